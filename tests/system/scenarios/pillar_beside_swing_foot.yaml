# Closed loop, something stops in front of the walking robot (issue 13): a pillar (radius 0.1 m, 1 m tall) is dropped
# just left of the straight line to the goal, about 0.6 m ahead of the walking robot, where its left foot would land
# within the next steps. The robot must step round it (shorter or sideways landings) and reach the goal.
name: pillar_beside_swing_foot
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: pillar
    shape: cylinder
    size: [0.1, 1.0]
    pose: {x: 1.6, y: 0.2, z: 3.0}
    trajectory:
      - {t: 4.3, x: 1.6, y: 0.2, z: 3.0}
      - {t: 4.5, x: 1.6, y: 0.2, z: 0.5}
