// What a controller knows about its vehicle, and what it is asked to do.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>

namespace cfswarm {

struct StateEstimate {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw (ZYX), rad
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();  // body rates p, q, r, rad/s
};

enum class SetpointKind : std::uint8_t {
  kIdle,       // motors off
  kPosition,   // p_W + yaw_rad
  kFullState,  // p_W, v_W, a_W (feed-forward), yaw_rad, yaw_rate_radps
  kVelocity,   // v_W + yaw_rate_radps
  kAttitude,   // roll_rad, pitch_rad, yaw_rad + thrust_N
};

// What a controller is asked to do; which fields count depends on the kind (above).
struct Setpoint {
  SetpointKind kind = SetpointKind::kIdle;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m
  double yaw_rad = 0.0;
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  // m/s^2
  double yaw_rate_radps = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double thrust_N = 0.0;  // collective thrust along body z
};

const char* ToString(SetpointKind kind);

}  // namespace cfswarm
