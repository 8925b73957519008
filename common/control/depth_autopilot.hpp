#pragma once
// The depth autopilot as one pure object: the chain every consumer flies (dive-autopilot over DDS,
// dive-sim's batch loop, the unit tests), so batch and DDS runs cannot drift apart:
//   vehicle state (measured) -> SampleClock (dt policy) -> StateEstimator (none = the measurement,
//   low_pass, or a Kalman filter on the nominal model fed the applied planes) -> controller state
//   -> CommandGenerator (toward the mission's target) -> L1Autopilot -> plane command and status.
// Pure: a sample (state, its sim time, the applied planes) in, a command out; no DDS, clock or log.
//
// The sample clock's verdicts (control/sample_clock.hpp):
//   First / Reset: initialise the law at the measurement and the generator at the vehicle's depth and
//                  depth rate (restart_reference), start from the applied planes (bumpless); a reset is a
//                  new vehicle time (a restarted plant), the mission stays
//   Step:          integrate over dt; while tracking the applied planes (the watchdog's backup drives),
//                  the law and generator follow the vehicle so that handing the planes back is bumpless
//   Repeat / Gap:  answer with the held command, integrate nothing (a gap restarts the estimator; a
//                  repeat is the same measurement again and is not fed to it twice)
#include <optional>

#include "control/command_generator.hpp"
#include "control/landing_reference.hpp"
#include "control/l1_autopilot.hpp"
#include "control/sample_clock.hpp"
#include "control/state_estimator.hpp"
#include "model/dive_plane_model.hpp"

namespace dive::control {

struct DepthAutopilotParams {
  L1Params law;
  CommandGeneratorParams command;
  StateEstimatorParams estimator;  // default none: the law sees the measurement (the paper)
  SampleClockParams clock;
  double speed_ftps = 0.0;  // the vehicle's forward speed U (the depth rate is measured through it)
  model::PlantParams nominal_plant;  // the model a Kalman estimator predicts with (plant.yaml's plant)
};

class DepthAutopilot {
 public:
  struct Sample {
    model::PlantState state;     // as measured (the wire's, in a service)
    double time_s;               // the vehicle's simulated time of the sample
    model::PlaneAngles applied;  // the planes the vehicle applies now (rad)
  };
  struct Output {
    SampleClock::Tick tick;
    Vector2 command_deg;         // saturated plane command, controller units
    model::PlaneAngles command;  // the same in rad, as sent to the planes
    double reference_ft;         // the reference depth the law flew this sample with
  };

  // design_input_deg: B0m, the law's design input matrix (sim::design_input_matrix).
  DepthAutopilot(const DepthAutopilotParams& p, const Eigen::Matrix2d& design_input_deg);

  // A new mission: fly toward target_ft with the reference rate limited to max_rate_ftps (0 = none).
  // Each manoeuvre starts from a depth origin at the vehicle, as the paper's x(0) = 0
  // (L1Autopilot::move_depth_origin says why). Before the first mission the target is "hold the
  // first measured depth".
  void set_target(double target_ft, double max_rate_ftps);
  // Hand-back: while true (the backup drives) the law takes the applied planes as its command and the
  // generator follows the vehicle; false (NOMINAL) = the law drives.
  void track_applied(bool tracking);
  // Forget the vehicle's time: the next sample initialises as the first (the mission stays).
  void reset() { clock_.forget(); }

  Output update(const Sample& sample);

  [[nodiscard]] const L1Status& law_status() const { return law_.status(); }
  [[nodiscard]] double reference_ft() const { return generator_.reference(); }  // for the next sample
  [[nodiscard]] const std::optional<double>& target_ft() const { return target_ft_; }
  [[nodiscard]] bool tracking_applied() const { return tracking_; }
  [[nodiscard]] std::uint32_t time_resets() const { return clock_.resets(); }
  [[nodiscard]] const StateEstimator& estimator() const { return estimator_; }

 private:
  void initialise(const Vector4& x, const model::PlaneAngles& applied);
  // Restarts the generator where the vehicle is and moves: h_r = h + 2 zeta h' / omega asks the law's
  // reference model for no acceleration at the current motion, so the law agrees with the planes it is
  // handed. With a landing weight, unless its response from there would run through the target; then h_r stands
  // back as far as it takes to land on it (landing_reference.hpp, on the generator followed by the
  // reference model). Landing is for a start or a restart against a moving vehicle, and after the
  // hand-back, not while the law tracks: a braking h_r makes it ask for other planes than the backup's
  // (the hand-back gate would compare a command masked by the applied planes), and switched on at the
  // hand-back at once it is a 3 deg plane step mid-dive, hence the ramp.
  // landing_weight blends the two: 0 = agree with the planes, 1 = land (after a hand-back it ramps up
  // over command.handback_landing_s).
  // Returns whether the landing braked; Untouched::IfItLands leaves the generator as it is when the
  // preferred course lands (the hand-back's ramp: the reference then flies on from its own state).
  enum class Untouched { Never, IfItLands };
  bool restart_reference(const Vector4& x, double landing_weight, Untouched untouched = Untouched::Never);

  DepthAutopilotParams p_;
  L1Autopilot law_;
  CommandGenerator generator_;
  StateEstimator estimator_;
  SampleClock clock_;
  LandingReference landing_;  // generator (hr - h*, hr', hr'', hr''') then reference model (h - h*, h')
  std::optional<double> target_ft_;  // none until a mission or the first sample (then: hold depth)
  std::optional<Vector4> last_x_;    // the last state the law saw (estimated)
  bool tracking_ = false;
  std::optional<double> since_handback_s_;  // time flown since the hand-back while the landing ramps up
};

// A plane command in controller degrees as the planes take it (rad).
model::PlaneAngles planes_from_deg(const Vector2& command_deg);

}  // namespace dive::control
