# A small test biped with other names and another axis order (hip roll-pitch-yaw, ankle roll-pitch).
# It proves that nothing downstream hard-codes hrp2c.
name: mini_biped
urdf: ../urdf/mini_biped.urdf
base_link: pelvis
legs:
  left:
    sole_frame: LeftSole
    joints: [LeftLegHipRoll, LeftLegHipPitch, LeftLegHipYaw, LeftLegKnee, LeftLegAnkleRoll, LeftLegAnklePitch]
  right:
    sole_frame: RightSole
    joints: [RightLegHipRoll, RightLegHipPitch, RightLegHipYaw, RightLegKnee, RightLegAnkleRoll, RightLegAnklePitch]
sole: {length: 0.14, width: 0.08}
standing:
  feet_separation: 0.12
  waist_height: 0.42
upper_body_posture: {}
