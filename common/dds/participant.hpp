// Domain participant: the root of every other entity. Deleting it deletes all its children.
#pragma once

#include "dds/entity.hpp"

#include <cstdint>

namespace dive::dds {

class Participant : public Entity {
 public:
  // DDS_DOMAIN_DEFAULT takes the domain id from the Cyclone configuration (CYCLONEDDS_URI),
  // which defaults to 0.
  explicit Participant(dds_domainid_t domain_id = DDS_DOMAIN_DEFAULT);

  [[nodiscard]] dds_domainid_t domain_id() const;

  // Manual liveliness for writers with Liveliness::ManualByParticipant.
  void assert_liveliness() const;
};

// Wall-clock time in ns since the Unix epoch, for the stamp_ns field of samples. Never use it
// for dt, periods or deadlines (those use std::chrono::steady_clock).
std::int64_t wall_clock_ns() noexcept;

}  // namespace dive::dds
