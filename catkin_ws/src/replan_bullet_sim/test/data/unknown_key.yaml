name: unknown_key
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal: {x: 1.0, y: 0.0, yaw: 0.0}
obstacles:
  - id: box
    shape: box
    size: [0.2, 0.2, 0.2]
    colour: red
    pose: {x: 1.0, y: 1.0, z: 0.1}
