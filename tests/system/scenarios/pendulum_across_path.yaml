# Closed loop, a pendulum-like bar swinging across the path (issue 17): a 1.4 m bar hangs from a pivot 2.3 m above
# the straight line to the goal, 2 m ahead of the start, and swings across the path from 2 s after the start (0.9
# rad each way, 2 s there and back, its amplitude decaying by e every 6 s). At rest it hangs at torso height over
# the path: the robot must not walk into its swing, and at last walks round it.
name: pendulum_across_path
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: pendulum
    shape: box
    size: [0.08, 0.08, 1.4]
    pose: {x: 2.0, y: 0.0, z: 1.6}
    swing: {pivot: {x: 2.0, y: 0.0, z: 2.3}, amplitude: 0.9, period: 2.0, start: 2.0, damping: 6.0}
