// The aerodynamics beyond the rotor model (docs/model.md §12): ground effect per rotor, Foerster's
// three-axis drag, and the downwash a drone's wake puts on drones below it. Plain-data parameters
// (the profile's `aero:` section) and pure, allocation-free functions; the swarm's downwash field
// (swarm/aerodynamics.h) and the vehicle's physics (vehicles/vehicle.cc) call them.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <compare>
#include <numbers>

namespace cfswarm {

// The profile's `aero:` keys (vehicles/params_schema.cc; values and sources in the profile YAML).
struct AeroParams {
  // Ground effect, Cheeseman-Bennett: T_IGE / T_OGE = 1 / (1 - K (R / 4h)^2), h the rotor's height
  // above the first surface straight below it, capped below at min_height; none beyond
  // max_height.
  bool ground_effect = false;
  double ground_effect_coefficient = 0;  // K, -
  double ground_effect_min_height_m = 0;
  double ground_effect_max_height_m = 0;
  // Foerster's drag: F_B = -diag(kx, ky, kz) (sum of rotor speeds) v_air_B at the CoG, in place
  // of the rotor model's in-plane rotor drag.
  bool full_drag = false;
  Eigen::Vector3d drag_coefficients = Eigen::Vector3d::Zero();  // kx, ky, kz, N/((rad/s)(m/s))
  // Downwash: a drone's wake, from its actual thrust, on every drone below it.
  bool downwash = false;
  double air_density_kgpm3 = 0;  // rho
  double wake_radius_m = 0;      // b0: the wake's Gaussian radius at the rotor plane
  double wake_spread = 0;        // k: its growth per metre below, -
  double wake_reach_m = 0;       // no wake farther below than this
  double wake_taper_m = 0;       // u^2 fades smoothly to zero over the reach's last taper_m
  double rotor_wake_cd = 0;      // C_r: force on a rotor disk in the wake, per 1/2 rho A u^2
  double body_wake_cda_m2 = 0;   // Cd A of the body (at the CoG)
};

// The effects a vehicle's world allows (the scenario's world: {aero: ...}, docs/model.md §12):
// an effect acts when the profile has it on and the world does not switch it off.
struct AeroSwitches {
  bool ground_effect = true;
  bool drag = true;
  bool downwash = true;
};

// T_IGE / T_OGE at rotor height h above a surface (Cheeseman-Bennett), with h >= min_height:
// 1 / (1 - K (R / 4h)^2) in the form with one division, h^2 / (h^2 - K R^2 / 16).
inline double GroundEffectRatio(double height_m, double rotor_radius_m, double coefficient,
                                double min_height_m) {
  const double h = std::max(height_m, min_height_m);
  const double h2 = h * h;
  return h2 / (h2 - coefficient * rotor_radius_m * rotor_radius_m * 0.0625);
}

// Foerster's drag in the body frame: -diag(k) * omega_sum * v_air_B.
inline Eigen::Vector3d FoersterDrag(const Eigen::Vector3d& k, double omega_sum,
                                    const Eigen::Vector3d& v_air_B) {
  return -omega_sum * k.cwiseProduct(v_air_B);
}

// Momentum theory: the induced velocity of rotors of total disk area A giving thrust T in hover,
// v_i = sqrt(T / (2 rho A)). Zero for T <= 0.
inline double InducedVelocity(double thrust_N, double air_density_kgpm3, double disk_area_m2) {
  if (!(thrust_N > 0)) return 0;
  return std::sqrt(thrust_N / (2 * air_density_kgpm3 * disk_area_m2));
}

// A drone's wake, as the downwash field stores it: the wake starts at the rotor-plane centre and
// goes straight down (world -z). Its radius grows linearly, r_w = b0 + k dz; its centreline
// velocity keeps the momentum flux equal to the thrust (a Gaussian jet: rho pi r_w^2 u_c^2 / 2 =
// T), so u_c^2 = 2 T / (rho pi r_w^2), at most the fully contracted slipstream's (2 v_i)^2 =
// 2 T / (rho A); across it u = u_c exp(-r^2 / r_w^2), cut to zero beyond r = kCutoff r_w. Over
// the last taper_m of its reach u^2 is multiplied by the smoothstep s(x) = x^2 (3 - 2x) of
// x = (reach - dz) / taper_m, so the force falls to zero at the reach continuously and with a
// continuous slope (no step for a drone crossing it); above the taper u^2 is the jet's, bit for
// bit. The taper only lowers u^2: every bound of the downwash field stays valid.
struct Wake {
  static constexpr double kCutoff = 3.0;  // Gaussian radii: exp(-2 * 9) = 1.5e-8 of the peak
  Eigen::Vector3d origin_W = Eigen::Vector3d::Zero();
  double jet_coefficient = 0;  // 2 T / (rho pi), m^4/s^2
  double max_u2 = 0;           // (2 v_i)^2 = 2 T / (rho A), m^2/s^2
  double radius_m = 0;         // b0
  double spread = 0;           // k
  double reach_m = 0;
  double taper_m = 0;  // at most reach_m; 0: none (the wake ends with a step at its reach)
  // u^2 of the wake at p_W, m^2/s^2: zero above the origin, at or beyond the reach, or beyond
  // the cutoff.
  double VelocitySquared(const Eigen::Vector3d& p_W) const {
    const double dz = origin_W.z() - p_W.z();
    if (!(dz > 0) || dz > reach_m) return 0;
    const double r_w = radius_m + spread * dz;
    const double dx = p_W.x() - origin_W.x();
    const double dy = p_W.y() - origin_W.y();
    const double r2 = (dx * dx + dy * dy) / (r_w * r_w);
    if (r2 > kCutoff * kCutoff) return 0;
    const double u2 = jet_coefficient / (r_w * r_w);
    const double v2 = (u2 < max_u2 ? u2 : max_u2) * ExpMinus(2 * r2);
    if (!(dz > reach_m - taper_m)) return v2;  // above the taper (never true with taper_m 0)
    return v2 * Taper((reach_m - dz) / taper_m);
  }
  // The smoothstep x^2 (3 - 2x) of x in [0, 1]: 0 and 1 at the ends with zero slope there.
  static double Taper(double x) {
    x = x < 0 ? 0 : (x > 1 ? 1 : x);
    return x * x * (3 - 2 * x);
  }
  // The wake's horizontal extent at its reach: beyond this no point feels it.
  double MaxHorizontalReach() const { return kCutoff * (radius_m + spread * reach_m); }

