// divectl: the operator's CLI. Exit codes: 0 ok/settled, 1 timed out, 2 usage or bad value,
// 3 no autopilot discovered, 4 measurement incomplete (depth --wait lost a sample it needs). Global options (--domain, --config, ...) go before or after the subcommand.
//   divectl depth 30 [--unit ft|m] [--wait] [--timeout-s 300] [--json]
//   divectl watch [--once] [--json] [--rate-hz N] [--autopilot]
//   divectl watch --fleet [--vehicles LIST] [--duration-s S] [--json] [--rate-hz N]
//   divectl status [--json]
//   divectl resume
#include <cstdlib>
#include <algorithm>
#include <exception>
#include <iostream>
#include <string_view>

#include "commands.hpp"
#include "node/cli_options.hpp"

int main(int argc, char** argv) {
  namespace ctl = dive::divectl;
  CLI::App app{"divectl: command depth and watch the dive-plane autopilot"};
  app.require_subcommand(1);
  dive::node::CommonOptions common;
  common.log_level = "warn";  // before add_common_options: --help shows the default divectl uses
  dive::node::add_common_options(app, common);
  // After add_common_options (which sets the environment footer), before the subcommands (which copy it).
  app.footer("Exit codes: 0 settled or acknowledged, 1 timed out, 2 usage error or bad value, 3 no autopilot\n"
             "discovered or acknowledging, 4 measurement incomplete (depth --wait lost a state or status it needs:\n"
             "no figures are given)\n" + app.get_footer());

  ctl::DepthArgs depth;
  ctl::WatchArgs watch;
  bool status_json = false;
  auto* d = app.add_subcommand("depth", "Publish a depth reference (optionally wait until settled)");
  d->add_option("value", depth.value, "Target depth")->required()->check(CLI::Range(0.0, 1e4));
  d->add_option("--unit", depth.unit, "m or ft")->check(CLI::IsMember({"m", "ft"}))->capture_default_str();
  d->add_flag("--wait", depth.wait, "Wait until the depth settles (2 % band)");
  d->add_option("--timeout-s", depth.timeout_s, "Give up after this many wall seconds")->check(CLI::PositiveNumber);
  d->add_flag("--json", depth.json, "Machine-readable output");
  auto* w = app.add_subcommand("watch", "Print the vehicle state");
  w->add_flag("--once", watch.once, "Print one sample and exit");
  w->add_flag("--json", watch.json, "JSON lines");
  w->add_option("--rate-hz", watch.rate_hz, "Print rate")->check(CLI::Range(0.01, 100.0));
  w->add_flag("--autopilot", watch.autopilot, "--json: also the autopilot's step, mission and in_control");
  w->add_flag("--fleet", watch.fleet, "Every vehicle on the domain (or those of --vehicles), one row each");
  w->add_option("--duration-s", watch.duration_s, "--fleet: exit after this many seconds (--json: one final object)")
      ->check(CLI::PositiveNumber);
  auto* st = app.add_subcommand("status", "Show the plant and autopilot status");
  st->add_flag("--json", status_json, "One JSON object");
  auto* rs = app.add_subcommand("resume", "Operator acknowledgement: let the watchdog leave BACKUP/SAFE");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? ctl::kOk : ctl::kUsage;
  }
  dive::node::apply_logging(common);
  // --vehicles names a fleet: only watch --fleet takes more than one vehicle; the others address one.
  // A list on the command line is the user's; DIVE_VEHICLES alone is the services' fleet (a compose file or a
  // shell exports it for them): it filters watch --fleet, and the other commands address --vehicle
  // (or the list's first) as CommonOptions resolved it.
  const bool list_on_command_line = std::any_of(argv + 1, argv + argc, [](const char* arg) {
    return std::string_view(arg).starts_with("--vehicles");
  });
  const char* env_list = std::getenv("DIVE_VEHICLES");
  const bool vehicles_given = list_on_command_line || (env_list != nullptr && *env_list != '\0');
  if (watch.fleet) {
    if (vehicles_given) watch.only_vehicles = common.vehicle_ids;
  } else if (list_on_command_line && common.vehicle_ids.size() > 1) {
    std::cerr << "divectl: " << (*w ? "watch" : *d ? "depth" : *rs ? "resume" : "status")
              << " addresses one vehicle (--vehicle ID); " << common.vehicle_ids.size()
              << " were given with --vehicles (watch --fleet shows many)\n";
    return ctl::kUsage;
  }
  if (watch.duration_s > 0 && !watch.fleet) {
    std::cerr << "divectl: --duration-s goes with watch --fleet\n";
    return ctl::kUsage;
  }
  if (const int rc = dive::node::check_security(common, "operator", "divectl")) return rc;
  try {
    if (*d) return ctl::depth_command(common, depth);
    if (*w) return watch.fleet ? ctl::fleet_watch_command(common, watch) : ctl::watch_command(common, watch);
    if (*rs) return ctl::resume_command(common);
    return ctl::status_command(common, status_json);
  } catch (const std::exception& e) {
    std::cerr << "divectl: " << e.what() << '\n';
    return ctl::kUsage;
  }
}
