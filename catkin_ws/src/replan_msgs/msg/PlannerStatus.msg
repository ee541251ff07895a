# What the planner did last and why.
uint8 STATE_IDLE=0             # no goal
uint8 STATE_PLANNING=1
uint8 STATE_EXECUTING=2        # a valid plan is being walked
uint8 STATE_STOPPING=3         # no valid plan: a stop trajectory was sent
uint8 STATE_GOAL_REACHED=4
uint8 STATE_FAILED=5           # goal unreachable or invalid
# What the trajectory of replan_latency_ms answered.
uint8 LATENCY_NONE=0           # a periodic tick (revalidation, shorter plan, searching on): no latency
uint8 LATENCY_ENVIRONMENT=1    # an obstacle, point-cloud or floor-zone update: the replanning latency
uint8 LATENCY_GOAL=2           # a goal, the start signal or the server's rejection: a query for a new walk
# What the last reaction to an invalid step changed: the graded changes, tried in this order.
uint8 CHANGE_NONE=0            # nothing could be changed (change_refused says why)
uint8 CHANGE_WAY_ON=1          # a new way on from the stance before the step (or the first uncommitted one)
uint8 CHANGE_SHORTER_LANDING=2 # the step lands short of its planned landing, then the feet close
uint8 CHANGE_TURNED_LANDING=3  # the step lands as far, turned or wider, then the feet close
uint8 CHANGE_STOP=4            # the feet close before the step
uint8 CHANGE_STEP_BACK=5       # the step's foot lands behind the stance foot, then the feet close

Header header
uint8 state
uint32 plan_id
string replan_reason           # e.g. "obstacle moved: step 4 collides", "goal changed", "shorter plan found"
string message                 # failures and rejected inputs, human readable
float64 planning_time_ms       # last planning query
float64 replan_latency_ms      # last update received -> trajectory published
uint8 latency_source           # LATENCY_*: what that update was
uint32 replans
uint32 failures
uint64 rejected_inputs
int32 steps_remaining
uint32 reanchors               # plans from rest that started from the measured stance, off the plan's (drift)
uint32 preemptions             # optional searches ended early: an obstacle update that changes something waited
uint32 committed_saved         # committed steps that became invalid and were changed in time (stop or new way)
uint32 committed_lost          # committed steps that became invalid and could not be changed: the robot takes them
uint32 escapes                 # escape steps: no first step left the stance at rest, one step checked on its real motion
float64 warning_time_s         # last reaction's warning: first update that found its collision -> the collision's time
uint32 warning_time_samples    # reactions with a warning time (one per collision answered); counts warning_time_s
int32 change_step              # trajectory step found invalid by the last reaction (committed or not); -1: none yet
uint8 change                   # CHANGE_*: what that reaction sent for it
string change_refused          # each change tried before it (or instead) and why it was refused
