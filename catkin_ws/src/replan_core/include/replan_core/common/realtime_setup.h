/// @file
/// Asking the system for real-time behaviour: SCHED_FIFO for a thread that must keep the wall clock (the controller's
/// loop, the simulator's physics), mlockall for the process. Either may be refused (no CAP_SYS_NICE, RLIMIT_RTPRIO 0,
/// RLIMIT_MEMLOCK); the caller logs it and runs on.
#pragma once

#include <string>

namespace replan {

struct RealtimeSetup {
  bool memory_locked = false;
  bool realtime_scheduling = false;
  bool cpu_pinned = false;
  std::string memory_message;  ///< what happened, for the start-up log
  std::string scheduling_message;
  std::string cpu_message;
};

/// mlockall(MCL_CURRENT | MCL_FUTURE) when `lock` is true, then pre-faults `stack_bytes` of the calling
/// thread's stack. Call from the loop thread before the first cycle.
void lockMemory(bool lock, size_t stack_bytes, RealtimeSetup* result);
/// SCHED_FIFO at `priority` (1..99) for the calling thread; priority 0 leaves the scheduler alone.
void setRealtimePriority(int priority, RealtimeSetup* result);
/// SCHED_OTHER for the calling thread: for a helper started from a real-time thread, which inherits its policy.
void setNormalScheduling();
/// Pins the calling thread to `cpu` (< 0: not pinned).
void pinToCpu(int cpu, RealtimeSetup* result);

}  // namespace replan
