# Closed loop, something stops in front of the walking robot (issue 13): a 0.5 x 0.6 x 0.7 m crate slides in from
# the left across the path at 1.8 m/s and stops on the straight line to the goal, beyond the committed steps: its face
# about 0.8 m ahead of the walking robot's feet centre. The robot, stopped or not, must find the way round at once.
name: crate_stops_ahead
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: crate
    shape: box
    size: [0.5, 0.6, 0.7]
    pose: {x: 2.05, y: 1.8, z: 0.35}
    trajectory:
      - {t: 4.0, x: 2.05, y: 1.8, z: 0.35}
      - {t: 5.0, x: 2.05, y: 0.0, z: 0.35}
