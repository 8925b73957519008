#pragma once
// WriterProgress: the rule that a writer's samples move forward. Every dive writer numbers the samples
// it writes of a vehicle 1, 2, 3, ... (seq), and the plant numbers its steps; a sample whose seq is not
// above the last accepted one from the same writer and vehicle (a replay, a duplicate, a writer whose
// counter went wrong), or whose step went back, is refused with its reason, and nothing of it is
// remembered. Pure and header-only: no DDS, no clock.
//
// Keyed by (writer, instance) as the reader gives them (SampleInfo::publication_handle and
// instance_handle): one plant or autopilot process writes every vehicle of its fleet with one writer,
// each vehicle with its own sequence. A restarted process is a new DDS writer, so a new key whose
// sequence and steps start again: the watchdog still sees a restarted autopilot's status sequence start
// over (it compares across writers), and a restarted plant's steps and time go back as a new writer
// (TIME_RESET), neither refused here.
//
// Which fields move forward is the topic's (docs/wire-validation.md):
//   seq   strictly increasing on every topic;
//   step  never decreasing where the writer counts it itself (VehicleState, PlantStatus): a lockstep
//         plant republishes the state it waits on with the same step and a new seq, and sends several
//         statuses within a step. A command's or an autopilot status's step echoes the plant's, which
//         goes back when the plant restarts under the same autopilot: it is not held to this rule.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>

namespace dive::node {

class WriterProgress {
 public:
  // Past this many (writer, instance) pairs the one least recently accepted is forgotten: its next
  // sample, if it ever comes, starts again. Far above a fleet's writers (a plant, an autopilot and the
  // watchdog's two command writers per vehicle), it bounds the memory a churn of short-lived writers
  // (divectl, scripts) would otherwise take.
  static constexpr std::size_t kDefaultMaxKeys = 4096;

  explicit WriterProgress(std::size_t max_keys = kDefaultMaxKeys) : max_keys_(max_keys < 1 ? 1 : max_keys) {}

  // "" when the sample moves forward (it is then the writer's last), else why it is refused.
  // `step`: only for topics whose writer counts the step itself (see above).
  std::string check(std::uint64_t writer, std::uint64_t instance, std::uint64_t seq,
                    std::optional<std::uint64_t> step = std::nullopt) {
    const Key key{writer, instance};
    const auto it = last_.find(key);
    if (it != last_.end()) {
      const Last& last = it->second;
      if (seq <= last.seq) return refuse("seq " + std::to_string(seq) + " not above the writer's last " + std::to_string(last.seq));
      if (step && last.step && *step < *last.step)
        return refuse("step " + std::to_string(*step) + " before the writer's last " + std::to_string(*last.step));
      it->second = Last{seq, step, ++clock_};
      return {};
    }
    if (last_.size() >= max_keys_) forget_least_recent();
    last_.emplace(key, Last{seq, step, ++clock_});
    return {};
  }

  [[nodiscard]] std::uint64_t refused() const noexcept { return refused_; }
  [[nodiscard]] std::size_t writers() const noexcept { return last_.size(); }

 private:
  using Key = std::pair<std::uint64_t, std::uint64_t>;
  struct Last {
    std::uint64_t seq;
    std::optional<std::uint64_t> step;
    std::uint64_t used;  // clock_ when last accepted
  };

  std::string refuse(std::string why) {
    ++refused_;
    return why;
  }
  // O(keys), and only when a new key arrives at the bound.
  void forget_least_recent() {
    auto oldest = last_.begin();
    for (auto it = last_.begin(); it != last_.end(); ++it)
      if (it->second.used < oldest->second.used) oldest = it;
    last_.erase(oldest);
  }

  std::size_t max_keys_;
  std::map<Key, Last> last_;
  std::uint64_t clock_ = 0, refused_ = 0;
};

}  // namespace dive::node
