# replan_core/planner: footstep RRT + replanner. Defaults live in PlannerParameters / ReplannerParameters; the node
# checks every range at start-up and logs each resolved value once.
robot: hrp2c
cache_dir: ""                    # swept-volume cache; "" = $REPLAN_CACHE_DIR or ~/.cache/replan
frame_id: map                    # every input must be in this frame; point clouds: or in one tf connects to it
floor_bounds: [-10.0, -10.0, 10.0, 10.0]   # m, xmin ymin xmax ymax: soles outside are never valid
start: [0.0, 0.0, 0.0]           # feet centre (x, y, yaw) where the robot stands at start
resolution: 0.02                 # m, OctoMap cell, [0.005, 0.2]
update_rate: 5.0                 # Hz, periodic revalidation (and retries), [0.5, 100]
marker_rate: 2.0                 # Hz, occupied-cell markers at most this often, [0.1, 30]
max_cloud_rate: 5.0              # Hz, point clouds integrated at most this often (the rest dropped), [0.1, 100]
teleport_distance: 1.0           # m, an obstacle moving farther in one update is reported, [0.05, 100]
goal_tolerance_xy: 0.10          # m, when a goal says 0, [0.01, 2]
goal_tolerance_yaw: 0.15         # rad, when a goal says 0, [0.01, pi]
goal_allowance_xy: 0.02          # m the plan keeps inside the goal's position tolerance (tracking error), [0, 0.5];
                                 # at most half the tolerance is kept
goal_allowance_yaw: 0.03         # rad the plan keeps inside the goal's heading tolerance, [0, 0.5]
time_budget: 1.0                 # s, one planning query at most, [0.01, 60]
improvement_time: 0.0            # s improving after the first solution of a forced replan, [0, 60]
goal_bias: 0.2                   # [0, 1]
seed: 1                          # RNG seed, [0, 2^30]
crossing_step_cost: 1.0          # added to the cost 1 of a crossing step (the long steps over a bar), [0, 100]
crossing_rank_penalty: 0.10      # m, crossing steps rank behind regular landings this much closer, [0, 10]
committed_steps: 2               # the step being executed and the next one, [1, 10]
horizon_steps: 8                 # uncommitted steps one generated trajectory walks (0: the whole plan), [0, 1000]
extend_below: 4                  # pending steps are spliced on below this many uncommitted steps, [1, 100]
replan_horizon_steps: 4          # uncommitted steps a replan's trajectory walks (0: horizon_steps), [0, horizon_steps];
                                 # its splice is part of the reaction latency, the rest follows as pending steps
reaction_budget: 0.025           # s, first query once a step became invalid, [0, 10]; finding nothing, a stop (valid
                                 # steps, then feet together) is sent at once and the search goes on (0: off)
preempt_searches: true           # an obstacle frame that changes something, arriving during a search for a shorter
                                 # plan or a search on after a stop, ends that search: its reaction does not wait
max_search_preemption: 1.0       # s: searches on preempted this long in a row, the next runs to its end, so that
                                 # something that keeps moving cannot keep the robot standing, [0, 60] (0: never)
server_margin: 0.30              # s between sending a trajectory and its first sample, [0, 2]; covers generation,
                                  # transport and validation of a long trajectory on a loaded machine
max_budget: 1.0                  # s, planning budget cap, [0.01, 60]
improvement_budget: 0.05         # s per search for a shorter plan, [0, 10]
improvement_period: 1.0          # s between searches for a shorter plan, [0.1, 600]
shorter_plan_ratio: 0.8          # take a new plan when it costs <= this times the rest of the current one, (0, 1]
# Measured stance: the soles' poses from tf (frame_id -> the robot config's sole frames). Planning from rest (start,
# finished walk or stop, new goal while standing) starts from them when they are off the plan's stance.
measured_stance: true            # false: plan from the model's feet only (no tf subscription)
measured_stance_max_age: 0.5     # s, older soles' transforms are stale and not used, [0.01, 10]
measured_max_sole_height: 0.03   # m, a sole higher above the floor is not standing on it, (0, 1]
measured_max_sole_tilt: 0.15     # rad, a sole tilted more is not flat on the floor, (0, 1.5]
reanchor_xy: 0.03                # m, measured feet centre off the plan's by more re-anchors planning from rest, (0, 1]
reanchor_yaw: 0.05               # rad, the same for the heading, (0, 1]
reanchor_max_xy: 0.5             # m, farther off is not believed (<= the server's rest_base_continuity_tolerance),
                                 # [reanchor_xy, 10]
reanchor_max_feet_mismatch: 0.05 # m, measured feet disagreeing more with the plan's placement of one foot relative
                                 # to the other are not believed, (0, 0.5]
