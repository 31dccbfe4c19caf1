// The aerodynamics of docs/model.md §12: ground effect against its closed form (over the ground
// and over a box) and in a hover; the downwash against its calibration point, its symmetry and
// limits, the grid against all pairs, a closed-loop scene; the world's switches; determinism.
#include <doctest/doctest.h>

#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include "engine/rotation.h"
#include "io/param_files.h"
#include "io/scenario.h"
#include "swarm/aerodynamics.h"
#include "swarm/swarm.h"

namespace cfswarm {
namespace {

constexpr double kG = 9.81;

std::filesystem::path TempDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("cfswarm_aero_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

Scenario ScenarioFromText(const std::string& name, const std::string& text) {
  const auto dir = TempDir(name);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << text;
  Scenario scenario = LoadScenario(path);
  std::filesystem::remove_all(dir);
  return scenario;
}

VehicleSpec ForsterSpec(const std::string& id, const Eigen::Vector3d& p_W) {
  VehicleSpec spec;
  spec.id = id;
  spec.params = LoadProfile("crazyflie2_forster");
  spec.controller = LoadController("pid");
  spec.spawn_p_W = p_W;
  return spec;
}

// Static geometry of one box (and the ground slab if `ground`).
StaticRayCaster OneBox(bool ground, const Eigen::Vector3d& center_W,
                       const Eigen::Vector3d& size_m) {
  StaticRayCaster geometry(ground);
  StaticShape box;
  box.center_W = center_W;
  box.size_m = size_m;
  geometry.Add({box}, 0);
  geometry.Build();
  return geometry;
}

BodyState Level(const Eigen::Vector3d& p_W) {
  BodyState s;
  s.p_W = p_W;
  return s;
}

// The rotor speeds of a hover: thrust = weight.
RotorSpeeds HoverSpeeds(const Crazyflie2Params& p) {
  const double w = std::sqrt(p.mass_kg * kG / (4 * p.thrust_constant));
  return {w, w, w, w};
}

// The downwash wrench on `lower` from the wakes of `uppers` (each hovering): the difference of
// the lower drone's wrench with and without the wake, world frame.
struct Push {
  Eigen::Vector3d f_W;
  Eigen::Vector3d tau_W;
};
Push DownwashOn(const BodyState& lower, const std::vector<BodyState>& uppers,
                const std::vector<RotorSpeeds>& upper_speeds) {
  const VehicleSpec spec = ForsterSpec("cf", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  std::vector<Wake> wakes;
  wakes.push_back(Wake{});  // the lower drone itself, index 0, hovering too (its own wake)
  wakes[0] = physics.MakeWake(lower, HoverSpeeds(spec.params));
  for (std::size_t j = 0; j < uppers.size(); ++j)
    wakes.push_back(physics.MakeWake(uppers[j], upper_speeds[j]));
  DownwashField field(3.0, 0.06);
  field.Build(wakes);
  std::array<Eigen::Vector3d, VehiclePhysics::kWakePoints> p_W;
  std::array<double, VehiclePhysics::kWakePoints> u2;
  physics.WakePoints(lower, &p_W);
  field.Sample(lower.p_W, p_W, 0, u2);
  const RotorSpeeds omega = HoverSpeeds(spec.params);
  Eigen::Vector3d f0, t0, f1, t1;
  physics.BodyWrench(lower, 0, omega, Eigen::Vector3d::Zero(), &f0, &t0, nullptr, nullptr);
  physics.BodyWrench(lower, 0, omega, Eigen::Vector3d::Zero(), &f1, &t1, nullptr, &u2);
  return {f1 - f0, t1 - t0};
}

// Extra downward force, grams, on a level drone dz below a hovering one (same x, y).
double DownwashGrams(double dz, double dx = 0) {
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  const Push push = DownwashOn(Level({dx, 0, 1.0}), {Level({0, 0, 1.0 + dz})}, {HoverSpeeds(p)});
  return -push.f_W.z() / kG * 1000;
}

}  // namespace

TEST_CASE(
    "ground effect: each rotor's gain is Cheeseman-Bennett's at its height, over the ground "
    "and over a box") {
  const VehicleSpec spec = ForsterSpec("cf1", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  const AeroParams& a = spec.params.aero;
  REQUIRE(physics.ground_effect());
  const double R = spec.params.rotor_radius_m, h_rotor = spec.params.rotor_height_m;
  auto check_over = [&](const StaticRayCaster& geometry, double surface_z, double x, double y) {
    for (double h : {0.005, 0.02, 0.03, 0.054, 0.1, 0.2, 0.4, 0.6}) {
      // h: the rotor plane's height above the surface; the CoG is rotor_height below it.
      const BodyState s = Level({x, y, surface_z + h - h_rotor});
      const std::array<double, 4> gain = physics.GroundEffectGains(s, &geometry);
      const double expected =
          h > a.ground_effect_max_height_m
              ? 1.0
              : 1.0 / (1.0 - a.ground_effect_coefficient *
                                 std::pow(R / (4 * std::max(h, a.ground_effect_min_height_m)), 2));
      for (int i = 0; i < 4; ++i) CHECK(gain[i] == doctest::Approx(expected).epsilon(1e-9));
    }
  };
  SUBCASE("over the ground, z = 0") { check_over(StaticRayCaster(true), 0.0, 0.3, -0.2); }
  SUBCASE("over a box whose top is at z = 0.8, no ground") {
    const StaticRayCaster geometry = OneBox(false, {2.0, 1.0, 0.4}, {1.0, 1.0, 0.8});
    check_over(geometry, 0.8, 2.1, 0.9);
    // Beside the box nothing is below: no gain.
    const std::array<double, 4> gain = physics.GroundEffectGains(Level({4, 1, 0.85}), &geometry);
    for (double g : gain) CHECK(g == 1.0);
  }
  SUBCASE("a rotor over the box's edge gains, the others over the void do not") {
    const StaticRayCaster geometry = OneBox(false, {0.0, 0.0, 0.4}, {1.0, 1.0, 0.8});
    // Rotor 0 (front-right, +x -y) and 3 (front-left, +x +y) are over the box if the CoG is at
    // x = 0.5 - 0.02: their hubs are at x = 0.5 - 0.02 + 0.0325.
    const std::array<double, 4> gain =
        physics.GroundEffectGains(Level({0.5 + 0.02, 0, 0.8 + 0.03}), &geometry);
    CHECK(gain[0] == 1.0);  // front rotors, beyond the edge
    CHECK(gain[3] == 1.0);
    CHECK(gain[1] > 1.0);  // back rotors, over the box
    CHECK(gain[2] > 1.0);
  }
}

TEST_CASE("ground effect: a drone hovering at 3 cm needs less thrust than at 1 m, by the ratio") {
  auto hover_thrust = [](double height, bool ground_effect) {
    const std::string text = std::string("world: {aero: {ground_effect: ") +
                             (ground_effect ? "true" : "false") +
                             "}}\n"
                             "vehicles:\n"
                             "  - id: cf1\n"
                             "    profile: crazyflie2_forster\n"
                             "    controller: pid\n"
                             "    spawn: [0, 0, " +
                             std::to_string(height) +
                             "]\n"
                             "    setpoints: [{t: 0, pos: [0, 0, " +
                             std::to_string(height) + "]}]\n";
    Scenario scenario = ScenarioFromText("hover", text);
    Swarm swarm(scenario.swarm, 1);
    double sum = 0;
    int n = 0;
    double z_min = 1e9, z_max = -1e9;
    while (swarm.clock().seconds() < 8.0) {
      swarm.Step();
      if (swarm.clock().seconds() < 5.0) continue;
      double w2 = 0;
      for (double w : swarm.rotor_speeds(0)) w2 += w * w;
      sum += w2;
      ++n;
      z_min = std::min(z_min, swarm.state(0).p_W.z());
      z_max = std::max(z_max, swarm.state(0).p_W.z());
    }
    CHECK(z_max - z_min < 1e-3);
    CHECK(std::abs(0.5 * (z_min + z_max) - height) < 2e-3);
    return sum / n;
  };
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  // The rotor plane 3 cm + rotor_height above the ground when the CoG is at 3 cm.
  const double predicted =
      GroundEffectRatio(0.03 + p.rotor_height_m, p.rotor_radius_m, p.aero.ground_effect_coefficient,
                        p.aero.ground_effect_min_height_m);
  const double high = hover_thrust(1.0, true);
  const double low = hover_thrust(0.03, true);
  MESSAGE("sum w^2 at 1 m / at 3 cm: " << high / low << ", the formula's ratio " << predicted);
  CHECK(high / low == doctest::Approx(predicted).epsilon(2e-4));
  CHECK(high / low > 1.005);
  // Without ground effect the two hovers need the same thrust.
  const double low_off = hover_thrust(0.03, false);
  CHECK(high / low_off == doctest::Approx(1.0).epsilon(2e-4));
}

TEST_CASE(
    "Foerster's drag: -diag(kx, ky, kz) (sum of rotor speeds) v_air_B, in place of rotor "
    "drag") {
  const VehicleSpec spec = ForsterSpec("cf1", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  REQUIRE(physics.full_drag());
  BodyState s = Level({0, 0, 1});
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  s.v_W = {1.0, -0.5, 0.4};
  const RotorSpeeds omega = {2000, 2100, 1900, 2050};
  Eigen::Vector3d f_W, tau_W;
  physics.BodyWrench(s, 0, omega, Eigen::Vector3d::Zero(), &f_W, &tau_W);
  const Eigen::Vector3d v_B = s.q_WB.conjugate() * s.v_W;
  const double sum = 2000 + 2100 + 1900 + 2050;
  const Eigen::Vector3d k(9.1785e-7, 9.1785e-7, 10.311e-7);
  double thrust = 0;
  for (double w : omega) thrust += spec.params.thrust_constant * w * w;
  const Eigen::Vector3d expected_B = Eigen::Vector3d(0, 0, thrust) - sum * k.cwiseProduct(v_B);
  const Eigen::Vector3d f_B = s.q_WB.conjugate() * f_W;
  for (int i = 0; i < 3; ++i) CHECK(f_B[i] == doctest::Approx(expected_B[i]).epsilon(1e-12));
  // crazyflie2 keeps RotorS's rotor drag: none along the rotor axis.
  VehicleSpec paper = spec;
  paper.params = LoadProfile("crazyflie2");
  const VehiclePhysics rotors(paper, 1000);
  CHECK(!rotors.full_drag());
  CHECK(!rotors.ground_effect());
  CHECK(!rotors.downwash());
}

TEST_CASE("downwash: the calibration point and the shape of the force with distance") {
  // Shi et al. (Neural-Swarm, ICRA 2020): a Crazyflie 30 cm under another, both hovering, feels
  // about 9 g more downward force. Stated tolerance: 10 % at that point (the fit's own).
  const double g30 = DownwashGrams(0.3);
  MESSAGE("extra downward force, g: 0.1 m "
          << DownwashGrams(0.1) << ", 0.2 m " << DownwashGrams(0.2) << ", 0.3 m " << g30
          << ", 0.5 m " << DownwashGrams(0.5) << ", 1 m " << DownwashGrams(1.0) << ", 1.5 m "
          << DownwashGrams(1.5) << ", 1.75 m " << DownwashGrams(1.75) << ", 2 m "
          << DownwashGrams(2.0));
  CHECK(g30 == doctest::Approx(9.0).epsilon(0.10));
  // Weaker with distance beyond 0.2 m, well within a Crazyflie's thrust margin everywhere, and
  // still there at 1 m (crazyswarm keeps drones out of a tall ellipsoid for it).
  CHECK(DownwashGrams(0.2) > g30);
  CHECK(DownwashGrams(0.5) < g30);
  CHECK(DownwashGrams(1.0) < DownwashGrams(0.5));
  CHECK(DownwashGrams(1.0) > 1.0);
  for (double dz : {0.05, 0.1, 0.2, 0.3, 0.5, 1.0, 2.0}) CHECK(DownwashGrams(dz) < 20.0);
  // The force scales with the upper drone's actual thrust (not a fixed function of distance):
  // half the thrust, half the force.
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  RotorSpeeds half = HoverSpeeds(p);
  for (double& w : half) w /= std::sqrt(2.0);
  const Push push = DownwashOn(Level({0, 0, 1}), {Level({0, 0, 1.3})}, {half});
  CHECK(-push.f_W.z() / kG * 1000 == doctest::Approx(g30 / 2).epsilon(1e-9));
  // Two drones stacked above add up.
  const Push two = DownwashOn(Level({0, 0, 1}), {Level({0, 0, 1.3}), Level({0, 0, 1.3})},
                              {HoverSpeeds(p), HoverSpeeds(p)});
  CHECK(-two.f_W.z() / kG * 1000 == doctest::Approx(2 * g30).epsilon(1e-9));
}

TEST_CASE("downwash: zero with the upper motors off, beside, above, beyond the reach") {
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  const RotorSpeeds off = {0, 0, 0, 0};
  Push push = DownwashOn(Level({0, 0, 1}), {Level({0, 0, 1.3})}, {off});
  CHECK(push.f_W.norm() == 0.0);
  CHECK(push.tau_W.norm() == 0.0);
  // Side by side at the same height, 10 cm apart: nothing.
  push = DownwashOn(Level({0.1, 0, 1}), {Level({0, 0, 1})}, {HoverSpeeds(p)});
  CHECK(push.f_W.norm() == 0.0);
  // The lower drone's wake does not push the upper one.
  push = DownwashOn(Level({0, 0, 1.3}), {Level({0, 0, 1.0})}, {HoverSpeeds(p)});
  CHECK(push.f_W.norm() == 0.0);
  // Beyond the reach (2 m) or far to the side.
  CHECK(DownwashGrams(2.5) == 0.0);
  CHECK(DownwashGrams(0.3, 1.0) == 0.0);
}

TEST_CASE("downwash: the wake fades out continuously before its reach") {
  // Over the reach's last wake_taper (1.5 to 2 m) u^2 is multiplied by a smoothstep: the force
  // is continuous in dz (no step for a drone crossing 2 m below another), zero at and beyond the
  // reach, and above the taper bit for bit the untapered jet's.
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  const AeroParams& a = p.aero;
  REQUIRE(a.wake_taper_m > 0);
  REQUIRE(a.wake_taper_m < a.wake_reach_m);
  const double R = p.rotor_radius_m, A = 4 * std::numbers::pi * R * R;
  const double T = p.mass_kg * kG;
  const Eigen::Vector3d origin(0.3, -0.2, 2.5);
  const Wake wake = MakeWake(a, origin, T, A);
  AeroParams untapered_params = a;
  untapered_params.wake_taper_m = 0;
  const Wake untapered = MakeWake(untapered_params, origin, T, A);
  const double reach = a.wake_reach_m, start = a.wake_reach_m - a.wake_taper_m;
  auto at = [&](double dz, double r) -> Eigen::Vector3d {
    return origin + Eigen::Vector3d(0.6 * r, 0.8 * r, -dz);
  };
  for (double r : {0.0, 0.05, 0.2}) {
    // Continuous at both ends of the taper and inside it: over 1e-6 m u^2 changes by about
    // its slope times 1e-6, far below 1e-5 of its value (without the taper it would step by its
    // whole value at the reach).
    const double u2_start = untapered.VelocitySquared(at(start, r));
    REQUIRE(u2_start > 0);
    for (double dz : {start - 1e-6, start, start + 0.1, start + 0.25, reach - 1e-3, reach - 1e-6}) {
      const double step =
          std::abs(wake.VelocitySquared(at(dz + 1e-6, r)) - wake.VelocitySquared(at(dz, r)));
      CHECK(step < 1e-5 * u2_start);
    }
    // Zero at and beyond the reach, while the untapered jet is not.
    CHECK(untapered.VelocitySquared(at(reach, r)) > 0.25 * u2_start);
    CHECK(wake.VelocitySquared(at(reach, r)) == 0.0);
    CHECK(wake.VelocitySquared(at(reach + 1e-6, r)) == 0.0);
    CHECK(wake.VelocitySquared(at(reach + 0.5, r)) == 0.0);
    // The taper's factor (tapered over untapered) falls monotonically from 1 to 0 through it
    // (off the axis u^2 itself may grow with depth there: the wake widens).
    double last = 1;
    for (int k = 1; k < 500; ++k) {
      const Eigen::Vector3d point = at(start + a.wake_taper_m * k / 500.0, r);
      const double now = wake.VelocitySquared(point) / untapered.VelocitySquared(point);
      CHECK(now <= last);
      CHECK(now >= 0);
      last = now;
    }
    // A smoothstep, flat at both ends (no kink in the force either): the factor 0.01 L inside
    // either end is 3 (0.01)^2 - 2 (0.01)^3 from its end value, not 0.01 as a linear fade's.
    for (double end : {start, reach}) {
      const double x = 0.01, sx = x * x * (3 - 2 * x);
      const Eigen::Vector3d point =
          at(end == start ? start + x * a.wake_taper_m : reach - x * a.wake_taper_m, r);
      const double factor = wake.VelocitySquared(point) / untapered.VelocitySquared(point);
      CHECK(factor == doctest::Approx(end == start ? 1 - sx : sx).epsilon(1e-6));
    }
    const double mid = start + a.wake_taper_m / 2;
    CHECK(wake.VelocitySquared(at(mid, r)) ==
          doctest::Approx(0.5 * untapered.VelocitySquared(at(mid, r))).epsilon(1e-9));
    // Above the taper: exactly the untapered jet.
    for (double dz : {0.05, 0.3, 1.0, 1.4, start - 1e-9}) {
      const double u = wake.VelocitySquared(at(dz, r));
      const double v = untapered.VelocitySquared(at(dz, r));
      CHECK(std::memcmp(&u, &v, sizeof(double)) == 0);
    }
  }
  // The force on a drone below, across the taper: continuous, and no more than a 1e-4 g step
  // over 1e-6 m anywhere between 1.4 m and 2.1 m.
  double worst = 0;
  for (double dz = 1.4; dz < 2.1; dz += 0.01) {
    worst = std::max(worst, std::abs(DownwashGrams(dz + 1e-6) - DownwashGrams(dz)));
  }
  for (double dz : {start - 1e-6, start, reach - 1e-6, reach}) {
    worst = std::max(worst, std::abs(DownwashGrams(dz + 1e-6) - DownwashGrams(dz)));
  }
  MESSAGE("largest change of the force over 1e-6 m in 1.4-2.1 m: " << worst << " g");
  CHECK(worst < 1e-4);
  CHECK(DownwashGrams(2.0 + 1e-6) == 0.0);
  CHECK(DownwashGrams(2.0) < 1e-9);
}

TEST_CASE("downwash: the torque of an off-centre wake against its closed form") {
  // A level drone dz below a hovering one, its CoG offset by d from the wake's axis: each hub
  // (arm_length from the CoG at +-45 degrees, rotor_height above it) is pushed down by
  // F_i = 1/2 rho C_r pi R^2 u^2(dz, r_i), r_i its own distance from the axis; the body's push acts
  // on the CoG's vertical, so the torque is sum_i p_i x (0, 0, -F_i) alone. The hub nearer the
  // axis is pushed harder: the drone tilts towards the axis (its far side up).
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  const AeroParams& a = p.aero;
  const double R = p.rotor_radius_m, A = 4 * std::numbers::pi * R * R;
  const double rho = a.air_density_kgpm3;
  double T = 0;
  for (double w : HoverSpeeds(p)) T += p.thrust_constant * w * w;
  const double h = p.rotor_height_m, s = p.arm_length_m / std::sqrt(2.0);
  const std::array<Eigen::Vector2d, 4> hubs = {Eigen::Vector2d(s, -s), Eigen::Vector2d(-s, -s),
                                               Eigen::Vector2d(-s, s), Eigen::Vector2d(s, s)};
  auto u2 = [&](double dz, double r) {
    const double r_w = a.wake_radius_m + a.wake_spread * dz;
    if (r > Wake::kCutoff * r_w) return 0.0;
    const double peak = std::min(2 * T / (rho * std::numbers::pi * r_w * r_w), 2 * T / (rho * A));
    return peak * std::exp(-2 * r * r / (r_w * r_w));
  };
  const std::array<Eigen::Vector2d, 3> dirs = {Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1),
                                               Eigen::Vector2d(-0.6, 0.8)};
  for (double dz : {0.3, 1.0}) {
    std::ostringstream table;
    double peak_tau = 0, peak_at = 0;
    for (double d : {0.0, 0.01, 0.03, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5}) {
      for (const Eigen::Vector2d& dir : dirs) {
        const Eigen::Vector2d cog = d * dir;
        const Push push =
            DownwashOn(Level({cog.x(), cog.y(), 1.0}), {Level({0, 0, 1.0 + dz})}, {HoverSpeeds(p)});
        Eigen::Vector3d tau = Eigen::Vector3d::Zero();
        for (const Eigen::Vector2d& hub : hubs) {
          const double f =
              0.5 * rho * a.rotor_wake_cd * std::numbers::pi * R * R * u2(dz, (cog + hub).norm());
          tau += Eigen::Vector3d(hub.x(), hub.y(), h).cross(Eigen::Vector3d(0, 0, -f));
        }
        const double scale = 1e-9 * (tau.norm() + 1e-7);
        CHECK(std::abs(push.tau_W.x() - tau.x()) < scale);
        CHECK(std::abs(push.tau_W.y() - tau.y()) < scale);
        CHECK(std::abs(push.tau_W.z()) < 1e-15);
        if (d == 0) {
          // Directly underneath: no torque (to rounding).
          CHECK(push.tau_W.norm() < 1e-12 * std::abs(push.f_W.z()));
          continue;
        }
        // The sign: the hubs on the axis' side are pushed harder, so the drone rolls about
        // z x dir the way that lowers that side: tau . (z x dir) < 0 (an offset along +x gives
        // tau_y < 0, along +y tau_x > 0), while the wake reaches it at all.
        if (tau.norm() > 0) {
          const Eigen::Vector3d normal =
              Eigen::Vector3d::UnitZ().cross(Eigen::Vector3d(dir.x(), dir.y(), 0));
          CHECK(push.tau_W.dot(normal) < 0);
        }
        if (dir.x() == 1 && tau.norm() > peak_tau) {
          peak_tau = tau.norm();
          peak_at = d;
        }
        if (dir.x() == 1) table << " " << d << " m: " << tau.norm() * 1e6 << ";";
      }
    }
    MESSAGE("downwash torque at dz " << dz << " m, uN m by offset:" << table.str() << " peak "
                                     << peak_tau * 1e6 << " uN m at " << peak_at << " m");
  }
}

TEST_CASE("downwash: symmetric and finite everywhere (directly under, touching, far away)") {
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  const BodyState upper = Level({0, 0, 2});
  // Directly under: a push straight down, no torque.
  for (double dz : {0.0301, 0.05, 0.3, 1.0}) {
    const Push push = DownwashOn(Level({0, 0, 2 - dz}), {upper}, {HoverSpeeds(p)});
    CHECK(push.f_W.allFinite());
    CHECK(push.f_W.z() < 0);
    CHECK(push.f_W.head<2>().norm() == 0.0);
    CHECK(push.tau_W.norm() < 1e-12 * std::abs(push.f_W.z()) + 1e-18);
  }
  // Mirror images feel mirrored wrenches: the same push, torques of opposite sign about the axis
  // of the offset's normal.
  for (double d : {0.01, 0.03, 0.08, 0.2}) {
    const Push px = DownwashOn(Level({d, 0, 1.7}), {upper}, {HoverSpeeds(p)});
    const Push mx = DownwashOn(Level({-d, 0, 1.7}), {upper}, {HoverSpeeds(p)});
    const Push py = DownwashOn(Level({0, d, 1.7}), {upper}, {HoverSpeeds(p)});
    CHECK(px.f_W.z() == doctest::Approx(mx.f_W.z()).epsilon(1e-12));
    CHECK(px.f_W.z() == doctest::Approx(py.f_W.z()).epsilon(1e-12));
    CHECK(px.tau_W.y() == doctest::Approx(-mx.tau_W.y()).epsilon(1e-12));
    CHECK(px.tau_W.y() == doctest::Approx(-py.tau_W.x()).epsilon(1e-12));
    // Off centre, the rotors nearer the wake's axis are pushed harder: a torque that tilts the
    // drone towards it (the far side up).
    CHECK(px.tau_W.y() < 0);
  }
  // Anywhere in a box around the upper drone, tilted too: finite, never upwards.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 2000; ++k) {
    BodyState lower = Level({0.3 * u(rng), 0.3 * u(rng), 2 + 2.5 * u(rng)});
    lower.q_WB = Eigen::Quaterniond(
        Eigen::AngleAxisd(0.5 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()));
    const Push push = DownwashOn(lower, {upper}, {HoverSpeeds(p)});
    CHECK(push.f_W.allFinite());
    CHECK(push.tau_W.allFinite());
    CHECK(push.f_W.z() <= 0);
  }
}

TEST_CASE("downwash field: the grid gives what all pairs give") {
  const VehicleSpec spec = ForsterSpec("cf", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> xy(-3, 3), z(0.2, 4), w(0, 3000);
  const int n = 400;
  std::vector<BodyState> states;
  std::vector<Wake> wakes;
  for (int i = 0; i < n; ++i) {
    states.push_back(Level({xy(rng), xy(rng), z(rng)}));
    const double s = i % 7 == 0 ? 0.0 : w(rng);  // some with motors off
    wakes.push_back(physics.MakeWake(states.back(), {s, s, s, s}));
  }
  const double cell =
      MakeWake(spec.params.aero, Eigen::Vector3d::Zero(), 1, 1).MaxHorizontalReach() + 2 * 0.06;
  DownwashField field(cell, 0.06);
  field.Build(wakes);
  int touched = 0;
  for (int i = 0; i < n; ++i) {
    std::array<Eigen::Vector3d, VehiclePhysics::kWakePoints> p_W;
    std::array<double, VehiclePhysics::kWakePoints> u2;
    physics.WakePoints(states[i], &p_W);
    field.Sample(states[i].p_W, p_W, i, u2);
    for (int j = 0; j < VehiclePhysics::kWakePoints; ++j) {
      double all = 0;
      for (int k = 0; k < n; ++k) {
        if (k != i) all += wakes[k].VelocitySquared(p_W[j]);
      }
      CHECK(u2[j] == doctest::Approx(all).epsilon(1e-12));
      touched += all > 0;
    }
  }
  MESSAGE(touched << " of " << n * VehiclePhysics::kWakePoints << " points in some wake");
  CHECK(touched > 10);
}

TEST_CASE("downwash field: the skips are exact (dense grid and hash give the same bits)") {
  // Layers of drones in tight grids, slightly tilted and offset, many in others' wakes and many
  // on the columns' edges: the dense grid (with its block and reach skips) must give exactly the
  // bits of the hash (which tests every entry of the 3 x 3 columns), and both what all pairs
  // give. One far-away wake with nothing near spreads the columns too wide for the dense grid.
  const VehicleSpec spec = ForsterSpec("cf", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  const double extent = 0.06;
  const double cell =
      MakeWake(spec.params.aero, Eigen::Vector3d::Zero(), 1, 1).MaxHorizontalReach() + 2 * extent;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1), w(1500, 2600);
  std::vector<BodyState> states;
  std::vector<Wake> wakes;
  for (int layer = 0; layer < 4; ++layer) {
    for (int k = 0; k < 144; ++k) {
      // Some exactly on a column's edge.
      const double x = k % 5 == 0 ? cell * (k % 12 - 6) : 0.31 * (k % 12) - 1.7 + 0.05 * u(rng);
      const double y = 0.27 * (k / 12) - 1.5 + 0.05 * u(rng);
      BodyState s = Level({x, y, 0.4 + 0.35 * layer + 0.1 * u(rng)});
      s.q_WB = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.2 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()));
      states.push_back(s);
      const double o = k % 9 == 0 ? 0.0 : w(rng);
      wakes.push_back(physics.MakeWake(s, {o, o, o, o}));
    }
  }
  const int n = static_cast<int>(states.size());
  DownwashField dense(cell, extent), hashed(cell, extent);
  dense.Build(wakes);
  std::vector<Wake> spread = wakes;
  spread.push_back(physics.MakeWake(Level({5.0e3, -4.0e3, 1.0}), HoverSpeeds(spec.params)));
  hashed.Build(spread);
  int touched = 0, several = 0;
  for (int i = 0; i < n; ++i) {
    std::array<Eigen::Vector3d, VehiclePhysics::kWakePoints> p_W;
    std::array<double, VehiclePhysics::kWakePoints> a, b;
    physics.WakePoints(states[i], &p_W);
    dense.Sample(states[i].p_W, p_W, i, a);
    hashed.Sample(states[i].p_W, p_W, i, b);
    int sources = 0;
    for (int k = 0; k < n; ++k) sources += k != i && wakes[k].VelocitySquared(p_W[4]) > 0;
    several += sources > 1;
    for (int j = 0; j < VehiclePhysics::kWakePoints; ++j) {
      CHECK(std::memcmp(&a[j], &b[j], sizeof(double)) == 0);
      double all = 0;
      for (int k = 0; k < n; ++k) {
        if (k != i) all += wakes[k].VelocitySquared(p_W[j]);
      }
      CHECK(a[j] == doctest::Approx(all).epsilon(1e-12));
      touched += all > 0;
    }
  }
  MESSAGE(touched << " of " << n * VehiclePhysics::kWakePoints << " points in some wake, "
                  << several << " drones under more than one");
  CHECK(touched > 200);
  CHECK(several > 20);
}

namespace {

// Every drone's sample of `field` (built from `wakes`) against the brute-force sum over all
// other wakes (within the rounding of a sum in another order) and, when given, against the bits
// of `reference` (built from the same wakes in the field's other mode). Returns the number of
// points some wake reaches.
int CheckAgainstAllPairs(const DownwashField& field, const DownwashField* reference,
                         const VehiclePhysics& physics, const std::vector<BodyState>& states,
                         const std::vector<Wake>& wakes) {
  const int n = static_cast<int>(states.size());
  int touched = 0;
  for (int i = 0; i < n; ++i) {
    std::array<Eigen::Vector3d, VehiclePhysics::kWakePoints> p_W;
    std::array<double, VehiclePhysics::kWakePoints> a, b;
    physics.WakePoints(states[i], &p_W);
    field.Sample(states[i].p_W, p_W, i, a);
    if (reference) reference->Sample(states[i].p_W, p_W, i, b);
    for (int j = 0; j < VehiclePhysics::kWakePoints; ++j) {
      double all = 0;
      int terms = 0;
      for (int k = 0; k < n; ++k) {
        if (k == i) continue;
        const double u2 = wakes[k].VelocitySquared(p_W[j]);
        all += u2;
        terms += u2 > 0;
      }
      CHECK(std::abs(a[j] - all) <= 1e-15 * std::max(terms, 1) * all);
      if (reference) CHECK(std::memcmp(&a[j], &b[j], sizeof(double)) == 0);
      touched += all > 0;
    }
  }
  return touched;
}

// A drone's extent (its farthest rotor from the CoG) and the field's column width for its profile,
// as the swarm sets them.
std::pair<double, double> FieldGeometry(const VehicleSpec& spec) {
  const double extent = std::hypot(spec.params.arm_length_m, spec.params.rotor_height_m);
  return {extent, MakeWake(spec.params.aero, Eigen::Vector3d::Zero(), 1, 1).MaxHorizontalReach() +
                      2 * extent};
}

}  // namespace

TEST_CASE("downwash field: the level-swarm shortcut leaves out no wake") {
  // A drone of a level swarm learns from one bit of the dense grid that no wake reaches it.
  // Level swarms whose neighbours sit around the wakes' sideways reach (so that some reach their
  // neighbours and some just miss), tilted, slightly stacked, stacked, far apart, in a tight
  // grid as the benchmark flies: the dense grid gives what all pairs give, and the bits of the
  // hash (which takes no shortcut: a far-away wake spreads the columns too wide for the grid).
  const VehicleSpec spec = ForsterSpec("cf", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  const auto [extent, cell] = FieldGeometry(spec);
  const Wake far = physics.MakeWake(Level({4.0e3, 3.0e3, 1.0}), HoverSpeeds(spec.params));
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1), w(1500, 2600);
  struct Layout {
    const char* name;
    int n;
    double side_m;    // the square the drones are in
    double height_m;  // their heights' spread above 1 m
    double tilt_rad;
    // Instead of at random in the square: 0 at random; 1 in a grid 0.5 m apart, jittered by
    // 2 mm; 2 in pairs 1.5 m apart, each drone's partner 0.1 to 0.4 m away (around the reach).
    int arrangement;
  };
  const Layout layouts[] = {
      {"level pairs", 400, 0.0, 0.06, 0.02, 2},
      {"level pairs, tilted", 400, 0.0, 0.03, 0.4, 2},
      {"level, dense", 400, 4.0, 0.01, 0.02, 0},
      {"level within a drone's size", 400, 4.0, 0.1, 0.05, 0},
      {"level, tilted", 300, 3.0, 0.02, 0.4, 0},
      {"a little above each other", 300, 3.0, 0.3, 0.1, 0},
      {"stacked", 300, 2.0, 2.0, 0.2, 0},
      {"far apart", 150, 18.0, 0.05, 0.1, 0},
      {"grid as in swarm_1000.yaml", 400, 0.0, 0.0, 0.01, 1},
  };
  for (const Layout& layout : layouts) {
    std::vector<BodyState> states;
    std::vector<Wake> wakes;
    for (int i = 0; i < layout.n; ++i) {
      BodyState s;
      if (layout.arrangement == 1) {
        s = Level({0.5 * (i % 20) + 0.002 * u(rng), 0.5 * (i / 20) + 0.002 * u(rng),
                   1.0 + 0.002 * u(rng)});
      } else if (layout.arrangement == 2) {
        const int pair = i / 2;
        Eigen::Vector3d p(1.5 * (pair % 15), 1.5 * (pair / 15), 1.0);
        if (i % 2 == 1) {
          const double d = 0.25 + 0.15 * u(rng), a = 3.2 * u(rng);
          p += Eigen::Vector3d(d * std::cos(a), d * std::sin(a),
                               0.5 * layout.height_m * (1 + u(rng)));
        }
        s = Level(p);
      } else {
        s = Level({0.5 * layout.side_m * u(rng), 0.5 * layout.side_m * u(rng),
                   1.0 + 0.5 * layout.height_m * (1 + u(rng))});
      }
      s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(
          layout.tilt_rad * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
      states.push_back(s);
      const double o = i % 11 == 0 ? 0.0 : w(rng);  // some with motors off
      wakes.push_back(physics.MakeWake(s, {o, o, o, o}));
    }
    DownwashField dense(cell, extent), hashed(cell, extent);
    dense.Build(wakes);
    std::vector<Wake> spread = wakes;
    spread.push_back(far);
    hashed.Build(spread);
    const int touched = CheckAgainstAllPairs(dense, &hashed, physics, states, wakes);
    MESSAGE(std::string(layout.name)
            << ": " << touched << " of " << layout.n * VehiclePhysics::kWakePoints
            << " points in some wake");
    if (layout.arrangement != 1) CHECK(touched > 0);
  }
}

TEST_CASE("downwash field: a swarm that shrinks and grows between builds") {
  // One field built again and again for swarms of other sizes and places gives what a new field
  // gives, bit for bit, and what all pairs give.
  const VehicleSpec spec = ForsterSpec("cf", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  const auto [extent, cell] = FieldGeometry(spec);
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1), w(1500, 2600);
  DownwashField reused(cell, extent);
  int touched = 0;
  for (const int n : {400, 30, 1000, 1, 0, 400, 120}) {
    const double side = 0.12 * std::sqrt(static_cast<double>(n)) + 0.5;
    const Eigen::Vector3d offset(20 * u(rng), 20 * u(rng), 0);
    std::vector<BodyState> states;
    std::vector<Wake> wakes;
    for (int i = 0; i < n; ++i) {
      BodyState s = Level(offset + Eigen::Vector3d(side * u(rng), side * u(rng),
                                                   1.0 + (i % 3 == 0 ? 0.4 : 0.05) * (1 + u(rng))));
      s.q_WB = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.1 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized()));
      states.push_back(s);
      const double o = w(rng);
      wakes.push_back(physics.MakeWake(s, {o, o, o, o}));
    }
    reused.Build(wakes);
    DownwashField fresh(cell, extent);
    fresh.Build(wakes);
    CHECK(reused.sources() == n);
    touched += CheckAgainstAllPairs(reused, &fresh, physics, states, wakes);
  }
  MESSAGE(touched << " points in some wake over all builds");
  CHECK(touched > 100);
}

TEST_CASE("downwash: the wake and the push against their closed forms") {
  // u^2 = min(2T / (rho pi r_w^2), 2T / (rho A)) exp(-2 r^2 / r_w^2), r_w = b0 + k dz, zero
  // beyond r = 3 r_w; the push
  // on a level drone below: 1/2 rho C_r (pi R^2) u^2 at each hub, 1/2 rho C_d A u^2 at the
  // rotor-plane centre.
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  const AeroParams& a = p.aero;
  const double R = p.rotor_radius_m, A = 4 * std::numbers::pi * R * R;
  const double T = p.mass_kg * kG;
  const Wake wake = MakeWake(a, Eigen::Vector3d(0.2, -0.1, 2.0), T, A);
  auto u2 = [&](double dz, double r) {
    const double r_w = a.wake_radius_m + a.wake_spread * dz;
    if (r > Wake::kCutoff * r_w) return 0.0;
    const double peak = std::min(2 * T / (a.air_density_kgpm3 * std::numbers::pi * r_w * r_w),
                                 2 * T / (a.air_density_kgpm3 * A));
    // The taper over the reach's last wake_taper: the smoothstep of the depth left.
    const double x = std::clamp((a.wake_reach_m - dz) / a.wake_taper_m, 0.0, 1.0);
    return peak * std::exp(-2 * r * r / (r_w * r_w)) * x * x * (3 - 2 * x);
  };
  for (double dz : {0.01, 0.1, 0.3, 0.5, 1.0, 1.5, 1.6, 1.9, 1.99}) {
    for (double r : {0.0, 0.03, 0.1, 0.25}) {
      const Eigen::Vector3d at(0.2 + r * 0.6, -0.1 - r * 0.8, 2.0 - dz);
      CHECK(wake.VelocitySquared(at) == doctest::Approx(u2(dz, r)).epsilon(1e-12));
    }
  }
  // (The cap, the fully contracted slipstream, binds only where r_w < 2R: never with this b0.)
  MESSAGE("u^2 under a hovering drone: 0.3 m " << u2(0.3, 0) << ", 1 m " << u2(1.0, 0)
                                               << " m^2/s^2");
  // The push on a level drone 0.3 m below (rotor plane to rotor plane), from the closed form.
  const double dz = 0.3;
  const BodyState upper = Level({0, 0, 1.0 + dz});
  const BodyState lower = Level({0, 0, 1.0});
  const Push push = DownwashOn(lower, {upper}, {HoverSpeeds(p)});
  double thrust = 0;
  for (double w : HoverSpeeds(p)) thrust += p.thrust_constant * w * w;
  const double T_up = thrust;
  auto u2_up = [&](double r) {
    const double r_w = a.wake_radius_m + a.wake_spread * dz;
    const double peak = std::min(2 * T_up / (a.air_density_kgpm3 * std::numbers::pi * r_w * r_w),
                                 2 * T_up / (a.air_density_kgpm3 * A));
    return peak * std::exp(-2 * r * r / (r_w * r_w));
  };
  // The hubs of a level drone are arm_length from its axis.
  const double expected = 4 * 0.5 * a.air_density_kgpm3 * a.rotor_wake_cd * std::numbers::pi * R *
                              R * u2_up(p.arm_length_m) +
                          0.5 * a.air_density_kgpm3 * a.body_wake_cda_m2 * u2_up(0.0);
  CHECK(-push.f_W.z() == doctest::Approx(expected).epsilon(1e-9));
  CHECK(push.tau_W.norm() < 1e-12);
}

TEST_CASE(
    "closed loop: a drone 0.3 m under another sags, recovers, and its controller ends up "
    "carrying the model's force; side by side nothing happens") {
  // cf1 hovers at 1 m; cf2 hovers at 1.3 m, 1.5 m to the side, and moves over cf1 in 3 s.
  const std::string text =
      "vehicles:\n"
      "  - id: cf1\n"
      "    profile: crazyflie2_forster\n"
      "    controller: pid\n"
      "    spawn: [0, 0, 1.0]\n"
      "    setpoints: [{t: 0, pos: [0, 0, 1.0]}]\n"
      "  - id: cf2\n"
      "    profile: crazyflie2_forster\n"
      "    controller: pid\n"
      "    spawn: [1.5, 0, 1.3]\n"
      "    setpoints: [{t: 0, pos: [1.5, 0, 1.3]}, {t: 3, pos: [1.0, 0, 1.3]},"
      " {t: 4, pos: [0.5, 0, 1.3]}, {t: 5, pos: [0, 0, 1.3]}]\n";
  Scenario scenario = ScenarioFromText("stack", text);
  Swarm swarm(scenario.swarm, 1);
  const int lower = swarm.IndexOf("cf1");
  const int upper = swarm.IndexOf("cf2");
  double z_before = 0, sag = 0, x_lo = 1e9, x_hi = -1e9, z_sum = 0, extra_sum = 0, model_sum = 0;
  int samples = 0;
  const Crazyflie2Params p = LoadProfile("crazyflie2_forster");
  while (swarm.clock().seconds() < 20.0) {
    swarm.Step();
    if (swarm.clock().seconds() < 2.9) z_before = swarm.state(lower).p_W.z();
    sag = std::max(sag, z_before - swarm.state(lower).p_W.z());
    if (swarm.clock().seconds() > 15.0 && swarm.clock().tick % 10 == 0) {
      x_lo = std::min(x_lo, swarm.state(lower).p_W.x());
      x_hi = std::max(x_hi, swarm.state(lower).p_W.x());
      z_sum += swarm.state(lower).p_W.z();
      double thrust = 0;
      for (double w : swarm.rotor_speeds(lower)) thrust += p.thrust_constant * w * w;
      extra_sum += (thrust - p.mass_kg * kG) / kG * 1000;
      model_sum +=
          -DownwashOn(swarm.state(lower), {swarm.state(upper)}, {swarm.rotor_speeds(upper)})
               .f_W.z() /
          kG * 1000;
      ++samples;
    }
  }
  MESSAGE("last 5 s: x in [" << x_lo << ", " << x_hi << "], mean z " << z_sum / samples
                             << ", mean extra thrust " << extra_sum / samples << " g, model "
                             << model_sum / samples << " g");
  // cf2 over cf1 at dz = 0.3 m: cf1 sagged and climbed back, and keeps swinging a few
  // centimetres across the wake (its off-centre push tilts it back towards the axis, and it
  // overshoots); on average its controller makes, beyond its weight, the thrust the model's
  // downwash takes away where the two are.
  MESSAGE("cf1 sagged " << sag * 1000 << " mm; cf2 at " << swarm.state(upper).p_W.transpose());
  CHECK(sag > 0.02);
  CHECK(std::abs(z_sum / samples - 1.0) < 0.015);
  CHECK(x_hi - x_lo < 0.2);
  CHECK(extra_sum / samples == doctest::Approx(model_sum / samples).epsilon(0.1));
  CHECK(model_sum / samples > 6.0);

  // Side by side at the same height, 0.1 m apart: cf1 flies exactly as it does alone.
  auto fly = [](const std::string& vehicles) {
    Scenario side = ScenarioFromText("side", "vehicles:\n" + vehicles);
    Swarm flight(side.swarm, 1);
    std::vector<double> z;
    while (flight.clock().seconds() < 5.0) {
      flight.Step();
      z.push_back(flight.state(flight.IndexOf("cf1")).p_W.z());
    }
    return z;
  };
  const std::string cf1 =
      "  - {id: cf1, profile: crazyflie2_forster, controller: pid, spawn: [0, 0, 1.0],"
      " setpoints: [{t: 0, pos: [0, 0, 1.0]}]}\n";
  const std::string cf2 =
      "  - {id: cf2, profile: crazyflie2_forster, controller: pid, spawn: [0.1, 0, 1.0],"
      " setpoints: [{t: 0, pos: [0.1, 0, 1.0]}]}\n";
  const std::vector<double> alone = fly(cf1), pair = fly(cf1 + cf2);
  REQUIRE(alone.size() == pair.size());
  double dev = 0;
  for (std::size_t k = 0; k < alone.size(); ++k) dev = std::max(dev, std::abs(alone[k] - pair[k]));
  MESSAGE("side by side: cf1's height differs from its flight alone by at most " << dev << " m");
  CHECK(dev == 0.0);
}

TEST_CASE("the world switches effects off; crazyflie2 has them all off") {
  const std::string text =
      "world: {aero: {downwash: false, drag: false}}\n"
      "vehicles:\n"
      "  - {id: cf1, profile: crazyflie2_forster, controller: pid, spawn: [0, 0, 1]}\n"
      "  - {id: cf2, profile: crazyflie2_forster, controller: pid, spawn: [0, 0, 1.3]}\n";
  Scenario scenario = ScenarioFromText("switches", text);
  CHECK(!scenario.swarm.world.aero.downwash);
  CHECK(!scenario.swarm.world.aero.drag);
  CHECK(scenario.swarm.world.aero.ground_effect);
  Swarm swarm(scenario.swarm, 1);
  CHECK(swarm.downwash() == nullptr);
  // A key the world does not know is refused with its place.
  CHECK_THROWS_WITH_AS(ScenarioFromText("bad", "world: {aero: {downwsh: false}}\nvehicles: []\n"),
                       doctest::Contains("world.aero"), std::exception);
  const Crazyflie2Params paper = LoadProfile("crazyflie2");
  CHECK(!paper.aero.ground_effect);
  CHECK(!paper.aero.full_drag);
  CHECK(!paper.aero.downwash);
}

TEST_CASE("aero on: bit-identical with 1, 2 and 3 threads") {
  // 48 drones taking off from the ground in a 0.25 m grid under 16 released in flight above
  // them: ground effect, downwash and drag all at work, two physics partitions.
  std::string text =
      "physics_partitions: 2\n"
      "swarms:\n"
      "  - id_prefix: low\n"
      "    formation: {type: grid, count: 48, columns: 8, spacing: 0.25, origin: [0, 0, 0.015]}\n"
      "    template:\n"
      "      profile: crazyflie2_forster\n"
      "      controller: pid\n"
      "      setpoints: [{t: 0.1, action: takeoff, height: 0.6, duration: 1.5}]\n"
      "  - id_prefix: high\n"
      "    formation: {type: grid, count: 16, columns: 4, spacing: 0.5, origin: [0.05, 0.05, "
      "1.0]}\n"
      "    template:\n"
      "      profile: crazyflie2_forster\n"
      "      controller: pid\n"
      "      setpoints: [{t: 0, rel: [0, 0, 1.0]}]\n";
  Scenario scenario = ScenarioFromText("threads", text);
  auto run = [&](int threads) {
    Swarm swarm(scenario.swarm, threads);
    for (int k = 0; k < 2500; ++k) swarm.Step();
    std::vector<double> out;
    for (int i = 0; i < swarm.size(); ++i) {
      const BodyState& s = swarm.state(i);
      for (int j = 0; j < 3; ++j) out.push_back(s.p_W[j]);
      for (int j = 0; j < 3; ++j) out.push_back(s.v_W[j]);
      for (int j = 0; j < 4; ++j) out.push_back(s.q_WB.coeffs()[j]);
    }
    return out;
  };
  // Three threads on two cores: threads that find no vehicle stack left wait for the downwash
  // field one of them builds, and the interleavings differ from run to run.
  const std::vector<double> one = run(1), two = run(2), three = run(3);
  REQUIRE(one.size() == two.size());
  REQUIRE(one.size() == three.size());
  CHECK(std::memcmp(one.data(), two.data(), one.size() * sizeof(double)) == 0);
  CHECK(std::memcmp(one.data(), three.data(), one.size() * sizeof(double)) == 0);
}

}  // namespace cfswarm

