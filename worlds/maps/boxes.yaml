# 15 boxes standing on the floor, 0.2 to 0.6 m wide and 0.2 to 1.2 m tall, in a 6 m x 6 m area.
# Build: cfswarm map build worlds/maps/boxes.yaml -o worlds/maps/boxes.bt
resolution: 0.05
random_boxes:
  count: 15
  size_min: [0.2, 0.2, 0.2]
  size_max: [0.6, 0.6, 1.2]
  area: {min: [-3, -3, 0], max: [3, 3, 2]}
  on_ground: true
  seed: 3
