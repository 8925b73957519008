#include "control/lyapunov.hpp"

namespace dive::control {

Eigen::Matrix4d solve_lyapunov(const Eigen::Matrix4d& a, const Eigen::Matrix4d& q) {
  // vec(P A + A^T P) = (A^T (x) I + I (x) A^T) vec(P)   (column-major vec)
  Eigen::Matrix<double, 16, 16> k = Eigen::Matrix<double, 16, 16>::Zero();
  const Eigen::Matrix4d at = a.transpose();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      k.block<4, 4>(4 * i, 4 * j) += at(i, j) * Eigen::Matrix4d::Identity();
      if (i == j) k.block<4, 4>(4 * i, 4 * j) += at;
    }
  const Eigen::Matrix4d minus_q = -q;
  const Eigen::Matrix<double, 16, 1> vec_q = Eigen::Map<const Eigen::Matrix<double, 16, 1>>(minus_q.data());
  const Eigen::Matrix<double, 16, 1> vec_p = k.fullPivLu().solve(vec_q);
  Eigen::Matrix4d p = Eigen::Map<const Eigen::Matrix4d>(vec_p.data());
  return 0.5 * (p + p.transpose());
}

}  // namespace dive::control
