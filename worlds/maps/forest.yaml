# 20 pillars, 0.1 m in radius and 2.5 m tall, in a 6 m x 6 m area, at least 0.8 m apart (axis to
# axis). A swarm crosses it safely above 2.5 m.
# Build: cfswarm map build worlds/maps/forest.yaml -o worlds/maps/forest.bt
resolution: 0.05
forest:
  count: 20
  radius: 0.1
  height: 2.5
  area: {min: [-3, -3], max: [3, 3]}
  min_spacing: 0.8
  seed: 7
