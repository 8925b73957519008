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
  bool try_write_raw(const void* sample) const;
  void write_dispose_raw(const void* sample) const;
  void dispose_raw(const void* sample) const;
  void unregister_raw(const void* sample) const;

 private:
  std::string topic_name_;
};

template <FlatSample T>
class Writer : public WriterBase {
 public:
  Writer(const Participant& participant, const Topic<T>& topic, const QosProfile& profile)
      : WriterBase(participant, topic.handle(), topic.name(), profile) {}

  void write(const T& sample) const { write_raw(&sample); }
  // Like write(), but a full history that stays full for max_blocking_time (a stalled reliable
  // reader) returns false instead of throwing: for loops that must keep running. Other errors throw.
  [[nodiscard]] bool try_write(const T& sample) const { return try_write_raw(&sample); }
  // Writes the sample and disposes its instance (the key, i.e. the vehicle, is gone).
  void write_dispose(const T& sample) const { write_dispose_raw(&sample); }
  void dispose(const T& key) const { dispose_raw(&key); }
  // Gives up this writer's claim on the instance of `key`: with exclusive ownership readers
  // accept the next-strongest writer at once, without waiting for a deadline or lease.
  void unregister_instance(const T& key) const { unregister_raw(&key); }
};

}  // namespace dive::dds
