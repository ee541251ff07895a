# A short walk for the replay, rviz and across-machines tests: two boxes beside the path and a goal change that
# makes the planner splice a new trajectory into the one being walked.
name: replay_short
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 1.6, y: 0.0, yaw: 0.0}
time_limit: 40
obstacles:
  - {id: box, shape: box, size: [0.3, 0.3, 0.6], pose: {x: 1.0, y: 0.5, z: 0.3}}
  - {id: crate, shape: box, size: [0.4, 0.3, 0.2], pose: {x: 0.6, y: -0.5, z: 0.1, yaw: 0.3}}
goal_changes:
  - {t: 4.0, x: 1.6, y: -0.3, yaw: 0.0}
