// The Crazyflie firmware's PID cascade (controller_pid.c, position_controller_pid.c,
// attitude_pid_controller.c, pid.c) written in SI. Position -> velocity reference and velocity ->
// world acceleration run at the position rate (firmware: 100 Hz), in the heading frame (world
// rotated by the estimated yaw); the acceleration becomes collective thrust (N) and roll/pitch
// references (rad). The attitude loop (500 Hz) turns angle errors into body-rate references, the
// rate loop (500 Hz) turns rate errors into angular accelerations, times the inertia the body
// torques. Thrust and torques go through Allocator to rotor speeds. Like pid.c, every PID
// integrates error * dt with its own loop's period, clamps that integral and clamps its output.
#pragma once

#include <Eigen/Geometry>

#include "vehicles/allocation.h"
#include "vehicles/controller.h"
#include "vehicles/crazyflie2_params.h"
#include "vehicles/param_schema.h"

namespace cfswarm {

// One PID of the cascade: out = kp e + ki I + kd de/dt, I = integral of e dt clamped to
// +-i_limit, out clamped to +-output_limit. Units: e in the loop's input unit (m, m/s, rad,
// rad/s), out in its output unit (m/s, m/s^2, rad/s, rad/s^2): kp in out/e, ki in out/(e s),
// kd in out s/e, i_limit in e s.
struct PidTerms {
  double kp = 0, ki = 0, kd = 0;
  double i_limit = 0;
  double output_limit = 0;
};

// Values and their derivation from the firmware's defaults: vehicles/controllers/pid.yaml.
struct PidGains {
  int position_rate_hz = 0;      // position and velocity loops
  int attitude_rate_hz = 0;      // angle -> body-rate reference
  int rate_rate_hz = 0;          // body rate -> torque
  PidTerms position_xy;          // heading-frame x, y: m -> m/s
  PidTerms position_z;           // world z: m -> m/s
  PidTerms velocity_xy;          // heading-frame x, y: m/s -> m/s^2
  PidTerms velocity_z;           // world z: m/s -> m/s^2
  double max_tilt_rad = 0;       // |roll|, |pitch| reference limit
  double min_thrust_N = 0;       // collective thrust floor of the velocity loop
  PidTerms attitude_roll_pitch;  // rad -> rad/s
  PidTerms attitude_yaw;         // rad (wrapped) -> rad/s
  PidTerms rate_roll_pitch;      // rad/s -> rad/s^2
  PidTerms rate_yaw;             // rad/s -> rad/s^2
};

// Every key is required; the values are in vehicles/controllers/pid.yaml.
const ParamSchema<PidGains>& PidGainsSchema();

class PidController final : public Controller {
 public:
  // Throws std::invalid_argument if a loop rate does not divide the physics rate.
  PidController(const PidGains& gains, const Crazyflie2Params& params, int physics_rate_hz);

  RotorSpeeds Update(const Setpoint& setpoint, const StateEstimate& estimate, Tick tick) override;
  std::span<const char* const> TelemetryNames() const override;
  void Telemetry(double* out) const override;
  bool Accepts(SetpointKind kind) const override;

  // The memory of one PID: its clamped integral and the last error (for the derivative).
  struct Axis {
    double integral = 0;    // error unit x s
    double prev_error = 0;  // valid once has_prev is set
    bool has_prev = false;
  };

  struct State {
    Axis pos_x, pos_y, pos_z;  // heading frame x, y; world z
    Axis vel_x, vel_y, vel_z;
    Axis att_roll, att_pitch, att_yaw;
    Axis rate_p, rate_q, rate_r;
    SetpointKind last_kind = SetpointKind::kIdle;
    // Velocity set-points command a yaw rate: the yaw they hold is integrated here.
    double yaw_hold_rad = 0;
    // Outputs of the slower loops, held until they run again.
    Eigen::Vector3d v_ref_W = Eigen::Vector3d::Zero();  // velocity reference, m/s
    Eigen::Vector3d a_cmd_W = Eigen::Vector3d::Zero();  // commanded acceleration, m/s^2
    Eigen::Vector3d rpy_ref = Eigen::Vector3d::Zero();  // roll, pitch, yaw references, rad
    double yaw_rate_ff_radps = 0;                       // yaw-rate feed-forward, rad/s
    Eigen::Vector3d w_ref_B = Eigen::Vector3d::Zero();  // body-rate reference, rad/s
    double thrust_N = 0;                                // collective thrust command
    Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();    // torque command, N m
    bool saturated = false;                             // the allocator reduced the request
    RotorSpeeds omega{};                                // rad/s
    bool armed = false;
  };
  const State& state() const { return state_; }

 private:
  void PositionLoop(const Setpoint& setpoint, const StateEstimate& estimate);
  void AttitudeLoop(const Setpoint& setpoint, const StateEstimate& estimate);
  void RateLoop(const StateEstimate& estimate);
  void OnKindChange(const Setpoint& setpoint, const StateEstimate& estimate);

  const PidGains gains_;
  const double mass_kg_;
  const Eigen::Vector3d inertia_kgm2_;
  const Allocator allocator_;
  const int position_divisor_, attitude_divisor_, rate_divisor_;
  const double position_dt_s_, attitude_dt_s_, rate_dt_s_;
  State state_;
};

}  // namespace cfswarm
