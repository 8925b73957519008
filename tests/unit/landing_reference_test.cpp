// LandingReference: a reference restarted against a moving vehicle settles on the target from the side it
// starts on. Checked on the backup's reference filter (4 poles at -0.05 rad/s) by flying the filter itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "control/command_generator.hpp"
#include "control/landing_reference.hpp"

using dive::control::CommandGenerator;
using dive::control::CommandGeneratorParams;
using dive::control::LandingReference;

namespace {
constexpr double kStepS = 0.02;
constexpr Eigen::Index kAcceleration = 2;
const CommandGeneratorParams kBackupReference{0.05, 1.0, 0.05, 1.0};

// Largest excursion past target_ft (descending toward it) of the filter flown for duration_s from where
// it was reset; also returns where it ends.
std::pair<double, double> fly(CommandGenerator& g, double target_ft, double duration_s) {
  double beyond = -1e9;
  for (int k = 0; k < static_cast<int>(duration_s / kStepS); ++k) beyond = std::max(beyond, g.step(target_ft, kStepS) - target_ft);
  return {beyond, g.reference()};
}
}  // namespace

// 3 m (9.84 ft) short of the target at 0.25 m/s (0.82 ft/s): the filter's free response from depth and
// rate alone runs through the target (it would need 4 zeta / w x 0.82 = 66 ft to stop), the landing one
// brakes and settles on it without crossing.
TEST(LandingReference, BrakesARestartThatWouldRunThroughTheTarget) {
  const double target_ft = 95.6, depth_ft = target_ft - 9.84, rate_ftps = 0.82;
  CommandGenerator plain(kBackupReference);
  plain.reset(depth_ft, rate_ftps);
  EXPECT_GT(fly(plain, target_ft, 600.0).first, 3.0);  // ft past the target

  CommandGenerator landing(kBackupReference);
  const LandingReference solver(landing.matrix(), Eigen::RowVector4d(1, 0, 0, 0));
  const double braking = solver.solve(Eigen::Vector4d(depth_ft - target_ft, rate_ftps, 0, 0), kAcceleration, 0.0);
  EXPECT_LT(braking, 0.0);  // decelerating the descent
  landing.reset(depth_ft, rate_ftps, braking);
  const auto [beyond_ft, end_ft] = fly(landing, target_ft, 1200.0);
  // The least braking touches the target; checked at 10 instants per time constant (2 s here), the
  // response can pass it between two of them by millimetres.
  EXPECT_LE(beyond_ft, 0.01);
  EXPECT_NEAR(end_ft, target_ft, 0.01);
}

// From rest, or moving away from the target, the plain restart already lands: the preferred value is
// returned as it is (to the bit), so a restart at rest flies as before.
TEST(LandingReference, KeepsThePreferredValueWhenItLands) {
  const CommandGenerator g(kBackupReference);
  const LandingReference solver(g.matrix(), Eigen::RowVector4d(1, 0, 0, 0));
  EXPECT_EQ(solver.solve(Eigen::Vector4d(-30.0, 0.0, 0, 0), kAcceleration, 0.0), 0.0);
  EXPECT_EQ(solver.solve(Eigen::Vector4d(-30.0, -0.5, 0, 0), kAcceleration, 0.0), 0.0);
  EXPECT_EQ(solver.solve(Eigen::Vector4d(0.0, 0.0, 0, 0), kAcceleration, 0.25), 0.25);  // at the target: no side
}

// Past the target and still moving away (a hand-back after an overshoot): it comes back without
// crossing to the other side.
TEST(LandingReference, ComesBackFromBeyondTheTargetWithoutCrossingAgain) {
  const double target_ft = 50.0, depth_ft = 52.0, rate_ftps = 0.3;
  CommandGenerator g(kBackupReference);
  const LandingReference solver(g.matrix(), Eigen::RowVector4d(1, 0, 0, 0));
  g.reset(depth_ft, rate_ftps, solver.solve(Eigen::Vector4d(depth_ft - target_ft, rate_ftps, 0, 0), kAcceleration, 0.0));
  double lowest_ft = 1e9;
  for (int k = 0; k < static_cast<int>(1200.0 / kStepS); ++k) lowest_ft = std::min(lowest_ft, g.step(target_ft, kStepS));
  EXPECT_GE(lowest_ft, target_ft - 0.01);
}
