// dive-sim: batch closed-loop simulator (no DDS), faster than real time.
//   dive-sim run [options]      one manoeuvre, metrics as text or JSON, optional CSV trace
//   dive-sim reproduce          the paper's Tables 1-5 side by side, also into docs/reproduction.md
//   dive-sim campaign           Monte-Carlo seeds x sea states of supervised runs (campaign_command.cpp)
//   dive-sim robustness         L1 vs LQR: delay margin, rate limit, noise (robustness_command.hpp)
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "campaign_command.hpp"
#include "config/config_loader.hpp"
#include "model/units.hpp"
#include "node/install_paths.hpp"
#include "robustness_command.hpp"
#include "sim/reproduction.hpp"

namespace {

constexpr int kExitUsage = 2;
using dive::model::kDegPerRad;

struct RunOptions {
  std::string config_dir;  // main sets the located default (node/install_paths.hpp)
  std::optional<double> initial_depth_ft, depth_ft, au, gamma, omega, command_omega, disturbance, duration_s, dt_s, substep_s,
      noise_sample_s;
  std::optional<std::uint64_t> seed;
  bool nonlinear = false;
  std::string csv;
  bool json = false;
};

// Positive finite number check for CLI11 (NaN/inf/<=0 are refused before anything runs).
const auto kPositive = CLI::Validator(
    [](std::string& s) -> std::string {
      try {
        const double v = std::stod(s);
        if (!std::isfinite(v) || v <= 0.0) return "must be a finite number > 0, got " + s;
      } catch (...) {
        return "must be a number, got " + s;
      }
      return {};
    },
    "POSITIVE");
const auto kNonNegative = CLI::Validator(
    [](std::string& s) -> std::string {
      try {
        const double v = std::stod(s);
        if (!std::isfinite(v) || v < 0.0) return "must be a finite number >= 0, got " + s;
      } catch (...) {
        return "must be a number, got " + s;
      }
      return {};
    },
    "NON-NEGATIVE");

dive::sim::SimConfig build_config(const RunOptions& o) {
  dive::sim::SimConfig c = dive::config::load_sim_config(o.config_dir);
  auto& sc = c.scenario;
  if (o.depth_ft) sc.target_depth_ft = *o.depth_ft;
  if (o.initial_depth_ft) sc.initial_depth_ft = *o.initial_depth_ft;
  if (o.au) sc.uncertainty_au = *o.au;
  if (o.gamma) c.autopilot.gamma = *o.gamma;
  if (o.omega) c.autopilot.omega1_radps = c.autopilot.omega2_radps = *o.omega;
  if (o.command_omega) c.command.omega1_radps = c.command.omega2_radps = *o.command_omega;
  if (o.disturbance) c.disturbance.scale = *o.disturbance;
  if (o.duration_s) sc.duration_s = *o.duration_s;
  if (o.dt_s) sc.sample_time_s = *o.dt_s;
  if (o.substep_s) c.autopilot.max_substep_s = *o.substep_s;
  else c.autopilot.max_substep_s = std::min(c.autopilot.max_substep_s, sc.sample_time_s);
  if (o.noise_sample_s) c.disturbance.noise_sample_time_s = *o.noise_sample_s;
  if (o.seed) c.disturbance.seed = *o.seed;
  if (o.nonlinear) c.plant.nonlinear.enabled = true;
  dive::config::validate(c);
  return c;
}

int run_command(const RunOptions& o) {
  const dive::sim::SimConfig cfg = build_config(o);
  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) throw dive::config::ConfigError("cannot write --csv file " + o.csv);
    csv << "time_s,depth_ft,reference_ft,pitch_deg,heave_ftps,pitch_rate_degps,bow_deg,stern_deg,"
           "omega1,omega2,mu1,mu2,sigma1,sigma2,prediction_error\n";
  }
  // CSV at 10 Hz keeps files small whatever the integration step.
  const long every = std::max(1L, std::lround(0.1 / cfg.scenario.sample_time_s));
  long k = 0;
  auto observer = [&](const dive::sim::SimSample& s) {
    if (k++ % every != 0) return;
    const auto* st = s.status;
    csv << s.time_s << ',' << s.state.depth_ft << ',' << s.reference_ft << ',' << s.state.pitch_rad * kDegPerRad << ','
        << s.state.heave_ftps << ',' << s.state.pitch_rate_radps * kDegPerRad << ',' << s.command_deg(0) << ','
        << s.command_deg(1) << ',' << st->omega_hat(0) << ',' << st->omega_hat(1) << ',' << st->mu_hat(0) << ','
        << st->mu_hat(1) << ',' << st->sigma_hat(0) << ',' << st->sigma_hat(1) << ',' << st->prediction_error_norm
        << '\n';
  };
  const auto t0 = std::chrono::steady_clock::now();
  const dive::sim::SimResult r = o.csv.empty() ? dive::sim::run_scenario(cfg) : dive::sim::run_scenario(cfg, observer);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto& m = r.metrics;
  if (o.json) {
    nlohmann::json j{{"settling_time_s", m.settling_time_s}, {"max_bow_deg", m.max_bow_deg},
                     {"max_stern_deg", m.max_stern_deg},     {"max_pitch_deg", m.max_pitch_deg},
                     {"final_depth_ft", m.final_depth_ft},   {"max_tracking_error_ft", m.max_tracking_error_ft},
                     {"converged", m.converged},             {"steps", r.steps},
                     {"wall_time_s", wall},                  {"target_depth_ft", cfg.scenario.target_depth_ft}};
    std::cout << j.dump() << '\n';
  } else {
    std::printf("target %.2f ft  au %.2f  gamma %g  disturbance %gx  dt %g s\n", cfg.scenario.target_depth_ft,
                cfg.scenario.uncertainty_au, cfg.autopilot.gamma, cfg.disturbance.scale, cfg.scenario.sample_time_s);
    std::printf("settling time   %10.4f s\nmax |bow|       %10.4f deg\nmax |stern|     %10.4f deg\n"
                "max |pitch|     %10.5f deg\nfinal depth     %10.4f ft\nconverged       %10s\n"
                "steps           %10ld  (%.3f s wall, %.0fx real time)\n",
                m.settling_time_s, m.max_bow_deg, m.max_stern_deg, m.max_pitch_deg, m.final_depth_ft,
                m.converged ? "yes" : "NO", r.steps, wall, cfg.scenario.duration_s / std::max(wall, 1e-9));
  }
  return 0;
}

