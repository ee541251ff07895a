# replan_bullet_sim/bullet_sim: the Bullet-simulated humanoid and the motion-capture room. Defaults live in the
# library's option structs; the node validates every range, logs each resolved value once and exits non-zero on a
# bad value.
robot: ""                    # non-empty: simulate this robot instead of the scenario's (hrp2c without a scenario)
time_step: 0.001              # s, physics step (1 kHz), (1e-5, 0.01]
solver_iterations: 30         # Bullet multibody solver iterations per step, [1, 1000]
ground_friction: 1.0          # Coulomb coefficient of the floor, [0, 10]
humanoid:
  friction: 1.0               # of the robot's links; Bullet multiplies the two
  collision_margin: 0.001     # m, [0, 0.05]
  self_collision: false       # link-vs-link collisions (parent/child pairs never collide)
  weld_upper_body: true       # the non-leg joints welded at the config posture (false: a servo each, commands move them)
servo:
  position_gain: 100.0        # 1/s, position loop of the joint servos (velocity loop implicit, effort-limited)
  max_velocity_scale: 1.0     # velocity command clamp, x URDF velocity limit (0 = none)
  extrapolation_horizon: 0.01 # s, target moves on with the feed-forward velocity between commands
lockstep: false               # true: publish /clock, run as fast as the controller's commands allow
lockstep_timeout: 1.0         # s of wall time to wait for a command before advancing anyway
lockstep_startup_timeout: 30.0 # s of wall time a connected controller has for its first command, (0, 600]
clock_rate: 100.0             # Hz of /clock (lockstep), the time base of every node but the controller, [1, 200]
display_clock_rate: 20.0      # Hz of /clock_display (lockstep), the clock the drawing nodes follow, [1, 200]
joint_state_rate: 50.0        # Hz of /joint_states and the base's /tf (rviz, the recorder), [1, 1000]
wait_for_start: true          # scenario time starts at the start signal (false: at node start)
publish_goal: true            # goal (latched) at the start, then the scenario's goal changes at their times
publish_floor_zones: true     # floor_zones (latched) for the server and the planner
publish_sole_tf: false        # base_link -> soles from the simulation (robot_state_publisher gives them otherwise)
shutdown_on_end: true         # exit 1 s after the run ends (goal reached, fall, time limit)
result_path: ""               # the run result JSON ("" = not written)
fall:
  min_waist_height_ratio: 0.6 # x the config's standing waist height
  max_tilt: 0.6               # rad
mocap:
  rate: 100.0                 # Hz, (0, 1000]
  latency: 0.0                # s, [0, 1]
  position_noise: 0.0         # m, standard deviation per axis
  orientation_noise: 0.0      # rad, standard deviation per axis
  dropout_probability: 0.0    # per obstacle and frame, [0, 1]
  seed: 1
camera:
  enabled: ""                 # "" = as the scenario says (sensors.depth_camera), "true" / "false" override
  link: head_link
  offset: [0.1, 0.0, 0.1, 0.0, 0.35, 0.0]  # x y z roll pitch yaw of head_camera in the link
  width: 64
  height: 48
  horizontal_fov: 1.0         # rad
  vertical_fov: 0.78          # rad
  min_range: 0.2              # m
  max_range: 5.0              # m
  rate: 10.0                  # Hz
  include_ground: false
