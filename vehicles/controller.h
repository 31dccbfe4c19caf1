// The controller interface: a small instance per vehicle, testable without Bullet, DDS or YAML.
// Gains are const members; integrators and held loop outputs are its state.
#pragma once

#include <span>

#include "engine/clock.h"
#include "vehicles/rotor_model.h"
#include "vehicles/state_estimate.h"

namespace cfswarm {

class Controller {
 public:
  virtual ~Controller() = default;
  // Rotor speed commands (rad/s) for this tick. Called once per physics tick; each inner loop
  // decides from the tick whether it is due.
  virtual RotorSpeeds Update(const Setpoint& setpoint, const StateEstimate& estimate,
                             Tick tick) = 0;
  // The controller's command signals, for logs (names fixed per controller type).
  virtual std::span<const char* const> TelemetryNames() const = 0;
  virtual void Telemetry(double* out) const = 0;
  virtual bool Accepts(SetpointKind kind) const = 0;
};

}  // namespace cfswarm
