#include "dds/security_log.hpp"

#include <dds/dds.h>
#include <spdlog/spdlog.h>

#include <array>
#include <mutex>
#include <utility>

namespace dive::dds {

namespace {
// Cyclone 0.10's own words for a refusal (src/core/ddsi/src/ddsi_handshake.c, ddsi_security_omg.c).
constexpr std::array<std::pair<std::string_view, SecurityRefusal>, 12> kRefusalMessages{{
    {"Validate remote identity failed", SecurityRefusal::kAuthentication},
    {"validate remote identity failed", SecurityRefusal::kAuthentication},
    {"Begin handshake reply failed", SecurityRefusal::kAuthentication},
    {"Begin handshake request failed", SecurityRefusal::kAuthentication},
    {"Process handshake failed", SecurityRefusal::kAuthentication},
    {"permissions from plugin", SecurityRefusal::kPermissions},
    {"Plugin does not allow remote participant", SecurityRefusal::kPermissions},
    {"Could not authenticate_peer_credential_token", SecurityRefusal::kPermissions},
    {"security_attributes mismatch", SecurityRefusal::kEndpoint},
    {"Non secure remote writer", SecurityRefusal::kEndpoint},
    {"Non secure remote reader", SecurityRefusal::kEndpoint},
    {"Access control does not allow remote", SecurityRefusal::kEndpoint},
}};

struct SinkState {
  std::mutex mutex;
  std::uint64_t refusals = 0;
  int captures = 0;
  std::string captured;
};

SinkState& state() {
  static SinkState s;  // never destroyed before Cyclone's threads: a function-local static outlives main
  return s;
}

void sink(void*, const dds_log_data_t* d) {
  if ((d->priority & (DDS_LC_FATAL | DDS_LC_ERROR | DDS_LC_WARNING)) == 0) return;
  std::string line(d->message, d->size);  // the sink gets the text without Cyclone's line header
  while (!line.empty() && (line.back() == '\n' || line.back() == ' ')) line.pop_back();
  const auto refusal = security_refusal_in(line);
  std::uint64_t refused = 0;
  {
    auto& s = state();
    const std::lock_guard lock(s.mutex);
    if (s.captures > 0) {
      if (!s.captured.empty()) s.captured += "; ";
      s.captured += line;
    }
    if (refusal) refused = ++s.refusals;
  }
  // Cyclone's own tracing prints every line as configured (config/cyclonedds.xml Tracing: warnings to
  // stderr); this adds the verdict and the count to a refusal's.
  if (refusal) spdlog::warn("DDS Security refused a remote peer ({}), {} so far", refusal_name(*refusal), refused);
}
}  // namespace

const char* refusal_name(SecurityRefusal r) noexcept {
  switch (r) {
    case SecurityRefusal::kAuthentication: return "authentication";
    case SecurityRefusal::kPermissions: return "permissions";
    case SecurityRefusal::kEndpoint: return "endpoint";
  }
  return "unknown";
}

std::optional<SecurityRefusal> security_refusal_in(std::string_view cyclone_message) noexcept {
  for (const auto& [words, refusal] : kRefusalMessages)
    if (cyclone_message.find(words) != std::string_view::npos) return refusal;
  return std::nullopt;
}

void install_cyclone_log_sink() {
  static std::once_flag once;
  std::call_once(once, [] { dds_set_log_sink(&sink, nullptr); });
}

std::uint64_t security_refusals() {
  auto& s = state();
  const std::lock_guard lock(s.mutex);
  return s.refusals;
}

CapturedLog::CapturedLog() {
  install_cyclone_log_sink();
  auto& s = state();
  const std::lock_guard lock(s.mutex);
  if (s.captures++ == 0) s.captured.clear();
}

CapturedLog::~CapturedLog() {
  auto& s = state();
  const std::lock_guard lock(s.mutex);
  --s.captures;
}

std::string CapturedLog::text() const {
  auto& s = state();
  const std::lock_guard lock(s.mutex);
  return s.captured;
}

}  // namespace dive::dds
