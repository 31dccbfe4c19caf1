// A vehicle's scripted set-points: timed actions, each held until the next (paper Sec. 2.2).
#pragma once

#include <vector>

#include "engine/clock.h"
#include "vehicles/state_estimate.h"

namespace cfswarm {

struct ScheduledAction {
  enum class Kind : std::uint8_t {
    kGoTo,  // position + yaw set-point
    kLand,  // descend at land_speed to the landing height, then motors off
    kStop,  // motors off at once
  };
  Kind kind = Kind::kGoTo;
  Tick tick = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // kGoTo: target; kLand: x, y kept from before
  double yaw_rad = 0.0;
  double land_speed_mps = 0.3;  // kLand
};

struct LandingParams {
  double ground_z_m = 0.0;  // CoG height when resting on the ground
  double cutoff_m = 0.03;   // motors off once the estimate is this close above ground_z_m
};

class SetpointSchedule {
 public:
  SetpointSchedule() = default;
  // Actions must be sorted by tick (checked; throws std::invalid_argument).
  SetpointSchedule(std::vector<ScheduledAction> actions, const LandingParams& landing);

  // The set-point for this tick; advances through the actions as their ticks come.
  Setpoint Update(Tick tick, double dt_s, const StateEstimate& estimate);
  bool empty() const { return actions_.empty(); }
  const std::vector<ScheduledAction>& actions() const { return actions_; }

 private:
  std::vector<ScheduledAction> actions_;
  LandingParams landing_;
  std::size_t next_ = 0;
  Setpoint current_;
  bool landing_active_ = false;
  double land_speed_mps_ = 0.0;
};

}  // namespace cfswarm
