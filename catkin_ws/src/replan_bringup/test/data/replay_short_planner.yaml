# Planner parameters of the replay_short runs over config/planner.yaml: a floor that encloses the scene (the RRT
# samples it; a 20 m x 20 m floor makes a 1.6 m walk needlessly slow to plan on a loaded machine).
floor_bounds: [-1.0, -1.5, 3.0, 1.5]
