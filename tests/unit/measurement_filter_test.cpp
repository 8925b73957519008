// First-order measurement low-pass (common/control/measurement_filter.hpp) against 1/(tau s + 1).
#include <gtest/gtest.h>

#include <cmath>

#include "control/measurement_filter.hpp"

using dive::control::MeasurementFilter;
using dive::control::MeasurementFilterParams;
using dive::control::Vector4;

TEST(MeasurementFilter, StepResponseIsOneMinusExpOfTimeOverTau) {
  MeasurementFilter f(MeasurementFilterParams{2.0, 0.5, 0.0, 1.0});
  f.reset(Vector4::Zero());
  Vector4 y;
  for (int k = 0; k < 100; ++k) y = f.update(Vector4::Ones(), 0.02);  // 2 s of a unit step
  EXPECT_NEAR(y(0), 1.0 - std::exp(-1.0), 1e-12);   // t = tau
  EXPECT_NEAR(y(1), 1.0 - std::exp(-4.0), 1e-12);   // t = 4 tau
  EXPECT_EQ(y(2), 1.0);                             // tau 0: passed through
  EXPECT_NEAR(y(3), 1.0 - std::exp(-2.0), 1e-12);
}

TEST(MeasurementFilter, ExactDiscretisationDoesNotDependOnTheStep) {
  MeasurementFilter coarse(MeasurementFilterParams{3.0, 3.0, 3.0, 3.0});
  MeasurementFilter fine(MeasurementFilterParams{3.0, 3.0, 3.0, 3.0});
  coarse.reset(Vector4::Zero());
  fine.reset(Vector4::Zero());
  const Vector4 u(65.0, 0.2, -1.0, 0.01);
  const Vector4 a = coarse.update(u, 0.2);
  Vector4 b;
  for (int k = 0; k < 10; ++k) b = fine.update(u, 0.02);
  EXPECT_TRUE(a.isApprox(b, 1e-12));
}

TEST(MeasurementFilter, FirstSampleInitialisesWithoutATransient) {
  MeasurementFilter f(MeasurementFilterParams{5.0, 5.0, 5.0, 5.0});
  const Vector4 x(90.0, 1.0, 0.5, -0.1);
  EXPECT_TRUE(f.update(x, 0.02).isApprox(x));
  EXPECT_TRUE(f.update(x, 0.0).isApprox(x));  // dt 0 (a republished sample) changes nothing
}

TEST(MeasurementFilter, WhiteNoiseVarianceDropsAsTheoryPredicts) {
  // Discrete first-order filter of white noise: var_out / var_in = (1 - a) / (1 + a), a = e^(-dt/tau).
  MeasurementFilter f(MeasurementFilterParams{1.0, 0.0, 0.0, 0.0});
  f.reset(Vector4::Zero());
  std::uint64_t lcg = 12345;
  double sum_sq = 0.0;
  constexpr int n = 400000, skip = 1000;
  for (int k = 0; k < n; ++k) {
    lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
    const double u = (static_cast<double>(lcg >> 11) / 9007199254740992.0 - 0.5) * std::sqrt(12.0);  // var 1
    const double y = f.update(Vector4(u, 0, 0, 0), 0.02)(0);
    if (k >= skip) sum_sq += y * y;
  }
  const double a = std::exp(-0.02);
  EXPECT_NEAR(sum_sq / (n - skip), (1 - a) / (1 + a), 0.05 * (1 - a) / (1 + a));
}
