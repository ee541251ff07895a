# The controller's command of one 200 Hz cycle: q = [x, q_lower, q_upper] (the paper's Algorithm 1).
# The robot interface tracks the joints; the free-flyer x is the reference the robot should follow.
Header header
int64 cycle                    # k
string[] name                  # every actuated joint of the robot (legs from phi_lower, upper body fixed)
float64[] position             # rad
float64[] velocity             # rad/s, feed-forward (finite differences of the buffer)
geometry_msgs/Pose base_reference   # free-flyer reference, map frame
geometry_msgs/Point com_reference
geometry_msgs/Point zmp_reference
uint8 support                  # LowerBodySample.SUPPORT_*
int32 step_index
