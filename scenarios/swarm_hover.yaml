# The main job: 25 Crazyflies in a 5 x 5 grid, 0.5 m apart. They take off one after another
# (0.2 s apart), hover 1 m above their spawn points, and land (descend, then motors off).
duration: 90.0
seed: 1
physics_rate: 1000
world: {gravity: [0, 0, -9.81], ground: true}
crash: {policy: motors_off}
log: {rate: 50}
swarms:
  - id_prefix: cf
    formation: {type: grid, count: 25, columns: 5, spacing: 0.5, origin: [-1.0, -1.0, 0.015]}
    stagger: 0.2          # s between take-offs, in formation order
    template:
      profile: crazyflie2
      controller: crazys
      estimator: none     # ideal odometry, like the paper's hover example
      setpoints:          # rel: x, y from each spawn point, z absolute
        - {t: 2.0, rel: [0, 0, 1.0], yaw: 0}
        - {t: 65.0, action: land, speed: 0.15}
