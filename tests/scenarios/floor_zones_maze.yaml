# Wet-floor zones that the soles must not touch: a slalom between three of them.
name: floor_zones_maze
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 3.6, y: 0.0, yaw: 0.0}
floor_zones:
  - {id: wet_1, polygon: [[0.8, -1.5], [1.2, -1.5], [1.2, 0.4], [0.8, 0.4]]}
  - {id: wet_2, polygon: [[1.8, -0.4], [2.2, -0.4], [2.2, 1.5], [1.8, 1.5]]}
  - {id: wet_3, polygon: [[2.8, -1.5], [3.1, -1.5], [3.1, 0.4], [2.8, 0.4]]}
