# The viewer's showcase: 100 Crazyflies in a 10 x 10 grid, 0.5 m apart. They take off one after
# another (0.05 s apart) to 1 m, each flies a small figure-eight (0.3 m x 0.2 m, 6 s period)
# twice, starting 0.05 s after its neighbour so that the grid ripples, and they land.
# `cfswarm run scenarios/swarm_100.yaml --view`, or --log swarm_100.csv and `cfswarm view`.
duration: 30.0
seed: 1
physics_rate: 1000
world: {gravity: [0, 0, -9.81], ground: true}
crash: {policy: motors_off}
log: {rate: 100}
swarms:
  - id_prefix: cf
    formation: {type: grid, count: 100, columns: 10, spacing: 0.5, origin: [-2.25, -2.25, 0.015]}
    stagger: 0.05
    template:
      profile: crazyflie2_forster
      controller: pid
      estimator: none
      setpoints:
        - {t: 1.0, action: takeoff, height: 1.0, duration: 2.5}
        - {t: 5.0, action: trajectory, figure_eight: {size: [0.3, 0.2], period: 6.0, loops: 2}}
        - {t: 20.0, action: land, duration: 3.0}
