#include <gtest/gtest.h>

#include <cmath>

#include "control/backup_controller.hpp"
#include "supervision/reference_model.hpp"

using namespace dive;

TEST(BackupController, TakesTheVehicleFrom10To30FtWithSmallPitch) {
  const model::DivePlaneModel plant(model::PlantParams{});
  control::BackupController backup(control::BackupParams{}, plant);
  model::PlantState s{};
  s.depth_ft = 10.0;
  backup.track_from(s, 0.0, 30.0);
  double max_pitch = 0.0, max_lag = 0.0;
  for (int k = 0; k < 30000; ++k) {  // 600 s at 20 ms
    const auto u = backup.update(s, 30.0, 0.02);
    ASSERT_LE(std::abs(u.bow_rad), 30.0 * M_PI / 180.0 + 1e-12);
    for (int j = 0; j < 4; ++j) s = plant.step_rk4(s, u, {}, 0.005);
    max_pitch = std::max(max_pitch, std::abs(s.pitch_rad));
    max_lag = std::max(max_lag, std::abs(s.depth_ft - backup.reference_ft()));
  }
  EXPECT_NEAR(s.depth_ft, 30.0, 0.05);
  EXPECT_LT(max_pitch, 0.01);  // rad: a depth change with the boat level
  EXPECT_LT(max_lag, 2.0);     // ft behind its own reference
}

TEST(BackupController, ClosedLoopIsStable) {
  // Discrete closed loop A_d - B_d K has all eigenvalues inside the unit circle (checked through the
  // response: a pitch disturbance dies out).
  const model::DivePlaneModel plant(model::PlantParams{});
  control::BackupController backup(control::BackupParams{}, plant);
  model::PlantState s{0.3, 0.02, 0.001, 50.0};
  backup.track_from({0, 0, 0, 50.0}, 0.0, 50.0);
  for (int k = 0; k < 20000; ++k) s = plant.step_rk4(s, backup.update(s, 50.0, 0.02), {}, 0.02);
  EXPECT_NEAR(s.pitch_rad, 0.0, 1e-6);
  EXPECT_NEAR(s.depth_ft, 50.0, 1e-3);
}

TEST(ReferenceModelResponse, CriticallyDampedStepResponse) {
  // h'' + 2 w h' + w^2 h = w^2 r: h(t) = r (1 - (1 + w t) e^{-w t}).
  supervision::ReferenceModelResponse m(0.1, 1.0);
  for (int k = 0; k < 3000; ++k) m.step(10.0, 0.01);  // 30 s
  EXPECT_NEAR(m.depth(), 10.0 * (1.0 - 4.0 * std::exp(-3.0)), 0.01);
}

TEST(BackupController, PlanesSaturateAtTheGivenPlaneLimit) {
  // The vehicle 50 ft off a reference that stays put: the law asks for far more than 10 deg of plane
  // (its gain is designed for 0.5 rad per 2 ft of depth error); both planes stop at the limit given.
  const model::DivePlaneModel plant(model::PlantParams{});
  control::BackupParams p;
  p.plane_limit_rad = 10.0 * M_PI / 180.0;
  control::BackupController backup(p, plant);
  backup.track_from({0, 0, 0, 0.0}, 0.0, 0.0);
  const auto u = backup.update({0, 0, 0, 50.0}, 0.0, 0.02);
  EXPECT_DOUBLE_EQ(std::abs(u.bow_rad), p.plane_limit_rad);
  EXPECT_DOUBLE_EQ(std::abs(u.stern_rad), p.plane_limit_rad);
}

TEST(BackupController, DefaultPlaneLimitIsThePlantsDefault) {
  EXPECT_NEAR(control::BackupParams{}.plane_limit_rad, 30.0 * M_PI / 180.0, 1e-15);  // plant.yaml: 30 deg
}
