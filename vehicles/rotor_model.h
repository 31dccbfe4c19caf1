// The RotorS motor model (docs/model.md §3): per rotor, thrust C_T w^2 along body +z at the hub,
// rotor drag and rolling moment against the air velocity in the rotor plane, yaw reaction torque,
// and a first-order lag from the commanded to the actual rotor speed.
#pragma once

#include <Eigen/Geometry>
#include <array>

#include "vehicles/crazyflie2_params.h"

namespace cfswarm {

using RotorSpeeds = std::array<double, 4>;  // rad/s, rotor order of RotorLayout

// The total rotor wrench about the centre of gravity, body frame.
struct Wrench {
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();    // N
  Eigen::Vector3d tau_B = Eigen::Vector3d::Zero();  // N m
};

class RotorModel {
 public:
  // Without in-plane drag the rotors make no rotor drag (a profile with Foerster's drag,
  // docs/model.md §12.2, has it on the body instead).
  RotorModel(const Crazyflie2Params& params, double dt_s, bool in_plane_drag = true);

  // Forces from the current rotor speeds; v_air_B is the CoG velocity relative to the air and w_B
  // the body rate, both in the body frame (so each hub's air velocity is v_air_B + w_B x p_B).
  // Rotor i's thrust is C_T w^2 times thrust_gain[i] (the ground effect; 1 without).
  Wrench Forces(const RotorSpeeds& omega, const Eigen::Vector3d& v_air_B,
                const Eigen::Vector3d& w_B) const {
    return Forces(omega, v_air_B, w_B, {1.0, 1.0, 1.0, 1.0});
  }
  Wrench Forces(const RotorSpeeds& omega, const Eigen::Vector3d& v_air_B,
                const Eigen::Vector3d& w_B, const std::array<double, 4>& thrust_gain) const;
  // C_T w^2: one rotor's thrust out of ground effect.
  double Thrust(double omega) const { return Thrust(thrust_constant_, omega); }
  static double Thrust(double thrust_constant, double omega) {
    return thrust_constant * omega * omega;
  }
  double thrust_constant() const { return thrust_constant_; }

  // One lag step: omega <- alpha omega + (1 - alpha) u, alpha by the direction of the change.
  // The command is clamped to [0, max rotor speed].
  void Lag(const RotorSpeeds& command, RotorSpeeds* omega) const;

  double alpha_up() const { return alpha_up_; }
  double alpha_down() const { return alpha_down_; }
  const RotorLayout& layout() const { return layout_; }

 private:
  RotorLayout layout_;
  double thrust_constant_;
  double moment_constant_m_;
  double drag_coefficient_;
  double rolling_moment_coefficient_;
  double max_speed_radps_;
  double alpha_up_;
  double alpha_down_;
};

}  // namespace cfswarm
