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

Setpoint SetpointSchedule::Update(Tick tick, double dt_s, const StateEstimate& estimate) {
  while (next_ < actions_.size() && actions_[next_].tick <= tick) {
    const ScheduledAction& action = actions_[next_++];
    switch (action.kind) {
      case ScheduledAction::Kind::kGoTo:
        current_ = {SetpointKind::kPosition, action.p_W, action.yaw_rad};
        landing_active_ = false;
        break;
      case ScheduledAction::Kind::kLand:
        if (current_.kind == SetpointKind::kPosition) {
          landing_active_ = true;
          land_speed_mps_ = action.land_speed_mps;
        }
        break;
      case ScheduledAction::Kind::kStop:
        current_ = {};
        landing_active_ = false;
        break;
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
