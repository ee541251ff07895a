# Closed loop, something stops in front of the walking robot (issue 13): a pillar (radius 0.1 m, 1 m tall) is dropped
# beside the left foot's track on the straight line to the goal (its edge 0.28 m left of that line), about 0.6 m
# ahead of the walking robot, by the next steps' landings. The robot must step round it and reach the goal.
# Not a system test yet: it reached the goal in two runs and fell in a third (8 contacts, CI emulation of 19:14 UTC).
name: pillar_beside_swing_foot
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: pillar
    shape: cylinder
    size: [0.1, 1.0]
    pose: {x: 1.6, y: 0.38, z: 3.0}
    trajectory:
      - {t: 4.3, x: 1.6, y: 0.38, z: 3.0}
      - {t: 4.5, x: 1.6, y: 0.38, z: 0.5}
