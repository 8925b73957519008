#pragma once
// divectl's JSON views of the wire samples (scripts and tests parse them: keys and units are stable).
// Every string from the wire goes through dive::node::sanitized (invalid UTF-8 bytes become '?'):
// nlohmann::json throws on invalid UTF-8 at dump(), and a peer's string<N> may lack its NUL.
// An event whose mode or reason is not an enumerator is skipped (dive::node::invalid_reason); the names
// are the supervisor's (supervision/mode.hpp), which names any other value "UNKNOWN(<value>)".
#include <cstdint>
#include <nlohmann/json.hpp>

#include "dds/dive_topics.hpp"

namespace dive::divectl {

// Angles in degrees, the rest in SI as on the wire.
nlohmann::json state_json(const dive_VehicleState& s);
// `now_ns` (wall) gives "age_s".
nlohmann::json plant_status_json(const dive_PlantStatus& p, std::int64_t now_ns);
nlohmann::json autopilot_status_json(const dive_AutopilotStatus& ap, std::int64_t now_ns);
nlohmann::json supervisor_event_json(const dive_SupervisorEvent& ev, std::int64_t now_ns);

}  // namespace dive::divectl
