# A box in the way of a 4 m walk that only the head's depth camera sees: no motion capture. The planner fuses the
# camera's cloud (head_camera frame, through tf) into its OctoMap and walks around the box.
name: depth_camera_box
robot: hrp2c
start: {x: 0.0, y: 0.0, yaw: 0.0}
goal:  {x: 4.0, y: 0.0, yaw: 0.0}
time_limit: 120
sensors: {motion_capture: false, depth_camera: true}
obstacles:
  - {id: box, shape: box, size: [0.5, 0.6, 0.8], pose: {x: 2.0, y: 0.0, z: 0.4}}
