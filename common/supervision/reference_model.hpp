#pragma once
// The L1 reference model's ideal depth response, h_m'' = -2 zeta w h_m' - w^2 (h_m - h_r): the
// envelope the tracking-error detector compares the vehicle against. Pure, dt passed in.
#include <algorithm>
#include <cmath>

namespace dive::supervision {

class ReferenceModelResponse {
 public:
  ReferenceModelResponse(double omega_radps, double zeta) : w_(omega_radps), zeta_(zeta) {}
  void reset(double depth, double rate) {
    h_ = depth;
    v_ = rate;
  }
  double step(double reference, double dt_s) {
    // Semi-implicit Euler in small sub-steps: the model is slow (w ~ 0.1 rad/s), so 10 ms is plenty.
    const int n = std::max(1, static_cast<int>(std::ceil(dt_s / 0.01)));
    const double h = dt_s / n;
    for (int i = 0; i < n; ++i) {
      v_ += h * (-2.0 * zeta_ * w_ * v_ - w_ * w_ * (h_ - reference));
      h_ += h * v_;
    }
    return h_;
  }
  [[nodiscard]] double depth() const { return h_; }

 private:
  double w_, zeta_;
  double h_ = 0.0, v_ = 0.0;
};

}  // namespace dive::supervision
