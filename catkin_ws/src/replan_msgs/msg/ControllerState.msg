# The 200 Hz controller's timeline and statistics, published at a low rate.
uint8 MODE_IDLE=0              # waiting for the start signal
uint8 MODE_RUNNING=1           # playing back the buffer
uint8 MODE_HOLDING=2           # buffer ran out: holding the last rest posture
uint8 MODE_STOPPING=3          # stop requested: finishing the current step

Header header
uint8 mode
int64 cycle                    # k: current cycle index, t = k * dt
float64 dt
int64 buffer_end               # first cycle index with no sample in the buffer
uint32 active_trajectory_id
uint64 trajectories_applied
uint64 late_cycles             # cycles that woke more than late_threshold_us after their deadline
float64 late_threshold_us
uint64 underruns               # cycles with no sample to play
uint64 overruns                # cycles whose computation ran past the next deadline
float64 lateness_p50_us
float64 lateness_p99_us
float64 lateness_p999_us
float64 lateness_max_us
float64 histogram_bin_us
uint64[] lateness_histogram    # counts per bin of histogram_bin_us, last bin open-ended
bool realtime_scheduling       # SCHED_FIFO was granted
bool memory_locked             # mlockall succeeded
uint64 trajectories_refused    # handed to the loop too late (after their start index) or while stopping
LowerBodySample last_sample    # the posture held once the buffer runs out (at cycle buffer_end - 1)