namespace cfswarm {

TEST_CASE("downwash: the swarm's field holds each vehicle's own wake (mixed profiles)") {
  // Four drones stacked in pairs, two with a heavier rotor (thrust constant) and a higher rotor
  // plane than the others: the swarm makes the wakes from a table of distinct wake sources, so
  // each vehicle must get its own. After a step, the field holds the wakes of the tick just
  // stepped (its states and rotor speeds, recorded before it).
  const std::string text =
      "vehicles:\n"
      "  - {id: a1, profile: crazyflie2_forster, controller: pid, spawn: [0, 0, 1.0],"
      " setpoints: [{t: 0, pos: [0, 0, 1.0]}]}\n"
      "  - {id: a2, profile: crazyflie2_forster, controller: pid, spawn: [0, 0, 1.4],"
      " setpoints: [{t: 0, pos: [0, 0, 1.4]}]}\n"
      "  - {id: b1, profile: crazyflie2_forster, controller: pid, spawn: [3, 0, 1.0],"
      " params: {thrust_constant: 2.0e-8, rotor_height: 0.03},"
      " setpoints: [{t: 0, pos: [3, 0, 1.0]}]}\n"
      "  - {id: b2, profile: crazyflie2_forster, controller: pid, spawn: [3, 0, 1.4],"
      " params: {thrust_constant: 2.0e-8, rotor_height: 0.03},"
      " setpoints: [{t: 0, pos: [3, 0, 1.4]}]}\n";
  Scenario scenario = ScenarioFromText("sources", text);
  std::vector<VehiclePhysics> physics;
  for (const VehicleSpec& spec : scenario.swarm.vehicles) physics.emplace_back(spec, 1000);
  std::vector<std::string> ids;
  for (const VehicleSpec& spec : scenario.swarm.vehicles) ids.push_back(spec.id);
  CHECK(!(physics[0].wake_source() == physics[2].wake_source()));
  Swarm swarm(scenario.swarm, 1);
  for (int k = 0; k < 200; ++k) swarm.Step();
  std::vector<Wake> expected(ids.size());
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const int i = swarm.IndexOf(ids[j]);
    expected[j] = physics[j].MakeWake(swarm.state(i), swarm.rotor_speeds(i));
    REQUIRE(expected[j].reach_m > 0);
  }
  swarm.Step();
  REQUIRE(swarm.downwash() != nullptr);
  // Points under each upper drone, sampled for no vehicle (self -1): the field's sum against each
  // vehicle's own wake, summed in the field's order (the two columns are far apart: one wake per
  // point).
  int reached = 0;
  for (const double x : {0.0, 0.02, 3.0, 3.03}) {
    for (const double z : {1.1, 1.2, 1.3, 1.35}) {
      const Eigen::Vector3d p(x, 0.01, z);
      std::array<double, 1> u2{};
      swarm.downwash()->Sample(p, std::span<const Eigen::Vector3d>(&p, 1), -1, u2);
      double sum = 0;
      for (const Wake& w : expected) sum += w.VelocitySquared(p);
      CHECK(u2[0] == sum);
      reached += sum > 0;
    }
  }
  CHECK(reached == 16);
}

}  // namespace cfswarm

