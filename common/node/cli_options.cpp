#include "node/cli_options.hpp"

#include <ctime>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <pthread.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "config/param_reader.hpp"
#include "node/fleet.hpp"
#include "node/install_paths.hpp"
#include "node/service_config.hpp"
#include "node/version.hpp"

namespace dive::node {

namespace {
// Read by Cyclone DDS itself (CYCLONEDDS_URI) or by the shipped config/cyclonedds.xml, so no option shows them.
constexpr const char* kDdsEnvironmentFooter =
    "Environment read by Cyclone DDS:\n"
    "  CYCLONEDDS_URI          Cyclone XML configuration, e.g. file://<config>/cyclonedds.xml\n"
    "  DIVE_DDS_INTERFACE      network interface (in config/cyclonedds.xml)\n"
    "  DIVE_DDS_AUTODETERMINE  true|false: let Cyclone pick the interface (in config/cyclonedds.xml)\n"
    "  CYCLONEDDS_VERBOSITY    Cyclone's log verbosity (in config/cyclonedds.xml)\n"
    "Config directory: --config > DIVE_CONFIG > <exe dir>/../share/dive/config > the build's source config/ > "
    "./config";
}  // namespace

void add_common_options(CLI::App& app, CommonOptions& o) {
  // Subcommands created after this inherit both: global options are accepted after the subcommand too.
  app.fallthrough();
  app.footer(kDdsEnvironmentFooter);
  add_version_flag(app);
  o.config_dir = default_config_dir();
  // 0..230: config/cyclonedds.xml's unicast ports for 100 participant indices per host stay below 65536.
  app.add_option("--domain", o.domain, "DDS domain id")->envname("DIVE_DOMAIN")->check(CLI::Range(0, 230))
      ->capture_default_str();
  app.add_option("--vehicle", o.vehicle_id, "Vehicle id (DDS key)")
      ->envname("DIVE_VEHICLE_ID")
      ->check([](const std::string& id) {
        return valid_vehicle_id(id) ? std::string{} : "1 to 32 printable characters, no ',' or space";
      })
      ->capture_default_str();
  app.add_option_function<std::string>(
         "--vehicles",
         [&o](const std::string& list) {
           try {
             o.vehicle_ids = parse_vehicle_list(list);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError("--vehicles", e.what());
           }
         },
         "Vehicles this process serves, e.g. sub1..sub50 or sub1,sub3 (replaces --vehicle)")
      ->envname("DIVE_VEHICLES");
  app.add_flag("--realtime", o.realtime,
               "SCHED_FIFO and locked memory (needs CAP_SYS_NICE and CAP_IPC_LOCK; refused without)")
      ->envname("DIVE_REALTIME");
  // --vehicle alone keeps meaning one vehicle: the list follows it unless --vehicles was given. With a list,
  // vehicle_id (the one a client such as divectl addresses) stays the --vehicle / DIVE_VEHICLE_ID given,
  // else it is the list's first.
  app.parse_complete_callback([&o, &app] {
    const char* env = std::getenv("DIVE_VEHICLES");  // CLI11 ignores an empty one (compose passes "")
    if (app.count("--vehicles") == 0 && (env == nullptr || *env == '\0')) o.vehicle_ids = {o.vehicle_id};
    else if (app.count("--vehicle") == 0) o.vehicle_id = o.vehicle_ids.front();
  });
  app.add_option("--config", o.config_dir, "Config directory")->envname("DIVE_CONFIG")->capture_default_str();
  app.add_option("--log-level", o.log_level, "trace|debug|info|warn|error")
      ->envname("DIVE_LOG_LEVEL")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}))
      ->capture_default_str();
  app.add_option("--heartbeat-file", o.heartbeat_file,
                 "Rewrite this file while the service loop works (for healthchecks: dive-health FILE)")
      ->envname("DIVE_HEARTBEAT_FILE");
  // 10 ms floor: each beat is a write + rename; 60 s ceiling: a checker's max age must exceed it.
  app.add_option("--heartbeat-interval-ms", o.heartbeat_interval_ms, "Minimum time between heartbeat rewrites")
      ->envname("DIVE_HEARTBEAT_INTERVAL_MS")
      ->check(CLI::Range(10, 60000))
      ->capture_default_str();
  app.add_option("--keystore", o.keystore, "DDS Security keystore directory (tools/dive-keystore init DIR)")
      ->envname("DIVE_KEYSTORE");
  app.add_option("--enclave", o.enclave, "Identity in the keystore (default: the program's own, e.g. plant)")
      ->envname("DIVE_ENCLAVE");
  // A function flag so that "not given" stays distinguishable from DIVE_INSECURE=0 (file decides).
  app.add_flag_function("--insecure", [&o](std::int64_t n) { o.insecure = n > 0; },
                        "Run WITHOUT DDS Security: anyone on the network can command the vehicle")
      ->envname("DIVE_INSECURE");
  app.add_flag("--hold-on-credential-error", o.hold_on_credential_error,
               "On a bad or expired credential, put the reason in the heartbeat file and wait for SIGTERM before "
               "exiting 2 (a container then shows it unhealthy instead of restarting it forever)")
      ->envname("DIVE_HOLD_ON_CREDENTIAL_ERROR");
}

