#pragma once
#include <Eigen/Dense>

namespace dive::control {

// Solves P A + A^T P = -Q for P (A Hurwitz, Q symmetric positive definite) via the Kronecker form.
Eigen::Matrix4d solve_lyapunov(const Eigen::Matrix4d& a, const Eigen::Matrix4d& q);

}  // namespace dive::control