int reproduce_command(const std::string& config_dir, const std::string& out_path, unsigned jobs) {
  const dive::sim::SimConfig base = dive::config::load_sim_config(config_dir);
  dive::sim::ReproductionOptions opt;
  opt.jobs = jobs;
  const auto rows = dive::sim::reproduce_all(base, opt);
  const std::string tables = dive::sim::render_markdown(rows, opt);
  std::cout << tables;
  if (out_path.empty()) return 0;
  // Only the generated block is replaced; the hand-written analysis around it stays.
  const std::string begin = "<!-- BEGIN GENERATED: dive-sim reproduce -->", end = "<!-- END GENERATED -->";
  std::string doc;
  if (std::ifstream in(out_path); in) doc.assign(std::istreambuf_iterator<char>(in), {});
  const auto b = doc.find(begin), e = doc.find(end);
  const std::string block = begin + "\n" + tables + "\n" + end;
  if (b != std::string::npos && e != std::string::npos && e > b) doc.replace(b, e + end.size() - b, block);
  else doc = "# Reproduction of Lee & Singh (2014)\n\n" + block + "\n" + doc;
  std::ofstream out(out_path);
  if (!out) throw dive::config::ConfigError("cannot write " + out_path);
  out << doc;
  std::cerr << "wrote " << out_path << '\n';
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"dive-sim: batch closed-loop simulation of the L1 dive-plane autopilot (Lee & Singh 2014)"};
  app.require_subcommand(1);
  // Before or after the subcommand alike, as in the other programs (node/cli_options.hpp).
  app.fallthrough();
  app.footer("Config directory: --config > DIVE_CONFIG > <exe dir>/../share/dive/config > the build's source "
             "config/ > ./config");
  RunOptions o;
  o.config_dir = dive::node::default_config_dir();
  app.add_option("--config", o.config_dir, "Directory with plant.yaml and autopilot.yaml")
      ->envname("DIVE_CONFIG")
      ->capture_default_str();

  auto* run = app.add_subcommand("run", "Simulate one depth manoeuvre and print its metrics");
  run->add_option("--depth-ft", o.depth_ft, "Target depth h* (ft)")->check(kPositive);
  run->add_option("--initial-depth-ft", o.initial_depth_ft, "Depth at rest at t = 0 (ft)")->check(kNonNegative);
  run->add_option("--au", o.au, "Uncertainty factor: design B0m = au * B0")->check(kPositive);
  run->add_option("--gamma", o.gamma, "Adaptation gain Gamma")->check(kPositive);
  run->add_option("--omega", o.omega, "Reference-model omega_i (rad/s)")->check(kPositive);
  run->add_option("--command-omega", o.command_omega, "Command-generator omega_ci (rad/s)")->check(kPositive);
  run->add_option("--disturbance", o.disturbance, "Random disturbance scale (0 off, 1/5/10 = Table 5)")->check(kNonNegative);
  run->add_flag("--nonlinear", o.nonlinear, "Add the unmodeled nonlinearities Zn, Mn (Case 3)");
  run->add_option("--duration-s", o.duration_s, "Simulated time (s)")->check(kPositive);
  run->add_option("--dt-s", o.dt_s, "Plant step = control sample time (s)")->check(kPositive);
  run->add_option("--substep-s", o.substep_s, "Max RK4 sub-step of the adaptive law (s)")->check(kPositive);
  run->add_option("--noise-sample-s", o.noise_sample_s, "Hold time of the white-noise samples (s)")->check(kPositive);
  run->add_option("--seed", o.seed, "Disturbance seed");
  run->add_option("--csv", o.csv, "Write a 10 Hz trace to this CSV file");
  run->add_flag("--json", o.json, "Print one JSON object");

  std::string out_path = "docs/reproduction.md";
  auto* rep = app.add_subcommand("reproduce", "Run every case of the paper's Tables 1-5, paper vs ours");
  rep->add_option("--out", out_path, "Markdown file to update ('' = print only)")->capture_default_str();
  unsigned jobs = 0;
  rep->add_option("--jobs", jobs, "Rows simulated at once (threads; 0 = one per hardware thread)")
      ->capture_default_str();
  auto* campaign = dive::sim_cli::add_campaign_command(app);  // dive-sim campaign: campaign_command.cpp
  const auto robustness = dive::sim_cli::add_robustness_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  try {
    if (*run) return run_command(o);
    if (*campaign) return dive::sim_cli::run_campaign_command(o.config_dir);
    if (*robustness->sub) return robustness->run(o.config_dir);
    return reproduce_command(o.config_dir, out_path, jobs);
  } catch (const dive::config::ConfigError& e) {
    std::cerr << "dive-sim: " << e.what() << '\n';
    return kExitUsage;
  }
}
