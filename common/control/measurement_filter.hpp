#pragma once
// First-order low-pass on each measured controller state (h, theta, h', Q) before the L1 law.
// Why: the paper's law adapts with Gamma = 1000 on the predictor error, and the paper assumes
// perfect measurements. Measured (tools/dive-soak, config/profiles/sensor-noise.yaml): 5 cm of
// depth noise alone drives every estimate to its projection bound within seconds and the planes
// bang between +-30 deg. Filtering the measurements trades a little phase lag (time constants of
// a second against a 120 s manoeuvre) for noise the adaptation can live with. A time constant of
// 0 passes that channel through unchanged (the paper's setting, and the default).
// Pure: measurement in, filtered state out, explicit dt; exact discretisation of 1/(tau s + 1).
#include <cmath>
#include <string>

#include "control/l1_autopilot.hpp"

namespace dive::control {

struct MeasurementFilterParams {
  double depth_tau_s = 0.0;
  double pitch_tau_s = 0.0;
  double depth_rate_tau_s = 0.0;
  double pitch_rate_tau_s = 0.0;

  [[nodiscard]] Vector4 taus() const { return {depth_tau_s, pitch_tau_s, depth_rate_tau_s, pitch_rate_tau_s}; }
  [[nodiscard]] bool enabled() const { return taus().maxCoeff() > 0.0; }
};

class MeasurementFilter {
 public:
  explicit MeasurementFilter(const MeasurementFilterParams& p) : tau_s_(p.taus()) {}

  // Starts the filter at `measured` (no transient from zero).
  void reset(const Vector4& measured) {
    state_ = measured;
    initialised_ = true;
  }

  // The filtered state after a step of dt_s with `measured` held over it.
  [[nodiscard]] const Vector4& update(const Vector4& measured, double dt_s) {
    if (!initialised_) {
      reset(measured);
      return state_;
    }
    for (int i = 0; i < 4; ++i) {
      const double a = tau_s_(i) > 0.0 ? std::exp(-dt_s / tau_s_(i)) : 0.0;
      state_(i) = a * state_(i) + (1.0 - a) * measured(i);
    }
    return state_;
  }

 private:
  Vector4 tau_s_;
  Vector4 state_ = Vector4::Zero();
  bool initialised_ = false;
};

}  // namespace dive::control
