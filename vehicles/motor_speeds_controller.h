// Open loop: plays a time schedule of rotor speed commands (system identification, tests).
#pragma once

#include <vector>

#include "vehicles/controller.h"

namespace cfswarm {

struct TimedRotorSpeeds {
  Tick tick = 0;        // from this tick on, until the next entry
  RotorSpeeds omega{};  // rad/s
};

class MotorSpeedsController final : public Controller {
 public:
  // Entries must be sorted by tick; before the first entry the motors are off.
  explicit MotorSpeedsController(std::vector<TimedRotorSpeeds> schedule);

  RotorSpeeds Update(const Setpoint& setpoint, const StateEstimate& estimate, Tick tick) override;
  std::span<const char* const> TelemetryNames() const override;
  void Telemetry(double* out) const override;
  bool Accepts(SetpointKind) const override { return true; }

 private:
  std::vector<TimedRotorSpeeds> schedule_;
  std::size_t next_ = 0;
  RotorSpeeds current_{};
};

}  // namespace cfswarm
