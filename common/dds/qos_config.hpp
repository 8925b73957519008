// QoS profiles from YAML (config/qos.yaml). Format:
//
//   profiles:
//     command:
//       reliability: reliable        # reliable | best_effort
//       max_blocking_s: 0.1          # [0, 60]
//       history: keep_last           # keep_last | keep_all
//       depth: 4                     # [1, 100000], keep_last only
//       durability: volatile         # volatile | transient_local
//       deadline_s: 0.25             # [0, 3600], 0 = infinite
//       liveliness: manual_by_topic  # automatic | manual_by_participant | manual_by_topic
//       lease_s: 0.5                 # [0, 3600], 0 = infinite
//       ownership: exclusive         # shared | exclusive
//       strength: 20                 # [0, 2147483647], writers only
//     command_backup:
//       base: command                # start from another profile, then override
//       strength: 10
//
// Every key is optional (defaults: QosProfile's); unknown keys and bad values are errors. The file is
// read through the same validating reader as every other config file (config/param_reader.hpp), so
// an error reads "<file>: profiles.<name>.<key>: <why> (allowed: ...) [line N]" and is a
// config::ConfigError: every program exits 2 on it.
#pragma once

#include "dds/qos.hpp"

#include <string>
#include <string_view>

namespace dive::dds {

// Loads and validates every profile. Throws config::ConfigError (a std::runtime_error) naming the
// file, the key path (e.g. "profiles.command.deadline_s") and the allowed values or range.
QosProfiles load_qos_profiles(const std::string& path);

// Same, from YAML text; `origin` names the source in error messages.
QosProfiles parse_qos_profiles(std::string_view yaml_text, std::string_view origin = "<string>");

// The profile called `name`; throws config::ConfigError listing the known names if absent.
const QosProfile& find_profile(const QosProfiles& profiles, const std::string& name);

}  // namespace dive::dds
