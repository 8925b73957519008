#include "sim/supervised_loop.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "control/depth_autopilot.hpp"
#include "model/units.hpp"
#include "model/world.hpp"
#include "sim/batch_watchdog.hpp"

namespace dive::sim {

namespace sv = supervision;

double settled_error_m(const std::vector<DepthCommand>& commands, double time_s, double depth_m,
                       double settle_after_s) {
  const auto later = std::upper_bound(commands.begin(), commands.end(), time_s,
                                      [](double t, const DepthCommand& c) { return t < c.at_s; });
  if (later == commands.begin()) return -1.0;
  const DepthCommand& latest = *std::prev(later);
  if (time_s - latest.at_s < settle_after_s) return -1.0;
  return std::abs(depth_m - latest.depth_m);
}

namespace {

bool finite(const model::PlantState& s) {
  return std::isfinite(s.depth_ft) && std::isfinite(s.pitch_rad) && std::isfinite(s.heave_ftps) &&
         std::isfinite(s.pitch_rate_radps);
}

bool finite(const model::PlaneAngles& u) { return std::isfinite(u.bow_rad) && std::isfinite(u.stern_rad); }

// What dive-autopilot publishes of one answer (autopilot_lane.cpp fill_status).
AutopilotReport report_of(const control::DepthAutopilot& autopilot, const control::DepthAutopilot::Output& out,
                          std::uint64_t step) {
  const auto& ls = autopilot.law_status();
  AutopilotReport r;
  r.step = step;
  r.healthy = ls.finite;
  r.prediction_error_norm = ls.prediction_error_norm;
  for (int i = 0; i < 6; ++i)
    if (ls.at_bound[static_cast<std::size_t>(i)]) r.at_projection_bound |= 1u << i;
  r.bow_saturated = ls.bow_saturated;
  r.stern_saturated = ls.stern_saturated;
  r.in_control = !autopilot.tracking_applied();
  r.reference_depth_m = model::m_from_ft(autopilot.reference_ft());
  r.command = out.command;
  if (const auto& target = autopilot.target_ft()) r.target_depth_m = model::m_from_ft(*target);
  return r;
}

// The forced fault of a unit test on the law's answer (LawFault).
void apply_fault(LawFault fault, AutopilotReport& r, std::optional<AutopilotReport>& frozen) {
  if (fault == LawFault::NonFinite) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    r.healthy = false;
    r.prediction_error_norm = nan;
    r.command = {nan, nan};
  } else if (fault == LawFault::Frozen) {
    if (!frozen) frozen = r;
    const std::uint64_t step = r.step;
    const bool in_control = r.in_control;
    r = *frozen;
    r.step = step;              // still answering each state, with the same numbers
    r.in_control = in_control;
  }
}

}  // namespace

SupervisedResult run_supervised(const SupervisedSetup& setup, const SupervisedScenario& sc) {
  const SupervisedServices& svc = setup.services;
  const double dt = svc.plant_step_s;
  model::DisturbanceParams sea = setup.sim.disturbance;
  sea.scale = sc.sea_scale;
  sea.seed = sc.seed;  // dive-plant's single vehicle flies its seed as given (plant_lane.cpp lane_seed)
  model::World world({setup.sim.plant, sea, {}, {}, model::ft_from_m(sc.initial_depth_m)});
  control::DepthAutopilot autopilot(depth_autopilot_params(setup.sim, svc.clock),
                                    design_input_matrix(world.model(), setup.sim.scenario.uncertainty_au));
  BatchWatchdogParams wp{setup.supervisor, setup.backup, setup.sim.autopilot.omega1_radps, setup.sim.autopilot.zeta1,
                         svc.safe, svc.clock};
  BatchWatchdog watchdog(wp, world.model());

  SupervisedResult result;
  result.changes.push_back({0.0, watchdog.mode(), watchdog.decision().reason});
  std::optional<AutopilotReport> status, frozen;  // the autopilot's answer to the previous state
  model::PlaneAngles planes = svc.safe;           // dive-plant starts at the safe angles
  std::size_t next_command = 0;
  const long steps = std::lround(sc.duration_s / dt);
  const double speed_ftps = setup.sim.plant.speed_ftps;
  for (long k = 0; k < steps; ++k) {
    const double t = world.time_s();
    // A depth command is accepted before the state of its time is answered (divectl depth, max rate 0).
    for (; next_command < sc.commands.size() && sc.commands[next_command].at_s <= t; ++next_command)
      autopilot.set_target(model::ft_from_m(sc.commands[next_command].depth_m),
                           model::ftps_from_mps(svc.max_depth_rate_mps));
    const auto measured = world.measure();
    if (measured && !finite(*measured)) {
      result.finite = false;
      break;
    }
    if (measured) {
      const model::PlantState& s = *measured;
      const auto step = static_cast<std::uint64_t>(world.steps());
      const double rate_mps = model::mps_from_ftps(s.heave_ftps * std::cos(s.pitch_rad) - speed_ftps * std::sin(s.pitch_rad));
      const VehicleReport vehicle{step, t, s, rate_mps, world.applied()};
      // The autopilot answers with the mode the last event told it (the watchdog's previous cycle), and
      // the watchdog answers this state with the autopilot's previous status: lockstep's exchange.
      autopilot.track_applied(watchdog.mode() != sv::Mode::Nominal);
      const auto out = autopilot.update({s, t, world.applied()});
      AutopilotReport answer = report_of(autopilot, out, step);
      if (sc.fault != LawFault::None && t >= sc.fault_at_s) apply_fault(sc.fault, answer, frozen);
      const model::PlaneAngles held = watchdog.cycle(status, vehicle, dt);
      status = answer;
      // The plant follows the strongest live writer: the autopilot in NOMINAL, the override outside it; a
      // non-finite command is refused by the plant (node::finite), which keeps the last one.
      const model::PlaneAngles wanted = watchdog.mode() == sv::Mode::Nominal ? answer.command : held;
      if (finite(wanted)) planes = wanted;
      const auto& d = watchdog.decision();
      if (d.changed) result.changes.push_back({t, d.mode, d.reason});
      if (d.changed && d.mode == sv::Mode::Nominal && !result.handed_over) {
        result.handed_over = true;
        result.handover_s = t;
      } else if (d.changed && d.mode != sv::Mode::Nominal && result.handed_over && !result.fell_back) {
        result.fell_back = true;
        result.first_fallback_s = t;
        result.first_fallback_reason = d.reason;
      }
      const double depth_m = model::m_from_ft(s.depth_ft);
      result.max_settled_error_m =
          std::max(result.max_settled_error_m, settled_error_m(sc.commands, t, depth_m, sc.settle_after_s));
      result.max_pitch_deg = std::max(result.max_pitch_deg, std::abs(model::deg_from_rad(s.pitch_rad)));
      result.max_envelope_error_m = std::max(result.max_envelope_error_m, std::abs(watchdog.envelope_error_m()));
      if (std::isfinite(answer.prediction_error_norm))
        result.max_prediction_error = std::max(result.max_prediction_error, answer.prediction_error_norm);
    }
    result.time_in_mode_s[static_cast<std::size_t>(watchdog.mode())] += dt;
    world.step(planes, dt);
  }
  result.final_mode = watchdog.mode();
  result.simulated_s = world.time_s();
  return result;
}

}  // namespace dive::sim
