# One 5 ms sample of phi_lower: the lower-body motion that the controller plays back.
uint8 SUPPORT_DOUBLE=0
uint8 SUPPORT_LEFT=1
uint8 SUPPORT_RIGHT=2

float64[] leg_positions        # rad, in the order of LowerBodyTrajectory.joint_names (12 leg joints)
geometry_msgs/Pose base_pose   # free-flyer (base_link, at the waist) in the map frame
geometry_msgs/Point com        # centre of mass, map frame (m)
geometry_msgs/Point zmp        # zero-moment point reference, map frame (m)
uint8 support                  # SUPPORT_* constant
int32 step_index               # index of the step being executed, -1 while standing
