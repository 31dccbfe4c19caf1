# Disturbance rejection while hovering: a 0.1 s push of 0.05 N in +x at t = 40 s, then a 0.05 s
# roll kick of 2e-4 N m at t = 60 s, and the recovery.
duration: 90.0
seed: 1
physics_rate: 1000
world: {gravity: [0, 0, -9.81], ground: true}
vehicles:
  - id: cf1
    profile: crazyflie2
    spawn: [0, 0, 0.015]
    controller: crazys
    estimator: none
    setpoints: [{t: 5.0, pos: [0, 0, 1], yaw: 0}]
    disturbances:
      - {t: 40.0, duration: 0.1, force: [0.05, 0, 0]}        # N, world frame
      - {t: 60.0, duration: 0.05, torque: [2.0e-4, 0, 0]}    # N m, body frame
