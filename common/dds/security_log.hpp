// What Cyclone DDS logs, read for DDS Security refusals. Cyclone refuses a remote participant or endpoint
// (a failed handshake, permissions signed by another CA, a writer whose protection differs from the
// reader's) without any status or callback: the only trace is a warning or error line in its log. Every
// process therefore sends Cyclone's log through one sink that counts the refusals, so a service can report
// them (PlantStatus.security_refusals) instead of leaving them in a log nobody reads. Cyclone's own tracing
// still prints its lines as configured (config/cyclonedds.xml: warnings and errors to stderr); the sink adds
// one line per refusal with its kind and the count.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dive::dds {

enum class SecurityRefusal {
  kAuthentication,  // the handshake failed: an identity not from our identity CA, a bad signature
  kPermissions,     // the peer's permissions are not signed by our permissions CA, or grant no join
  kEndpoint,        // a remote reader or writer refused: protection mismatch, unsecured, not granted
};

[[nodiscard]] const char* refusal_name(SecurityRefusal r) noexcept;

// Pure: the refusal one Cyclone log message reports, if any. Messages that are not refusals -- among them
// "Remote secure participant ... not allowed", which Cyclone logs when a peer's first announcement arrives
// before its own handshake has finished and which the next announcement repairs -- give nullopt.
[[nodiscard]] std::optional<SecurityRefusal> security_refusal_in(std::string_view cyclone_message) noexcept;

// Installs the process-wide Cyclone log sink (idempotent; Participant does it).
void install_cyclone_log_sink();

// The refusals counted since the sink was installed (all participants of the process); each is logged
// with its kind.
[[nodiscard]] std::uint64_t security_refusals();

// While a CapturedLog lives, the warning and error lines Cyclone logs are also collected (participant
// creation puts them in its exception: Cyclone says why a plugin refused a file only in its log).
class CapturedLog {
 public:
  CapturedLog();
  ~CapturedLog();
  CapturedLog(const CapturedLog&) = delete;
  CapturedLog& operator=(const CapturedLog&) = delete;
  [[nodiscard]] std::string text() const;
};

}  // namespace dive::dds
