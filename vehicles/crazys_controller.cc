#include "vehicles/crazys_controller.h"

#include <algorithm>
#include <cmath>

#include "engine/rotation.h"

namespace cfswarm {
namespace {

// Anti-windup by conditional integration: the integrator moves only if the output is inside its
// limits, or if the move takes the output back toward them.
void IntegrateClamped(double* integrator, double increment, double unclamped_output, double lo,
                      double hi) {
  const bool high = unclamped_output > hi && increment > 0;
  const bool low = unclamped_output < lo && increment < 0;
  if (!high && !low) *integrator += increment;
}

}  // namespace

std::array<double, 4> MixPwm(double thrust_pwm, double delta_roll, double delta_pitch,
                             double delta_yaw) {
  return {thrust_pwm - delta_pitch / 2 - delta_roll / 2 - delta_yaw,
          thrust_pwm + delta_pitch / 2 - delta_roll / 2 + delta_yaw,
          thrust_pwm + delta_pitch / 2 + delta_roll / 2 - delta_yaw,
          thrust_pwm - delta_pitch / 2 + delta_roll / 2 + delta_yaw};
}

double PwmToSpeed(const CrazySGains& gains, double pwm) {
  return std::clamp(gains.pwm_slope_radps * pwm + gains.pwm_offset_radps, 0.0,
                    gains.pwm_max_speed_radps);
}

CrazySController::CrazySController(const CrazySGains& gains, int physics_rate_hz)
    : gains_(gains),
      position_divisor_(
          Schedule::Divisor("crazys.position", gains.position_rate_hz, physics_rate_hz)),
      attitude_divisor_(
          Schedule::Divisor("crazys.attitude", gains.attitude_rate_hz, physics_rate_hz)),
      rate_divisor_(Schedule::Divisor("crazys.rate", gains.rate_rate_hz, physics_rate_hz)),
      position_dt_s_(1.0 / gains.position_rate_hz),
      attitude_dt_s_(1.0 / gains.attitude_rate_hz),
      rate_dt_s_(1.0 / gains.rate_rate_hz) {}

void CrazySController::PositionLoop(const Setpoint& setpoint, const StateEstimate& estimate) {
  State& s = state_;
  // Altitude.
  const double e_z = setpoint.p_W.z() - estimate.p_W.z();
  const double z_dot = estimate.v_W.z();
  const double i_z_step = gains_.ki_z * e_z * position_dt_s_;
  const double delta_unclamped = gains_.kp_z * e_z + s.i_z + i_z_step - gains_.kd_z * z_dot;
  IntegrateClamped(&s.i_z, i_z_step, delta_unclamped, gains_.delta_pwm_min, gains_.delta_pwm_max);
  const double delta = std::clamp(gains_.kp_z * e_z + s.i_z - gains_.kd_z * z_dot,
                                  gains_.delta_pwm_min, gains_.delta_pwm_max);
  s.thrust_pwm = gains_.hover_pwm + delta;

  // Horizontal, eqs. (7a)-(7b): position errors rotated by yaw are the body velocity set-points.
  const double yaw = estimate.rpy.z();
  const double cos_yaw = std::cos(yaw), sin_yaw = std::sin(yaw);
  const double dx = setpoint.p_W.x() - estimate.p_W.x();
  const double dy = setpoint.p_W.y() - estimate.p_W.y();
  const double x_e = dx * cos_yaw + dy * sin_yaw;
  const double y_e = dy * cos_yaw - dx * sin_yaw;
  const Eigen::Vector3d v_B = estimate.q_WB.conjugate() * estimate.v_W;
  const double ex = x_e - v_B.x();
  const double ey = y_e - v_B.y();
  const double lim = gains_.max_tilt_rad;

  const double i_pitch_step = gains_.ki_pitch * ex * position_dt_s_;
  IntegrateClamped(&s.i_pitch, i_pitch_step, gains_.kp_pitch * ex + s.i_pitch + i_pitch_step, -lim,
                   lim);
  s.pitch_cmd = std::clamp(gains_.kp_pitch * ex + s.i_pitch, -lim, lim);

  const double i_roll_step = gains_.ki_roll * ey * position_dt_s_;
  IntegrateClamped(&s.i_roll, i_roll_step, gains_.kp_roll * ey + s.i_roll + i_roll_step, -lim, lim);
  s.roll_cmd = std::clamp(gains_.kp_roll * ey + s.i_roll, -lim, lim);

  // Yaw: the error is wrapped (CrazyS does not wrap it).
  s.yaw_rate_cmd = std::clamp(gains_.kp_yaw * WrapPi(setpoint.yaw_rad - yaw),
                              -gains_.max_yaw_rate_radps, gains_.max_yaw_rate_radps);
}

void CrazySController::AttitudeLoop(const StateEstimate& estimate) {
  State& s = state_;
  const double e_roll = s.roll_cmd - estimate.rpy.x();
  const double e_pitch = s.pitch_cmd - estimate.rpy.y();
  s.i_p += gains_.ki_p * e_roll * attitude_dt_s_;
  s.i_q += gains_.ki_q * e_pitch * attitude_dt_s_;
  s.p_cmd = gains_.kp_p * e_roll + s.i_p;
  s.q_cmd = gains_.kp_q * e_pitch + s.i_q;
}

void CrazySController::RateLoop(const StateEstimate& estimate) {
  State& s = state_;
  s.delta_roll = gains_.rate_gain_roll * (s.p_cmd - estimate.w_B.x());
  s.delta_pitch = gains_.rate_gain_pitch * (s.q_cmd - estimate.w_B.y());
  const double e_r = s.yaw_rate_cmd - estimate.w_B.z();
  s.i_yaw_rate += gains_.ki_yaw_rate * e_r * rate_dt_s_;
  s.delta_yaw = gains_.rate_gain_yaw * e_r + s.i_yaw_rate;
}

RotorSpeeds CrazySController::Update(const Setpoint& setpoint, const StateEstimate& estimate,
                                     Tick tick) {
  // Before the first set-point, and on an idle set-point, the motors are off and nothing
  // integrates.
  if (setpoint.kind != SetpointKind::kPosition) {
    state_ = State{};
    return {0.0, 0.0, 0.0, 0.0};
  }
  // On the tick that arms the controller every loop runs once, so no loop starts from zero output.
  const bool arming = !state_.armed;
  state_.armed = true;
  if (arming || tick % position_divisor_ == 0) PositionLoop(setpoint, estimate);
  if (arming || tick % attitude_divisor_ == 0) AttitudeLoop(estimate);
  if (arming || tick % rate_divisor_ == 0) RateLoop(estimate);

  const auto pwm =
      MixPwm(state_.thrust_pwm, state_.delta_roll, state_.delta_pitch, state_.delta_yaw);
  return {PwmToSpeed(gains_, pwm[0]), PwmToSpeed(gains_, pwm[1]), PwmToSpeed(gains_, pwm[2]),
          PwmToSpeed(gains_, pwm[3])};
}

std::span<const char* const> CrazySController::TelemetryNames() const {
  static constexpr const char* kNames[] = {"roll_cmd", "pitch_cmd", "yawrate_cmd", "thrust_cmd"};
  return kNames;
}

void CrazySController::Telemetry(double* out) const {
  out[0] = state_.roll_cmd;
  out[1] = state_.pitch_cmd;
  out[2] = state_.yaw_rate_cmd;
  out[3] = state_.thrust_pwm;
}

}  // namespace cfswarm
