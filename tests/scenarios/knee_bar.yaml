# A bar hanging at knee height (0.40-0.46 m): no sole touches it, yet any step under it hits the knees.
name: knee_bar
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.4, y: 0.0, yaw: 0.0}
obstacles:
  - {id: knee_bar, shape: box, size: [0.06, 3.0, 0.06], pose: {x: 1.2, y: 0.4, z: 0.43}}
