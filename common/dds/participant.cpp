#include "dds/participant.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>

#include "dds/error.hpp"
#include "dds/security_log.hpp"

namespace dive::dds {

namespace {
// How often an insecure participant repeats its warning: often enough that a long log of an
// unsecured run cannot be read without seeing it, rare enough not to drown the service's lines.
constexpr std::chrono::seconds kInsecureReminder{60};

std::string domain_name(dds_domainid_t domain_id) {
  return domain_id == DDS_DOMAIN_DEFAULT ? std::string("default domain") : "domain " + std::to_string(domain_id);
}

void warn_insecure(dds_domainid_t domain_id) {
  spdlog::warn("INSECURE: DDS Security is OFF on {} (--insecure / DIVE_INSECURE / security.insecure): any process "
               "on the network can read every topic and command the vehicle",
               domain_name(domain_id));
}

dds_entity_t create_insecure(dds_domainid_t domain_id) {
  install_cyclone_log_sink();
  warn_insecure(domain_id);
  return check(dds_create_participant(domain_id, nullptr, nullptr), "dds_create_participant", domain_name(domain_id));
}

dds_entity_t create_secure(dds_domainid_t domain_id, const SecurityOptions& security) {
  validate_enclave(security);
  std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)> qos(dds_create_qos(), &dds_delete_qos);
  if (!qos) throw SecurityError("dds_create_qos: out of memory");
  set_security_properties(qos.get(), security);
  const CapturedLog capture;
  const dds_entity_t rc = dds_create_participant(domain_id, qos.get(), nullptr);
  if (rc < 0)
    throw SecurityError("dds_create_participant(" + domain_name(domain_id) + ", enclave " +
                        enclave_dir(security).string() + "): " + dds_strretcode(rc) + " (" + std::to_string(rc) +
                        "): " + (capture.text().empty() ? "Cyclone logged no reason" : capture.text()));
  spdlog::info("DDS Security on: {} as enclave {}", domain_name(domain_id), enclave_dir(security).string());
  return rc;
}
}  // namespace

struct Participant::InsecureReminder {
  std::mutex mutex;
  std::condition_variable_any wake;
  std::jthread thread;
  explicit InsecureReminder(dds_domainid_t domain_id)
      : thread([this, domain_id](const std::stop_token& stop) {
          std::unique_lock lock(mutex);
          while (!wake.wait_for(lock, stop, kInsecureReminder, [] { return false; }) && !stop.stop_requested())
            warn_insecure(domain_id);
        }) {}
};

Participant::Participant(dds_domainid_t domain_id, const SecurityOptions& security)
    : Entity(security.insecure ? create_insecure(domain_id) : create_secure(domain_id, security)),
      reminder_(security.insecure ? std::make_unique<InsecureReminder>(domain_id) : nullptr) {}

Participant::Participant(Participant&&) noexcept = default;
Participant& Participant::operator=(Participant&&) noexcept = default;
Participant::~Participant() = default;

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
