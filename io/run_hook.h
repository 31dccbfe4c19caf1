// Something that watches or drives a run from outside the swarm (the live viewer, the DDS bridge).
// The runner calls it at one fixed point of the step pipeline: between ticks, never during one.
#pragma once

#include "swarm/swarm.h"

namespace cfswarm {

class RunHook {
 public:
  virtual ~RunHook() = default;
  // Once, before the first tick (the swarm at tick 0). `duration_s` is the planned length.
  virtual void Begin(Swarm& swarm, double duration_s) {
    (void)swarm;
    (void)duration_s;
  }
  // At every tick boundary, before the first tick and after every step: read the state of the
  // current tick, inject set-points for the next one. May block (lockstep co-simulation).
  virtual void BetweenTicks(Swarm& swarm) = 0;
  // Once, after the last tick (also after a failure or an interrupt).
  virtual void End(const Swarm& swarm) { (void)swarm; }
};

}  // namespace cfswarm
