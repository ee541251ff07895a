name: missing_mesh
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal: {x: 1.0, y: 0.0, yaw: 0.0}
obstacles:
  - id: chair
    shape: mesh
    file: meshes/no_such_chair.stl
    pose: {x: 2.0, y: 0.0, z: 0.0}
