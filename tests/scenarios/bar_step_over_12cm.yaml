# A 12 cm bar across a 1.6 m corridor: the only way is to step over it with a high enough swing apex.
name: bar_step_over_12cm
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.3, y: 0.0, yaw: 0.0}
obstacles:
  - {id: bar, shape: box, size: [0.05, 1.7, 0.12], pose: {x: 1.2, y: 0.0, z: 0.06}}
  - {id: wall_left,  shape: box, size: [3.6, 0.1, 1.5], pose: {x: 1.2, y: 0.85, z: 0.75}}
  - {id: wall_right, shape: box, size: [3.6, 0.1, 1.5], pose: {x: 1.2, y: -0.85, z: 0.75}}
  - {id: wall_back,  shape: box, size: [0.1, 1.6, 1.5], pose: {x: -0.55, y: 0.0, z: 0.75}}
  - {id: wall_front, shape: box, size: [0.1, 1.6, 1.5], pose: {x: 2.95, y: 0.0, z: 0.75}}
