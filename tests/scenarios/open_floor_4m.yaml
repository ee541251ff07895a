# Open floor, a straight 4 m walk: the from-scratch timing reference (target: median <= 100 ms).
name: open_floor_4m
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
