// Domain participant: the root of every other entity. Deleting it deletes all its children.
#pragma once

#include <cstdint>
#include <memory>

#include "dds/entity.hpp"
#include "dds/security.hpp"

namespace dive::dds {

class Participant : public Entity {
 public:
  // DDS_DOMAIN_DEFAULT takes the domain id from the Cyclone configuration (CYCLONEDDS_URI),
  // which defaults to 0. Secure unless `security.insecure`: the enclave is validated first
  // (SecurityError naming the file and the reason) and its credentials given to Cyclone's
  // builtin plugins; a creation Cyclone refuses throws SecurityError with Cyclone's logged reason.
  // Insecure: no DDS Security at all, a warning at creation and every kInsecureReminder.
  Participant(dds_domainid_t domain_id, const SecurityOptions& security);
  Participant(Participant&&) noexcept;
  Participant& operator=(Participant&&) noexcept;
  ~Participant();

  [[nodiscard]] dds_domainid_t domain_id() const;
  [[nodiscard]] bool secure() const noexcept { return !reminder_; }

  // Manual liveliness for writers with Liveliness::ManualByParticipant.
  void assert_liveliness() const;

 private:
  struct InsecureReminder;
  std::unique_ptr<InsecureReminder> reminder_;
};

// Wall-clock time in ns since the Unix epoch, for the stamp_ns field of samples. Never use it
// for dt, periods or deadlines (those use std::chrono::steady_clock).
std::int64_t wall_clock_ns() noexcept;

}  // namespace dive::dds
