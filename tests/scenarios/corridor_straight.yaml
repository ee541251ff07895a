# A 1.2 m wide, 5 m long corridor between 1.5 m walls.
name: corridor_straight
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.5, y: 0.0, yaw: 0.0}
obstacles:
  - {id: wall_left,  shape: box, size: [5.6, 0.1, 1.5], pose: {x: 2.3, y: 0.65, z: 0.75}}
  - {id: wall_right, shape: box, size: [5.6, 0.1, 1.5], pose: {x: 2.3, y: -0.65, z: 0.75}}
  - {id: wall_back,  shape: box, size: [0.1, 1.4, 1.5], pose: {x: -0.55, y: 0.0, z: 0.75}}
