#include "engine/clock.h"

#include <cmath>
#include <stdexcept>

namespace cfswarm {

Tick Clock::TickAt(double t_s) const {
  // Round to the nearest tick first so that t = 5.0 at 1 kHz is tick 5000, not 4999 or 5001.
  const double ticks = t_s * rate_hz;
  const double nearest = std::round(ticks);
  if (std::abs(ticks - nearest) < 1e-6) return static_cast<Tick>(nearest);
  return static_cast<Tick>(std::ceil(ticks));
}

Schedule::Schedule(int physics_rate_hz) : physics_rate_hz_(physics_rate_hz) {
  if (physics_rate_hz <= 0) {
    throw std::invalid_argument("physics rate must be a positive number of Hz, got " +
                                std::to_string(physics_rate_hz));
  }
}

int Schedule::Divisor(const std::string& name, int rate_hz, int physics_rate_hz) {
  if (rate_hz <= 0 || rate_hz > physics_rate_hz || physics_rate_hz % rate_hz != 0) {
    throw std::invalid_argument("loop '" + name + "' at " + std::to_string(rate_hz) +
                                " Hz does not divide the physics rate of " +
                                std::to_string(physics_rate_hz) + " Hz");
  }
  return physics_rate_hz / rate_hz;
}

int Schedule::Add(const std::string& name, int rate_hz) {
  loops_.push_back({name, rate_hz, Divisor(name, rate_hz, physics_rate_hz_)});
  return static_cast<int>(loops_.size()) - 1;
}

}  // namespace cfswarm
