# phi^n_lower: trajectory n, one sample per controller cycle from start_index on.
# The controller keeps its buffer before start_index and replaces everything from start_index on.
# Every trajectory ends at rest: double support, CoM settled over the feet, zero velocity.
Header header                  # frame_id: the world frame (map)
uint32 id                      # n, increasing per planner
int64 start_index              # k0: controller cycle of samples[0]
float64 dt                     # s between samples; must equal the controller period (0.005)
string[] joint_names           # the 12 leg joints, left chain then right chain
LowerBodySample[] samples
