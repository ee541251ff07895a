# The poses and shapes of all tracked 3D obstacles at one instant (motion capture or simulator).
Header header
Obstacle3D[] obstacles
