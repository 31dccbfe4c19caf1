// `estimator: kalman` in closed loop: the firmware's EKF (docs/model.md §13) on the IMU and the
// sources the profile mounts (§13.6), flying the controllers of the scenario files.
#include <doctest/doctest.h>

#include <cmath>
#include <cstring>

#include "io/param_files.h"
#include "swarm/swarm.h"
#include "tests/swarm/test_util.h"
#include "vehicles/estimators/kalman_estimator.h"
#include "vehicles/estimators/kalman_onboard.h"

namespace cfswarm {
namespace {

// The estimate (position and covariance diagonal) of a vehicle flying kalman.
const KalmanOnboard& Kalman(const Swarm& swarm, int i) {
  const auto* k = dynamic_cast<const KalmanOnboard*>(&swarm.vehicle(i).estimator());
  REQUIRE(k != nullptr);
  return *k;
}

struct Hover {
  double max_deviation_m = 0;  // |truth - set-point|, any axis, while hovering
  double max_error_m = 0;      // |estimate - truth|, any axis
  double inside_3_sigma = 0;   // fraction of (sample, axis) with |error| <= 3 sigma
};

// Flies `scenario` and measures from t0 to t1 (s), every 10 ms.
Hover Fly(Scenario scenario, double t0, double t1) {
  Swarm swarm(scenario.swarm, 1);
  Hover h;
  int samples = 0, inside = 0;
  while (swarm.clock().seconds() < scenario.duration_s) {
    swarm.Step();
    REQUIRE(swarm.healthy());
    const double t = swarm.clock().seconds();
    if (t < t0 || t > t1 || swarm.clock().tick % 10 != 0) continue;
    const BodyState& s = swarm.state(0);
    const KalmanOnboard& k = Kalman(swarm, 0);
    const Setpoint& sp = swarm.vehicle(0).setpoint();
    for (int a = 0; a < 3; ++a) {
      h.max_deviation_m = std::max(h.max_deviation_m, std::abs(s.p_W[a] - sp.p_W[a]));
      const double e = k.estimator().output().p_W[a] - s.p_W[a];
      h.max_error_m = std::max(h.max_error_m, std::abs(e));
      const double sigma = std::sqrt(static_cast<double>(k.estimator().core().data().P(a, a)));
      inside += std::abs(e) <= 3 * sigma ? 1 : 0;
      ++samples;
    }
  }
  h.inside_3_sigma = static_cast<double>(inside) / samples;
  CHECK(swarm.crash_count() == 0);
  return h;
}

TEST_CASE("kalman + motion capture, mellinger: hover within 1 cm of the set-point") {
  const Scenario s = test::Load("hover_kalman_mocap.yaml");
  REQUIRE(std::string(s.swarm.vehicles[0].estimator.name()) == "kalman");
  REQUIRE(s.swarm.vehicles[0].params.sensors.has_mocap);
  const Hover h = Fly(s, 8.0, 18.0);
  MESSAGE("hover: max deviation " << h.max_deviation_m * 100 << " cm, max estimate error "
                                  << h.max_error_m * 1000 << " mm, inside 3 sigma "
                                  << h.inside_3_sigma * 100 << " %");
  CHECK(h.max_deviation_m < 0.01);
  // 100 Hz positions with sub-millimetre noise and 10 ms latency: millimetres.
  CHECK(h.max_error_m < 0.005);
  CHECK(h.inside_3_sigma >= 0.99);
}

// RMS of |truth - set-point| over the 18.25 s of the figure-eight that starts at t0 (s).
double FigureEightRms(const Scenario& scenario, double t0) {
  Swarm swarm(scenario.swarm, 1);
  double sum = 0;
  int samples = 0;
  while (swarm.clock().seconds() < scenario.duration_s) {
    swarm.Step();
    REQUIRE(swarm.healthy());
    const double t = swarm.clock().seconds();
    if (t < t0 || t >= t0 + 18.25) continue;
    sum += (swarm.state(0).p_W - swarm.vehicle(0).setpoint().p_W).squaredNorm();
    ++samples;
  }
  REQUIRE(samples > 0);
  return std::sqrt(sum / samples);
}

TEST_CASE(
    "kalman + motion capture, mellinger: the figure-eight within 1.5x the ideal state's RMS") {
  // The same figure-eight on the ideal state (it starts 2 s earlier there).
  const double ideal = FigureEightRms(test::Load("figure8_mellinger.yaml"), 5.0);
  const Scenario shipped = test::Load("figure8_kalman_mocap.yaml");
  const VehicleSpec& v = shipped.swarm.vehicles[0];
  REQUIRE(std::string(v.estimator.name()) == "kalman");
  REQUIRE(v.params.aero.full_drag);

  // The scenario's dragB_x/y is the profile's drag at hover: k_xy * sum(omega_hover) / m, with
  // 4 C_T omega^2 = m g.
  const double m = v.params.mass_kg;
  const double omega_hover = std::sqrt(m * 9.81 / (4 * v.params.thrust_constant));
  const Eigen::Vector3f drag = v.estimator.params.As<KalmanParams>().core.drag_B;
  CHECK(drag.x() ==
        doctest::Approx(v.params.aero.drag_coefficients.x() * 4 * omega_hover / m).epsilon(0.005));
  CHECK(drag.y() == drag.x());
  CHECK(drag.z() == 0.0f);

  for (std::uint64_t seed : {1, 2, 3}) {
    CAPTURE(seed);
    Scenario s = shipped;
    s.swarm.seed = seed;
    const double with_drag = FigureEightRms(s, 7.0);
    // The firmware's platform default, dragB = 0: the filter explains the drag by a tilt.
    s.swarm.vehicles[0].estimator.params.Mutable<KalmanParams>().core.drag_B.setZero();
    const double without = FigureEightRms(s, 7.0);
    MESSAGE("seed " << seed << ": ideal " << ideal * 100 << " cm, kalman " << with_drag * 100
                    << " cm, with dragB = 0 " << without * 100 << " cm");
    CHECK(with_drag < 1.5 * ideal);
    CHECK(without > 2.0 * ideal);
  }
}

TEST_CASE("kalman without a position source: the covariance of x and y grows, z stays bounded") {
  Scenario s = test::Load("hover_kalman_mocap.yaml");
  s.swarm.vehicles[0].params.sensors.has_mocap = false;
  s.swarm.vehicles[0].actions.clear();  // on the ground, motors off
  s.duration_s = 5.0;
  Swarm swarm(s.swarm, 1);
  while (swarm.clock().seconds() < s.duration_s) swarm.Step();
  const KalmanCoreData& d = Kalman(swarm, 0).estimator().core().data();
  // Nothing measures x or y: their variance stays at the first bound (10 m, docs/model.md
  // §13.4) and only grows.
  CHECK(d.P(kKalmanX, kKalmanX) >= 100.0f * 0.99f);
  CHECK(std::isfinite(d.P(kKalmanZ, kKalmanZ)));
}

bool BitEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(double)) == 0;
}

