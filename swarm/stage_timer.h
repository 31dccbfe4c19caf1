// The stages of a tick, and their timing for the benchmark. A stage is timed by a scoped timer on
// the thread that runs it, into that thread's own accumulators. The tick is compiled twice, timed
// and untimed (Swarm::Tick<kTimed>), and the untimed timer is an empty object: with timing off a
// stage costs exactly what its function costs, with no clock read and no branch.
#pragma once

#include <array>
#include <chrono>

namespace cfswarm {

// In pipeline order (ARCHITECTURE.md "The step pipeline"). The vehicle stages and the physics
// stages of one tick run at the same time on different threads; the serial tail follows.
enum class Stage : int {
  kSense,        // IMU and odometry samples
  kEstimate,     // attitude (and state) estimate
  kSetpoint,     // the commander: scripted actions or the external set-point
  kControl,      // rotor speed commands
  kRotors,       // rotor lag: tick k's speeds to tick k + 1's
  kDownwash,     // the wakes of tick k into the downwash field, before the forces read it
  kForces,       // rotor, drag and external wrenches, applied to the Bullet bodies
  kBulletStep,   // one Bullet step of a partition
  kReadBack,     // the partition's bodies' states into tick k + 1's buffer
  kContacts,     // new contacts and the crash policy
  kBounds,       // the world's bounds
  kHealth,       // non-finite states
  kRepartition,  // bodies moved between physics partitions
  kCount
};
inline constexpr int kStageCount = static_cast<int>(Stage::kCount);

// The stage's name, as the benchmark prints it.
constexpr const char* ToString(Stage stage) {
  constexpr std::array<const char*, kStageCount> kNames = {
      "sense",  "estimate",  "setpoint", "control", "rotors", "downwash",   "forces",
      "bullet", "read_back", "contacts", "bounds",  "health", "repartition"};
  return kNames[static_cast<int>(stage)];
}

// Accumulated seconds of CPU per stage, summed over threads, and of whole ticks.
struct StageTimes {
  std::array<double, kStageCount> cpu_s{};
  double wall_s = 0;

  double operator[](Stage stage) const { return cpu_s[static_cast<int>(stage)]; }
  // The stages first..last inclusive.
  double Sum(Stage first, Stage last) const {
    double sum = 0;
    for (int s = static_cast<int>(first); s <= static_cast<int>(last); ++s) sum += cpu_s[s];
    return sum;
  }
  double stack_cpu_s() const { return Sum(Stage::kSense, Stage::kRotors); }
  double physics_cpu_s() const { return Sum(Stage::kDownwash, Stage::kReadBack); }
  double serial_s() const { return Sum(Stage::kContacts, Stage::kRepartition); }
};

// One thread's accumulators, on cache lines of their own (threads write them during the tick).
struct alignas(64) StageClock {
  std::array<double, kStageCount> seconds{};
};

// Adds the time between its construction and its destruction to one accumulator; empty when
// kTimed is false.
template <bool kTimed>
class ScopedStageTimer {
 public:
  explicit ScopedStageTimer(double* /*accumulator_s*/) {}
};

template <>
class ScopedStageTimer<true> {
 public:
  explicit ScopedStageTimer(double* accumulator_s)
      : accumulator_s_(accumulator_s), start_(std::chrono::steady_clock::now()) {}
  ~ScopedStageTimer() {
    *accumulator_s_ +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  ScopedStageTimer(const ScopedStageTimer&) = delete;
  ScopedStageTimer& operator=(const ScopedStageTimer&) = delete;

 private:
  double* accumulator_s_;
  std::chrono::steady_clock::time_point start_;
};

// Runs one stage under its timer.
template <bool kTimed, class F>
inline void Timed(StageClock& clock, Stage stage, F&& run) {
  const ScopedStageTimer<kTimed> timer(&clock.seconds[static_cast<int>(stage)]);
  run();
}

}  // namespace cfswarm
