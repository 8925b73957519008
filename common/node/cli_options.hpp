#pragma once
// Options every program takes: --domain, --vehicle / --vehicles, --realtime, --config, --log-level, --heartbeat-file,
// --heartbeat-interval-ms, and the DDS Security ones --keystore, --enclave, --insecure (also from
// environment; the security ones also from services.yaml 'security', flag > env > file), plus --version
// (node/version.hpp). Options of the program go before or after a subcommand alike
// (`divectl depth 10 --domain 5` == `divectl --domain 5 depth 10`), and --help lists each option's
// environment variable and the ones Cyclone DDS reads (CYCLONEDDS_URI).
//
// The config directory (qos.yaml, services.yaml, ...), first match wins:
//   1. --config DIR
//   2. DIVE_CONFIG
//   3. <directory of the executable>/../share/dive/config, if it exists (an installed tree)
//   4. the source tree's config/ this binary was built from, if it exists (a build tree)
//   5. "config", relative to the working directory
// (3-5: node/install_paths.hpp.) A relative --config/DIVE_CONFIG is taken against the working directory.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dds/participant.hpp"
#include "node/credential_expiry.hpp"
#include "node/heartbeat.hpp"

namespace dive::node {

struct CommonOptions {
  int domain = 0;                // DIVE_DOMAIN
  std::string vehicle_id = "sub1";  // DIVE_VEHICLE_ID
  // --vehicles / DIVE_VEHICLES (node/fleet.hpp): the vehicles this process serves; when given it replaces
  // --vehicle. Resolved by add_common_options' parse callback, so it is never empty after parsing.
  std::vector<std::string> vehicle_ids = {"sub1"};
  // --realtime / DIVE_REALTIME: SCHED_FIFO, locked memory (node/realtime.hpp); refused loudly without the
  // capability. Off by default.
  bool realtime = false;
  std::string config_dir = "config";  // DIVE_CONFIG; add_common_options sets the located default (above)
  std::string log_level = "info";     // DIVE_LOG_LEVEL
  std::string heartbeat_file;         // DIVE_HEARTBEAT_FILE; empty = no heartbeat (node/heartbeat.hpp)
  int heartbeat_interval_ms = 250;    // DIVE_HEARTBEAT_INTERVAL_MS: rewrite the file at most this often
  // Unset = not given on the command line or in the environment: services.yaml 'security' decides.
  std::optional<std::string> keystore;  // DIVE_KEYSTORE: keystore root (tools/dive-keystore init DIR)
  std::string enclave;                  // DIVE_ENCLAVE; empty = the program's own (plant, operator, ...)
  std::optional<bool> insecure;         // DIVE_INSECURE: run without DDS Security (loudly logged)
  // DIVE_HOLD_ON_CREDENTIAL_ERROR: a refused credential (check_security) leaves the reason in the heartbeat
  // file and waits for SIGTERM before exiting 2, instead of exiting at once: under a restart policy
  // (compose) the container then stays up and unhealthy with the reason, instead of restarting forever.
  bool hold_on_credential_error = false;
};

// Call before adding subcommands: they inherit the fall-through and the --help footer.
void add_common_options(CLI::App& app, CommonOptions& o);
// Applies the log level to spdlog's default logger (after parsing).
void apply_logging(const CommonOptions& o);
// The service's heartbeat (disabled when no --heartbeat-file / DIVE_HEARTBEAT_FILE was given).
Heartbeat make_heartbeat(const CommonOptions& o);

// The exit code of a program whose credentials are missing or bad (as for a bad config key).
inline constexpr int kExitBadCredentials = 2;

// The participant's security: flag > env > <config>/services.yaml 'security'; a relative keystore
// is taken against the current directory; the enclave is `default_enclave` unless --enclave was
// given. Neither keystore nor insecure, or a bad enclave: dds::SecurityError (exit 2).
dds::SecurityOptions security_options(const CommonOptions& o, const std::string& default_enclave);

// For mains, right after parsing: resolves and validates the security options before anything else
// starts (a bad credential is reported on stderr as "<program>: <file>: <reason>"; returns 2) and
// stores the result in `o` (absolute keystore, enclave, insecure), so make_participant(o) needs no
// further look-ups. With o.hold_on_credential_error, a refusal first waits for SIGTERM or SIGINT. Returns 0
// when fine. Use as:
//   if (const int rc = dive::node::check_security(common, "plant", "dive-plant")) return rc;
int check_security(CommonOptions& o, const std::string& default_enclave, const std::string& program);
// What a program that passed check_security runs as: its identity and when it expires, or insecure.
SecurityIdentity security_identity(const CommonOptions& o);

// A participant on o.domain with security_options(o, o.enclave): secure unless o says insecure.
dds::Participant make_participant(const CommonOptions& o);
// The same without check_security first (tools, test programs): the enclave is `default_enclave`
// unless --enclave was given; a bad credential throws dds::SecurityError.
dds::Participant make_participant(const CommonOptions& o, const std::string& default_enclave);

}  // namespace dive::node
