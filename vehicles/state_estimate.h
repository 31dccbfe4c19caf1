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
  kIdle,      // motors off
  kPosition,  // position + yaw
};

struct Setpoint {
  SetpointKind kind = SetpointKind::kIdle;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m
  double yaw_rad = 0.0;
};

const char* ToString(SetpointKind kind);

}  // namespace cfswarm
