name: bad_value
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal: {x: 1.0, y: 0.0, yaw: 0.0}
time_limit: -5
