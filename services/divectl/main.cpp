// divectl: the operator's CLI. Exit codes: 0 ok/settled, 1 timed out, 2 usage or bad value,
// 3 no autopilot discovered. Global options (--domain, --config, ...) go before or after the subcommand.
//   divectl depth 30 [--unit ft|m] [--wait] [--timeout-s 300] [--json]
//   divectl watch [--once] [--json] [--rate-hz N]
//   divectl status [--json]
//   divectl resume
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "node/cli_options.hpp"

int main(int argc, char** argv) {
  namespace ctl = dive::divectl;
  CLI::App app{"divectl: command depth and watch the dive-plane autopilot"};
  app.require_subcommand(1);
  dive::node::CommonOptions common;
  common.log_level = "warn";  // before add_common_options: --help shows the default divectl uses
  dive::node::add_common_options(app, common);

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
  auto* st = app.add_subcommand("status", "Show the plant and autopilot status");
  st->add_flag("--json", status_json, "One JSON object");
  auto* rs = app.add_subcommand("resume", "Operator acknowledgement: let the watchdog leave BACKUP/SAFE");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? ctl::kOk : ctl::kUsage;
  }
  dive::node::apply_logging(common);
  if (const int rc = dive::node::check_security(common, "operator", "divectl")) return rc;
  try {
    if (*d) return ctl::depth_command(common, depth);
    if (*w) return ctl::watch_command(common, watch);
    if (*rs) return ctl::resume_command(common);
    return ctl::status_command(common, status_json);
  } catch (const std::exception& e) {
    std::cerr << "divectl: " << e.what() << '\n';
    return ctl::kUsage;
  }
}