 private:
  static double ExpMinus(double x);
};

// The constants of a wake (the profile's aero keys that MakeWake reads).
struct WakeConstants {
  double air_density_kgpm3 = 0;
  double radius_m = 0;  // b0
  double spread = 0;    // k
  double reach_m = 0;
  double taper_m = 0;
  static WakeConstants Of(const AeroParams& aero) {
    return {aero.air_density_kgpm3, aero.wake_radius_m, aero.wake_spread, aero.wake_reach_m,
            aero.wake_taper_m};
  }
  auto operator<=>(const WakeConstants&) const = default;
};

// The wake of a drone with total thrust T and total rotor disk area A, from the rotor-plane
// centre origin_W; all zero (no wake) for T <= 0.
inline Wake MakeWake(const WakeConstants& constants, const Eigen::Vector3d& origin_W,
                     double thrust_N, double disk_area_m2) {
  Wake wake;
  wake.origin_W = origin_W;
  wake.radius_m = constants.radius_m;
  wake.spread = constants.spread;
  if (!(thrust_N > 0)) return wake;  // no thrust, no wake: reach 0
  wake.reach_m = constants.reach_m;
  wake.taper_m = std::min(constants.taper_m, constants.reach_m);
  const double rho = constants.air_density_kgpm3;
  wake.jet_coefficient = 2 * thrust_N / (rho * std::numbers::pi);
  const double v_i = InducedVelocity(thrust_N, rho, disk_area_m2);
  wake.max_u2 = 4 * v_i * v_i;
  return wake;
}
inline Wake MakeWake(const AeroParams& aero, const Eigen::Vector3d& origin_W, double thrust_N,
                     double disk_area_m2) {
  return MakeWake(WakeConstants::Of(aero), origin_W, thrust_N, disk_area_m2);
}

// The downward force on a disk or body of Cd A in a downward stream of u^2: 1/2 rho Cd A u^2.
inline double WakeForce(double air_density_kgpm3, double cda_m2, double u2) {
  return 0.5 * air_density_kgpm3 * cda_m2 * u2;
}

}  // namespace cfswarm
