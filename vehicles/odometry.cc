#include "vehicles/odometry.h"

#include <cmath>
#include <stdexcept>

namespace cfswarm {

Odometry::Odometry(const OdometryParams& params, double dt_s, std::uint64_t seed)
    : params_(params),
      noisy_(params.position_sigma_m > 0 || params.velocity_sigma_mps > 0 ||
             params.attitude_sigma_rad > 0 || params.rate_sigma_radps > 0),
      rng_(seed) {
  const double ticks = params.latency_s / dt_s;
  if (std::abs(ticks - std::round(ticks)) > 1e-9) {
    throw std::invalid_argument("odometry.latency must be a whole number of physics ticks");
  }
  delay_line_.resize(static_cast<std::size_t>(std::round(ticks)) + 1);
}

BodyState Odometry::Measure(const BodyState& truth) {
  delay_line_[head_] = truth;
  head_ = (head_ + 1) % delay_line_.size();
  if (filled_ < delay_line_.size()) ++filled_;
  // The oldest state in the line; until it has filled, the first one seen.
  BodyState out = filled_ == delay_line_.size() ? delay_line_[head_] : delay_line_[0];
  if (!noisy_) return out;
  auto noise3 = [this](double sigma) {
    return Eigen::Vector3d(sigma * rng_.Normal(), sigma * rng_.Normal(), sigma * rng_.Normal());
  };
  out.p_W += noise3(params_.position_sigma_m);
  out.v_W += noise3(params_.velocity_sigma_mps);
  const Eigen::Vector3d rotation = noise3(params_.attitude_sigma_rad);
  if (rotation.norm() > 0) {
    out.q_WB =
        (out.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(rotation.norm(), rotation.normalized())))
            .normalized();
  }
  out.w_B += noise3(params_.rate_sigma_radps);
  return out;
}

}  // namespace cfswarm
