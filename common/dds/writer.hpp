// Writer<T>: publishes samples of T on a Topic<T>.
#pragma once

#include "dds/entity.hpp"
#include "dds/participant.hpp"
#include "dds/qos.hpp"
#include "dds/status.hpp"
#include "dds/topic.hpp"

#include <cstddef>
#include <string>

namespace dive::dds {

// Outcome of Writer<T>::try_write: the dds_write return code, never an exception. Tests true when
// the sample was written, so `if (!w.try_write(s))` reads as before.
struct WriteStatus {
  dds_return_t rc = DDS_RETCODE_OK;
  explicit operator bool() const noexcept { return rc == DDS_RETCODE_OK; }
  // A reliable reader did not acknowledge within max_blocking_s (a stalled or stopped peer).
  [[nodiscard]] bool timed_out() const noexcept { return rc == DDS_RETCODE_TIMEOUT; }
  // "dds_write(dive/vehicle_state): <dds_strretcode> (-n)" style text for a log line.
  [[nodiscard]] std::string message(const std::string& topic, const char* call = "dds_write") const;
};

// The type-independent part; use Writer<T>.
class WriterBase : public Entity {
 public:
  [[nodiscard]] Matched publication_matched() const;
  [[nodiscard]] LivelinessLost liveliness_lost() const;
  [[nodiscard]] DeadlineMissed offered_deadline_missed() const;
  [[nodiscard]] IncompatibleQos offered_incompatible_qos() const;

  // Manual liveliness (Liveliness::ManualByTopic); every write() also asserts it.
  void assert_liveliness() const;

  // True once at least `count` readers are matched, false on timeout.
  bool wait_for_readers(std::size_t count, Duration timeout) const;
  // True once every matched reliable reader acknowledged everything written, false on timeout.
  bool wait_for_acks(Duration timeout) const;

  [[nodiscard]] const std::string& topic_name() const noexcept { return topic_name_; }

 protected:
  WriterBase(const Participant& participant, dds_entity_t topic, std::string topic_name,
             const QosProfile& profile);
  void write_raw(const void* sample) const;
  WriteStatus try_write_raw(const void* sample) const noexcept;
  void write_dispose_raw(const void* sample) const;
  void dispose_raw(const void* sample) const;
  void unregister_raw(const void* sample) const;
  WriteStatus try_unregister_raw(const void* sample) const noexcept;

 private:
  std::string topic_name_;
};

template <FlatSample T>
class Writer : public WriterBase {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const QosProfile& profile)
      : WriterBase(participant, topic.handle(), topic.name(), profile) {}

  void write(const T& sample) const { write_raw(&sample); }
  // Like write(), but never throws: a full history that stays full for max_blocking_time (a stalled
  // reliable reader, WriteStatus::timed_out()) or any other dds_write error comes back as the
  // status, for control loops that must count the error and keep running.
  [[nodiscard]] WriteStatus try_write(const T& sample) const noexcept { return try_write_raw(&sample); }
  // Writes the sample and disposes its instance (the key, i.e. the vehicle, is gone).
  void write_dispose(const T& sample) const { write_dispose_raw(&sample); }
  void dispose(const T& key) const { dispose_raw(&key); }
  // Gives up this writer's claim on the instance of `key`: with exclusive ownership readers
  // accept the next-strongest writer at once, without waiting for a deadline or lease.
  void unregister_instance(const T& key) const { unregister_raw(&key); }
  // As unregister_instance, but the dds_unregister_instance code comes back instead of an exception.
  [[nodiscard]] WriteStatus try_unregister_instance(const T& key) const noexcept { return try_unregister_raw(&key); }
};

}  // namespace dive::dds
