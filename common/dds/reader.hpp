// Reader<T>: receives samples of T from a Topic<T>.
#pragma once

#include "dds/entity.hpp"
#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "dds/status.hpp"
#include "dds/topic.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dive::dds {

enum class InstanceState { Alive, NotAliveDisposed, NotAliveNoWriters };

struct SampleInfo {
  // False for an "invalid sample": only the key fields are set and it merely reports an
  // instance state change (its writers were deleted, lost liveliness, or disposed it).
  bool valid_data = false;
  InstanceState instance_state = InstanceState::Alive;
  std::int64_t source_timestamp_ns = 0;  // set by the writer at write()
  std::uint64_t instance_handle = 0;
  std::uint64_t publication_handle = 0;  // the writer's Entity::instance_handle()
};

template <typename T>
struct Sample {
  T data;
  SampleInfo info;
};

// The type-independent part; use Reader<T>.
class ReaderBase : public Entity {
 public:
  [[nodiscard]] DeadlineMissed requested_deadline_missed() const;
  [[nodiscard]] LivelinessChanged liveliness_changed() const;
  [[nodiscard]] Matched subscription_matched() const;
  [[nodiscard]] IncompatibleQos requested_incompatible_qos() const;
  [[nodiscard]] SampleLost sample_lost() const;

  // True once at least `count` writers are matched, false on timeout.
  bool wait_for_writers(std::size_t count, Duration timeout) const;
  // True once an unread sample (valid or not) is in the reader, false on timeout.
  bool wait_for_data(Duration timeout) const;

  [[nodiscard]] const std::string& topic_name() const noexcept { return topic_name_; }

 protected:
  ReaderBase(const Participant& participant, dds_entity_t topic, std::string topic_name,
             const QosProfile& profile);
  // dds_take (take = true) or dds_read into caller-owned samples; returns the count.
  std::size_t fetch(bool take, void** samples, std::vector<SampleInfo>& infos, std::size_t max) const;
  // As fetch, but returns the dds_take/dds_read return code (count, or a negative error) instead of throwing.
  dds_return_t try_fetch(bool take, void** samples, std::vector<SampleInfo>& infos, std::size_t max) const;

 private:
  std::string topic_name_;
};

template <FlatSample T>
class Reader : public ReaderBase {
 public:
  static constexpr std::size_t kBatch = 32;

  Reader(const Participant& participant, const Topic<T>& topic, const QosProfile& profile)
      : ReaderBase(participant, topic.handle(), topic.name(), profile) {}

  // Removes up to `max` samples, oldest first per instance, including invalid ones.
  std::vector<Sample<T>> take_samples(std::size_t max = kBatch) const { return fetch_samples(true, max); }
  // As take_samples but leaves them in the reader (marked read).
  std::vector<Sample<T>> read_samples(std::size_t max = kBatch) const { return fetch_samples(false, max); }

  // Removes up to `max` samples and returns the valid ones.
  std::vector<T> take(std::size_t max = kBatch) const { return valid_only(fetch_samples(true, max)); }
  std::vector<T> read(std::size_t max = kBatch) const { return valid_only(fetch_samples(false, max)); }

  // Like take_samples(), but a dds_take error is returned (negative; `out` is then empty) instead of
  // thrown: for control loops that count the error and keep running. Returns the count otherwise.
  dds_return_t try_take_samples(std::vector<Sample<T>>& out, std::size_t max = kBatch) const {
    auto& buf = scratch(max);
    std::vector<SampleInfo> infos;
    out.clear();
    const dds_return_t n = try_fetch(true, buf.ptrs.data(), infos, max);
    for (dds_return_t i = 0; i < n; ++i) out.push_back(Sample<T>{buf.take(static_cast<std::size_t>(i)), infos[static_cast<std::size_t>(i)]});
    return n;
  }

  // take() for control loops: never throws; a failed dds_take is counted in `errors` and yields nothing,
  // so one bad take costs one cycle, not the loop.
  std::vector<T> take_counting(std::uint64_t& errors, std::size_t max = kBatch) const {
    std::vector<Sample<T>> samples;
    std::vector<T> out;
    if (try_take_samples(samples, max) < 0) {
      ++errors;
      return out;
    }
    for (auto& s : samples)
      if (s.info.valid_data) out.push_back(s.data);
    return out;
  }

  // Removes everything the reader holds and returns the newest valid sample, if any.
  std::optional<T> take_latest() const {
    std::optional<T> latest;
    while (true) {
      auto batch = fetch_samples(true, kBatch);
      for (auto& s : batch) {
        if (s.info.valid_data) {
          latest = s.data;
        }
      }
      if (batch.size() < kBatch) {
        return latest;
      }
    }
  }

 private:
  std::vector<Sample<T>> fetch_samples(bool take, std::size_t max) const {
    auto& buf = scratch(max);
    std::vector<SampleInfo> infos;
    const std::size_t n = fetch(take, buf.ptrs.data(), infos, max);
    std::vector<Sample<T>> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(Sample<T>{buf.take(i), infos[i]});
    return out;
  }

  // What dds_take/dds_read deserialise into: one buffer per thread and type, grown to the largest
  // `max` asked and kept value-initialised between calls (take() clears the entry it hands out), so a
  // call costs O(samples returned). A fresh zeroed buffer of `max` samples per call was most of
  // dive-record's own CPU in a lockstep soak (6 readers, 256 each, ~3 wake-ups per step).
  struct Scratch {
    std::vector<T> data;
    std::vector<void*> ptrs;
    T take(std::size_t i) {
      T sample = data[i];
      data[i] = T{};
      return sample;
    }
  };
  static Scratch& scratch(std::size_t max) {
    thread_local Scratch buf;
    if (buf.data.size() < max) {
      buf.data.resize(max);
      buf.ptrs.resize(max);
      for (std::size_t i = 0; i < max; ++i) buf.ptrs[i] = &buf.data[i];  // after the resize: it may move
    }
    return buf;
  }

  static std::vector<T> valid_only(const std::vector<Sample<T>>& samples) {
    std::vector<T> out;
    out.reserve(samples.size());
    for (const auto& s : samples) {
      if (s.info.valid_data) {
        out.push_back(s.data);
      }
    }
    return out;
  }
};

}  // namespace dive::dds
