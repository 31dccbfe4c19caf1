# The viewer's tests: three drones take off to different heights, one turns; a box and a
# cylinder stand beside them. 5 s.
duration: 5.0
seed: 3
physics_rate: 1000
world:
  ground: true
  bounds: {min: [-3, -3, -0.1], max: [3, 3, 3]}
  obstacles:
    - {box: {center: [0.5, 1.2, 0.4], size: [0.6, 0.3, 0.8]}, name: crate}
    - {cylinder: {center: [-0.8, 0.8, 0.75], radius: 0.15, height: 1.5}, name: pole}
log: {rate: 100}
vehicles:
  - id: cf1
    spawn: [0, 0, 0.015]
    controller: pid
    setpoints: [{t: 0.5, pos: [0, 0, 1.0], duration: 2.0}]
  - id: cf2
    spawn: [0.5, 0, 0.015]
    controller: pid
    setpoints: [{t: 0.5, pos: [0.5, 0, 0.6], duration: 2.0, yaw: 0.8}]
  - id: cf3
    spawn: [1.0, 0, 0.015]
    controller: pid
    setpoints: [{t: 0.5, pos: [1.0, -0.3, 1.4], duration: 2.0}]