namespace cfswarm {

TEST_CASE(
    "ground effect over the bare ground: the hubs' heights alone give the general path's bits") {
  // Over the bare ground the gains take each hub's height from its z alone; with an obstacle far
  // away the general path (each hub's full position, HeightBelow) runs instead. Both must give the
  // same bits for tilted drones near the ground, anywhere over the slab.
  const VehicleSpec spec = ForsterSpec("cf1", Eigen::Vector3d::Zero());
  const VehiclePhysics physics(spec, 1000);
  const StaticRayCaster bare(true);
  const StaticRayCaster with_far_box = OneBox(true, {500.0, 500.0, 1.0}, {1.0, 1.0, 2.0});
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-50, 50), z(-0.02, 0.6), tilt(-0.6, 0.6);
  int in_effect = 0;
  for (int k = 0; k < 20000; ++k) {
    BodyState s = Level({xy(rng), xy(rng), z(rng)});
    s.q_WB = FromEulerZyx(tilt(rng), tilt(rng), 3 * tilt(rng));
    const std::array<double, 4> fast = physics.GroundEffectGains(s, &bare);
    const std::array<double, 4> general = physics.GroundEffectGains(s, &with_far_box);
    REQUIRE(std::memcmp(fast.data(), general.data(), sizeof fast) == 0);
    in_effect += fast[0] > 1.0;
  }
  MESSAGE(in_effect << " of 20000 states with rotor 0 in ground effect");
  CHECK(in_effect > 5000);
}

}  // namespace cfswarm
