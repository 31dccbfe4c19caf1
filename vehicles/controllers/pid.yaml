# The Crazyflie firmware's PID cascade in SI (vehicles/pid_controller.h), gains converted from the
# firmware's defaults (platform_defaults_cf2.h, position_controller_pid.c,
# attitude_pid_controller.c, pid.c).
#
# Conversions, for the crazyflie2_forster profile (m = 0.027 kg, arm |x| = |y| = 0.0325269 m,
# J = (1.657171e-5, 1.657171e-5, 2.9261652e-5) kg m^2, C_M = 0.004459273 m):
# - Angles: 1 deg = pi/180 rad. A gain from an angle to a rate (1/s) is the same number in deg and
#   rad; a gain whose input alone is an angle or a rate is multiplied by 180/pi.
# - Thrust: the firmware's motor command ("PWM", 0..65535) with thrustBase 36000 at hover, rotor
#   speed proportional to the command and thrust to speed squared (the rotor model here), so
#   around hover one motor gives dF/dPWM = 2 (m g / 4) / 36000 = 3.679e-6 N, and the collective
#   command gives 4 x that / m = 2 g / 36000 = 5.45e-4 m/s^2 per unit.
# - Roll and pitch commands: the mixer adds +-u/2 to each motor, so the torque is
#   4 (u/2) 3.679e-6 N x 0.0325269 m = 2.393e-7 N m per unit, an angular acceleration of
#   2.393e-7 / J_x = 0.014441 rad/s^2 per unit.
# - Yaw command: +-u on each motor, torque 4 u 3.679e-6 N x C_M = 6.562e-8 N m per unit, i.e.
#   6.562e-8 / J_z = 0.0022425 rad/s^2 per unit.
# - Velocity to tilt (deg per m/s) becomes velocity to acceleration by a = g tan(tilt) ~ g tilt:
#   x pi/180 x 9.81 = x 0.171217.
# - Integrator limits (pid.c clamps the integral of the error, not its output): deg s -> rad s
#   for angles, deg -> rad for rates.
#   The firmware leaves the position and velocity integrals unclamped (5000); here they are
#   limited to what the integral should ever need to add.
# Retuned, with the reason: position.z.ki, see there. Every other value is the firmware's.
rates:
  position: 100      # Hz, POSITION_RATE (position and velocity loops)
  attitude: 500      # Hz, ATTITUDE_RATE
  rate: 500          # Hz, the rate loop runs with the attitude loop
position:            # m -> m/s (PID_POS_*)
  xy:
    kp: 2.0          # 2.0 (m/s)/m
    ki: 0.0          # 0.0
    kd: 0.0          # 0.0
    i_limit: 1.0     # firmware 5000 (no limit); unused with ki = 0
    output_limit: 1.1  # xyVelMax 1.0 m/s x velMaxOverhead 1.10
  z:
    kp: 2.0          # 2.0
    # Retuned from the firmware's 0.5 to 0: during a 1 m take-off from a position set-point the
    # integral winds up to ~0.7 m s (the climb is velocity-limited), overshoots by 11 cm and
    # needs 5.6 s to settle within 5 cm (target: 3 s); with its limit cut to 0.02 m s it meets the
    # targets but can add only 0.01 m/s. The velocity loop's integral already removes the
    # steady error from weight or thrust mismatch.
    ki: 0.0          # firmware 0.5
    kd: 0.0          # 0.0
    i_limit: 1.0     # firmware 5000 (no limit); unused with ki = 0
    output_limit: 1.1  # max(zVelMax 1.0, 0.5) m/s x 1.10
velocity:            # m/s -> m/s^2 (PID_VEL_*)
  xy:
    kp: 4.2804       # 25 deg/(m/s) x 0.171217
    ki: 0.17122      # 1 deg/m x 0.171217
    kd: 0.0          # 0.0
    i_limit: 5.84    # firmware 5000 (no limit); here the integral adds at most 1 m/s^2 (6 deg)
    output_limit: 3.9635  # rpLimit 20 deg x rpLimitOverhead 1.10 = 22 deg: 9.81 tan(22 deg)
  z:
    kp: 13.625       # 25 x thrustScale 1000 = 25000 PWM/(m/s) x 5.45e-4
    ki: 8.175        # 15 x 1000 = 15000 PWM/m x 5.45e-4
    kd: 0.0          # 0.0
    i_limit: 0.367   # firmware 5000 (no limit); here the integral adds at most 3 m/s^2
    output_limit: 17.858  # UINT16_MAX / 2 = 32767.5 PWM x 5.45e-4
  max_tilt: 0.349066  # rpLimit 20 deg
  min_thrust: 0.08175 # thrustMin 20000 PWM: m g (20000 / 36000)^2 N
attitude:            # rad -> rad/s (PID_ROLL_*, PID_PITCH_*, PID_YAW_*)
  roll_pitch:
    kp: 6.0          # 6.0 (deg/s)/deg
    ki: 3.0          # 3.0
    kd: 0.0          # 0.0
    i_limit: 0.349066  # 20 deg s
    output_limit: 34.9066  # firmware: none; here the gyro's range, 2000 deg/s
  yaw:
    kp: 6.0          # 6.0
    ki: 1.0          # 1.0
    kd: 0.35         # 0.35 s
    i_limit: 6.283185  # 360 deg s
    output_limit: 34.9066  # as roll and pitch
rate:                # rad/s -> rad/s^2, times J = body torque (PID_*_RATE_*)
  roll_pitch:
    kp: 206.856      # 250 units/(deg/s) x 180/pi x 0.014441
    ki: 413.712      # 500 units/deg x 180/pi x 0.014441
    kd: 2.06856      # 2.5 units/(deg/s^2) x 180/pi x 0.014441
    i_limit: 0.581195  # 33.3 deg
    output_limit: 473.198  # int16 saturation, 32767 units x 0.014441
  yaw:
    kp: 15.418       # 120 units/(deg/s) x 180/pi x 0.0022425
    ki: 2.14568      # 16.7 units/deg x 180/pi x 0.0022425
    kd: 0.0          # 0.0
    i_limit: 2.909464  # 166.7 deg
    output_limit: 73.479  # 32767 units x 0.0022425
