#include "config/config_loader.hpp"

#include "model/units.hpp"

namespace dive::config {
namespace {

void read_bounds(ParamReader r, control::ProjectionBounds& b, double epsilon) {
  r.number("lower", b.lower, -1e6, 1e6, "1");
  r.number("upper", b.upper, -1e6, 1e6, "1");
  b.epsilon = epsilon;
  r.reject_unknown();
}
}  // namespace

void read_plant(ParamReader r, model::PlantParams& p) {
  // SI in the file; the model keeps the paper's ft and slug (its Appendix 1 figures), converted here.
  number_in_model_units(r, "length_m", p.length_ft, 0.3, 600.0, "m", model::ft_from_m);
  number_in_model_units(r, "speed_mps", p.speed_ftps, 0.03, 30.0, "m/s", model::ftps_from_mps);
  number_in_model_units(r, "mass_kg", p.mass_slug, 10.0, 1e10, "kg", model::slug_from_kg);
  number_in_model_units(r, "density_kgpm3", p.rho_slugpft3, 50.0, 5000.0, "kg/m^3", model::slugpft3_from_kgpm3);
  number_in_model_units(r, "gravity_mps2", p.gravity_ftps2, 0.3, 30.0, "m/s^2", model::ftps2_from_mps2);
  number_in_model_units(r, "zg_minus_zb_m", p.zg_minus_zb_ft, -30.0, 30.0, "m", model::ft_from_m);
  r.retired("length_ft", "config files are in SI: use length_m");
  r.retired("speed_ftps", "config files are in SI: use speed_mps");
  r.retired("mass_slug", "config files are in SI: use mass_kg");
  r.retired("rho_slugpft3", "config files are in SI: use density_kgpm3");
  r.retired("gravity_ftps2", "config files are in SI: use gravity_mps2");
  r.retired("zg_minus_zb_ft", "config files are in SI: use zg_minus_zb_m");
  r.number("iy_nd", p.iy_nd, 1e-9, 1.0, "1");
  r.number("plane_limit_deg", p.plane_limit_deg, 0.1, 90.0, "deg");
  r.number("plane_rate_limit_degps", p.plane_rate_limit_degps, 0.0, 1000.0, "deg/s");
  r.number("actuator_delay_s", p.actuator_delay_s, 0.0, 60.0, "s");
  r.number("sensor_delay_s", p.sensor_delay_s, 0.0, 60.0, "s");
  auto c = r.child("coefficients");
  auto& k = p.coeff;
  for (auto [name, field] : {std::pair{"z_w", &k.z_w}, {"z_wdot", &k.z_wdot}, {"z_qdot", &k.z_qdot}, {"z_q", &k.z_q},
                             {"z_bow", &k.z_bow}, {"z_stern", &k.z_stern}, {"m_w", &k.m_w}, {"m_wdot", &k.m_wdot},
                             {"m_qdot", &k.m_qdot}, {"m_q", &k.m_q}, {"m_bow", &k.m_bow}, {"m_stern", &k.m_stern}})
    c.number(name, *field, -1.0, 1.0, "1 (non-dimensional)");
  c.reject_unknown();
  auto n = r.child("nonlinear");
  n.boolean("enabled", p.nonlinear.enabled);
  n.boolean("as_force", p.nonlinear.as_force);
  n.number("zn_ww", p.nonlinear.zn_ww, -1e9, 1e9, "see docs");
  n.number("zn_qq", p.nonlinear.zn_qq, -1e9, 1e9, "see docs");
  n.number("mn_ww", p.nonlinear.mn_ww, -1e9, 1e9, "see docs");
  n.number("mn_qq", p.nonlinear.mn_qq, -1e9, 1e9, "see docs");
  n.reject_unknown();
  r.reject_unknown();
}

void read_disturbance(ParamReader r, model::DisturbanceParams& d) {
  r.number("scale", d.scale, 0.0, 1000.0, "x paper level");
  // The model's Zd, Md are in slug ft/s^2 = lbf and slug ft^2/s^2 = lbf ft (the paper's units).
  number_in_model_units(r, "force_std_per_scale_n", d.force_std_per_scale, 0.0, 5e9, "N", model::lbf_from_n);
  number_in_model_units(r, "moment_std_per_scale_nm", d.moment_std_per_scale, 0.0, 1.5e12, "N m",
                        model::lbfft_from_nm);
  r.retired("force_std_per_scale", "config files are in SI: use force_std_per_scale_n");
  r.retired("moment_std_per_scale", "config files are in SI: use moment_std_per_scale_nm");
  r.number("filter_pole_radps", d.filter_pole_radps, 1e-3, 1e4, "rad/s");
  r.number("noise_sample_time_s", d.noise_sample_time_s, 1e-5, 1.0, "s");
  r.unsigned_integer("seed", d.seed);
  r.reject_unknown();
}

void read_autopilot(ParamReader r, control::L1Params& a, double& uncertainty_au) {
  r.number("uncertainty_au", uncertainty_au, 1e-3, 100.0, "1");
  auto m = r.child("reference_model");
  m.number("omega1_radps", a.omega1_radps, 1e-4, 100.0, "rad/s");
  m.number("zeta1", a.zeta1, 1e-3, 100.0, "1");
  m.number("omega2_radps", a.omega2_radps, 1e-4, 100.0, "rad/s");
  m.number("zeta2", a.zeta2, 1e-3, 100.0, "1");
  m.reject_unknown();
  r.number("gamma", a.gamma, 1e-6, 1e7, "1");
  r.number("lyapunov_q", a.lyapunov_q, 1e-9, 1e9, "1");
  r.number("filter_gain_kf", a.filter_gain_kf, 1e-6, 1e4, "1/s");
  r.number("omega_initial", a.omega_initial, 1e-9, 1e6, "1");
  r.retired("plane_limit_deg", "the one plane limit is plant.yaml 'plant.plane_limit_deg'");
  r.number("max_substep_s", a.max_substep_s, 1e-6, 0.1, "s");
  r.boolean("predictor_uses_applied_input", a.predictor_uses_applied_input);
  double origin_span_m = model::m_from_ft(a.depth_origin_span_ft);
  r.number("depth_origin_span_m", origin_span_m, 0.0, 1000.0, "m");
  a.depth_origin_span_ft = model::ft_from_m(origin_span_m);
  auto p = r.child("projection");
  double eps = a.omega_bounds.epsilon;
  p.number("epsilon", eps, 1e-12, 0.999999, "1");
  read_bounds(p.child("omega"), a.omega_bounds, eps);
  read_bounds(p.child("mu"), a.mu_bounds, eps);
  read_bounds(p.child("sigma"), a.sigma_bounds, eps);
  p.reject_unknown();
  r.reject_unknown();
}

void read_command_generator(ParamReader r, control::CommandGeneratorParams& c) {
  r.number("omega1_radps", c.omega1_radps, 1e-4, 100.0, "rad/s");
  r.number("zeta1", c.zeta1, 1e-3, 100.0, "1");
  r.number("omega2_radps", c.omega2_radps, 1e-4, 100.0, "rad/s");
  r.number("zeta2", c.zeta2, 1e-3, 100.0, "1");
  r.number("handback_landing_s", c.handback_landing_s, 0.01, 600.0, "s");
  number_in_model_units(r, "landing_tolerance_m", c.landing_tolerance_ft, 0.0, 10.0, "m", model::ft_from_m);
  r.reject_unknown();
}

void read_measurement_filter(ParamReader r, control::MeasurementFilterParams& f) {
  r.number("depth_tau_s", f.depth_tau_s, 0.0, 100.0, "s");
  r.number("pitch_tau_s", f.pitch_tau_s, 0.0, 100.0, "s");
  r.number("depth_rate_tau_s", f.depth_rate_tau_s, 0.0, 100.0, "s");
  r.number("pitch_rate_tau_s", f.pitch_rate_tau_s, 0.0, 100.0, "s");
  r.reject_unknown();
}

void read_estimator(ParamReader r, control::StateEstimatorParams& e) {
  using control::EstimatorKind;
  std::string kind = control::to_string(e.kind);
  r.text("kind", kind, {"none", "low_pass", "kalman"});
  e.kind = kind == "kalman" ? EstimatorKind::Kalman : kind == "low_pass" ? EstimatorKind::LowPass : EstimatorKind::None;
  read_measurement_filter(r.child("low_pass"), e.low_pass);
  auto k = r.child("kalman");
  // White accelerations standing for what the nominal model leaves out (sea, nonlinear terms): a
  // density in (m/s^2)^2/Hz = m^2/s^3 scales as length^2, so ft^2/s^3 = m^2/s^3 * (ft/m)^2.
  auto ft2_from_m2 = [](double m2) { return model::ft_from_m(model::ft_from_m(m2)); };
  number_in_model_units(k, "heave_accel_density_m2ps3", e.kalman.heave_accel_density, 0.0, 1e3, "m^2/s^3",
                        ft2_from_m2);
  k.number("pitch_accel_density_rad2ps3", e.kalman.pitch_accel_density, 0.0, 1e3, "rad^2/s^3");
  // The sensors' standard deviations the filter weighs the measurements by (> 0: a perfect sensor needs
  // no filter). The plant's emulated sensors are a per-run --environment file the autopilot does not
  // read, so they are stated here too; a soak profile shares one YAML anchor between the two.
  auto s = k.child("sensor");
  constexpr double kTiny = 1e-9;
  number_in_model_units(s, "depth_noise_std_m", e.kalman.depth_noise_std_ft, kTiny, 100.0, "m", model::ft_from_m);
  number_in_model_units(s, "pitch_noise_std_deg", e.kalman.pitch_noise_std_rad, kTiny, 90.0, "deg",
                        model::rad_from_deg);
  number_in_model_units(s, "heave_noise_std_mps", e.kalman.heave_noise_std_ftps, kTiny, 100.0, "m/s",
                        model::ftps_from_mps);
  number_in_model_units(s, "pitch_rate_noise_std_degps", e.kalman.pitch_rate_noise_std_radps, kTiny, 1000.0,
                        "deg/s", model::rad_from_deg);
  s.reject_unknown();
  k.reject_unknown();
  r.reject_unknown();
  if (e.kind == EstimatorKind::LowPass && !e.low_pass.enabled())
    r.fail("low_pass", "kind low_pass with every time constant 0 filters nothing",
           "a time constant > 0 s, or kind none");
  if (e.kind == EstimatorKind::Kalman)
    if (auto why = e.kalman.validate(); !why.empty()) r.fail("kalman", why);
}

void validate(const sim::SimConfig& cfg) {
  if (auto e = cfg.plant.validate(); !e.empty()) throw ConfigError("plant: " + e);
  if (auto e = cfg.disturbance.validate(); !e.empty()) throw ConfigError("disturbance: " + e);
  if (auto e = cfg.autopilot.validate(); !e.empty()) throw ConfigError("autopilot: " + e);
  if (auto e = cfg.command.validate(); !e.empty()) throw ConfigError("command_generator: " + e);
}

sim::SimConfig load_sim_config(const std::string& dir) {
  sim::SimConfig cfg;
  const std::string plant_file = dir + "/plant.yaml";
  ParamReader plant_root(load_yaml_file(plant_file, true), plant_file, "");
  read_plant(plant_root.child("plant"), cfg.plant);
  read_disturbance(plant_root.child("disturbance"), cfg.disturbance);
  plant_root.reject_unknown();

  const std::string ap_file = dir + "/autopilot.yaml";
  ParamReader ap_root(load_yaml_file(ap_file, true), ap_file, "");
  read_autopilot(ap_root.child("autopilot"), cfg.autopilot, cfg.scenario.uncertainty_au);
  read_command_generator(ap_root.child("command_generator"), cfg.command);
  ap_root.retired("measurement_filter",
                  "the measurement low-pass is estimator: {kind: low_pass, low_pass: {depth_tau_s, ...}} (issue 13)");
  read_estimator(ap_root.child("estimator"), cfg.estimator);
  ap_root.reject_unknown();
  // The law saturates its command where the actuator does: one plane limit, plant.yaml's.
  cfg.autopilot.plane_limit_deg = cfg.plant.plane_limit_deg;
  validate(cfg);
  return cfg;
}

}  // namespace dive::config
