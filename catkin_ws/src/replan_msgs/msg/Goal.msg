# The walking goal: the feet centre on the floor.
Header header
float64 x
float64 y
float64 yaw
float64 tolerance_xy           # m; 0 selects the planner's default
float64 tolerance_yaw          # rad; 0 selects the planner's default
