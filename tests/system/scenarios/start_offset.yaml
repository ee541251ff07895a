# The robot does not stand where the planner and the controller were told (reach_start_offset.test tells them
# (0.15, -0.05, 0.1)): a 1.5 m walk on open floor that reaches its goal only if planning starts from the measured
# feet, as after a drift.
name: start_offset
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 1.5, y: 0.0, yaw: 0.0}
goal_tolerance: {xy: 0.10, yaw: 0.15}
time_limit: 60
