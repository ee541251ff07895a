#include "replan_core/common/realtime_setup.h"

#include <alloca.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace replan {

void lockMemory(bool lock, size_t stack_bytes, RealtimeSetup* result) {
  if (!lock) {
    result->memory_locked = false;
    result->memory_message = "mlockall not requested (lock_memory false)";
    return;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    result->memory_locked = true;
    result->memory_message = "mlockall(MCL_CURRENT|MCL_FUTURE) granted";
  } else {
    result->memory_locked = false;
    result->memory_message = std::string("mlockall refused: ") + std::strerror(errno) +
                             " (page faults may delay cycles; raise RLIMIT_MEMLOCK or run with CAP_IPC_LOCK)";
  }
  // Touch the stack the loop will use so that its pages are resident before the first cycle.
  volatile char* stack = static_cast<volatile char*>(alloca(stack_bytes));
  for (size_t i = 0; i < stack_bytes; i += 4096) stack[i] = 0;
}

void setRealtimePriority(int priority, RealtimeSetup* result) {
  if (priority <= 0) {
    result->realtime_scheduling = false;
    result->scheduling_message = "SCHED_FIFO not requested (priority 0): running SCHED_OTHER";
    return;
  }
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) {
    result->realtime_scheduling = true;
    result->scheduling_message = "SCHED_FIFO priority " + std::to_string(priority) + " granted";
  } else {
    result->realtime_scheduling = false;
    result->scheduling_message = std::string("SCHED_FIFO priority ") + std::to_string(priority) +
                                 " refused: " + std::strerror(rc) +
                                 " (running SCHED_OTHER; grant CAP_SYS_NICE or an rtprio limit in limits.conf)";
  }
}

void setNormalScheduling() {
  sched_param param{};
  param.sched_priority = 0;
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
}

void pinToCpu(int cpu, RealtimeSetup* result) {
  if (cpu < 0) {
    result->cpu_pinned = false;
    result->cpu_message = "not pinned to a CPU";
    return;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  const int rc = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
  result->cpu_pinned = rc == 0;
  result->cpu_message = rc == 0 ? "pinned to CPU " + std::to_string(cpu)
                                : "pinning to CPU " + std::to_string(cpu) + " refused: " + std::strerror(rc);
}

}  // namespace replan
