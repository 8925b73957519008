#pragma once
// One recorded topic: a reader that keeps every sample, its CSV file and per-writer sequence tracking.
// A file that cannot be written (full disk, I/O error) sets write_error(), and the recording must stop
// (record_loop.cpp); a DDS take error is counted ("read_errors") and recording goes on.
#include <spdlog/spdlog.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"
#include "node/vehicle_grant.hpp"

namespace dive::record {

// A recorder must not lose samples to its own history: keep every sample until it is written.
// Every writer of a topic: for the commands, the autopilot's partition and the watchdog's; for the operators'
// requests, the default partition and every vehicle's.
template <typename T>
dds::QosProfile observer_profile(const dds::QosProfiles& qos) {
  if constexpr (std::is_same_v<T, dive_HydroplaneCommand>) return dds::find_profile(qos, "command_observer");
  else if constexpr (std::is_same_v<T, dive_DepthReference> || std::is_same_v<T, dive_OperatorRequest>)
    return node::hearing_every_vehicle(dds::profile_for<T>(qos));
  else return dds::profile_for<T>(qos);
}

inline dds::QosProfile recorder_profile(dds::QosProfile p) {
  p.history = dds::History::KeepAll;
  return p;
}

// A string field as one CSV cell: a peer's text must not add columns or rows.
inline std::string csv_text(std::string s) {
  for (char& c : s) {
    if (c == ',') c = ';';
    else if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

// What one writer's samples of one vehicle say about themselves. Every writer numbers the samples it
// writes 1, 2, ... per vehicle (idl/dive.idl), so the seq of a received sample is how many that writer had
// written by then: the ones missing are those before the first received (first - 1) and the gaps after.
struct WriterSequence {
  std::uint64_t first = 0, last = 0;  // seq of the first and the highest sample received
  std::uint64_t received = 0;         // samples received (rows written)
  std::uint64_t missing_before_first = 0, missing_in_gaps = 0;
  std::uint64_t repeated = 0;         // a seq at or below the highest already received (never expected)

  void observe(std::uint64_t seq) {
    ++received;
    if (received == 1) {
      first = last = seq;
      missing_before_first = seq > 0 ? seq - 1 : 0;
      return;
    }
    if (seq <= last) {
      ++repeated;
      return;
    }
    missing_in_gaps += seq - last - 1;
    last = seq;
  }
  [[nodiscard]] std::uint64_t lost() const { return missing_before_first + missing_in_gaps; }
};

// One topic: a reader, its CSV file and per-writer sequence tracking.
class TopicRecorder {
 public:
  virtual ~TopicRecorder() = default;
  // Takes what arrived and appends it to the CSV; returns the number of samples taken.
  virtual std::size_t drain() = 0;
  // Pushes the buffered rows to the file (a failure sets write_error()).
  virtual void flush() = 0;
  virtual const dds::Entity& condition() const = 0;
  virtual nlohmann::json summary() const = 0;
  // Set once the file failed: "<path>: <strerror>"; the recording must stop.
  [[nodiscard]] virtual const std::string& write_error() const = 0;
  // Flushes and closes the file; false (and write_error()) if that failed.
  virtual bool close() = 0;
};

template <typename T>
class Recorder final : public TopicRecorder {
 public:
  using Row = std::function<void(std::ostream&, const T&)>;
  Recorder(const dds::Participant& p, const dds::QosProfiles& qos, const std::filesystem::path& dir,
           const std::string& file, const std::string& header, Row row)
      : topic_(dds::make_topic<T>(p, qos)),
        reliable_(dds::profile_for<T>(qos).reliability == dds::Reliability::Reliable),
        exclusive_(dds::profile_for<T>(qos).ownership == dds::Ownership::Exclusive),
        reader_(p, topic_, recorder_profile(observer_profile<T>(qos))),
        ready_(reader_),
        path_(dir / file),
        out_(path_),
        row_(std::move(row)) {
    if (!out_) throw std::runtime_error("cannot write " + path_.string() + ": " + std::strerror(errno));
    // Every double with 17 significant digits, which read back to the same bits: `dive-soak replay`
    // compares two recordings for a bit-identical trajectory.
    out_.precision(std::numeric_limits<double>::max_digits10);
    out_ << "recv_ns,writer,vehicle_id,seq,stamp_ns," << header << '\n';
    flush();
  }
  std::size_t drain() override {
    if (!error_.empty()) return 0;  // the file is dead: leave the samples in the reader
    std::vector<dds::Sample<T>> samples;
    if (const auto rc = reader_.try_take_samples(samples, 256); rc < 0) {
      if (++read_errors_ == 1 || read_errors_ % 100 == 0)
        spdlog::warn("dive-record: dds_take({}): {} ({} read errors so far)", topic_.name(), dds_strretcode(rc),
                     read_errors_);
      return 0;
    }
    std::size_t taken = 0;
    errno = 0;  // so a failure of the stream's own buffer write below reports its errno, not a stale one
    for (const auto& s : samples) {
      if (!s.info.valid_data) continue;
      ++taken;
      sequences_[{s.info.publication_handle, dds::get_string(s.data.vehicle_id)}].observe(s.data.seq);
      ++samples_;
      ++unflushed_;
      out_ << dds::wall_clock_ns() << ',' << s.info.publication_handle << ','
           << csv_text(dds::get_string(s.data.vehicle_id)) << ',' << s.data.seq << ',' << s.data.stamp_ns << ',';
      row_(out_, s.data);
      out_ << '\n';
    }
    // The stream writes by itself when its buffer fills; a failure there shows at once.
    if (!out_ && error_.empty()) error_ = path_.string() + ": " + (errno != 0 ? std::strerror(errno) : "write failed");
    return taken;
  }
  const dds::Entity& condition() const override { return ready_; }
  nlohmann::json summary() const override {
    std::uint64_t lost = 0;
    nlohmann::json writers = nlohmann::json::array();
    for (const auto& [key, w] : sequences_) {
      lost += w.lost();
      writers.push_back({{"writer", key.first}, {"vehicle_id", key.second}, {"first_seq", w.first},
                         {"last_seq", w.last}, {"received", w.received},
                         {"missing_before_first", w.missing_before_first}, {"missing_in_gaps", w.missing_in_gaps},
                         {"repeated", w.repeated}});
    }
    nlohmann::json j{{"topic", topic_.name()}, {"file", path_.filename().string()}, {"reliable", reliable_}, {"exclusive", exclusive_},
                     {"samples", samples_}, {"lost", lost}, {"writers", std::move(writers)},
                     {"read_errors", read_errors_}, {"sample_lost_status", reader_.sample_lost().total_count}};
    if (!error_.empty()) {
      j["write_error"] = error_;
      // Received but maybe not on disk: written to the stream after its last successful flush.
      j["rows_unwritten"] = unflushed_;
    }
    return j;
  }
  const std::string& write_error() const override { return error_; }
  bool close() override {
    if (out_.is_open()) {
      flush();
      out_.close();
      if (out_.fail() && error_.empty()) error_ = path_.string() + ": " + std::strerror(errno);
    }
    return error_.empty();
  }

  void flush() override {
    if (!error_.empty()) return;
    errno = 0;
    out_.flush();
    if (!out_) {
      // errno is that of the failed write(2) (ENOSPC on a full disk); 0 if the stream failed otherwise.
      error_ = path_.string() + ": " + (errno != 0 ? std::strerror(errno) : "write failed");
      return;
    }
    unflushed_ = 0;
  }

 private:
  dds::Topic<T> topic_;
  bool reliable_;  // the topic's QoS (qos.yaml): a lost sample there is a failure, best effort only a figure
  // Exclusive ownership: this reader, like every reader of the topic, keeps only the strongest live writer's
  // samples per vehicle; DDS drops the others before they are taken and counts them in SAMPLE_LOST.
  bool exclusive_;
  dds::Reader<T> reader_;
  dds::ReadCondition ready_;
  std::filesystem::path path_;
  std::ofstream out_;
  Row row_;
  std::map<std::pair<std::uint64_t, std::string>, WriterSequence> sequences_;  // by (writer, vehicle_id)
  std::uint64_t samples_ = 0, read_errors_ = 0;
  std::uint64_t unflushed_ = 0;  // rows written to the stream since its last successful flush
  std::string error_;
};

}  // namespace dive::record
