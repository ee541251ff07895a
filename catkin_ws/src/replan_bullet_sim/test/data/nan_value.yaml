name: nan_value
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal: {x: .nan, y: 0.0, yaw: 0.0}
