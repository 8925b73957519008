#include <gtest/gtest.h>

#include "control/lyapunov.hpp"

TEST(Lyapunov, ResidualOfThePapersReferenceModelIsZero) {
  // Am of the paper with zeta = 1, omega = 0.1 and Q = 500 I.
  Eigen::Matrix4d am = Eigen::Matrix4d::Zero();
  am.block<2, 2>(0, 2).setIdentity();
  am(2, 0) = am(3, 1) = -0.01;
  am(2, 2) = am(3, 3) = -0.2;
  const Eigen::Matrix4d q = 500.0 * Eigen::Matrix4d::Identity();
  const Eigen::Matrix4d p = dive::control::solve_lyapunov(am, q);
  EXPECT_LT((p * am + am.transpose() * p + q).norm(), 1e-6 * q.norm());
  EXPECT_LT((p - p.transpose()).norm(), 1e-9);
  EXPECT_GT(p.selfadjointView<Eigen::Lower>().eigenvalues().minCoeff(), 0.0);  // P > 0
}

TEST(Lyapunov, ScalarCaseMatchesClosedForm) {
  // Diagonal A = -a I: P = q / (2 a).
  const Eigen::Matrix4d a = -0.5 * Eigen::Matrix4d::Identity();
  const Eigen::Matrix4d p = dive::control::solve_lyapunov(a, 3.0 * Eigen::Matrix4d::Identity());
  EXPECT_NEAR(p(0, 0), 3.0, 1e-12);
  EXPECT_NEAR(p(0, 1), 0.0, 1e-12);
}
