#include "robustness_command.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "config/config_loader.hpp"
#include "config/environment_config.hpp"
#include "config/watchdog_config.hpp"
#include "model/units.hpp"
#include "sim/paper_tables.hpp"
#include "sim/robustness.hpp"

namespace dive::sim_cli {
namespace {

using nlohmann::json;

constexpr int kQuickCurvePoints = 11;  // --quick: a point every 10 % of the curves' range

// The profile's sensor model and the autopilot settings it ships for noise (its `config: autopilot.yaml`
// overrides, read with the same readers as autopilot.yaml itself).
struct NoiseProfile {
  model::SensorParams sensor;
  sim::SimConfig filtered_l1;
};

NoiseProfile load_noise_profile(const std::string& path, const sim::SimConfig& base) {
  const YAML::Node root = config::load_yaml_file(path, false);
  config::ParamReader r(root, path, "");
  NoiseProfile p{{}, base};
  config::read_sensor(r.child("sensor"), p.sensor);
  if (auto e = p.sensor.validate(); !e.empty()) throw config::ConfigError(path + ": sensor: " + e);
  auto ap = r.child("config").child("autopilot.yaml");
  double au = base.scenario.uncertainty_au;
  config::read_estimator(ap.child("estimator"), p.filtered_l1.estimator);
  config::read_autopilot(ap.child("autopilot"), p.filtered_l1.autopilot, au);
  p.filtered_l1.scenario.uncertainty_au = au;
  config::validate(p.filtered_l1);
  return p;  // the profile's other keys (commands, pass, ...) are dive-soak's
}

// The LQR backup as the watchdog ships it (watchdog.yaml), given the L1's command generator so both
// fly the same reference toward the same target.
sim::SimConfig lqr_config(const sim::SimConfig& base, const std::string& config_dir) {
  sim::SimConfig c = base;
  c.controller = sim::Controller::lqr;
  c.backup = config::load_watchdog_config(config_dir).backup;
  c.backup.reference = base.command;
  return c;
}

json stats_json(const sim::RunStats& s) {
  return {{"held", s.held},
          {"settling_time_s", s.metrics.settling_time_s},
          {"max_bow_deg", s.metrics.max_bow_deg},
          {"max_stern_deg", s.metrics.max_stern_deg},
          {"max_pitch_deg", s.metrics.max_pitch_deg},
          {"final_depth_ft", s.metrics.final_depth_ft},
          {"settled_rms_ft", s.settled_rms_ft},
          {"settled_max_ft", s.settled_max_ft},
          {"last_hold_peak_to_peak_ft", s.last_hold_peak_to_peak_ft},
          {"rms_bow_rate_degps", s.rms_bow_rate_degps},
          {"rms_stern_rate_degps", s.rms_stern_rate_degps},
          {"total_variation_deg", s.total_variation_deg},
          {"peak_plane_rate_degps", s.peak_plane_rate_degps}};
}

json report_json(const sim::RobustnessReport& r, double wall_s) {
  const auto& o = r.options;
  json j{{"options",
          {{"sample_time_s", o.sample_time_s}, {"noise_sample_time_s", o.noise_sample_time_s},
           {"duration_s", o.duration_s}, {"hold_s", o.hold_s}, {"settled_from_s", o.settled_from_s},
           {"ts_tolerance", o.ts_tolerance}, {"min_rate_degps", o.min_rate_degps}, {"max_rate_degps", o.max_rate_degps}}},
         {"wall_time_s", wall_s},
         {"noise_case", r.noise_case}};
  for (const auto& c : r.cases)
    j["cases"].push_back({{"label", c.label}, {"target_depth_ft", c.target_depth_ft}, {"nonlinear", c.nonlinear}});
  for (const auto& d : r.delay)
    j["delay_margin"].push_back({{"case", d.case_label}, {"controller", d.pilot}, {"channel", sim::channel_name(d.channel)},
                                 {"held_without_delay", d.held_without_delay}, {"bounded", d.bounded},
                                 {"margin_s", d.margin_s}, {"first_lost_s", d.first_lost_s},
                                 {"at_margin", stats_json(d.at_margin)}, {"at_first_lost", stats_json(d.at_first_lost)},
                                 {"runs", d.runs}});
  for (const auto& x : r.rate)
    j["rate_limit"].push_back({{"case", x.case_label}, {"controller", x.pilot}, {"unlimited", stats_json(x.unlimited)},
                               {"found", x.found}, {"all_pass", x.all_pass}, {"min_rate_degps", x.min_rate_degps},
                               {"failing_rate_degps", x.failing_rate_degps}, {"at_min_rate", stats_json(x.at_min_rate)},
                               {"at_failing_rate", stats_json(x.at_failing_rate)}, {"runs", x.runs}});
  for (const auto& c : r.curves) {
    json pts = json::array();
    for (const auto& p : c.points) pts.push_back({{"x", p.x}, {"stats", stats_json(p.stats)}});
    j["curves"].push_back({{"controller", c.pilot}, {"quantity", c.quantity}, {"points", pts}});
  }
  for (const auto& n : r.noise)
    j["noise"].push_back({{"controller", n.pilot}, {"multiple", n.multiple},
                          {"depth_noise_std_m", model::m_from_ft(n.sensor.depth_noise_std_ft)},
                          {"dropped_samples", n.dropped}, {"stats", stats_json(n.stats)}});
  return j;
}

constexpr const char* kReportBlock = "dive-sim robustness";
constexpr const char* kSweepBlock = "dive-sim robustness --sweep-bandwidth";

json sweep_json(const sim::ParameterSweep& s, double wall_s) {
  json j{{"case", s.case_label}, {"controller", s.pilot}, {"channel", sim::channel_name(s.channel)},
         {"configured_filter_gain_kf", s.configured_kf}, {"configured_gamma", s.configured_gamma},
         {"sample_time_s", s.options.sample_time_s}, {"duration_s", s.options.duration_s},
         {"probe_delay_s", s.probe_delay_s}, {"wall_time_s", wall_s}};
  for (const auto& p : s.points) {
    const auto& d = p.margin;
    j["points"].push_back({{"parameter", sim::parameter_name(p.parameter)}, {"factor", p.factor}, {"value", p.value},
                           {"held_without_delay", d.held_without_delay}, {"bounded", d.bounded},
                           {"margin_s", d.margin_s}, {"first_lost_s", d.first_lost_s},
                           {"without_delay", stats_json(d.without_delay)}, {"at_margin", stats_json(d.at_margin)},
                           {"at_first_lost", stats_json(d.at_first_lost)},
                           {"at_probe_delay", stats_json(p.at_probe_delay)}, {"runs", d.runs + 1}});
  }
  return j;
}

void write_generated_block(const std::string& path, const std::string& name, const std::string& tables) {
  // Only the named generated block is replaced; the hand-written analysis around it stays. A block not
  // in the file yet goes at its end.
  const std::string begin = "<!-- BEGIN GENERATED: " + name + " -->", end = "<!-- END GENERATED -->";
  std::string doc;
  if (std::ifstream in(path); in) doc.assign(std::istreambuf_iterator<char>(in), {});
  const auto b = doc.find(begin), e = doc.find(end, b == std::string::npos ? 0 : b);
  const std::string block = begin + "\n" + tables + "\n" + end;
  if (b != std::string::npos && e != std::string::npos) doc.replace(b, e + end.size() - b, block);
  else if (doc.empty()) doc = "# Robustness: L1 autopilot and LQR backup\n\n" + block + "\n";
  else doc += (doc.back() == '\n' ? "\n" : "\n\n") + block + "\n";
  std::ofstream out(path);
  if (!out) throw config::ConfigError("cannot write " + path);
  out << doc;
  std::cerr << "wrote " << path << '\n';
}

// A finished report or sweep: its tables on stdout, its wall time on stderr, its JSON and the doc's
// generated block where asked for.
struct Outcome {
  std::string tables;
  json doc;
  const char* block;  // the generated block's name, also the label of the wall-time line
  double wall_s;
};

void publish(const Outcome& o, const std::string& json_path, const std::string& out_path) {
  std::cout << o.tables;
  std::cerr << o.block << ": " << o.wall_s << " s wall\n";
  if (!json_path.empty()) {
    std::ofstream out(json_path);
    if (!out) throw config::ConfigError("cannot write --json file " + json_path);
    out << o.doc.dump(1) << '\n';
  }
  if (!out_path.empty()) write_generated_block(out_path, o.block, o.tables);
}

}  // namespace

int RobustnessCommand::run(const std::string& config_dir) const {
  const sim::SimConfig base = config::load_sim_config(config_dir);
  const NoiseProfile profile =
      load_noise_profile(noise_profile.empty() ? config_dir + "/profiles/sensor-noise.yaml" : noise_profile, base);
  const sim::SimConfig lqr = lqr_config(base, config_dir);
  const std::vector<sim::Pilot> pilots{{"L1", base}, {"LQR", lqr}};
  const std::vector<sim::Pilot> noise_pilots{
      {"L1", base}, {"L1 + noise filter", profile.filtered_l1}, {"LQR", lqr}};
  // Table 3's rows, the deepest first (its curves are plotted: the bow comes closest to its limit),
  // then Case 3's unmodeled Zn, Mn on the deepest.
  std::vector<sim::RobustCase> cases;
  for (const auto& row : sim::paper_rows())
    if (row.table == "3") cases.insert(cases.begin(), {"Table 3, " + row.label, row.depth_ft, false});
  cases.push_back({"Case 3 (Zn, Mn), h* = 30 ft", 30.0, true});

  sim::RobustnessOptions opt;
  opt.jobs = jobs;
  if (sweep_bandwidth || sweep_gamma) {
    // The headline case (the report's curves' case), the actuator channel: the report measured the same
    // margin on every channel.
    std::vector<sim::SweptParameter> params;
    if (sweep_bandwidth) params.push_back(sim::SweptParameter::filter_gain_kf);
    if (sweep_gamma) params.push_back(sim::SweptParameter::gamma);
    for (const double f : sweep_factors) {  // every scaled law must be a valid one before hours of runs
      control::L1Params a = base.autopilot;
      a.filter_gain_kf *= sweep_bandwidth ? f : 1.0;
      a.gamma *= sweep_gamma ? f : 1.0;
      if (auto e = a.validate(); !e.empty())
        throw config::ConfigError("--sweep-factors " + std::to_string(f) + ": autopilot: " + e);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const sim::ParameterSweep sweep =
        sim::sweep_delay_margin(pilots.front(), cases.front(), sim::DelayChannel::actuator, params, sweep_factors,
                                sweep_probe_delay_s, opt);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    publish({sim::render_sweep_markdown(sweep), sweep_json(sweep, wall), kSweepBlock, wall}, json_path, out_path);
    return 0;
  }
  if (quick) {  // the deepest Table 3 row and Case 3, coarser curves (docs/robustness.md says which ran)
    cases = {cases.front(), cases.back()};
    opt.curve_points = kQuickCurvePoints;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const sim::RobustnessReport report = sim::run_robustness(pilots, cases, noise_pilots, cases.front(), profile.sensor, opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  publish({sim::render_robustness_markdown(report), report_json(report, wall), kReportBlock, wall}, json_path,
          out_path);
  return 0;
}

std::unique_ptr<RobustnessCommand> add_robustness_command(CLI::App& app) {
  auto cmd = std::make_unique<RobustnessCommand>();
  cmd->sub = app.add_subcommand("robustness",
                                "L1 vs LQR on Table 3: time-delay margin, plane rate limit, sensor noise");
  cmd->sub->add_option("--out", cmd->out_path, "Markdown file to update ('' = print only)")->capture_default_str();
  cmd->sub->add_option("--json", cmd->json_path, "Write every result as JSON (tools/plot-robustness reads it)");
  cmd->sub->add_option("--noise-profile", cmd->noise_profile,
                       "Soak profile whose sensor section is noise level 1 (default: <config>/profiles/sensor-noise.yaml)");
  cmd->sub->add_option("--jobs", cmd->jobs, "Independent runs at once (threads; 0 = one per hardware thread)")
      ->capture_default_str();
  cmd->sub->add_flag("--quick", cmd->quick,
                     "Table 3 h* = 30 ft and Case 3 only, 11-point curves (the full pass adds h* = 20 and 10 ft, 25 points)");
  cmd->sub->add_flag("--sweep-bandwidth", cmd->sweep_bandwidth,
                     "Instead of the report: the L1's delay margin against its filter gain kf (autopilot.yaml "
                     "filter_gain_kf) at --sweep-factors of its value, on Table 3 h* = 30 ft");
  cmd->sub->add_flag("--sweep-gamma", cmd->sweep_gamma,
                     "Instead of the report: the L1's delay margin against its adaptation gain gamma (with "
                     "--sweep-bandwidth: both)");
  cmd->sub->add_option("--sweep-factors", cmd->sweep_factors, "Factors of the configured kf / gamma to sweep")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->sub->add_option("--sweep-probe-delay-s", cmd->sweep_probe_delay_s,
                       "With a sweep: the actuator delay of one extra run per point (its Ts and residual oscillation)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  return cmd;
}

}  // namespace dive::sim_cli
