# A 4 m x 4 m room with 2 m walls, 0.1 m thick, and a 1.2 m x 0.8 m window in the +x wall
# (from y = -0.6 to 0.6 m, z = 0.8 to 1.6 m). The walls stand outside the floor, so the free
# inside is x, y in [-2, 2] m.
# Build: cfswarm map build worlds/maps/room_window.yaml -o worlds/maps/room_window.bt
resolution: 0.05
room:
  size: [4, 4]
  wall_height: 2.0
  wall_thickness: 0.1
  window: {wall: +x, offset: 0, bottom: 0.8, width: 1.2, height: 0.8}
