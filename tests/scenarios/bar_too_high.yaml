# A 40 cm barrier, too high to step over, across the middle of the room: the way is round its end.
# A footprint-only planner steps "over" it (both soles land clear of it) and the shins hit it.
name: bar_too_high
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.4, y: 0.0, yaw: 0.0}
obstacles:
  - {id: barrier, shape: box, size: [0.05, 3.0, 0.40], pose: {x: 1.2, y: 0.3, z: 0.20}}
