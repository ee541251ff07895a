# The goal is 1.5 m behind the robot, facing back: it must turn round (or walk backwards) first.
name: goal_behind
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: -1.5, y: 0.0, yaw: 3.14159}
obstacles:
  - {id: crate, shape: box, size: [0.4, 0.6, 0.5], pose: {x: -0.8, y: 0.0, z: 0.25}}
