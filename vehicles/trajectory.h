// Smooth references for the high-level commander: polynomial pieces in x, y, z and yaw, evaluated
// with their first two derivatives into full-state set-points.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

namespace cfswarm {

// c0 + c1 t + ... + c7 t^7 on [0, duration].
struct Polynomial7 {
  std::array<double, 8> c{};
  // The value (derivative 0), velocity (1) or acceleration (2) at t.
  double Eval(double t, int derivative) const;
};

struct TrajectoryPiece {
  double duration_s = 0;
  std::array<Polynomial7, 4> axes;  // x, y, z (m), yaw (rad)
};

// A reference sample: position, velocity, acceleration, yaw and yaw rate.
struct ReferenceSample {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  double yaw = 0;
  double yaw_rate = 0;
};

class Trajectory {
 public:
  Trajectory() = default;
  explicit Trajectory(std::vector<TrajectoryPiece> pieces);
  double duration_s() const { return duration_s_; }
  bool empty() const { return pieces_.empty(); }
  // Clamped to [0, duration]: after the end, the last point with zero velocity and acceleration.
  ReferenceSample Eval(double t) const;

  // A rest-to-rest move: per axis the quintic from (p0, v0, a0) to (p1, 0, 0) in duration_s, so
  // position, velocity and acceleration are continuous at both ends. Yaw goes the short way.
  static Trajectory Quintic(const ReferenceSample& from, const Eigen::Vector3d& p1, double yaw1,
                            double duration_s);
  // A figure-eight x = ax sin(w t), y = ay sin(2 w t) around the origin, `loops` periods, made of
  // degree-7 Hermite pieces (8 per period) that match the curve's position, velocity,
  // acceleration and jerk at every knot. It starts and ends at rest at the origin: the first and
  // last eighth of the curve are replaced by pieces of twice their length from and to rest, so
  // the whole lasts loops * period + period / 4.
  static Trajectory FigureEight(double size_x_m, double size_y_m, double period_s, int loops);

 private:
  std::vector<TrajectoryPiece> pieces_;
  std::vector<double> starts_;  // start time of each piece
  double duration_s_ = 0;
};

}  // namespace cfswarm
