# replan_server/server: trajectory validation. Defaults live in ValidatorConfig; the node checks every
# range and logs each resolved value once.
robot: hrp2c
dt: 0.005                          # s, must equal the controller's dt
frame_id: map                      # trajectories must be in this frame
start_margin_cycles: 10            # k0 >= controller cycle + margin (50 ms), [1, 2000]
continuity_tolerance: 0.02         # rad, per joint at k0 against the controller's buffer, (0, 0.5]
base_continuity_tolerance: 0.02    # m, free-flyer position at k0, (0, 0.5]
rest_base_continuity_tolerance: 0.5 # m, free-flyer position at k0 of a walk from rest (k0 at or after the buffer's
                                   # last sample, both in double support), [base_continuity_tolerance, 5]: the
                                   # planner re-anchors a walk from rest on where the robot really stands; the joints
                                   # still continue within continuity_tolerance
base_orientation_continuity_tolerance: 0.02 # rad, free-flyer orientation at k0 while walking, (0, 0.5]
rest_base_orientation_tolerance: 0.5 # rad, free-flyer orientation at k0 of a walk from rest,
                                   # [base_orientation_continuity_tolerance, pi]
limit_tolerance: 1.0e-6            # rad beyond the URDF limits still accepted, [0, 0.1]
rest_samples: 20                   # the last samples that must be at rest, [2, 2000]
rest_joint_velocity: 0.01          # rad/s over those samples, (0, 1]
rest_com_velocity: 0.005           # m/s over those samples, (0, 0.5]
com_support_margin: 0.0            # m, final CoM inside the feet's convex hull by this, [-0.1, 0.1]
rest_sole_height_difference: 0.01  # m, both soles on one floor at the end, (0, 0.1]
buffer_duration: 120.0             # s, longest trajectory (the controller's buffer), [1, 600]
footstep_marker_height: 0.01       # m, thickness of the footstep markers
