#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "control/l1_autopilot.hpp"

using namespace dive::control;

namespace {
Eigen::Matrix2d paper_like_b0m() {
  // Shape of 1.6 * B0 in controller units (heave row per deg, pitch row deg/s^2 per deg).
  Eigen::Matrix2d b;
  b << -1.64e-3, -6.75e-4, 2.48e-4, -1.12e-3;
  return b;
}
}  // namespace

TEST(L1Autopilot, AllZeroCase) {
  L1Autopilot ap(L1Params{}, paper_like_b0m());
  ap.reset(Vector4::Zero());
  for (int k = 0; k < 1000; ++k) {
    const Vector2 u = ap.update(Vector4::Zero(), Vector2::Zero(), 0.01);
    ASSERT_EQ(u(0), 0.0);
    ASSERT_EQ(u(1), 0.0);
  }
  EXPECT_EQ(ap.status().sigma_hat.norm(), 0.0);
  EXPECT_EQ(ap.status().mu_hat.norm(), 0.0);
  EXPECT_EQ(ap.status().prediction_error_norm, 0.0);
}

TEST(L1Autopilot, ReferenceGainGivesUnitDcGain) {
  // Kg = -(C0 Am^-1 Bm)^-1, so C0 (-Am^-1) Bm Kg = I: the reference model tracks y_r with unit gain.
  L1Autopilot ap(L1Params{}, paper_like_b0m());
  Eigen::Matrix<double, 4, 2> bm = Eigen::Matrix<double, 4, 2>::Zero();
  bm.block<2, 2>(2, 0) = paper_like_b0m();
  const Eigen::Matrix<double, 2, 4> c0 = (Eigen::Matrix<double, 2, 4>() << 1, 0, 0, 0, 0, 1, 0, 0).finished();
  const Eigen::Matrix2d dc = -c0 * ap.reference_model().inverse() * bm * ap.reference_gain();
  EXPECT_LT((dc - Eigen::Matrix2d::Identity()).norm(), 1e-9);
  // Am has a double pole at -omega for zeta = 1.
  const auto eig = ap.reference_model().eigenvalues();
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(eig(i).real(), -0.1, 1e-4);
}

