# Planner parameters of the planner_netns test over config/planner.yaml: replay_short's floor, and a server margin
# for a trajectory that crosses the link. Where the kernel has no netem, the link is delay_link.py's userspace delay
# line, which passes a trajectory (hundreds of kB) far more slowly than a LAN: with the default 0.3 s, one trajectory
# in a run reached the server 6 cycles before its start (10 required).
floor_bounds: [-1.0, -1.5, 3.0, 1.5]
server_margin: 0.6
