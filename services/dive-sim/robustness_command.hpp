#pragma once
// dive-sim robustness: the L1 autopilot and the LQR backup on the paper's Table 3 manoeuvre (and
// Case 3's nonlinear plant): time-delay margin, plane rate limit, sensor noise (sim/robustness.hpp).
// Tables to stdout and into docs/robustness.md's generated block, everything as JSON for the plots.
#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

namespace dive::sim_cli {

struct RobustnessCommand {
  CLI::App* sub = nullptr;
  std::string out_path = "docs/robustness.md";
  std::string json_path;
  std::string noise_profile;  // empty: <config dir>/profiles/sensor-noise.yaml
  unsigned jobs = 0;
  bool quick = false;  // --quick: h* = 30 ft and Case 3 only, 11-point curves
  // --sweep-bandwidth / --sweep-gamma: instead of the report, the L1's delay margin at these factors of
  // its filter gain kf / adaptation gain Gamma (sim::sweep_delay_margin), into its own generated block.
  bool sweep_bandwidth = false, sweep_gamma = false;
  std::vector<double> sweep_factors{0.5, 1.0, 2.0, 4.0};
  double sweep_probe_delay_s = 2.0;  // one extra run per point at this delay (a quarter of the shipped margin)
  // Throws config::ConfigError (exit 2) for a bad config, profile or output path.
  [[nodiscard]] int run(const std::string& config_dir) const;
};

std::unique_ptr<RobustnessCommand> add_robustness_command(CLI::App& app);

}  // namespace dive::sim_cli
