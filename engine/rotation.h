// Attitude conventions (docs/model.md §1): q_WB rotates body vectors into the world; Euler
// angles are ZYX (yaw, then pitch, then roll).
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace cfswarm {

// The z component of q * v, computed as Eigen's quaternion-vector product computes it (uv = 2 q.vec
// x v; v + w uv + q.vec x uv), so it equals (q * v).z() bit for bit, for a third of the work.
inline double RotatedZ(const Eigen::Quaterniond& q, const Eigen::Vector3d& v) {
  double uvx = q.y() * v.z() - q.z() * v.y();
  double uvy = q.z() * v.x() - q.x() * v.z();
  double uvz = q.x() * v.y() - q.y() * v.x();
  uvx += uvx;
  uvy += uvy;
  uvz += uvz;
  return (v.z() + q.w() * uvz) + (q.x() * uvy - q.y() * uvx);
}

// Roll, pitch, yaw (rad) of q_WB.
inline Eigen::Vector3d EulerZyx(const Eigen::Quaterniond& q) {
  const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

inline Eigen::Quaterniond FromEulerZyx(double roll, double pitch, double yaw) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// Wraps an angle to (-pi, pi].
inline double WrapPi(double angle) {
  double wrapped = std::remainder(angle, 2.0 * M_PI);
  if (wrapped <= -M_PI) wrapped += 2.0 * M_PI;
  return wrapped;
}

}  // namespace cfswarm
