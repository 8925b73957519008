#pragma once
// How long a program's DDS Security identity has left, as every program reports it: in its start-up log,
// in its heartbeat file (so the container healthcheck shows it) and in `divectl status`. Identities are
// valid for `dive-keystore init/add --days` (365 by default); an expired one is refused at start, so a
// certificate that runs out silently would stop the whole vehicle at its next restart. Pure: the time
// is passed in.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dive::node {

// What a program runs as: an enclave's identity, or no DDS Security at all.
struct SecurityIdentity {
  bool insecure = false;
  std::string enclave;                // empty when insecure
  std::int64_t not_after_unix_s = 0;  // the certificate's notAfter
  double warning_days = 30.0;         // services.yaml security.expiry_warning_days
};

struct ExpiryVerdict {
  double days_left = 0.0;  // negative once expired
  bool warning = false;    // within warning_days of the end
  bool expired = false;
  std::string text;        // e.g. "identity plant expires 2027-01-03T04:00:00Z (in 9.9 days): renew it ..."
};

[[nodiscard]] ExpiryVerdict judge_expiry(const SecurityIdentity& id, std::int64_t now_unix_s);

// One line for the heartbeat file: "identity <enclave> <not_after_unix_s> <warning_days>" or "insecure".
[[nodiscard]] std::string format_security_line(const SecurityIdentity& id);
// The inverse; nullopt when `line` is neither form.
[[nodiscard]] std::optional<SecurityIdentity> parse_security_line(std::string_view line);

// "2027-01-03T04:00:00Z"
[[nodiscard]] std::string utc_iso8601(std::int64_t unix_s);

}  // namespace dive::node
