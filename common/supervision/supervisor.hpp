#pragma once
// The watchdog's decision logic (PX4 failsafe style): update(now, inputs) -> decision. Pure: time is
// passed in, DDS statuses arrive as plain values, no I/O. Modes: NOMINAL (L1 drives) -> BACKUP
// (fixed-gain backup drives) -> SAFE (planes at safe angles). Every detector has hysteresis.
#include <string>
#include <vector>

#include "model/units.hpp"
#include "supervision/detectors.hpp"
#include "supervision/mode.hpp"

namespace dive::supervision {

struct SupervisorParams {
  double status_deadline_s = 0.25;      // no autopilot status for this long: frozen or dead
  double state_timeout_s = 2.0;         // no vehicle state for this long: SAFE
  double saturation_hold_s = 10.0;      // a plane at its limit this long, with no progress (below): a fault
  double tracking_envelope_m = 3.0;     // |h - h_model| around the reference-model response
  double tracking_clear_m = 2.0;
  double tracking_hold_s = 2.0;
  double prediction_error_bound = 0.08; // |x_hat - x| (controller units)
  double prediction_error_clear = 0.04;
  double prediction_error_hold_s = 2.0;
  unsigned pinned_mask = 60;            // which at_projection_bound bits count (default mu, sigma)
  double pinned_hold_s = 10.0;          // estimates at a bound this long, with no progress: a fault
  // Loss of progress: |h - target| at least progress_floor_m and not smaller than progress_window_s ago
  // (judged afresh from each new target). Saturation and pinned estimates count only together with it
  // (hard manoeuvres saturate; sigma sits at its bound in normal operation).
  double progress_floor_m = 2.0;
  double progress_window_s = 10.0;
  double max_pitch_rad = model::rad_from_deg(20.0);  // operating limits
  double min_depth_m = -0.05, max_depth_m = 300.0;  // the hull at the surface, with a few centimetres of tolerance
  double target_margin_m = 1.0;         // the autopilot's deepest accepted target lies this far above max_depth_m
  double surface_target_margin_m = 0.05;  // and its shallowest this far below min_depth_m (0 m: a surfacing)
  double max_depth_rate_mps = 2.0;
  double limit_hold_s = 0.5;
  double backup_grace_s = 30.0;         // in BACKUP with limits still exceeded this long: SAFE
  double recovery_s = 10.0;             // autopilot healthy this long before NOMINAL again
  double bumpless_max_step_rad = model::rad_from_deg(2.0);  // |u_autopilot - u_backup| allowed at hand-back
  double bumpless_filter_s = 1.0;       // the gap is low-passed: a quiet second, not one quiet sample
  bool require_operator_ack = false;    // recovery also needs `divectl resume`
  int max_auto_recoveries = 2;          // more faults than this within the window latch BACKUP until resume
  double recovery_window_s = 600.0;
  double clear_hold_s = 1.0;            // every detector must stay clear this long
  bool start_in_backup = true;          // the autopilot has to prove itself healthy for recovery_s first

  [[nodiscard]] std::string validate() const;
};

struct SupervisorInputs {
  // Vehicle state.
  bool state_finite = true;
  double state_age_s = 0.0;
  double depth_m = 0.0, pitch_rad = 0.0, depth_rate_mps = 0.0;
  // Autopilot, from its status topic and DDS statuses.
  bool autopilot_alive = true;        // liveliness of the autopilot's writers
  double status_age_s = 0.0;          // since the last autopilot status sample
  bool autopilot_finite = true;       // status.healthy
  double prediction_error_norm = 0.0;
  unsigned at_projection_bound = 0;
  bool bow_saturated = false, stern_saturated = false;
  double model_tracking_error_m = 0.0;  // h - h_model (reference-model response)
  double target_depth_m = 0.0;          // the mission's target: progress is closing on it
  double command_gap_rad = 0.0;         // max |u_autopilot - u_applied| of the same step, for the hand-back
  bool operator_resume = false;         // edge: a resume request arrived this cycle
};

struct SupervisorDecision {
  Mode mode = Mode::Nominal;
  Reason reason = Reason::None;
  bool changed = false;     // a transition happened in this update: publish and log it once
  double since_s = 0.0;     // when the current mode was entered
  std::string detail;       // human-readable, e.g. the value that tripped
};

// What the detectors saw in the last update (for logs and for measuring margins).
struct SupervisorSignals {
  double tracking_error_m = 0.0;     // |h - h_model| now
  double target_error_m = 0.0;       // |h - target| now
  double error_then_m = 0.0;         // |h - target| progress_window_s ago
  bool no_progress = false;          // ProgressMonitor verdict
  bool saturated_held = false;       // a plane at its limit for saturation_hold_s
  bool pinned_held = false;          // masked estimates at a bound for pinned_hold_s
  double command_gap_filtered_rad = 0.0;
};

class Supervisor {
 public:
  explicit Supervisor(const SupervisorParams& p);
  SupervisorDecision update(double now_s, const SupervisorInputs& in);
  // The vehicle's time went backwards (a restarted plant): every detector starts afresh and the backup
  // drives, as at start-up; the autopilot earns the planes back through the normal recovery path.
  // Not an autopilot fault: it does not count toward the latch. SAFE for an exceeded limit stays SAFE
  // (only an operator leaves it); SAFE for lost state becomes BACKUP.
  SupervisorDecision restart(double now_s, std::string detail);
  // The autopilot was replaced by a new incarnation (its status sequence started again) faster than
  // the status deadline could see it gone: a fault (it died), and like a fresh autopilot at start-up the
  // new one drives only after recovery_s of health. No-op outside NOMINAL (it is being proven already).
  SupervisorDecision autopilot_restarted(double now_s, std::string detail);
  [[nodiscard]] Mode mode() const { return decision_.mode; }
  [[nodiscard]] const SupervisorDecision& decision() const { return decision_; }
  [[nodiscard]] const SupervisorSignals& signals() const { return signals_; }
  [[nodiscard]] const SupervisorParams& params() const { return p_; }

 private:
  // First active autopilot fault, or Reason::None.
  Reason autopilot_fault(double now_s, const SupervisorInputs& in, std::string& detail);
  void enter(double now_s, Mode m, Reason r, std::string detail);

  SupervisorParams p_;
  HoldDetector status_timeout_, liveliness_, non_finite_, saturation_, pinned_, limits_, state_timeout_;
  HoldDetector saturation_fault_, pinned_fault_;  // held condition AND no progress, with the clear hold
  ThresholdDetector tracking_, prediction_;
  ProgressMonitor progress_;
  double progress_target_m_ = 0.0;  // the target progress_ is judged against
  LowPass gap_filter_;
  SupervisorDecision decision_;
  SupervisorSignals signals_;
  double healthy_since_s_ = -1.0;  // < 0: not healthy
  double limit_in_backup_since_s_ = -1.0;
  bool resume_pending_ = false;
  std::vector<double> fault_times_s_;  // entries into BACKUP from NOMINAL, for the latch
};

}  // namespace dive::supervision
