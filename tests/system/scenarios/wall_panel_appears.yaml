# Closed loop, something stops in front of the walking robot (issue 13): a 1.6 m wide, 1.5 m tall wall panel is
# lowered across the path about 1 m ahead of the walking robot (from above its head to the floor in 0.2 s). The way
# round is on either side; the robot must take it at once and reach the goal.
name: wall_panel_appears
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: panel
    shape: box
    size: [0.1, 1.6, 1.5]
    pose: {x: 2.0, y: 0.0, z: 3.5}
    trajectory:
      - {t: 3.8, x: 2.0, y: 0.0, z: 3.5}
      - {t: 4.0, x: 2.0, y: 0.0, z: 0.75}
