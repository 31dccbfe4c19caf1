#include "vehicles/allocation.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace cfswarm {
namespace {

// The interval of s in which lo <= a + s b <= hi holds for every component, intersected with
// [s_lo, s_hi]; returns false if it is empty.
bool FeasibleScale(const Eigen::Vector4d& a, const Eigen::Vector4d& b, double lo, double hi,
                   double* s_lo, double* s_hi) {
  for (int i = 0; i < 4; ++i) {
    if (b[i] == 0.0) {
      if (a[i] < lo || a[i] > hi) return false;
      continue;
    }
    double s1 = (lo - a[i]) / b[i], s2 = (hi - a[i]) / b[i];
    if (s1 > s2) std::swap(s1, s2);
    *s_lo = std::max(*s_lo, s1);
    *s_hi = std::min(*s_hi, s2);
  }
  return *s_lo <= *s_hi;
}

}  // namespace

Allocator::Allocator(const Crazyflie2Params& params)
    : thrust_constant_(params.thrust_constant),
      max_rotor_thrust_N_(params.thrust_constant * params.max_rotor_speed_radps *
                          params.max_rotor_speed_radps) {
  const RotorLayout layout = MakeRotorLayout(params);
  for (int i = 0; i < 4; ++i) {
    // A rotor's thrust F along body z at (x, y, h) gives the torque p x F = (y F, -x F, 0), and
    // the reaction torque -spin C_M F about z.
    mix_(0, i) = 1.0;
    mix_(1, i) = layout.p_B[i].y();
    mix_(2, i) = -layout.p_B[i].x();
    mix_(3, i) = -layout.spin[i] * params.moment_constant_m;
  }
  unmix_ = mix_.inverse();
}

AllocationResult Allocator::Allocate(double thrust_N, const Eigen::Vector3d& tau_B) const {
  const double f_max = max_rotor_thrust_N_;
  const Eigen::Vector4d thrust_part = unmix_.col(0) * thrust_N;
  const Eigen::Vector4d roll_pitch_part = unmix_.col(1) * tau_B.x() + unmix_.col(2) * tau_B.y();
  const Eigen::Vector4d yaw_part = unmix_.col(3) * tau_B.z();
  Eigen::Vector4d f = thrust_part + roll_pitch_part + yaw_part;
  AllocationResult result;
  if ((f.array() < 0.0).any() || (f.array() > f_max).any()) {
    result.saturated = true;
    const Eigen::Vector4d per_newton = unmix_.col(0);  // each rotor's share of 1 N of thrust
    Eigen::Vector4d rp = roll_pitch_part;
    // Roll and pitch are kept whole if some collective thrust makes them fit; otherwise they
    // are scaled down just enough.
    const double spread = rp.maxCoeff() - rp.minCoeff();
    if (spread > f_max) rp *= f_max / spread;
    // The thrust closest to the request with which roll and pitch fit.
    double t_lo = -INFINITY, t_hi = INFINITY;
    FeasibleScale(rp, per_newton, 0.0, f_max, &t_lo, &t_hi);
    // With roll and pitch scaled to the full range the interval is a point, and round-off may
    // invert it; std::clamp needs lo <= hi.
    t_hi = std::max(t_hi, t_lo);
    const double thrust = std::clamp(thrust_N, t_lo, t_hi);
    const Eigen::Vector4d base = per_newton * thrust + rp;
    // As much of the yaw torque as fits on top.
    double s_lo = 0.0, s_hi = 1.0;
    const double s = FeasibleScale(base, yaw_part, 0.0, f_max, &s_lo, &s_hi) ? s_hi : 0.0;
    f = base + s * yaw_part;
  }
  for (int i = 0; i < 4; ++i) {
    result.omega[i] = std::sqrt(std::clamp(f[i], 0.0, f_max) / thrust_constant_);
  }
  return result;
}

}  // namespace cfswarm
