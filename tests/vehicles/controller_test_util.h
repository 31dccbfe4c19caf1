// Helpers shared by the controller tests: a still estimate at a pose, a position set-point.
#pragma once

#include "engine/rotation.h"
#include "vehicles/state_estimate.h"

namespace cfswarm::test {

inline StateEstimate Estimate(const Eigen::Vector3d& p_W, double roll = 0, double pitch = 0,
                              double yaw = 0) {
  StateEstimate e;
  e.p_W = p_W;
  e.q_WB = FromEulerZyx(roll, pitch, yaw);
  e.rpy = {roll, pitch, yaw};
  return e;
}

inline Setpoint Position(const Eigen::Vector3d& p_W, double yaw = 0) {
  Setpoint s;
  s.kind = SetpointKind::kPosition;
  s.p_W = p_W;
  s.yaw_rad = yaw;
  return s;
}

}  // namespace cfswarm::test
