# The simulator alone: the robot stands, one scripted box moves, motion capture and contacts are published.
name: sim_standing
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal: {x: 1.0, y: 0.0, yaw: 0.0}     # not walked to: the run lasts until the time limit
time_limit: 30
obstacles:
  - id: box
    shape: box
    size: [0.3, 0.3, 0.3]
    pose: {x: 1.5, y: 1.0, z: 0.15}
    trajectory:
      - {t: 0.0, x: 1.5, y: 1.0, z: 0.15}
      - {t: 5.0, x: 1.5, y: -1.0, z: 0.15}
  - id: ball
    shape: sphere
    size: [0.1]
    pose: {x: 2.0, y: 0.0, z: 0.5}
floor_zones:
  - id: wet
    polygon: [[0.5, -0.3], [0.8, -0.3], [0.8, 0.3], [0.5, 0.3]]
