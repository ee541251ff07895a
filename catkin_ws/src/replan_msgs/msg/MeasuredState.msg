# What the robot (or the simulator) measures, for stabilizers and monitoring.
Header header
geometry_msgs/Pose base_pose   # estimated free-flyer pose, map frame
geometry_msgs/Twist base_twist
geometry_msgs/Point zmp        # measured ZMP (centre of pressure of both feet), map frame
float64 left_normal_force      # N
float64 right_normal_force     # N
