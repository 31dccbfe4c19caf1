# A swarm served over DDS for an external planner: 9 Crazyflies on a 3 x 3 grid, 0.6 m apart,
# with no scripted set-points: they wait on the ground for commands (rt/swarm/cmd or
# rt/<id>/cmd_*). Run `cfswarm run scenarios/dds_swarm.yaml --dds --realtime`, then
# `cfswarm planner` in a second terminal (README "DDS interface").
duration: 120.0
seed: 1
physics_rate: 1000
world: {gravity: [0, 0, -9.81], ground: true}
crash: {policy: motors_off}
log: {rate: 50}
dds:
  rate: 100               # rt/swarm/state and rt/clock, Hz
  drones: auto            # per-drone ROS 2 topics for all (up to 50 drones)
  command_timeout: 10     # s of simulated time without commands ...
  on_timeout: land        # ... and a flying drone lands
swarms:
  - id_prefix: cf
    formation: {type: grid, count: 9, columns: 3, spacing: 0.6, origin: [-0.6, -0.6, 0.015]}
    template:
      profile: crazyflie2_forster  # Förster's rotor constants: the pid and mellinger gains are the firmware's
      controller: mellinger
      estimator: none
