# A 4 m x 4 m room with 2 m walls and a window (1.2 m wide, 0.8 m tall, 0.8 m above the floor)
# in its +x wall (worlds/maps/room_window.bt, from worlds/maps/room_window.yaml).
bounds: {min: [-6, -6, -0.1], max: [6, 6, 4]}
obstacles:
  - {octomap: room_window, name: room}
