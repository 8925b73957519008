#include <gtest/gtest.h>

#include <cmath>

#include "model/dive_plane_model.hpp"
#include "model/plane_actuator.hpp"

using namespace dive::model;

TEST(Plant, AllZeroCaseStaysAtRest) {
  const DivePlaneModel plant(PlantParams{});
  PlantState s{};
  for (int k = 0; k < 1000; ++k) s = plant.step_rk4(s, {}, {}, 0.01);
  EXPECT_EQ(s.depth_ft, 0.0);
  EXPECT_EQ(s.pitch_rad, 0.0);
  EXPECT_EQ(s.heave_ftps, 0.0);
  EXPECT_EQ(s.pitch_rate_radps, 0.0);
}

TEST(Plant, OpenLoopLinearisationIsStable) {
  // The hydrostatic term 2 m g (zG - zB) / (rho L^5 I'2) must be a restoring moment.
  const DivePlaneModel plant(PlantParams{});
  const Eigen::Matrix3d a = plant.linearised_free_dynamics();
  const auto eig = a.eigenvalues();
  for (int i = 0; i < 3; ++i) EXPECT_LT(eig(i).real(), 0.0) << "eigenvalue " << eig(i);
  // Hand value of the restoring coefficient: 2*1.52e5*32.2*(-1.5) / (2*286^5*(5.6867e-4 + 0.0025)).
  const double restoring = 2 * 1.52e5 * 32.2 * -1.5 / (2.0 * std::pow(286.0, 5) * (5.6867e-4 + 0.0025));
  EXPECT_NEAR(restoring, -1.2502e-3, 1e-6);
  EXPECT_LT(a(2, 1), 0.0);  // dQ/dtheta < 0
  // The pitch pendulum's period is of the order of 2 pi / sqrt(|restoring|) ~ 180 s.
  double max_imag = 0.0;
  for (int i = 0; i < 3; ++i) max_imag = std::max(max_imag, std::abs(eig(i).imag()));
  EXPECT_NEAR(max_imag, std::sqrt(-restoring), 0.3 * std::sqrt(-restoring));
}

TEST(Plant, DepthKinematics) {
  const PlantParams p{};
  const DivePlaneModel plant(p);
  const PlantState nose_up{0.0, 0.1, 0.0, 50.0};
  EXPECT_NEAR(plant.derivative(nose_up, {}, {}).depth_rate, -p.speed_ftps * std::sin(0.1), 1e-12);
  const PlantState sinking{1.0, 0.0, 0.0, 50.0};
  EXPECT_NEAR(plant.derivative(sinking, {}, {}).depth_rate, 1.0, 1e-12);
}

TEST(Plant, InputMatrixSignsFollowTheCoefficients) {
  // Z'dB, Z'dS < 0, M'dB > 0, M'dS < 0; the added-mass coupling is weak so signs survive M^-1.
  const Eigen::Matrix2d b0 = DivePlaneModel(PlantParams{}).input_matrix_rad();
  EXPECT_LT(b0(0, 0), 0.0);
  EXPECT_LT(b0(0, 1), 0.0);
  EXPECT_GT(b0(1, 0), 0.0);
  EXPECT_LT(b0(1, 1), 0.0);
  // Hand computation of the stern column: M = [1 a; b 1], a = -Z'qdot L/m'3 = 91.95,
  // b = -M'wdot/(L I'2) = 2.279e-4; R = (Z'dS U^2/(L m'3), M'dS U^2/(L^2 I'2)) = (-0.088762, -7.078e-4).
  const double a = 0.0045 * 286 / 0.0139969, b = 0.0002 / (286 * 0.00306867);
  const double r1 = -0.005 * 8.43 * 8.43 / (286 * 0.0139969), r2 = -0.0025 * 8.43 * 8.43 / (286.0 * 286 * 0.00306867);
  EXPECT_NEAR(b0(0, 1), (r1 - a * r2) / (1 - a * b), 1e-4 * std::abs(b0(0, 1)));
  EXPECT_NEAR(b0(1, 1), (r2 - b * r1) / (1 - a * b), 1e-4 * std::abs(b0(1, 1)));
}

TEST(Plant, Rk4IsFourthOrder) {
  const DivePlaneModel plant(PlantParams{});
  const PlantState s0{0.5, 0.02, 0.001, 0.0};
  const PlaneAngles planes{0.2, -0.1};
  auto integrate = [&](double dt) {
    PlantState s = s0;
    for (int k = 0; k < std::lround(20.0 / dt); ++k) s = plant.step_rk4(s, planes, {}, dt);
    return s;
  };
  const PlantState ref = integrate(0.01);
  const double e1 = std::abs(integrate(2.0).depth_ft - ref.depth_ft);
  const double e2 = std::abs(integrate(1.0).depth_ft - ref.depth_ft);
  EXPECT_GT(e1 / e2, 10.0);  // 16 for an exact fourth-order method
}

TEST(PlaneActuator, SaturatesAndRateLimits) {
  const double lim = 30.0 * M_PI / 180.0;
  PlaneActuator sat(lim, 0.0);
  EXPECT_DOUBLE_EQ(sat.apply({1.0, -1.0}, 0.01).bow_rad, lim);
  EXPECT_DOUBLE_EQ(sat.apply({1.0, -1.0}, 0.01).stern_rad, -lim);
  PlaneActuator rate(lim, 0.1);
  EXPECT_NEAR(rate.apply({0.3, 0.0}, 0.5).bow_rad, 0.05, 1e-12);
}
