#include "vehicles/trajectory.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/rotation.h"

namespace cfswarm {
namespace {

// The degree-7 polynomial on [0, T] with the given value and first three derivatives at 0 and T.
Polynomial7 Hermite7(const std::array<double, 4>& d0, const std::array<double, 4>& d1, double T) {
  Eigen::Matrix<double, 8, 8> m = Eigen::Matrix<double, 8, 8>::Zero();
  Eigen::Matrix<double, 8, 1> rhs;
  for (int k = 0; k < 4; ++k) {
    // Row k: k-th derivative at 0; row 4 + k: k-th derivative at T.
    double factorial = 1;
    for (int f = 2; f <= k; ++f) factorial *= f;
    m(k, k) = factorial;
    for (int n = k; n < 8; ++n) {
      double coefficient = 1;
      for (int f = 0; f < k; ++f) coefficient *= (n - f);
      m(4 + k, n) = coefficient * std::pow(T, n - k);
    }
    rhs(k) = d0[k];
    rhs(4 + k) = d1[k];
  }
  const Eigen::Matrix<double, 8, 1> c = m.fullPivLu().solve(rhs);
  Polynomial7 p;
  for (int n = 0; n < 8; ++n) p.c[n] = c(n);
  return p;
}

}  // namespace

double Polynomial7::Eval(double t, int derivative) const {
  double sum = 0;
  double power = 1;  // t^(n - derivative)
  for (int n = derivative; n < 8; ++n) {
    double coefficient = c[n];
    for (int f = 0; f < derivative; ++f) coefficient *= (n - f);
    sum += coefficient * power;
    power *= t;
  }
  return sum;
}

Trajectory::Trajectory(std::vector<TrajectoryPiece> pieces) : pieces_(std::move(pieces)) {
  for (const auto& piece : pieces_) {
    if (!(piece.duration_s > 0))
      throw std::invalid_argument("trajectory pieces need a positive duration");
    starts_.push_back(duration_s_);
    duration_s_ += piece.duration_s;
  }
}

ReferenceSample Trajectory::Eval(double t) const {
  ReferenceSample s;
  if (pieces_.empty()) return s;
  const bool after_end = t >= duration_s_;
  t = std::clamp(t, 0.0, duration_s_);
  std::size_t i = std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin();
  i = i == 0 ? 0 : i - 1;
  const TrajectoryPiece& piece = pieces_[i];
  const double local = std::min(t - starts_[i], piece.duration_s);
  for (int axis = 0; axis < 3; ++axis) {
    s.p[axis] = piece.axes[axis].Eval(local, 0);
    if (!after_end) {
      s.v[axis] = piece.axes[axis].Eval(local, 1);
      s.a[axis] = piece.axes[axis].Eval(local, 2);
    }
  }
  s.yaw = piece.axes[3].Eval(local, 0);
  if (!after_end) s.yaw_rate = piece.axes[3].Eval(local, 1);
  return s;
}

Trajectory Trajectory::Quintic(const ReferenceSample& from, const Eigen::Vector3d& p1, double yaw1,
                               double duration_s) {
  if (!(duration_s > 0)) throw std::invalid_argument("a move needs a positive duration");
  TrajectoryPiece piece;
  piece.duration_s = duration_s;
  const double T = duration_s;
  auto quintic = [T](double p0, double v0, double a0, double pf) {
    // p(t) = p0 + v0 t + a0/2 t^2 + c3 t^3 + c4 t^4 + c5 t^5 with p(T) = pf, p'(T) = p''(T) = 0.
    const double h = pf - p0 - v0 * T - 0.5 * a0 * T * T;
    const double hv = -v0 - a0 * T;
    const double ha = -a0;
    Polynomial7 p;
    p.c[0] = p0;
    p.c[1] = v0;
    p.c[2] = 0.5 * a0;
    p.c[3] = (10 * h - 4 * hv * T + 0.5 * ha * T * T) / std::pow(T, 3);
    p.c[4] = (-15 * h + 7 * hv * T - ha * T * T) / std::pow(T, 4);
    p.c[5] = (6 * h - 3 * hv * T + 0.5 * ha * T * T) / std::pow(T, 5);
    return p;
  };
  for (int axis = 0; axis < 3; ++axis) {
    piece.axes[axis] = quintic(from.p[axis], from.v[axis], from.a[axis], p1[axis]);
  }
  piece.axes[3] = quintic(from.yaw, from.yaw_rate, 0.0, from.yaw + WrapPi(yaw1 - from.yaw));
  return Trajectory({piece});
}

Trajectory Trajectory::FigureEight(double size_x_m, double size_y_m, double period_s, int loops) {
  if (!(period_s > 0) || loops < 1)
    throw std::invalid_argument("a figure-eight needs a period and loops");
  const double ax = size_x_m / 2, ay = size_y_m / 2, w = 2 * M_PI / period_s;
  // The k-th derivative of A sin(f t).
  auto d = [](double A, double f, double t, int k) {
    const double phase = f * t + k * M_PI / 2;
    return A * std::pow(f, k) * std::sin(phase);
  };
  constexpr int kPiecesPerPeriod = 8;
  const double T = period_s / kPiecesPerPeriod;
  auto state = [&](double t, double A, double f) {
    return std::array<double, 4>{d(A, f, t, 0), d(A, f, t, 1), d(A, f, t, 2), d(A, f, t, 3)};
  };
  constexpr std::array<double, 4> kRest{0, 0, 0, 0};
  std::vector<TrajectoryPiece> pieces;
  // The curve passes its centre at full speed; it is entered and left from rest at the centre by
  // a piece of twice the length that joins (or leaves) it one piece later (earlier).
  const int n = kPiecesPerPeriod * loops;
  TrajectoryPiece lead_in;
  lead_in.duration_s = 2 * T;
  lead_in.axes[0] = Hermite7(kRest, state(T, ax, w), 2 * T);
  lead_in.axes[1] = Hermite7(kRest, state(T, ay, 2 * w), 2 * T);
  pieces.push_back(lead_in);
  for (int i = 1; i < n - 1; ++i) {
    const double t0 = i * T, t1 = (i + 1) * T;
    TrajectoryPiece piece;
    piece.duration_s = T;
    piece.axes[0] = Hermite7(state(t0, ax, w), state(t1, ax, w), T);
    piece.axes[1] = Hermite7(state(t0, ay, 2 * w), state(t1, ay, 2 * w), T);
    pieces.push_back(piece);  // z and yaw: zero polynomials (offsets are added by the commander)
  }
  TrajectoryPiece lead_out;
  lead_out.duration_s = 2 * T;
  lead_out.axes[0] = Hermite7(state((n - 1) * T, ax, w), kRest, 2 * T);
  lead_out.axes[1] = Hermite7(state((n - 1) * T, ay, 2 * w), kRest, 2 * T);
  pieces.push_back(lead_out);
  return Trajectory(std::move(pieces));
}

}  // namespace cfswarm
