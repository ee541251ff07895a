# The motion estimate of one tracked obstacle (replan_core ObstacleMotionEstimator), in the frame of its message.
string id
geometry_msgs/Pose pose        # filtered, at the message's stamp
geometry_msgs/Twist twist      # linear (m/s) and angular (rad/s) velocity in that frame; zero when still
float64 position_sigma         # m, standard deviation of the position now
float64 velocity_sigma         # m/s, of the velocity
float64 position_sigma_1s      # m, of the position predicted 1 s ahead, with the allowance for acceleration
bool still                     # within its noise: the planner checks it as a static obstacle
bool stale                     # not measured for a while: its motion is no longer believed
# Its velocity reversed within the planner's ~motion_envelope_memory (a swing, a to-and-fro): the planner checks it
# anywhere in the range its pose took over that memory, not along its velocity (zero then).
bool oscillating
geometry_msgs/Point envelope_center   # middle of the range of its positions (oscillating only)
geometry_msgs/Vector3 envelope_half   # m, half extents of that range, along the frame's axes
float64 envelope_rotation             # rad, the largest turn from its present orientation over that memory
