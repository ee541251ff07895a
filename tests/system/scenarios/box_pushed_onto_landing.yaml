# Closed loop, a box pushed into the committed landing (issue 17): on the straight walk to the goal, as the robot
# lifts its right foot for its fifth step (about 4.2 s after the start, landing at x = 1.24 m), a low box (0.3 x 0.3
# x 0.12 m) pushed in from the left at 1.9 m/s stops on the landing of the next step, the left foot's at x = 1.48 m:
# a committed step, whose lift-off (about 5.0 s) is 0.75 s ahead. The box is seen moving on across the path (at a
# constant speed it would have passed before that step), then stopping on the landing. The robot must not step onto
# it: the step is changed (a stop, a new way round) and the robot walks round the box. Low: with a 0.3 m tall box
# there, the swept volumes refused the stop's closing step and every step from the stance next to it (by hand, two
# trials), and the robot took the step onto it.
name: box_pushed_onto_landing
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 90
obstacles:
  - id: box
    shape: box
    size: [0.3, 0.3, 0.12]
    pose: {x: 1.62, y: 0.91, z: 0.06}
    trajectory:
      - {t: 3.85, x: 1.62, y: 0.91, z: 0.06}
      - {t: 4.25, x: 1.62, y: 0.16, z: 0.06}
