// Move-only owner of one Cyclone entity handle: exactly one dds_delete per handle.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <functional>

namespace dive::dds {

// Communication statuses, usable as a mask (Status::A | Status::B).
enum class Status : std::uint32_t {
  None = 0,
  DataAvailable = DDS_DATA_AVAILABLE_STATUS,
  RequestedDeadlineMissed = DDS_REQUESTED_DEADLINE_MISSED_STATUS,
  RequestedIncompatibleQos = DDS_REQUESTED_INCOMPATIBLE_QOS_STATUS,
  LivelinessChanged = DDS_LIVELINESS_CHANGED_STATUS,
  SubscriptionMatched = DDS_SUBSCRIPTION_MATCHED_STATUS,
  SampleLost = DDS_SAMPLE_LOST_STATUS,
  SampleRejected = DDS_SAMPLE_REJECTED_STATUS,
  OfferedDeadlineMissed = DDS_OFFERED_DEADLINE_MISSED_STATUS,
  OfferedIncompatibleQos = DDS_OFFERED_INCOMPATIBLE_QOS_STATUS,
  LivelinessLost = DDS_LIVELINESS_LOST_STATUS,
  PublicationMatched = DDS_PUBLICATION_MATCHED_STATUS,
};

constexpr Status operator|(Status a, Status b) noexcept {
  return static_cast<Status>(static_cast<std::uint32_t>(a) | static_cast<std::uint32_t>(b));
}

// A relative timeout; Infinite waits forever.
using Duration = std::chrono::nanoseconds;
inline constexpr Duration kInfinite = Duration::max();

// Converts to a dds_duration_t, mapping kInfinite (and anything beyond) to DDS_INFINITY.
dds_duration_t to_dds_duration(Duration d) noexcept;

class Entity {
 public:
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept;
  Entity& operator=(Entity&& other) noexcept;

  [[nodiscard]] dds_entity_t handle() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ > 0; }

  // DDS instance handle of this entity; equals dds_sample_info_t::publication_handle of the
  // samples a writer wrote.
  [[nodiscard]] std::uint64_t instance_handle() const;

  // Which statuses make this entity trigger a WaitSet it is attached to.
  void set_status_mask(Status mask);
  [[nodiscard]] Status status_mask() const;

 protected:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  ~Entity();

  // Blocks until `done()` is true or `timeout` passes, re-evaluating `done()` whenever one of
  // `statuses` changes on this entity. `done()` must read (and so reset) those statuses.
  // The status mask is narrowed to `statuses` while waiting and restored afterwards.
  bool wait_for_status(Status statuses, Duration timeout, const std::function<bool()>& done) const;

 private:
  void reset() noexcept;
  dds_entity_t handle_ = 0;
};

}  // namespace dive::dds
