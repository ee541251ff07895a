# The goal is inside a closed pen of 1.2 m walls: no plan exists; the planner must say so and never emit one.
name: unreachable_goal
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.5, y: 0.0, yaw: 0.0}
obstacles:
  - {id: pen_n, shape: box, size: [1.6, 0.1, 1.2], pose: {x: 2.5, y: 0.75, z: 0.6}}
  - {id: pen_s, shape: box, size: [1.6, 0.1, 1.2], pose: {x: 2.5, y: -0.75, z: 0.6}}
  - {id: pen_w, shape: box, size: [0.1, 1.6, 1.2], pose: {x: 1.75, y: 0.0, z: 0.6}}
  - {id: pen_e, shape: box, size: [0.1, 1.6, 1.2], pose: {x: 3.25, y: 0.0, z: 0.6}}
