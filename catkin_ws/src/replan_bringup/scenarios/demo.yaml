# The default demo: a 6 m walk, a bar to step over, a box that slides into the path, and a goal change.
name: demo_bar_sliding_box_goal_change
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 6.0, y: 0.0, yaw: 0.0}
goal_tolerance: {xy: 0.10, yaw: 0.15}
time_limit: 150
obstacles:
  - id: bar                          # 5 cm bar across the room: stepping over is far shorter than going round
    shape: box
    size: [0.05, 4.0, 0.05]
    pose: {x: 1.6, y: 0.0, z: 0.025}
  - id: sliding_box                  # slides into the straight path while the robot walks
    shape: box
    size: [0.4, 0.4, 0.6]
    pose: {x: 3.6, y: 1.4, z: 0.3}
    trajectory:
      - {t: 8.0, x: 3.6, y: 1.4, z: 0.3}
      - {t: 12.0, x: 3.6, y: 0.0, z: 0.3}
  - id: pillar
    shape: cylinder
    size: [0.15, 1.8]
    pose: {x: 5.0, y: -0.9, z: 0.9}
floor_zones:
  - id: wet_floor
    polygon: [[2.4, -1.2], [2.8, -1.2], [2.8, -0.3], [2.4, -0.3]]
goal_changes:
  - {t: 30.0, x: 6.0, y: 1.2, yaw: 1.57}
