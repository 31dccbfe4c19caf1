// The tracking controllers flown through the scenario files (take-off, figure-eight, land), with
// ideal odometry and through the IMU and complementary filter (controllers issue targets).
#include <doctest/doctest.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "io/input_error.h"
#include "io/param_files.h"
#include "swarm/swarm.h"
#include "tests/swarm/test_util.h"

namespace cfswarm {
namespace {

struct Flight {
  double takeoff_s = -1;  // from the take-off command until within 5 cm of 1 m for good
  double rms_m = 0;       // over the figure-eight (t = 5 .. 23.25 s)
  bool landed = false;    // idle set-point, on the ground, rotors stopped at the end
  std::int64_t crashes = 0;
};

Flight Fly(const std::string& scenario_name, bool with_estimator) {
  Scenario scenario = test::Load(scenario_name);
  if (with_estimator) {
    for (VehicleSpec& spec : scenario.swarm.vehicles) {
      spec.estimator = EstimatorKind::kComplementary;
      spec.filter = LoadFilterParams("complementary");
    }
  }
  Swarm swarm(scenario.swarm, 1);
  Flight flight;
  double sum = 0;
  int samples = 0;
  double last_outside = 0;
  while (swarm.clock().seconds() < scenario.duration_s) {
    swarm.Step();
    REQUIRE(swarm.healthy());
    const double t = swarm.clock().seconds();
    const BodyState& s = swarm.state(0);
    if (t >= 1.0 && t < 5.0 && std::abs(s.p_W.z() - 1.0) > 0.05) last_outside = t;
    const Setpoint& sp = swarm.vehicle(0).setpoint();
    if (t >= 5.0 && t <= 23.25) {
      sum += (s.p_W - sp.p_W).squaredNorm();
      ++samples;
    }
  }
  flight.takeoff_s = last_outside - 1.0;
  flight.rms_m = std::sqrt(sum / samples);
  flight.landed = swarm.vehicle(0).setpoint().kind == SetpointKind::kIdle &&
                  std::abs(swarm.state(0).p_W.z() - 0.015) < 0.002 &&
                  swarm.rotor_speeds(0)[0] < 1.0;
  flight.crashes = swarm.crash_count();
  return flight;
}

TEST_CASE("pid: take-off in under 3 s, figure-eight RMS under 5 cm, land with motors off") {
  const Flight f = Fly("figure8_pid.yaml", false);
  MESSAGE("pid: take-off " << f.takeoff_s << " s, figure-eight RMS " << f.rms_m * 100 << " cm");
  CHECK(f.takeoff_s < 3.0);
  CHECK(f.rms_m < 0.05);
  CHECK(f.landed);
  CHECK(f.crashes == 0);
}

TEST_CASE("mellinger: take-off in under 3 s, figure-eight RMS under 5 cm, land with motors off") {
  const Flight f = Fly("figure8_mellinger.yaml", false);
  MESSAGE("mellinger: take-off " << f.takeoff_s << " s, figure-eight RMS " << f.rms_m * 100
                                 << " cm");
  CHECK(f.takeoff_s < 3.0);
  CHECK(f.rms_m < 0.05);
  CHECK(f.landed);
  CHECK(f.crashes == 0);
}

TEST_CASE(
    "pid and mellinger through the IMU and complementary filter: figure-eight RMS under 15 cm") {
  for (const char* name : {"figure8_pid.yaml", "figure8_mellinger.yaml"}) {
    CAPTURE(name);
    const Flight f = Fly(name, true);
    MESSAGE(std::string(name) << " with the estimator: take-off " << f.takeoff_s << " s, RMS "
                              << f.rms_m * 100 << " cm");
    CHECK(f.rms_m < 0.15);
    CHECK(f.crashes == 0);
    CHECK(f.landed);
  }
}

TEST_CASE("the crazys controller rejects take-off and trajectories with a clear error") {
  const auto dir =
      std::filesystem::temp_directory_path() / ("cfswarm_tracking_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bad.yaml").string();
  std::ofstream(path) << "vehicles:\n"
                         "  - id: cf1\n"
                         "    controller: crazys\n"
                         "    setpoints:\n"
                         "      - {t: 1, action: takeoff, height: 1, duration: 2}\n";
  CHECK_THROWS_WITH_AS(LoadScenario(path),
                       doctest::Contains("bad.yaml:5: key 'vehicles[0].setpoints[0]'"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cfswarm