TEST_CASE(
    "kalman with motion capture, Flow deck and Multi-ranger: bit-identical on 1 and 2 threads") {
  Scenario s = test::Load("hover_kalman_mocap.yaml");
  // Eight drones, each source on some of them, in a row.
  const VehicleSpec base = s.swarm.vehicles[0];
  s.swarm.vehicles.clear();
  for (int i = 0; i < 8; ++i) {
    VehicleSpec v = base;
    v.id = "cf" + std::to_string(i + 1);
    v.spawn_p_W.x() = 0.5 * i;
    for (ScheduledAction& a : v.actions) a.p_W.x() += 0.5 * i;
    v.params.sensors.has_mocap = i % 2 == 0;
    v.params.sensors.has_flow_deck = i % 2 == 1;
    v.params.sensors.has_multiranger = i % 3 == 0;
    v.params.sensors.mocap.dropout = 0.1;
    v.params.sensors.flow_deck.flow.dropout = 0.1;
    s.swarm.vehicles.push_back(v);
  }
  Swarm one(s.swarm, 1), two(s.swarm, 2);
  int mismatches = 0;
  for (int k = 0; k < 4000; ++k) {  // calibration and take-off
    one.Step();
    two.Step();
    for (int i = 0; i < one.size(); ++i) {
      const StateEstimate& a = one.vehicle(i).estimate();
      const StateEstimate& b = two.vehicle(i).estimate();
      if (!BitEqual(one.state(i).p_W, two.state(i).p_W) || !BitEqual(a.p_W, b.p_W) ||
          !BitEqual(a.v_W, b.v_W) || !BitEqual(a.w_B, b.w_B)) {
        ++mismatches;
      }
    }
  }
  CHECK(mismatches == 0);
  // The drones with motion capture flew on their estimates; every drone stayed finite.
  CHECK(one.healthy());
  for (int i = 0; i < one.size(); i += 2) {
    CAPTURE(i);
    CHECK(one.state(i).p_W.z() > 0.5);
    CHECK(std::abs(one.vehicle(i).estimate().p_W.z() - one.state(i).p_W.z()) < 0.02);
  }
}

