# The Mellinger controller (vehicles/mellinger_controller.h), gains in SI, derived from the defaults
# of the Crazyflie firmware's controller_mellinger.c (Hoenig & Preiss; unchanged since 2018).
#
# Conversions. The firmware's desired force is already in N and its mass CF_MASS = 0.027 kg is
# ours, so the position gains carry over as they are. Its torque commands are int16 "PWM" deltas
# for the legacy mixer (power_distribution_quadrotor.c: motor = T -+ roll/2 -+ pitch/2 -+ yaw),
# and its thrust-to-PWM factor massThrust = 132000 PWM per N of collective thrust gives each motor
#   k = 1 / (4 * 132000) = 1.89394e-6 N per PWM.
# With the rotors at |x| = |y| = a = 0.046/sqrt(2) = 0.0325269 m and THRUST2TORQUE = 0.005964552 m
# (the firmware's, Foerster's identified yaw torque per thrust):
#   roll/pitch:  1 unit = 2 a k         = 1.23208e-7 N m
#   yaw:         1 unit = 4 * 0.005964552 k = 4.51860e-8 N m
# The firmware's rotation error is vee(R_d^T R - R^T R_d), without the 1/2 (its "fast version"
# evaluates to 2 sin(angle)): so its kR and ki_m act on twice our e_R, which doubles them here and
# halves its integral limits.
rate: 500               # Hz; firmware ATTITUDE_RATE (the whole controller runs at this rate)
position:               # F_des = m (a_d + g) + kp e_p + kd e_v + ki int(e_p)
  kp_xy: 0.4            # N/m           firmware kp_xy 0.4 (N/m; per kg: 14.8 /s^2)
  kd_xy: 0.2            # N/(m/s)       firmware kd_xy 0.2 (7.4 /s: omega_n 3.85 rad/s, zeta 0.96)
  ki_xy: 0.05           # N/(m s)       firmware ki_xy 0.05
  i_range_xy: 0.2       # m s           RETUNED from firmware i_range_xy 2.0, see below
  kp_z: 1.25            # N/m           firmware kp_z 1.25 (46.3 /s^2)
  kd_z: 0.4             # N/(m/s)       firmware kd_z 0.4 (14.8 /s: omega_n 6.8 rad/s, zeta 1.09)
  ki_z: 0.05            # N/(m s)       firmware ki_z 0.05
  i_range_z: 0.15       # m s           RETUNED from firmware i_range_z 0.4, see below
  # Why the integral limits are smaller than the firmware's: the firmware only ever sees smooth
  # trajectories (its high-level commander), so its integrals stay small. A set-point step winds
  # them up (a 1 m step in x integrates ~0.5 m s), and with time constants kp/ki of 8 s (xy) and
  # 25 s (z) they then decay slowly: with the firmware's limits the x step was still 3.8 cm off
  # after 6 s (within 5 cm only after 3.96 s) and the step take-off hovered 1.3 cm high after
  # 4-10 s. These limits still give ki i_range = 0.01 N sideways (the weight's share at 2.2 deg
  # of tilt) and 0.0075 N up (2.8 % of the weight): x step within 5 cm after 1.3 s, hover 5.5 mm.
attitude:               # roll and pitch: tau = -kr e_R - kw e_w - kd_omega d(e_w)/dt - ki int(e_R)
  kr_xy: 0.01724912     # N m/rad       firmware kR_xy 70000 * 2 * 1.23208e-7
  kw_xy: 0.00246416     # N m/(rad/s)   firmware kw_xy 20000 * 1.23208e-7
  ki_xy: 0.0            # N m/(rad s)   firmware ki_m_xy 0
  kd_omega_xy: 2.46416e-5  # N m s^2/rad  firmware kd_omega_rp 200 * 1.23208e-7 (1.5 J_x of
                        #               virtual inertia: with it the slow attitude pole is ~8 rad/s)
  i_range_xy: 0.5       # rad s         firmware i_range_m_xy 1.0 / 2
  max_torque_xy: 0.003942656  # N m     firmware clamp 32000 * 1.23208e-7
yaw:
  kr: 0.00542232        # N m/rad       firmware kR_z 60000 * 2 * 4.51860e-8 (185 /s^2 on J_z)
  kw: 0.000542232       # N m/(rad/s)   firmware kw_z 12000 * 4.51860e-8 (omega_n 13.6, zeta 0.68)
  ki: 4.5186e-5         # N m/(rad s)   firmware ki_m_z 500 * 2 * 4.51860e-8
  i_range: 750          # rad s         firmware i_range_m_z 1500 / 2 (in effect no limit)
  max_torque: 0.001445952  # N m        firmware clamp 32000 * 4.51860e-8
