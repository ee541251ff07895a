# Moving obstacles (issue 17): a 0.5 x 0.6 x 0.7 m crate crosses the path at 0.5 m/s, 1.8 m ahead of the start,
# reaching the straight line to the goal 6 s after the start, about when the walking robot would be there.
name: crossing_crate_0_5
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: crate
    shape: box
    size: [0.5, 0.6, 0.7]
    pose: {x: 1.8, y: 3.0, z: 0.35}
    trajectory:
      - {t: 0.000, x: 1.8, y: 3.0, z: 0.35}
      - {t: 12.000, x: 1.8, y: -3.0, z: 0.35}
