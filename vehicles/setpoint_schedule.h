// A vehicle's scripted set-points: timed actions, each held until the next (paper Sec. 2.2), and
// the high-level commander (as in the firmware): take-off, land and go-to as smooth moves, and
// polynomial trajectories, all sampled into full-state set-points every tick.
#pragma once

#include <vector>

#include <memory>

#include "engine/clock.h"
#include "vehicles/state_estimate.h"
#include "vehicles/trajectory.h"

namespace cfswarm {

struct ScheduledAction {
  enum class Kind : std::uint8_t {
    kGoTo,        // to p_W, yaw_rad: at once (a position set-point), or in duration_s (smooth)
    kLand,        // down to the landing height, then motors off: at land_speed, or in duration_s
    kStop,        // motors off at once
    kTakeoff,     // up to the height p_W.z() in duration_s, keeping x, y and yaw
    kTrajectory,  // follow `trajectory`
    kVelocity,    // hold the world velocity v_W and yaw rate yaw_rate_radps
    kAttitude,    // hold roll_rad, pitch_rad, yaw_rad and thrust_N
  };
  Kind kind = Kind::kGoTo;
  Tick tick = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // kGoTo: target; kTakeoff, kLand: z = height
  double yaw_rad = 0.0;
  double land_speed_mps = 0.3;  // kLand without a duration
  double duration_s = 0.0;      // kGoTo, kTakeoff, kLand: 0 = at once (kGoTo) or at land_speed
  bool relative = false;        // kGoTo: p_W is an offset from the current set-point;
                                // kTrajectory: the trajectory starts where the vehicle is
  std::shared_ptr<const Trajectory> trajectory;   // kTrajectory
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // kVelocity, m/s
  double yaw_rate_radps = 0.0;                    // kVelocity
  double roll_rad = 0.0, pitch_rad = 0.0;         // kAttitude
  double thrust_N = 0.0;                          // kAttitude

  // The set-point kind the action produces.
  SetpointKind produces() const;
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
  // The reference a smooth move starts from: the current set-point, or the estimate when idle.
  ReferenceSample CurrentReference(const StateEstimate& estimate) const;
  bool empty() const { return actions_.empty(); }
  // A command from outside (a planner over DDS): drops the scripted actions still to come and
  // runs `action` at `tick`, starting from `current` (the set-point the vehicle flies now).
  void Command(ScheduledAction action, Tick tick, const Setpoint& current);
  const std::vector<ScheduledAction>& actions() const { return actions_; }

 private:
  std::vector<ScheduledAction> actions_;
  LandingParams landing_;
  std::size_t next_ = 0;
  Setpoint current_;
  bool landing_active_ = false;
  double land_speed_mps_ = 0.0;
  // The smooth move or trajectory being flown, if any.
  Trajectory move_;
  bool move_active_ = false;
  Tick move_start_ = 0;
  Eigen::Vector3d move_origin_W_ = Eigen::Vector3d::Zero();
  double move_yaw0_ = 0.0;
  bool land_after_move_ = false;
};

}  // namespace cfswarm