TEST_CASE("Flow deck only, pid: 60 s hover drifts < 0.3 m, height within 5 cm, 3 sigma >= 99 %") {
  for (std::uint64_t seed : {1, 2, 3}) {
    CAPTURE(seed);
    Scenario s = test::Load("flowdeck_hover.yaml");
    s.swarm.seed = seed;
    REQUIRE(s.swarm.vehicles[0].params.sensors.has_flow_deck);
    REQUIRE_FALSE(s.swarm.vehicles[0].params.sensors.has_mocap);
    Swarm swarm(s.swarm, 1);
    Eigen::Vector3d start = Eigen::Vector3d::Zero();
    double max_height_error = 0;
    int samples = 0, inside = 0;
    while (swarm.clock().seconds() < 65.0) {
      swarm.Step();
      REQUIRE(swarm.healthy());
      const double t = swarm.clock().seconds();
      if (t < 5.0 || swarm.clock().tick % 10 != 0) continue;
      const BodyState& truth = swarm.state(0);
      if (samples == 0) start = truth.p_W;
      max_height_error = std::max(max_height_error, std::abs(truth.p_W.z() - 0.5));
      const KalmanOnboard& k = Kalman(swarm, 0);
      for (int a = 0; a < 3; ++a) {
        const double e = k.estimator().output().p_W[a] - truth.p_W[a];
        inside +=
            std::abs(e) <= 3 * std::sqrt(static_cast<double>(k.estimator().core().data().P(a, a)))
                ? 1
                : 0;
        ++samples;
      }
    }
    const double drift = (swarm.state(0).p_W - start).head<2>().norm();
    const double consistency = static_cast<double>(inside) / samples;
    MESSAGE("seed " << seed << ": drift " << drift << " m, height error " << max_height_error * 100
                    << " cm, inside 3 sigma " << consistency * 100 << " %");
    CHECK(drift < 0.3);
    CHECK(max_height_error < 0.05);
    CHECK(consistency >= 0.99);
    CHECK(swarm.crash_count() == 0);
  }
}

TEST_CASE("Multi-ranger in the forest: the side rangers see the pillars, the drone crosses") {
  const Scenario s = test::Load("forest_multiranger.yaml");
  Swarm swarm(s.swarm, 1);
  int valid_side = 0, reads = 0;
  double closest_m = 1e9;
  while (swarm.clock().seconds() < 14.0) {
    swarm.Step();
    REQUIRE(swarm.healthy());
    if (swarm.clock().tick % 100 != 0 || swarm.clock().seconds() < 5.0) continue;
    const SensorSuite* sensors = swarm.vehicle(0).sensors();
    REQUIRE(sensors != nullptr);
    const MultirangerReading& r = sensors->last_multiranger();
    ++reads;
    for (RangerDirection d : {RangerDirection::kLeft, RangerDirection::kRight}) {
      const std::uint16_t mm = r.range_mm[static_cast<int>(d)];
      if (mm != kRangerInvalidMm) {
        ++valid_side;
        closest_m = std::min(closest_m, mm / 1000.0);
      }
    }
  }
  MESSAGE("side rangers: " << valid_side << " valid of " << 2 * reads << ", closest " << closest_m
                           << " m");
  CHECK(valid_side > 0);
  CHECK(closest_m > 0.05);  // the drone passed the pillars without touching one
  CHECK(swarm.state(0).p_W.x() > 4.0);
  CHECK(swarm.crash_count() == 0);
}

}  // namespace
}  // namespace cfswarm
