#include "node/recorder_wait.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdint>

#include "dds/waitset.hpp"

namespace dive::node {

namespace {
// How often `stop` is asked while nothing matches: a service's shutdown signal wakes only its own waitset,
// so this is how late a SIGTERM during the wait can end it.
constexpr auto kStopPollSlice = std::chrono::milliseconds(200);

// Undoes the narrowed status masks and the attachments on every exit (the writers outlive the wait).
class MatchWait {
 public:
  MatchWait(const dds::Participant& participant, const std::vector<dds::WriterBase*>& writers)
      : waitset_(participant) {
    for (auto* writer : writers) {
      saved_.push_back({writer, writer->status_mask()});
      writer->set_status_mask(dds::Status::PublicationMatched);
      waitset_.attach(*writer);
    }
  }
  ~MatchWait() {
    for (const auto& [writer, mask] : saved_) {
      waitset_.detach(*writer);
      writer->set_status_mask(mask);
    }
  }
  MatchWait(const MatchWait&) = delete;
  MatchWait& operator=(const MatchWait&) = delete;

  void wait(dds::Duration timeout) { (void)waitset_.wait(timeout); }

 private:
  dds::WaitSet waitset_;
  std::vector<std::pair<dds::WriterBase*, dds::Status>> saved_;
};
}  // namespace

bool keep_all_reader_matched(const dds::WriterBase& writer) {
  std::vector<dds_instance_handle_t> readers(8);
  dds_return_t n = 0;
  while (true) {  // the count comes back even when it is more than the room given
    n = dds_get_matched_subscriptions(writer.handle(), readers.data(), readers.size());
    if (n < 0) return false;
    if (static_cast<std::size_t>(n) <= readers.size()) break;
    readers.resize(static_cast<std::size_t>(n));
  }
  for (dds_return_t i = 0; i < n; ++i) {
    dds_builtintopic_endpoint_t* reader = dds_get_matched_subscription_data(writer.handle(), readers[i]);
    if (reader == nullptr) continue;  // unmatched since
    dds_history_kind_t kind = DDS_HISTORY_KEEP_LAST;
    std::int32_t depth = 0;
    const bool keep_all = dds_qget_history(reader->qos, &kind, &depth) && kind == DDS_HISTORY_KEEP_ALL;
    dds_builtintopic_free_endpoint(reader);
    if (keep_all) return true;
  }
  return false;
}

RecorderWait wait_for_recorder(const char* service, const dds::Participant& participant,
                               const std::vector<dds::WriterBase*>& writers, double timeout_s,
                               const std::function<bool()>& stop) {
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  const auto deadline = started + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  RecorderWait out;
  const auto unmatched = [&] {
    std::vector<std::string> topics;
    for (const auto* w : writers)
      if (!keep_all_reader_matched(*w)) topics.push_back(w->topic_name());
    return topics;
  };
  spdlog::info("{}: waiting up to {} s for the recorder (a reader keeping every sample) on its {} writers before "
               "the first write", service, timeout_s, writers.size());
  {
    MatchWait matched(participant, writers);
    while (true) {
      // Reading each writer's status resets it, so the next match triggers the waitset again.
      for (const auto* w : writers) (void)w->publication_matched();
      out.unmatched_topics = unmatched();
      if (out.unmatched_topics.empty()) {
        out.matched = true;
        break;
      }
      if (stop()) {
        out.stopped = true;
        break;
      }
      const auto now = Clock::now();
      if (now >= deadline) break;
      matched.wait(std::min<dds::Duration>(kStopPollSlice, deadline - now));
    }
  }
  out.waited_s = std::chrono::duration<double>(Clock::now() - started).count();
  if (out.matched) {
    spdlog::info("{}: recorder matched after {:.3f} s", service, out.waited_s);
  } else if (!out.stopped) {
    std::string topics;
    for (const auto& t : out.unmatched_topics) topics += (topics.empty() ? "" : ", ") + t;
    spdlog::warn("{}: no recorder matched on {} after {:.3f} s: writing anyway (a recording misses what these "
                 "writers write until it matches them)",
                 service, topics, out.waited_s);
  }
  return out;
}

}  // namespace dive::node
