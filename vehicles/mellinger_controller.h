// Geometric tracking control on SO(3) (Mellinger & Kumar, ICRA 2011) as the Crazyflie firmware's
// controller_mellinger.c implements it, written in SI: a desired force from the position and
// velocity errors with acceleration feed-forward and clamped integrals; the desired rotation from
// the force direction and the yaw; torques from the rotation error, the angular velocity error,
// its derivative and a clamped integral; collective thrust is the desired force along body z.
// One loop (firmware: 500 Hz); thrust and torques go through Allocator to rotor speeds, which are
// held between loop ticks.
#pragma once

#include <Eigen/Geometry>

#include "vehicles/allocation.h"
#include "vehicles/controller.h"
#include "vehicles/crazyflie2_params.h"
#include "vehicles/param_schema.h"

namespace cfswarm {

// Values and their derivation from the firmware's defaults: vehicles/controllers/mellinger.yaml.
struct MellingerGains {
  int rate_hz = 0;  // the one control loop; must divide the physics rate
  // Desired force F = m (a_d + g) + kp e_p + kd e_v + ki I_p, per axis (x, y share gains).
  double kp_xy = 0, kd_xy = 0, ki_xy = 0;  // N/m, N/(m/s), N/(m s)
  double kp_z = 0, kd_z = 0, ki_z = 0;     // N/m, N/(m/s), N/(m s)
  double i_range_xy_ms = 0;                // |I_p,x|, |I_p,y| limit, m s
  double i_range_z_ms = 0;                 // |I_p,z| limit, m s
  // Torque tau = -kR e_R - kw e_w - kd_omega d(e_w)/dt - ki I_R in the body frame, with
  // e_R = 1/2 vee(R_d^T R - R^T R_d) (rad for small errors), e_w = w_B - w_d,B (rad/s) and
  // I_R = int e_R dt.
  double kr_xy = 0, kw_xy = 0, ki_m_xy = 0;  // N m/rad, N m/(rad/s), N m/(rad s)
  double kd_omega_xy = 0;                 // on the rate of the roll/pitch rate error, N m s^2/rad
  double kr_z = 0, kw_z = 0, ki_m_z = 0;  // N m/rad, N m/(rad/s), N m/(rad s)
  double i_range_m_xy_rads = 0;           // |I_R,x|, |I_R,y| limit, rad s
  double i_range_m_z_rads = 0;            // |I_R,z| limit, rad s
  double max_torque_xy_Nm = 0;            // |tau_x|, |tau_y| limit (the firmware's +-32000)
  double max_torque_z_Nm = 0;             // |tau_z| limit
};

// Every key is required; the values are in vehicles/controllers/mellinger.yaml.
const ParamSchema<MellingerGains>& MellingerGainsSchema();

class MellingerController final : public Controller {
 public:
  // Throws std::invalid_argument if the loop rate does not divide the physics rate.
  MellingerController(const MellingerGains& gains, const Crazyflie2Params& params,
                      int physics_rate_hz);

  RotorSpeeds Update(const Setpoint& setpoint, const StateEstimate& estimate, Tick tick) override;
  std::span<const char* const> TelemetryNames() const override;
  void Telemetry(double* out) const override;
  bool Accepts(SetpointKind kind) const override;

  struct State {
    Eigen::Vector3d i_p_W = Eigen::Vector3d::Zero();  // integral of the position error, m s
    Eigen::Vector3d i_R = Eigen::Vector3d::Zero();    // integral of e_R, rad s
    // The last loop's angular velocity error, for its derivative (valid after the first loop).
    Eigen::Vector3d prev_e_w_B = Eigen::Vector3d::Zero();  // rad/s
    bool have_prev_e_w = false;
    // Velocity set-points command a yaw rate: the yaw they hold is integrated here.
    double yaw_hold_rad = 0;
    SetpointKind last_kind = SetpointKind::kIdle;
    // Outputs of the last loop, held until the next.
    Eigen::Vector3d rpy_des = Eigen::Vector3d::Zero();  // desired roll, pitch, yaw (ZYX), rad
    Eigen::Vector3d e_R = Eigen::Vector3d::Zero();      // rad
    double thrust_N = 0;                                // commanded collective thrust
    Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();    // commanded torque, N m
    bool saturated = false;                             // the allocator reduced the request
    RotorSpeeds omega{};                                // rad/s
    bool armed = false;
  };
  const State& state() const { return state_; }

 private:
  void Loop(const Setpoint& setpoint, const StateEstimate& estimate);

  const MellingerGains gains_;
  const double mass_kg_;
  const Allocator allocator_;
  const int divisor_;
  const double dt_s_;
  State state_;
};

}  // namespace cfswarm
