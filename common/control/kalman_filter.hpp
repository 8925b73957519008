#pragma once
// A linear Kalman filter for a continuous-time model sampled at a varying dt (issue 13: the autopilot's
// state estimate, built from the nominal model, instead of a per-channel low-pass with its own time
// constants):
//   x' = A x + B u + w,  E[w w^T] = Qc (continuous white noise, per second)
//   y_k = C x_k + v_k,   E[v v^T] = R
// The model is discretised exactly for each dt (zero-order hold on u; Van Loan for the process noise),
// and the discretisation is cached, so a fixed sample period costs one matrix exponential in all.
// Pure: model, measurement, input and dt in, estimate and covariance out; no clock, no log.
//
//   KalmanFilter<4, 2, 4> kf({A, B, C, Qc, R});
//   kf.reset(y0, P0);                     // start at the first measurement
//   const auto& x = kf.update(y, u, dt);  // predict over dt with u held, then correct with y
#include <Eigen/Dense>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

namespace dive::control {

template <int N, int M, int P>  // states, inputs, measurements
class KalmanFilter {
 public:
  using State = Eigen::Matrix<double, N, 1>;
  using Input = Eigen::Matrix<double, M, 1>;
  using Measurement = Eigen::Matrix<double, P, 1>;
  using StateMatrix = Eigen::Matrix<double, N, N>;
  struct Model {
    StateMatrix a;
    Eigen::Matrix<double, N, M> b;
    Eigen::Matrix<double, P, N> c;
    StateMatrix process_noise_density;              // Qc
    Eigen::Matrix<double, P, P> measurement_noise;  // R
  };

  explicit KalmanFilter(const Model& m) : m_(m) {}

  // Starts at x0 (e.g. the first measurement) with covariance p0.
  void reset(const State& x0, const StateMatrix& p0) {
    x_ = x0;
    p_ = p0;
    initialised_ = true;
  }
  [[nodiscard]] bool initialised() const { return initialised_; }

  // Predicts over dt_s with u held, then corrects with y. dt_s <= 0 or non-finite: correction only.
  const State& update(const Measurement& y, const Input& u, double dt_s) {
    if (std::isfinite(dt_s) && dt_s > 0.0) predict(u, dt_s);
    correct(y);
    return x_;
  }

  void predict(const Input& u, double dt_s) {
    discretise(dt_s);
    x_ = ad_ * x_ + bd_ * u;
    p_ = ad_ * p_ * ad_.transpose() + qd_;
  }

  void correct(const Measurement& y) {
    const Eigen::Matrix<double, P, P> s = m_.c * p_ * m_.c.transpose() + m_.measurement_noise;
    const Eigen::Matrix<double, N, P> k = p_ * m_.c.transpose() * s.inverse();
    innovation_ = y - m_.c * x_;
    x_ += k * innovation_;
    // Joseph form: stays symmetric positive semi-definite however the gain is rounded.
    const StateMatrix i_kc = StateMatrix::Identity() - k * m_.c;
    p_ = i_kc * p_ * i_kc.transpose() + k * m_.measurement_noise * k.transpose();
  }

  [[nodiscard]] const State& state() const { return x_; }
  [[nodiscard]] const StateMatrix& covariance() const { return p_; }
  [[nodiscard]] const Measurement& innovation() const { return innovation_; }
  [[nodiscard]] const StateMatrix& discrete_a() const { return ad_; }
  [[nodiscard]] const StateMatrix& discrete_process_noise() const { return qd_; }

 private:
  void discretise(double dt_s) {
    if (dt_s == cached_dt_s_) return;
    // Zero-order hold: exp([[A, B], [0, 0]] dt) = [[Ad, Bd], [0, I]].
    Eigen::Matrix<double, N + M, N + M> hold = Eigen::Matrix<double, N + M, N + M>::Zero();
    hold.template topLeftCorner<N, N>() = m_.a * dt_s;
    hold.template topRightCorner<N, M>() = m_.b * dt_s;
    const Eigen::Matrix<double, N + M, N + M> e_hold = hold.exp();
    ad_ = e_hold.template topLeftCorner<N, N>();
    bd_ = e_hold.template topRightCorner<N, M>();
    // Van Loan: exp([[-A, Qc], [0, A^T]] dt) = [[., Ad^-1 Qd], [0, Ad^T]].
    Eigen::Matrix<double, 2 * N, 2 * N> vl = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
    vl.template topLeftCorner<N, N>() = -m_.a * dt_s;
    vl.template topRightCorner<N, N>() = m_.process_noise_density * dt_s;
    vl.template bottomRightCorner<N, N>() = m_.a.transpose() * dt_s;
    const Eigen::Matrix<double, 2 * N, 2 * N> e_vl = vl.exp();
    qd_ = ad_ * e_vl.template topRightCorner<N, N>();
    qd_ = 0.5 * (qd_ + qd_.transpose()).eval();
    cached_dt_s_ = dt_s;
  }

  Model m_;
  State x_ = State::Zero();
  StateMatrix p_ = StateMatrix::Identity();
  Measurement innovation_ = Measurement::Zero();
  StateMatrix ad_ = StateMatrix::Identity(), qd_ = StateMatrix::Zero();
  Eigen::Matrix<double, N, M> bd_ = Eigen::Matrix<double, N, M>::Zero();
  double cached_dt_s_ = -1.0;
  bool initialised_ = false;
};

}  // namespace dive::control
