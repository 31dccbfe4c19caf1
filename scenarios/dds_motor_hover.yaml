# Lockstep co-simulation with an external controller (the CrazyS paper's Simulink pattern): one
# Crazyflie whose rotor speeds come from outside over rt/cf1/cmd_motor_speeds, one command per
# 2 ms period answering the odometry of that period. Run
# `cfswarm run scenarios/dds_motor_hover.yaml --dds --lockstep`, then
# `cfswarm motor-controller --id cf1` in a second terminal (README "DDS interface").
duration: 10.0
seed: 1
physics_rate: 1000
world: {gravity: [0, 0, -9.81], ground: true}
dds:
  rate: 500               # the control period: 2 ms
  odom_rate: 500
  pose_rate: 100
  imu_rate: 500
vehicles:
  - id: cf1
    profile: crazyflie2
    spawn: [0, 0, 0.015]
    controller: pid       # used only if set-points come instead of rotor speeds
    estimator: none
