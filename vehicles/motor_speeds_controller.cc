#include "vehicles/motor_speeds_controller.h"

#include <algorithm>
#include <stdexcept>

namespace cfswarm {

MotorSpeedsController::MotorSpeedsController(std::vector<TimedRotorSpeeds> schedule)
    : schedule_(std::move(schedule)) {
  if (!std::is_sorted(schedule_.begin(), schedule_.end(),
                      [](const auto& a, const auto& b) { return a.tick < b.tick; })) {
    throw std::invalid_argument("motor_speeds entries must be in time order");
  }
}

RotorSpeeds MotorSpeedsController::Update(const Setpoint&, const StateEstimate&, Tick tick) {
  while (next_ < schedule_.size() && schedule_[next_].tick <= tick) {
    current_ = schedule_[next_].omega;
    ++next_;
  }
  return current_;
}

std::span<const char* const> MotorSpeedsController::TelemetryNames() const {
  static constexpr const char* kNames[] = {"w_cmd0", "w_cmd1", "w_cmd2", "w_cmd3"};
  return kNames;
}

void MotorSpeedsController::Telemetry(double* out) const {
  std::copy(current_.begin(), current_.end(), out);
}

}  // namespace cfswarm
