#include "supervision/supervisor.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace dive::supervision {

std::string SupervisorParams::validate() const {
  std::ostringstream err;
  auto positive = [&](double v, const char* name) {
    if (err.tellp() == 0 && !(std::isfinite(v) && v > 0.0)) err << name << " must be > 0";
  };
  positive(status_deadline_s, "status_deadline_s");
  positive(state_timeout_s, "state_timeout_s");
  positive(tracking_envelope_m, "tracking_envelope_m");
  positive(prediction_error_bound, "prediction_error_bound");
  positive(max_pitch_rad, "max_pitch_rad");
  positive(max_depth_rate_mps, "max_depth_rate_mps");
  positive(bumpless_max_step_rad, "bumpless_max_step_rad");
  if (err.tellp() == 0 && !(tracking_clear_m < tracking_envelope_m)) err << "tracking_clear_m must be below tracking_envelope_m";
  if (err.tellp() == 0 && !(prediction_error_clear < prediction_error_bound))
    err << "prediction_error_clear must be below prediction_error_bound";
  positive(progress_floor_m, "progress_floor_m");
  positive(progress_window_s, "progress_window_s");
  if (err.tellp() == 0 && !(min_depth_m < max_depth_m)) err << "min_depth_m must be below max_depth_m";
  if (err.tellp() == 0 && !(target_margin_m >= 0.0)) err << "target_margin_m must be >= 0";
  if (err.tellp() == 0 && !(surface_target_margin_m >= 0.0)) err << "surface_target_margin_m must be >= 0";
  if (err.tellp() == 0 && !(bumpless_filter_s >= 0.0)) err << "bumpless_filter_s must be >= 0";
  if (err.tellp() == 0 && max_auto_recoveries < 0) err << "max_auto_recoveries must be >= 0";
  return err.str();
}

Supervisor::Supervisor(const SupervisorParams& p)
    : p_(p),
      status_timeout_(0.0, p.clear_hold_s),
      liveliness_(0.0, p.clear_hold_s),
      non_finite_(0.0, p.clear_hold_s),
      saturation_(p.saturation_hold_s, p.clear_hold_s),
      pinned_(p.pinned_hold_s, p.clear_hold_s),
      limits_(p.limit_hold_s, p.clear_hold_s),
      state_timeout_(0.0, p.clear_hold_s),
      saturation_fault_(0.0, p.clear_hold_s),
      pinned_fault_(0.0, p.clear_hold_s),
      tracking_(p.tracking_envelope_m, p.tracking_clear_m, p.tracking_hold_s, p.clear_hold_s),
      prediction_(p.prediction_error_bound, p.prediction_error_clear, p.prediction_error_hold_s, p.clear_hold_s),
      progress_(p.progress_floor_m, p.progress_window_s),
      gap_filter_(p.bumpless_filter_s) {
  if (p.start_in_backup) {
    decision_.mode = Mode::Backup;
    decision_.detail = "starting: waiting for a healthy autopilot";
  }
}

