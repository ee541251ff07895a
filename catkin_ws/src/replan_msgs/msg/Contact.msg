# Ground-truth contact between a robot link and a scene obstacle (simulator).
string robot_link
string obstacle_id
float64 depth                  # penetration depth, m (positive = penetrating)
geometry_msgs/Point position   # map frame
