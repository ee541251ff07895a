# The server's verdict on the last trajectory it received, and its counters.
uint8 ACCEPTED=0
uint8 REJECTED_MALFORMED=1     # non-finite values, wrong sizes or joint names, bad dt
uint8 REJECTED_JOINT_LIMITS=2
uint8 REJECTED_TOO_LATE=3      # start_index not at least the margin after the controller's cycle
uint8 REJECTED_DISCONTINUOUS=4 # not continuous with the buffer at start_index
uint8 REJECTED_NOT_AT_REST=5
uint8 REJECTED_NOT_STARTED=6   # controller has no timeline yet

Header header
uint32 trajectory_id
uint8 verdict
string reason                  # human readable detail
int64 controller_cycle         # k when the verdict was made
uint64 accepted
uint64 rejected
uint64[] rejected_by_verdict   # indexed by verdict constant
