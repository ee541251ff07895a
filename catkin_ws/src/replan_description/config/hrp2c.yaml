# Walking description of hrp2c: what the URDF does not say. Read by replan_core's loadRobot().
name: hrp2c
urdf: ../urdf/hrp2c.urdf          # relative to this file
base_link: base_link              # the free-flyer, at the waist (REP-120)
legs:                             # six actuated joints each, from the base to the sole
  left:
    sole_frame: l_sole
    joints: [l_hip_yaw, l_hip_roll, l_hip_pitch, l_knee, l_ankle_pitch, l_ankle_roll]
  right:
    sole_frame: r_sole
    joints: [r_hip_yaw, r_hip_roll, r_hip_pitch, r_knee, r_ankle_pitch, r_ankle_roll]
sole: {length: 0.24, width: 0.14}  # rectangle centred on the sole frame (m)
standing:
  feet_separation: 0.19           # lateral distance between sole centres (m)
  waist_height: 0.70              # base_link above the floor while walking; knees bent (m)
# The posture Algorithm 1 holds fixed (rad). Arms slightly out and bent keep the hands off the hips.
upper_body_posture:
  chest_yaw: 0.0
  chest_pitch: 0.0
  head_yaw: 0.0
  head_pitch: 0.0
  l_shoulder_pitch: 0.26
  l_shoulder_roll: 0.17
  l_shoulder_yaw: 0.0
  l_elbow: -0.52
  l_wrist_yaw: 0.0
  l_wrist_pitch: 0.0
  l_hand: 0.17
  r_shoulder_pitch: 0.26
  r_shoulder_roll: -0.17
  r_shoulder_yaw: 0.0
  r_elbow: -0.52
  r_wrist_yaw: 0.0
  r_wrist_pitch: 0.0
  r_hand: 0.17
