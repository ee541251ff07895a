# An overhead beam at chest height (bottom 0.75 m): the legs could pass under it, the body cannot.
# The floor under it is free, so a footprint-only planner walks straight into it.
name: beam_too_low
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.6, y: 0.0, yaw: 0.0}
obstacles:
  - {id: beam, shape: box, size: [0.15, 3.0, 0.15], pose: {x: 1.3, y: 0.4, z: 0.825}}
