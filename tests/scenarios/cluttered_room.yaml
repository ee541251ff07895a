# A 6 m x 5 m room with furniture-sized boxes, cylinders and a floor zone between start and goal.
# The way runs east along the south wall, then north along the east wall; the gaps on it are 1.3 m or more,
# because hrp2c's swept volumes, arms included, are about 1.05 m wide. The furniture between leaves only gaps
# narrower than that: a planner that sees only the feet (or a bounding box of the legs) takes them.
name: cluttered_room
robot: hrp2c
start: {x: 0.5, y: 0.5, yaw: 0.0}
goal:  {x: 5.2, y: 4.2, yaw: 0.8}
obstacles:
  - {id: wall_south, shape: box, size: [6.2, 0.1, 1.2], pose: {x: 3.0, y: -0.3, z: 0.6}}
  - {id: wall_north, shape: box, size: [6.2, 0.1, 1.2], pose: {x: 3.0, y: 5.0, z: 0.6}}
  - {id: wall_west,  shape: box, size: [0.1, 5.4, 1.2], pose: {x: -0.1, y: 2.35, z: 0.6}}
  - {id: wall_east,  shape: box, size: [0.1, 5.4, 1.2], pose: {x: 6.1, y: 2.35, z: 0.6}}
  - {id: table,      shape: box, size: [1.2, 0.8, 0.75], pose: {x: 2.0, y: 1.9, z: 0.375}}
  - {id: shelf,      shape: box, size: [0.4, 1.6, 1.8], pose: {x: 3.4, y: 3.6, z: 0.9}}
  - {id: crate_1,    shape: box, size: [0.5, 0.5, 0.5], pose: {x: 1.0, y: 3.4, z: 0.25, yaw: 0.4}}
  - {id: crate_2,    shape: box, size: [0.6, 0.4, 0.4], pose: {x: 4.1, y: 1.9, z: 0.2, yaw: -0.3}}
  - {id: column_1,   shape: cylinder, size: [0.2, 2.0], pose: {x: 3.2, y: 1.45, z: 1.0}}
  - {id: column_2,   shape: cylinder, size: [0.15, 2.0], pose: {x: 4.1, y: 3.3, z: 1.0}}
  - {id: ball,       shape: sphere, size: [0.25], pose: {x: 2.4, y: 2.9, z: 0.25}}
  - {id: chair,      shape: box, size: [0.45, 0.45, 0.9], pose: {x: 2.9, y: 2.4, z: 0.45, yaw: 0.7}}
floor_zones:
  - {id: rug_wet, polygon: [[0.3, 1.5], [1.1, 1.5], [1.1, 2.3], [0.3, 2.3]]}
