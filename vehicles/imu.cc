#include "vehicles/imu.h"

#include <cmath>

namespace cfswarm {

ImuChannel::ImuChannel(const ImuNoiseParams& params, double dt_s, std::uint64_t seed)
    : sigma_white_(params.noise_density / std::sqrt(dt_s)),
      phi_(std::exp(-dt_s / params.correlation_time_s)),
      sigma_bias_(std::sqrt(-params.random_walk * params.random_walk * params.correlation_time_s /
                            2.0 * std::expm1(-2.0 * dt_s / params.correlation_time_s))),
      rng_(seed) {
  for (int i = 0; i < 3; ++i) turn_on_bias_[i] = params.turn_on_bias_sigma * rng_.Normal();
}

Eigen::Vector3d ImuChannel::Measure(const Eigen::Vector3d& truth) {
  Eigen::Vector3d measured;
  for (int i = 0; i < 3; ++i) {
    bias_[i] = phi_ * bias_[i] + sigma_bias_ * rng_.Normal();
    measured[i] = truth[i] + bias_[i] + turn_on_bias_[i] + sigma_white_ * rng_.Normal();
  }
  return measured;
}

Imu::Imu(const ImuParams& params, double sample_dt_s, std::uint64_t gyro_seed,
         std::uint64_t accel_seed)
    : gyro_(params.gyro, sample_dt_s, gyro_seed), accel_(params.accel, sample_dt_s, accel_seed) {}

}  // namespace cfswarm
