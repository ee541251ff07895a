# replan_control/controller: the 200 Hz loop (Algorithm 1). Defaults live in ControlLoopConfig; the node
# checks every range and logs each resolved value once.
robot: hrp2c                # robot config in replan_description (or a path to a robot config YAML)
dt: 0.005                   # s, cycle period = phi_lower sample period, [0.001, 0.05]
late_threshold_us: 2500.0   # a cycle waking later than this counts as late, (0, dt]
buffer_duration: 120.0      # s of samples per buffer, [1, 600]
min_lead_cycles: 2          # a trajectory must start at least this many cycles ahead, [1, 1000]
realtime_priority: 80       # SCHED_FIFO priority, 0 = do not ask, [0, 99]
lock_memory: true           # mlockall(MCL_CURRENT | MCL_FUTURE)
cpu: -1                     # pin the loop thread to this CPU, -1 = not pinned
continuity_tolerance: 0.1   # rad, refuse a trajectory moving a leg joint further at k0 (guard behind the server), [0.001, 3.2]
start_x: 0.0                # m, feet centre of the standing posture held before the first trajectory
start_y: 0.0
start_yaw: 0.0              # rad, [-pi, pi]
state_rate: 5.0             # Hz, controller/state and /diagnostics, [0.1, 50]
sim_connect_timeout: 30.0   # s, under use_sim_time: wait this long for the simulator on joint_command, [0, 600]
frame_id: map
