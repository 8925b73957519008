#include "config/environment_config.hpp"

#include "config/param_reader.hpp"
#include "model/units.hpp"

namespace dive::config {
using model::ft_from_m;
using model::ftps_from_mps;
using model::rad_from_deg;

void read_sensor(ParamReader s, model::SensorParams& sensor) {
  double depth_m = 0.0, pitch_deg = 0.0, heave_mps = 0.0, rate_degps = 0.0;
  std::int64_t max_samples = 1;
  s.number("depth_noise_std_m", depth_m, 0.0, 100.0, "m");
  s.number("pitch_noise_std_deg", pitch_deg, 0.0, 90.0, "deg");
  s.number("heave_noise_std_mps", heave_mps, 0.0, 100.0, "m/s");
  s.number("pitch_rate_noise_std_degps", rate_degps, 0.0, 1000.0, "deg/s");
  s.number("dropout_probability", sensor.dropout_probability, 0.0, 0.99, "per sample");
  s.integer("dropout_max_samples", max_samples, 1, 1000);
  s.unsigned_integer("seed", sensor.seed);
  s.reject_unknown();
  sensor.depth_noise_std_ft = ft_from_m(depth_m);
  sensor.pitch_noise_std_rad = rad_from_deg(pitch_deg);
  sensor.heave_noise_std_ftps = ftps_from_mps(heave_mps);
  sensor.pitch_rate_noise_std_radps = rad_from_deg(rate_degps);
  sensor.dropout_max_samples = static_cast<std::uint32_t>(max_samples);
}

EnvironmentConfig load_environment(const std::string& path) {
  const YAML::Node root_node = load_yaml_file(path, false);
  ParamReader root(root_node, path, "");
  EnvironmentConfig env;

  const YAML::Node gusts = root_node["gusts"];
  if (gusts && !gusts.IsSequence()) throw ConfigError(root.where("gusts") + ": must be a list of gust steps");
  root.declare("gusts");  // a list: its entries are read one by one below
  for (std::size_t i = 0; gusts && i < gusts.size(); ++i) {
    ParamReader g(gusts[i], path, "gusts[" + std::to_string(i) + "]");
    model::GustStep step;
    g.number("start_s", step.start_s, 0.0, 1e9, "s");
    g.number("duration_s", step.duration_s, 0.0, 1e9, "s");
    // The model adds them to Zd, Md: slug ft/s^2 = lbf and slug ft^2/s^2 = lbf ft.
    number_in_model_units(g, "force_z_n", step.force_z, -5e9, 5e9, "N", model::lbf_from_n);
    number_in_model_units(g, "moment_m_nm", step.moment_m, -1.5e12, 1.5e12, "N m", model::lbfft_from_nm);
    g.retired("force_z", "config files are in SI: use force_z_n");
    g.retired("moment_m", "config files are in SI: use moment_m_nm");
    g.reject_unknown();
    env.gusts.push_back(step);
  }

  read_sensor(root.child("sensor"), env.sensor);
  root.reject_unknown();
  if (auto e = env.sensor.validate(); !e.empty()) throw ConfigError(path + ": sensor: " + e);
  return env;
}

}  // namespace dive::config
