#pragma once
// What the watchdog reads from the autopilot, shared by the DDS lane (services/dive-watchdog/watchdog_lane)
// and the batch watchdog (sim/batch_watchdog) so both judge a status the same way:
//  - AutopilotReport: the fields of dive_AutopilotStatus the supervisor uses, SI as on the wire;
//  - read_status: the supervisor inputs a status carries;
//  - HandbackGap: the law's answer to state s against the planes applied in state s, paired by step.
// Pure: values in, values out.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>

#include "model/dive_plane_model.hpp"
#include "supervision/supervisor.hpp"

namespace dive::supervision {

struct AutopilotReport {
  std::uint64_t step = 0;                // the state this status answers
  bool healthy = true;                   // the law's state is finite
  double prediction_error_norm = 0.0;    // |x_hat - x|, controller units
  unsigned at_projection_bound = 0;      // bit i: estimate i at its bound (omega1, omega2, mu1, mu2, sigma1, sigma2)
  bool bow_saturated = false, stern_saturated = false;
  bool in_control = false;               // the law drives (not tracking the backup)
  double reference_depth_m = 0.0;        // h_r for the next sample
  model::PlaneAngles command;            // the law's answer to `step` (rad)
  std::optional<double> target_depth_m;  // the accepted mission, if any
};

inline void read_status(SupervisorInputs& in, const AutopilotReport& s) {
  in.autopilot_finite = s.healthy;
  in.prediction_error_norm = s.prediction_error_norm;
  in.at_projection_bound = s.at_projection_bound;
  // Saturation only counts while the law drives; while tracking the backup its flags are the backup's.
  in.bow_saturated = s.in_control && s.bow_saturated;
  in.stern_saturated = s.in_control && s.stern_saturated;
}

// The hand-back gap: while the backup drives, the law restarts every step from the applied planes, so its
// answer minus the planes applied in the same state is the step the planes would take if it got them now
// (the bump). The latest status and the latest state can be several steps apart over DDS; under plane
// work that mismatch alone exceeded the bumpless step (BACKUP for minutes), hence the pairing by step.
class HandbackGap {
 public:
  void applied(std::uint64_t step, const model::PlaneAngles& planes) { applied_[step % kRing] = AtStep{step, planes}; }
  void law(std::uint64_t step, const model::PlaneAngles& planes) { law_[step % kRing] = AtStep{step, planes}; }

  // The gap of the newest step both are known for (rad, the larger plane's); the last one stands while no
  // newer pair exists.
  double gap_rad() {
    std::optional<std::uint64_t> paired;
    for (const auto& law : law_) {
      if (!law || (paired && law->step <= *paired)) continue;
      const auto& applied = applied_[law->step % kRing];
      if (!applied || applied->step != law->step) continue;
      paired = law->step;
      gap_rad_ = std::max(std::abs(law->planes.bow_rad - applied->planes.bow_rad),
                          std::abs(law->planes.stern_rad - applied->planes.stern_rad));
    }
    return gap_rad_;
  }

 private:
  struct AtStep {
    std::uint64_t step = 0;
    model::PlaneAngles planes;
  };
  static constexpr std::size_t kRing = 64;  // > the states that can arrive between two pairings
  std::array<std::optional<AtStep>, kRing> applied_{}, law_{};
  double gap_rad_ = 0.0;
};

}  // namespace dive::supervision
