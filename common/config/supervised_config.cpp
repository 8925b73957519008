#include "config/supervised_config.hpp"

#include <algorithm>
#include <cmath>

#include "config/config_loader.hpp"
#include "config/param_reader.hpp"
#include "config/watchdog_config.hpp"
#include "model/units.hpp"

namespace dive::config {

sim::SupervisedSetup load_supervised_setup(const std::string& dir) {
  sim::SupervisedSetup setup;
  setup.sim = load_sim_config(dir);
  const WatchdogConfig wd = load_watchdog_config(dir);
  setup.supervisor = wd.supervisor;
  setup.backup = wd.backup;
  // services.yaml: the same keys, units and ranges as node::load_service_config.
  const std::string file = dir + "/services.yaml";
  ParamReader root(load_yaml_file(file, true), file, "");
  auto p = root.child("plant");
  double rate_hz = 1.0 / setup.services.plant_step_s;
  p.number("rate_hz", rate_hz, 1.0, 1000.0, "Hz");
  setup.services.plant_step_s = 1.0 / rate_hz;
  double safe_bow_deg = model::deg_from_rad(setup.services.safe.bow_rad);
  double safe_stern_deg = model::deg_from_rad(setup.services.safe.stern_rad);
  p.number("safe_bow_deg", safe_bow_deg, -setup.sim.plant.plane_limit_deg, setup.sim.plant.plane_limit_deg, "deg");
  p.number("safe_stern_deg", safe_stern_deg, -setup.sim.plant.plane_limit_deg, setup.sim.plant.plane_limit_deg, "deg");
  setup.services.safe = {model::rad_from_deg(safe_bow_deg), model::rad_from_deg(safe_stern_deg)};
  auto a = root.child("autopilot");
  a.number("max_depth_rate_mps", setup.services.max_depth_rate_mps, 0.001, 100.0, "m/s");
  a.number("min_dt_s", setup.services.clock.min_dt_s, 1e-6, 1.0, "s");
  a.number("max_dt_s", setup.services.clock.max_dt_s, 1e-4, 10.0, "s");
  if (auto e = setup.services.clock.validate(); !e.empty()) throw ConfigError(file + ": autopilot: " + e);
  return setup;
}

sim::SupervisedScenario load_supervised_profile(const std::string& path, double duration_s) {
  sim::SupervisedScenario sc;
  sc.duration_s = duration_s;
  ParamReader root(load_yaml_file(path, false), path, "");
  for (const char* key : {"faults", "gusts", "sensor", "nonlinear", "config"})
    if (root.has(key))
      root.fail(key, "the batch campaign flies no such profile (use tools/dive-soak campaign, the lockstep runs)",
                "name, initial_depth_m, disturbance, commands, pass");
  std::string name;
  root.text("name", name);
  root.number("initial_depth_m", sc.initial_depth_m, -1.0, 10000.0, "m");
  root.declare("disturbance");  // scale and seed are the campaign's grid
  auto pass = root.child("pass");
  pass.number("settle_after_s", sc.settle_after_s, 0.0, 86400.0, "s");
  for (const auto& k : pass.keys()) pass.declare(k);  // the soak's verdict keys: not the batch's business
  auto commands = root.child("commands");
  double period_s = 0.0;
  commands.number("period_s", period_s, 0.0, 86400.0, "s");
  commands.declare("sequence");
  commands.reject_unknown();
  const YAML::Node doc = load_yaml_file(path, false);
  const YAML::Node seq = doc["commands"] ? doc["commands"]["sequence"] : YAML::Node();
  std::vector<sim::DepthCommand> once;
  if (seq) {
    if (!seq.IsSequence()) commands.fail("sequence", "not a list", "a list of {at_s, depth_m}");
    for (std::size_t i = 0; i < seq.size(); ++i) {
      ParamReader item(seq[i], path, "commands.sequence[" + std::to_string(i) + "]");
      sim::DepthCommand c{std::nan(""), std::nan("")};
      item.number("at_s", c.at_s, 0.0, 86400.0, "s");
      item.number("depth_m", c.depth_m, -1.0, 10000.0, "m");
      item.reject_unknown();
      if (std::isnan(c.at_s) || std::isnan(c.depth_m)) item.fail("at_s", "each command needs at_s and depth_m", "numbers");
      once.push_back(c);
    }
  }
  if (once.empty()) commands.fail("sequence", "no depth commands", "at least one {at_s, depth_m}");
  // Repeated every period_s (0 = once) over the run, as tools/dive/profile.py expand().
  for (int k = 0;; ++k) {
    bool any = false;
    for (const auto& c : once) {
      const double at_s = k * period_s + c.at_s;
      if (at_s < duration_s) {
        sc.commands.push_back({at_s, c.depth_m});
        any = true;
      }
    }
    if (!any || period_s <= 0.0) break;
  }
  std::stable_sort(sc.commands.begin(), sc.commands.end(),
                   [](const sim::DepthCommand& a, const sim::DepthCommand& b) { return a.at_s < b.at_s; });
  root.reject_unknown();
  return sc;
}

}  // namespace dive::config
