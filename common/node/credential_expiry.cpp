#include "node/credential_expiry.hpp"

#include <cstdio>
#include <ctime>
#include <sstream>

namespace dive::node {

namespace {
constexpr double kSecondsPerDay = 86400.0;
constexpr std::string_view kIdentity = "identity ", kInsecure = "insecure";
}  // namespace

std::string utc_iso8601(std::int64_t unix_s) {
  const std::time_t t = static_cast<std::time_t>(unix_s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

ExpiryVerdict judge_expiry(const SecurityIdentity& id, std::int64_t now_unix_s) {
  ExpiryVerdict v;
  if (id.insecure) {
    v.text = "INSECURE: DDS Security is off, anyone on the network can command the vehicle";
    return v;
  }
  v.days_left = static_cast<double>(id.not_after_unix_s - now_unix_s) / kSecondsPerDay;
  v.expired = v.days_left <= 0.0;
  v.warning = !v.expired && v.days_left <= id.warning_days;
  char buf[256];
  if (v.expired) {
    std::snprintf(buf, sizeof buf, "EXPIRED: identity %s expired %s (%.1f days ago): renew it (dive-keystore renew)",
                  id.enclave.c_str(), utc_iso8601(id.not_after_unix_s).c_str(), -v.days_left);
  } else if (v.warning) {
    std::snprintf(buf, sizeof buf,
                  "WARNING: identity %s expires %s (in %.1f days, warning from %.0f days): renew it (dive-keystore renew)",
                  id.enclave.c_str(), utc_iso8601(id.not_after_unix_s).c_str(), v.days_left, id.warning_days);
  } else {
    std::snprintf(buf, sizeof buf, "identity %s expires %s (in %.0f days)", id.enclave.c_str(),
                  utc_iso8601(id.not_after_unix_s).c_str(), v.days_left);
  }
  v.text = buf;
  return v;
}

std::string format_security_line(const SecurityIdentity& id) {
  if (id.insecure) return std::string(kInsecure);
  std::ostringstream o;
  o << kIdentity << id.enclave << ' ' << id.not_after_unix_s << ' ' << id.warning_days;
  return o.str();
}

std::optional<SecurityIdentity> parse_security_line(std::string_view line) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  SecurityIdentity id;
  if (line == kInsecure) {
    id.insecure = true;
    return id;
  }
  if (line.substr(0, kIdentity.size()) != kIdentity) return std::nullopt;
  std::istringstream in{std::string(line.substr(kIdentity.size()))};
  std::string rest;
  if (!(in >> id.enclave >> id.not_after_unix_s >> id.warning_days) || (in >> rest)) return std::nullopt;
  return id;
}

}  // namespace dive::node
