# An L-shaped corridor, 1.2 m wide: 3 m ahead, then 2.5 m to the left.
name: corridor_turn
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 3.0, y: 2.5, yaw: 1.57}
obstacles:
  - {id: outer_right, shape: box, size: [4.2, 0.1, 1.5], pose: {x: 1.55, y: -0.65, z: 0.75}}
  - {id: outer_far,   shape: box, size: [0.1, 4.0, 1.5], pose: {x: 3.65, y: 1.3, z: 0.75}}
  - {id: inner_left,  shape: box, size: [3.0, 0.1, 1.5], pose: {x: 0.95, y: 0.65, z: 0.75}}
  - {id: inner_up,    shape: box, size: [0.1, 2.7, 1.5], pose: {x: 2.4, y: 2.0, z: 0.75}}
  - {id: back,        shape: box, size: [0.1, 1.4, 1.5], pose: {x: -0.55, y: 0.0, z: 0.75}}
