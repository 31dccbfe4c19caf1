#include "engine/clock.h"

#include <doctest/doctest.h>

#include <stdexcept>
#include <string>

namespace cfswarm {
namespace {

TEST_CASE("Schedule: over 1 s at 1 kHz each loop runs exactly rate x 1 s times") {
  Schedule schedule(1000);
  const int rates[] = {100, 250, 500, 1000};
  int index[4];
  for (int i = 0; i < 4; ++i) index[i] = schedule.Add("loop" + std::to_string(rates[i]), rates[i]);
  int runs[4] = {0, 0, 0, 0};
  // One second is the 1000 ticks 0..999 (tick 1000 starts the next second).
  for (Tick tick = 0; tick < 1000; ++tick) {
    for (int i = 0; i < 4; ++i) runs[i] += schedule.Due(index[i], tick) ? 1 : 0;
  }
  for (int i = 0; i < 4; ++i) {
    CAPTURE(rates[i]);
    CHECK(runs[i] == rates[i]);
    CHECK(schedule.loop(index[i]).divisor == 1000 / rates[i]);
    CHECK(schedule.loop(index[i]).rate_hz == rates[i]);
  }
  // Due ticks of the 250 Hz loop are evenly spaced, 4 ticks apart, starting at tick 0.
  CHECK(schedule.Due(index[1], 0));
  CHECK(schedule.Due(index[1], 4));
  CHECK_FALSE(schedule.Due(index[1], 2));
  CHECK_FALSE(schedule.Due(index[1], 5));
}

TEST_CASE("Schedule: a rate that does not divide the physics rate throws, naming the loop") {
  Schedule schedule(1000);
  CHECK_THROWS_WITH_AS(schedule.Add("attitude_loop", 300), doctest::Contains("attitude_loop"),
                       std::invalid_argument);
  CHECK_THROWS_AS(schedule.Add("zero", 0), std::invalid_argument);
  CHECK_THROWS_AS(schedule.Add("negative", -100), std::invalid_argument);
  CHECK_THROWS_AS(schedule.Add("faster_than_physics", 2000), std::invalid_argument);
  CHECK_THROWS_WITH_AS(Schedule::Divisor("estimator", 333, 1000), doctest::Contains("estimator"),
                       std::invalid_argument);
  CHECK_THROWS_AS(Schedule(0), std::invalid_argument);
  CHECK(Schedule::Divisor("ok", 200, 1000) == 5);
}

TEST_CASE("Clock: seconds derive from integer ticks, TickAt is the first tick at or after t") {
  Clock clock;
  clock.rate_hz = 1000;
  CHECK(clock.TickAt(5.0) == 5000);
  CHECK(clock.TickAt(0.0) == 0);
  // Not a whole tick: the next one.
  CHECK(clock.TickAt(0.0015) == 2);
  CHECK(clock.TickAt(1.0 / 3.0) == 334);
  // Times written as decimal fractions of a tick period must not be pushed to the next tick by
  // floating-point error (0.001 * 3 is 0.0030000000000000001, 4.35 * 1000 is 4349.9999999999991).
  for (int k = 0; k <= 20000; ++k) {
    CAPTURE(k);
    REQUIRE(clock.TickAt(k * 0.001) == k);
  }
  CHECK(clock.TickAt(4.35) == 4350);
  clock.tick = 2500;
  CHECK(clock.seconds() == 2.5);
  CHECK(clock.dt_s() == 0.001);
  Clock slow;
  slow.rate_hz = 250;
  CHECK(slow.TickAt(1.0) == 250);
  CHECK(slow.TickAt(0.001) == 1);
}

}  // namespace
}  // namespace cfswarm
