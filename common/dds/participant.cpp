#include "dds/participant.hpp"

#include "dds/error.hpp"

#include <string>

namespace dive::dds {

namespace {
dds_entity_t create_participant(dds_domainid_t domain_id) {
  const dds_entity_t rc = dds_create_participant(domain_id, nullptr, nullptr);
  const std::string domain =
      domain_id == DDS_DOMAIN_DEFAULT ? std::string("default domain") : "domain " + std::to_string(domain_id);
  return check(rc, "dds_create_participant", domain);
}
}  // namespace

Participant::Participant(dds_domainid_t domain_id) : Entity(create_participant(domain_id)) {}

dds_domainid_t Participant::domain_id() const {
  dds_domainid_t id = 0;
  check(dds_get_domainid(handle(), &id), "dds_get_domainid");
  return id;
}

void Participant::assert_liveliness() const {
  check(dds_assert_liveliness(handle()), "dds_assert_liveliness(participant)");
}

std::int64_t wall_clock_ns() noexcept { return dds_time(); }

}  // namespace dive::dds
