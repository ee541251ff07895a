# The motion estimates of all tracked obstacles at one instant (planner/obstacle_motion).
Header header
ObstacleMotion[] obstacles