TEST(L1Autopilot, RejectsBadDtAndNonFiniteInputHoldingTheCommand) {
  L1Autopilot ap(L1Params{}, paper_like_b0m());
  ap.reset(Vector4::Zero());
  for (int k = 0; k < 200; ++k) ap.update(Vector4::Zero(), Vector2(5.0, 0.0), 0.01);
  const Vector2 held = ap.status().command_deg;
  ASSERT_GT(held.norm(), 0.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double dt : {0.0, -0.01, nan, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(ap.update(Vector4::Zero(), Vector2(5.0, 0.0), dt), held);
    EXPECT_TRUE(ap.status().last_update_rejected);
  }
  EXPECT_EQ(ap.update(Vector4(nan, 0, 0, 0), Vector2(5.0, 0.0), 0.01), held);
  EXPECT_EQ(ap.update(Vector4::Zero(), Vector2(nan, 0.0), 0.01), held);
  EXPECT_TRUE(ap.status().last_update_rejected);
  ap.update(Vector4::Zero(), Vector2(5.0, 0.0), 0.01);
  EXPECT_FALSE(ap.status().last_update_rejected);
}

TEST(L1Autopilot, CommandSaturatesAtThePlaneLimit) {
  L1Params p;
  p.plane_limit_deg = 30.0;
  L1Autopilot ap(p, paper_like_b0m());
  ap.reset(Vector4::Zero());
  // A huge step reference with the plant not moving: the filter state winds past the limit.
  for (int k = 0; k < 2000; ++k) ap.update(Vector4::Zero(), Vector2(1000.0, 0.0), 0.01);
  const auto& st = ap.status();
  EXPECT_LE(st.command_deg.cwiseAbs().maxCoeff(), 30.0);
  EXPECT_TRUE(st.bow_saturated || st.stern_saturated);
}

TEST(L1Autopilot, EstimatesStayWithinProjectionBounds) {
  L1Params p;
  L1Autopilot ap(p, paper_like_b0m());
  ap.reset(Vector4::Zero());
  // A measurement that jumps around far from anything the predictor can explain.
  for (int k = 0; k < 3000; ++k) {
    const double s = (k % 7 - 3) * 10.0;
    ap.update(Vector4(s, -s / 10, s / 5, s / 20), Vector2(50.0, 0.0), 0.01);
    const auto& st = ap.status();
    ASSERT_TRUE(st.finite);
    for (int i = 0; i < 2; ++i) {
      ASSERT_GE(st.omega_hat(i), p.omega_bounds.lower);
      ASSERT_LE(st.omega_hat(i), p.omega_bounds.upper);
      ASSERT_LE(std::abs(st.mu_hat(i)), p.mu_bounds.upper);
      ASSERT_LE(std::abs(st.sigma_hat(i)), p.sigma_bounds.upper);
    }
  }
}

TEST(L1Autopilot, SubstepsMakeTheResultIndependentOfTheSamplePeriodSplit) {
  // Ten 1 ms updates and one 10 ms update with 1 ms sub-steps integrate the same ODE with x held.
  L1Params p;
  p.max_substep_s = 0.001;
  L1Autopilot a(p, paper_like_b0m()), b(p, paper_like_b0m());
  const Vector4 x(1.0, 0.01, 0.1, 0.0);
  a.reset(Vector4::Zero());
  b.reset(Vector4::Zero());
  for (int k = 0; k < 10; ++k) a.update(x, Vector2(2.0, 0.0), 0.001);
  b.update(x, Vector2(2.0, 0.0), 0.01);
  EXPECT_NEAR((a.status().command_deg - b.status().command_deg).norm(), 0.0, 1e-12);
}

TEST(L1Params, ValidateNamesTheProblem) {
  L1Params p;
  EXPECT_TRUE(p.validate().empty());
  p.gamma = -1;
  EXPECT_NE(p.validate().find("gamma"), std::string::npos);
  p = L1Params{};
  p.omega_bounds.lower = 0.0;
  EXPECT_NE(p.validate().find("omega"), std::string::npos);
}

TEST(L1Autopilot, StatusReadOnlyAtTheEndEqualsStatusReadEveryUpdate) {
  // The status is completed when read: one autopilot read after every update, its twin only at the end,
  // must agree on every field, and the prediction error must be of the last measurement.
  L1Autopilot every(L1Params{}, paper_like_b0m()), at_end(L1Params{}, paper_like_b0m());
  every.reset(Vector4::Zero());
  at_end.reset(Vector4::Zero());
  Vector4 x = Vector4::Zero();
  for (int k = 0; k < 500; ++k) {
    x = Vector4(0.01 * k, -0.002 * k, 0.1, 0.01);
    every.update(x, Vector2(20.0, 0.0), 0.01);
    ASSERT_TRUE(every.status().finite);
    at_end.update(x, Vector2(20.0, 0.0), 0.01);
  }
  const auto& a = every.status();
  const auto& b = at_end.status();
  EXPECT_EQ(a.predicted_state, b.predicted_state);
  EXPECT_EQ(a.prediction_error_norm, b.prediction_error_norm);
  EXPECT_DOUBLE_EQ(b.prediction_error_norm, (b.predicted_state - x).norm());
  EXPECT_GT(b.prediction_error_norm, 0.0);
  EXPECT_EQ(a.omega_hat, b.omega_hat);
  EXPECT_EQ(a.mu_hat, b.mu_hat);
  EXPECT_EQ(a.sigma_hat, b.sigma_hat);
  EXPECT_EQ(a.at_bound, b.at_bound);
  EXPECT_EQ(a.command_deg, b.command_deg);
  EXPECT_EQ(a.bow_saturated, b.bow_saturated);
  EXPECT_EQ(a.stern_saturated, b.stern_saturated);
  EXPECT_EQ(at_end.command_deg(), b.command_deg);
}

TEST(L1Autopilot, StatusAfterSetCommandIsOfTheCommandSet) {
  // Bumpless transfer hands the law another controller's planes: the status read afterwards must describe
  // those planes (saturated beyond the 30 deg limit, not finite if not finite), even when it was already
  // read (completed) after the reset, as the services do.
  const L1Params params;
  L1Autopilot ap(params, paper_like_b0m());
  ap.reset(Vector4::Zero());
  ASSERT_FALSE(ap.status().bow_saturated);
  ASSERT_TRUE(ap.status().finite);
  const double beyond_deg = params.plane_limit_deg + 5.0;
  ap.set_command(Vector2(beyond_deg, -beyond_deg));
  EXPECT_TRUE(ap.status().bow_saturated);
  EXPECT_TRUE(ap.status().stern_saturated);
  EXPECT_EQ(ap.status().command_deg, Vector2(params.plane_limit_deg, -params.plane_limit_deg));
  ap.set_command(Vector2(0.0, 1.0));
  EXPECT_FALSE(ap.status().bow_saturated);
  EXPECT_FALSE(ap.status().stern_saturated);
  ap.set_command(Vector2(std::numeric_limits<double>::quiet_NaN(), 0.0));
  EXPECT_FALSE(ap.status().finite);
}
