#include "vehicles/setpoint_schedule.h"

#include <algorithm>
#include <stdexcept>

namespace cfswarm {

SetpointSchedule::SetpointSchedule(std::vector<ScheduledAction> actions,
                                   const LandingParams& landing)
    : actions_(std::move(actions)), landing_(landing) {
  if (!std::is_sorted(actions_.begin(), actions_.end(),
                      [](const auto& a, const auto& b) { return a.tick < b.tick; })) {
    throw std::invalid_argument("set-points must be in time order");
  }
}

SetpointKind ScheduledAction::produces() const {
  switch (kind) {
    case Kind::kGoTo:
      return duration_s > 0 ? SetpointKind::kFullState : SetpointKind::kPosition;
    case Kind::kLand:
      return duration_s > 0 ? SetpointKind::kFullState : SetpointKind::kPosition;
    case Kind::kStop:
      return SetpointKind::kIdle;
    case Kind::kTakeoff:
    case Kind::kTrajectory:
      return SetpointKind::kFullState;
    case Kind::kVelocity:
      return SetpointKind::kVelocity;
    case Kind::kAttitude:
      return SetpointKind::kAttitude;
  }
  return SetpointKind::kIdle;
}

ReferenceSample SetpointSchedule::CurrentReference(const StateEstimate& estimate) const {
  ReferenceSample r;
  if (current_.kind == SetpointKind::kIdle) {
    r.p = estimate.p_W;
    r.yaw = estimate.rpy.z();
    return r;
  }
  // Velocity and attitude set-points hold no position: a move after them starts where the
  // vehicle is, at the velocity it was told to fly.
  if (current_.kind == SetpointKind::kVelocity || current_.kind == SetpointKind::kAttitude) {
    r.p = estimate.p_W;
    r.v = current_.kind == SetpointKind::kVelocity ? current_.v_W : estimate.v_W;
    r.yaw = estimate.rpy.z();
    return r;
  }
  r.p = current_.p_W;
  r.yaw = current_.yaw_rad;
  if (current_.kind == SetpointKind::kFullState) {
    r.v = current_.v_W;
    r.a = current_.a_W;
    r.yaw_rate = current_.yaw_rate_radps;
  }
  return r;
}

void SetpointSchedule::Command(ScheduledAction action, Tick tick, const Setpoint& current) {
  actions_.resize(next_);
  action.tick = tick;
  actions_.push_back(std::move(action));
  current_ = current;
  move_active_ = false;
  landing_active_ = false;
  land_after_move_ = false;
}

Setpoint SetpointSchedule::Update(Tick tick, double dt_s, const StateEstimate& estimate) {
  while (next_ < actions_.size() && actions_[next_].tick <= tick) {
    const ScheduledAction& action = actions_[next_++];
    const ReferenceSample from = CurrentReference(estimate);
    auto start_move = [&](Trajectory move, const Eigen::Vector3d& origin, double yaw0, bool land) {
      move_ = std::move(move);
      move_active_ = true;
      move_start_ = tick;
      move_origin_W_ = origin;
      move_yaw0_ = yaw0;
      land_after_move_ = land;
      landing_active_ = false;
    };
    switch (action.kind) {
      case ScheduledAction::Kind::kGoTo: {
        const Eigen::Vector3d target = action.relative ? from.p + action.p_W : action.p_W;
        const double yaw = action.relative ? from.yaw + action.yaw_rad : action.yaw_rad;
        if (action.duration_s > 0) {
          start_move(Trajectory::Quintic(from, target, yaw, action.duration_s),
                     Eigen::Vector3d::Zero(), 0.0, false);
        } else {
          current_ = {SetpointKind::kPosition, target, yaw};
          move_active_ = false;
          landing_active_ = false;
        }
        break;
      }
      case ScheduledAction::Kind::kTakeoff:
        start_move(Trajectory::Quintic(from, {from.p.x(), from.p.y(), action.p_W.z()}, from.yaw,
                                       action.duration_s),
                   Eigen::Vector3d::Zero(), 0.0, false);
        break;
      case ScheduledAction::Kind::kLand:
        if (current_.kind == SetpointKind::kIdle) break;  // already down
        if (action.duration_s > 0) {
          start_move(Trajectory::Quintic(from, {from.p.x(), from.p.y(), action.p_W.z()}, from.yaw,
                                         action.duration_s),
                     Eigen::Vector3d::Zero(), 0.0, true);
        } else {
          // The ramp of the position set-point (for controllers that take positions only).
          current_ = {SetpointKind::kPosition, from.p, from.yaw};
          move_active_ = false;
          landing_active_ = true;
          land_speed_mps_ = action.land_speed_mps;
        }
        break;
      case ScheduledAction::Kind::kTrajectory:
        start_move(*action.trajectory, action.relative ? from.p : Eigen::Vector3d::Zero(),
                   action.relative ? from.yaw : 0.0, false);
        break;
      case ScheduledAction::Kind::kStop:
        current_ = {};
        landing_active_ = false;
        move_active_ = false;
        break;
      case ScheduledAction::Kind::kVelocity:
        current_ = {};
        current_.kind = SetpointKind::kVelocity;
        current_.v_W = action.v_W;
        current_.yaw_rate_radps = action.yaw_rate_radps;
        // The reference position and yaw a later smooth move starts from.
        current_.p_W = estimate.p_W;
        current_.yaw_rad = estimate.rpy.z();
        landing_active_ = false;
        move_active_ = false;
        break;
      case ScheduledAction::Kind::kAttitude:
        current_ = {};
        current_.kind = SetpointKind::kAttitude;
        current_.roll_rad = action.roll_rad;
        current_.pitch_rad = action.pitch_rad;
        current_.yaw_rad = action.yaw_rad;
        current_.thrust_N = action.thrust_N;
        current_.p_W = estimate.p_W;
        landing_active_ = false;
        move_active_ = false;
        break;
    }
  }
  if (move_active_) {
    const double t = static_cast<double>(tick - move_start_) * dt_s;
    const ReferenceSample s = move_.Eval(t);
    current_ = {};
    current_.kind = SetpointKind::kFullState;
    current_.p_W = move_origin_W_ + s.p;
    current_.v_W = s.v;
    current_.a_W = s.a;
    current_.yaw_rad = move_yaw0_ + s.yaw;
    current_.yaw_rate_radps = s.yaw_rate;
    // A landing ends with the motors off once the vehicle is down (or a second after the move).
    if (land_after_move_ && t >= move_.duration_s() &&
        (estimate.p_W.z() < landing_.ground_z_m + landing_.cutoff_m ||
         t >= move_.duration_s() + 1.0)) {
      current_ = {};
      move_active_ = false;
    }
  }
  if (landing_active_) {
    // The set-point descends at the landing speed; the motors stop once the vehicle is down.
    current_.p_W.z() = std::max(landing_.ground_z_m, current_.p_W.z() - land_speed_mps_ * dt_s);
    if (current_.p_W.z() <= landing_.ground_z_m &&
        estimate.p_W.z() < landing_.ground_z_m + landing_.cutoff_m) {
      current_ = {};
      landing_active_ = false;
    }
  }
  return current_;
}

}  // namespace cfswarm
