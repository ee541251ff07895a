# Open floor: the goal 2.5 m ahead moves 4 s after the start (mid-walk) to 1.5 m to the side, facing it.
name: goal_change
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.5, y: 0.0, yaw: 0.0}
time_limit: 90
goal_changes:
  - {t: 4.0, x: 1.5, y: -1.2, yaw: -1.57}
