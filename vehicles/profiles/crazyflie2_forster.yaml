# Crazyflie 2.0 with Foerster's identified rotor constants (CrazyS crazyflie2_forster.xacro).
# Everything else as in crazyflie2. The realistic choice for agile flight: crazyflie2's C_D is the
# value of a 1.5 kg hexacopter and makes sideways flight very slow (CrazyS issue #56).
base: crazyflie2
thrust_constant: 1.71465181e-8       # N/(rad/s)^2
moment_constant: 0.004459273         # m
max_rotor_speed: 3052                # rad/s
rotor_drag_coefficient: 1.066428e-6  # N/((rad/s)(m/s))
rolling_moment_coefficient: 0.0