Reason Supervisor::autopilot_fault(double now_s, const SupervisorInputs& in, std::string& detail) {
  char buf[160];
  // Every detector is updated every cycle (their hold timers must run) before the first is chosen.
  const bool stale = status_timeout_.update(now_s, in.status_age_s > p_.status_deadline_s);
  const bool dead = liveliness_.update(now_s, !in.autopilot_alive);
  const bool nan = non_finite_.update(now_s, !in.autopilot_finite);
  const bool saturated_held = saturation_.update(now_s, in.bow_saturated || in.stern_saturated);
  const bool pinned_held = pinned_.update(now_s, (in.at_projection_bound & p_.pinned_mask) != 0);
  // Progress is closing on the target, not keeping up with the reference model: with a plane at its stop
  // the vehicle falls behind the model's rate and still closes on the target (a 9 m ascent in the 5x sea:
  // 1.3 -> 2.0 m behind the model over 10 s with the bow at 30 deg, 0.6 m closer to the target).
  if (in.target_depth_m != progress_target_m_) {
    progress_.reset();
    progress_target_m_ = in.target_depth_m;
  }
  const double target_error_m = in.depth_m - in.target_depth_m;
  const bool no_progress = progress_.update(now_s, target_error_m);
  const bool saturated = saturation_fault_.update(now_s, saturated_held && no_progress);
  const bool pinned = pinned_fault_.update(now_s, pinned_held && no_progress);
  signals_.tracking_error_m = std::abs(in.model_tracking_error_m);
  signals_.target_error_m = std::abs(target_error_m);
  signals_.error_then_m = progress_.error_then_m();
  signals_.no_progress = no_progress;
  signals_.saturated_held = saturated_held;
  signals_.pinned_held = pinned_held;
  const bool tracking = tracking_.update(now_s, in.model_tracking_error_m);
  const bool prediction = prediction_.update(now_s, in.prediction_error_norm);
  if (dead) return detail = "autopilot writers not alive", Reason::LivelinessLost;
  if (stale) {
    std::snprintf(buf, sizeof buf, "no autopilot status for %.3f s (deadline %.3f s)", in.status_age_s, p_.status_deadline_s);
    return detail = buf, Reason::CommandDeadline;
  }
  if (nan) return detail = "autopilot reports non-finite state", Reason::NonFinite;
  if (tracking) {
    std::snprintf(buf, sizeof buf, "depth %.2f m off the reference-model response (envelope %.2f m)",
                  in.model_tracking_error_m, p_.tracking_envelope_m);
    return detail = buf, Reason::TrackingError;
  }
  if (prediction) {
    std::snprintf(buf, sizeof buf, "prediction error %.4f above %.4f", in.prediction_error_norm, p_.prediction_error_bound);
    return detail = buf, Reason::PredictionError;
  }
  if (saturated) {
    std::snprintf(buf, sizeof buf, "plane at its limit for more than %.1f s, %.2f m from the target and not closing (%.2f m %.0f s ago)",
                  p_.saturation_hold_s, signals_.target_error_m, signals_.error_then_m, p_.progress_window_s);
    return detail = buf, Reason::Saturation;
  }
  if (pinned) {
    std::snprintf(buf, sizeof buf, "estimates at bounds (mask 0x%x) for %.1f s, %.2f m from the target and not closing",
                  in.at_projection_bound, p_.pinned_hold_s, signals_.target_error_m);
    return detail = buf, Reason::EstimatePinned;
  }
  return Reason::None;
}

void Supervisor::enter(double now_s, Mode m, Reason r, std::string detail) {
  decision_.changed = decision_.mode != m || decision_.reason != r;
  decision_.mode = m;
  decision_.reason = r;
  decision_.since_s = now_s;
  decision_.detail = std::move(detail);
  healthy_since_s_ = -1.0;
  limit_in_backup_since_s_ = -1.0;
}

