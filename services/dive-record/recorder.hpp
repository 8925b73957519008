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
#include <vector>

#include "dds/dive_topics.hpp"
#include "dds/reader.hpp"
#include "dds/strings.hpp"
#include "dds/waitset.hpp"

namespace dive::record {

// A recorder must not lose samples to its own history: keep every sample until it is written.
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
        reader_(p, topic_, recorder_profile(dds::profile_for<T>(qos))),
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
      auto& last = last_seq_[s.info.publication_handle];
      if (last != 0 && s.data.seq > last + 1) lost_ += s.data.seq - last - 1;
      last = s.data.seq;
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
    nlohmann::json j{{"topic", topic_.name()}, {"file", path_.filename().string()}, {"samples", samples_},
                     {"lost", lost_}, {"writers", last_seq_.size()}, {"read_errors", read_errors_},
                     {"sample_lost_status", reader_.sample_lost().total_count}};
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
  dds::Reader<T> reader_;
  dds::ReadCondition ready_;
  std::filesystem::path path_;
  std::ofstream out_;
  Row row_;
  std::map<std::uint64_t, std::uint64_t> last_seq_;
  std::uint64_t samples_ = 0, lost_ = 0, read_errors_ = 0;
  std::uint64_t unflushed_ = 0;  // rows written to the stream since its last successful flush
  std::string error_;
};

}  // namespace dive::record
