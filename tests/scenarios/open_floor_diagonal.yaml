# Open floor, a diagonal walk ending with a turn: forward steps, then turning on the spot.
name: open_floor_diagonal
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 3.0, y: 2.0, yaw: 1.57}
