# A forest: 20 pillars of 0.1 m radius, 2.5 m tall, in a 6 m x 6 m area (worlds/maps/forest.bt,
# built by `cfswarm map build worlds/maps/forest.yaml -o worlds/maps/forest.bt`).
bounds: {min: [-8, -8, -0.1], max: [8, 8, 6]}
obstacles:
  - {octomap: forest, name: forest}