SupervisorDecision Supervisor::update(double now_s, const SupervisorInputs& in) {
  decision_.changed = false;
  resume_pending_ = (resume_pending_ || in.operator_resume) && decision_.mode != Mode::Nominal;
  std::string detail;
  const Reason fault = autopilot_fault(now_s, in, detail);
  const double gap_rad = gap_filter_.update(now_s, in.command_gap_rad);
  signals_.command_gap_filtered_rad = gap_rad;
  const bool state_lost = state_timeout_.update(now_s, in.state_age_s > p_.state_timeout_s) || !in.state_finite;
  const bool limit = limits_.update(now_s, std::abs(in.pitch_rad) > p_.max_pitch_rad || in.depth_m > p_.max_depth_m ||
                                               in.depth_m < p_.min_depth_m ||
                                               std::abs(in.depth_rate_mps) > p_.max_depth_rate_mps);
  char buf[128];
  if (state_lost && decision_.mode != Mode::Safe) {
    std::snprintf(buf, sizeof buf, "no valid vehicle state for %.2f s", in.state_age_s);
    enter(now_s, Mode::Safe, Reason::StateDeadline, buf);
    return decision_;
  }
  switch (decision_.mode) {
    case Mode::Nominal:
      if (fault != Reason::None || limit) {
        std::erase_if(fault_times_s_, [&](double t) { return now_s - t > p_.recovery_window_s; });
        fault_times_s_.push_back(now_s);
      }
      if (fault != Reason::None) enter(now_s, Mode::Backup, fault, detail);
      else if (limit) {
        std::snprintf(buf, sizeof buf, "operating limit: depth %.2f m, pitch %.3f rad, rate %.3f m/s", in.depth_m,
                      in.pitch_rad, in.depth_rate_mps);
        enter(now_s, Mode::Backup, Reason::OperatingLimit, buf);
      }
      break;
    case Mode::Backup: {
      if (limit) {
        if (limit_in_backup_since_s_ < 0.0) limit_in_backup_since_s_ = now_s;
        if (now_s - limit_in_backup_since_s_ >= p_.backup_grace_s) {
          enter(now_s, Mode::Safe, Reason::OperatingLimit, "operating limits still exceeded under the backup controller");
          break;
        }
      } else {
        limit_in_backup_since_s_ = -1.0;
      }
      const bool healthy = fault == Reason::None && !limit;
      if (!healthy) {
        healthy_since_s_ = -1.0;
        break;
      }
      if (healthy_since_s_ < 0.0) healthy_since_s_ = now_s;
      const bool long_enough = now_s - healthy_since_s_ >= p_.recovery_s;
      // A controller that keeps failing is not handed the planes again without an operator.
      const bool latched = static_cast<int>(fault_times_s_.size()) > p_.max_auto_recoveries;
      const bool acked = !(p_.require_operator_ack || latched) || resume_pending_;
      // Hand back only when the law's command has stayed within the bumpless step of the applied planes
      // (same step, low-passed over bumpless_filter_s): one quiet sample among plane work is no evidence
      // of agreement, and waiting for one held BACKUP for minutes under hard plane work.
      const bool bumpless = gap_rad <= p_.bumpless_max_step_rad;
      if (long_enough && bumpless && acked) {
        std::snprintf(buf, sizeof buf, "autopilot healthy for %.1f s, command gap %.4f rad (filtered %.4f)",
                      now_s - healthy_since_s_, in.command_gap_rad, gap_rad);
        enter(now_s, Mode::Nominal, resume_pending_ ? Reason::OperatorResume : Reason::Recovered, buf);
        if (resume_pending_) fault_times_s_.clear();
        resume_pending_ = false;
      }
      break;
    }
    case Mode::Safe:
      // SAFE for lack of vehicle state (a paused, lost or restarting plant) is not a controller fault:
      // once valid states are back the backup drives from there, and the autopilot earns the planes back
      // through the normal recovery path. Any other SAFE (limits exceeded under the backup) takes an
      // operator; the backup drives first.
      if (!state_lost && decision_.reason == Reason::StateDeadline) {
        enter(now_s, Mode::Backup, Reason::Recovered, "vehicle state back: backup controller drives");
      } else if (resume_pending_ && !state_lost) {
        enter(now_s, Mode::Backup, Reason::OperatorResume, "operator resume: backup controller drives");
        resume_pending_ = false;
      }
      break;
  }
  return decision_;
}

SupervisorDecision Supervisor::restart(double now_s, std::string detail) {
  for (HoldDetector* d : {&status_timeout_, &liveliness_, &non_finite_, &saturation_, &pinned_, &limits_, &state_timeout_})
    d->reset();
  tracking_.reset();
  prediction_.reset();
  // SAFE for an exceeded limit stays SAFE (an operator leaves it); SAFE for lost state ends here.
  const bool operator_safe = decision_.mode == Mode::Safe && decision_.reason != Reason::StateDeadline;
  const Mode next = operator_safe ? Mode::Safe : Mode::Backup;
  enter(now_s, next, Reason::TimeReset, std::move(detail));
  decision_.changed = true;  // always published: the reset itself is news
  return decision_;
}

SupervisorDecision Supervisor::autopilot_restarted(double now_s, std::string detail) {
  decision_.changed = false;
  if (decision_.mode != Mode::Nominal) {
    healthy_since_s_ = -1.0;  // the new incarnation's health counts from now
    return decision_;
  }
  std::erase_if(fault_times_s_, [&](double t) { return now_s - t > p_.recovery_window_s; });
  fault_times_s_.push_back(now_s);
  enter(now_s, Mode::Backup, Reason::LivelinessLost, std::move(detail));
  return decision_;
}

}  // namespace dive::supervision
