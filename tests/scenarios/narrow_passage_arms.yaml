# A wall with a 0.55 m slot: wide enough for the legs (soles span 0.33 m), too narrow for the arms (about 0.65 m).
# A 1.2 m door further along is the way through.
name: narrow_passage_arms
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 2.4, y: 0.0, yaw: 0.0}
obstacles:
  - {id: wall_a, shape: box, size: [0.1, 2.0, 1.6], pose: {x: 1.2, y: 1.275, z: 0.8}}
  - {id: wall_b, shape: box, size: [0.1, 1.2, 1.6], pose: {x: 1.2, y: -0.875, z: 0.8}}
  - {id: wall_c, shape: box, size: [0.1, 1.0, 1.6], pose: {x: 1.2, y: -3.175, z: 0.8}}