// Logs go to stderr: stdout is the programs' data (divectl --json, a bench's JSON line), and a warning
// there (the insecure reminder) broke every script reading divectl status --json.
void apply_logging(const CommonOptions& o) {
  spdlog::set_default_logger(
      std::make_shared<spdlog::logger>("dive", std::make_shared<spdlog::sinks::stderr_color_sink_mt>()));
  spdlog::set_level(spdlog::level::from_str(o.log_level));
}

Heartbeat make_heartbeat(const CommonOptions& o) {
  if (!o.heartbeat_file.empty())
    spdlog::info("heartbeat: {} at most every {} ms", o.heartbeat_file, o.heartbeat_interval_ms);
  Heartbeat beat(o.heartbeat_file, std::chrono::milliseconds(o.heartbeat_interval_ms));
  if (beat.enabled()) beat.set_security_line(format_security_line(security_identity(o)));
  return beat;
}

SecurityIdentity security_identity(const CommonOptions& o) {
  constexpr double kSecondsPerDay = 86400.0;
  SecurityIdentity id;
  id.insecure = o.insecure.value_or(false);
  if (id.insecure) return id;
  id.enclave = o.enclave;
  id.not_after_unix_s = dds::identity_not_after_unix_s({o.keystore.value_or(""), o.enclave, false, ""});
  id.warning_days = load_security_params(o.config_dir).expiry_warning_s / kSecondsPerDay;
  return id;
}

dds::SecurityOptions security_options(const CommonOptions& o, const std::string& default_enclave) {
  const bool from_file = !o.keystore || !o.insecure;
  const SecurityParams file = from_file ? load_security_params(o.config_dir) : SecurityParams{};
  dds::SecurityOptions s;
  // A keystore given on the command line or in the environment outranks the file's insecure: true.
  s.insecure = o.insecure ? *o.insecure : (!o.keystore && file.insecure);
  const std::string keystore = o.keystore.value_or(file.keystore);
  s.enclave = o.enclave.empty() ? default_enclave : o.enclave;
  if (s.insecure) return s;
  if (keystore.empty())
    throw dds::SecurityError(
        "no DDS Security keystore: give --keystore DIR / DIVE_KEYSTORE (tools/dive-keystore init DIR makes one) or "
        "--insecure to run unsecured");
  s.keystore_dir = std::filesystem::absolute(keystore).lexically_normal().string();
  dds::validate_enclave(s);
  return s;
}

dds::Participant make_participant(const CommonOptions& o) {
  return dds::Participant(o.domain, security_options(o, o.enclave));
}

dds::Participant make_participant(const CommonOptions& o, const std::string& default_enclave) {
  return dds::Participant(o.domain, security_options(o, default_enclave));
}

namespace {
// Blocks SIGTERM and SIGINT and waits for one. Called before any thread exists, so no thread takes them.
void hold_refused(const CommonOptions& o, const std::string& why) {
  if (!o.heartbeat_file.empty()) {
    if (const auto error = write_refusal(o.heartbeat_file, why); !error.empty())
      std::cerr << "cannot leave the reason in the heartbeat file: " << error << '\n';
  }
  std::cerr << "holding (--hold-on-credential-error): fix the credentials (dive-keystore check / renew), then "
               "restart; exits 2 on SIGTERM\n";
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGTERM);
  sigaddset(&stop, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  int signal = 0;
  (void)sigwait(&stop, &signal);
}
}  // namespace

int check_security(CommonOptions& o, const std::string& default_enclave, const std::string& program) {
  try {
    const auto s = security_options(o, default_enclave);
    o.insecure = s.insecure;
    o.keystore = s.keystore_dir;
    o.enclave = s.enclave;
    const auto expiry = judge_expiry(security_identity(o), std::time(nullptr));
    if (expiry.warning) spdlog::warn("{}: {}", program, expiry.text);
    else if (!s.insecure) spdlog::info("{}: {}", program, expiry.text);
    return 0;
  } catch (const config::ConfigError& e) {  // dds::SecurityError, or a bad services.yaml 'security' key
    std::cerr << program << ": " << e.what() << '\n';
    if (o.hold_on_credential_error) hold_refused(o, program + ": " + e.what());
  }
  return kExitBadCredentials;
}

}  // namespace dive::node
