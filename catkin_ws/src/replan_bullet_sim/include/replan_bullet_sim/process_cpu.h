/// @file
/// The CPU budget of the stack's processes over a run: each node's CPU time (user + system, all its threads) from
/// /proc/<pid>/stat, read once when the run starts and once when it ends. Linux only; a process on another machine or
/// one that ended is reported as not measured, with the reason.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace replan {
namespace sim {

/// CPU seconds (user + system) that process `pid` has used so far; false with the reason when /proc cannot say (pid
/// <= 0: a process of another machine).
bool processCpuSeconds(int pid, double* cpu_s, std::string* error);

/// Parses the text of /proc/<pid>/stat (the command name may hold spaces and parentheses); ticks per second as
/// sysconf(_SC_CLK_TCK) gives them.
bool parseProcStat(const std::string& stat, double ticks_per_s, double* cpu_s, std::string* error);

/// CPU seconds the hypervisor has stolen from this machine's vCPUs so far, all CPUs together (the steal column of
/// /proc/stat's first line); false with the reason where the kernel does not report it.
bool machineStealSeconds(double* steal_s, std::string* error);
/// Parses the first line of /proc/stat ("cpu user nice system idle iowait irq softirq steal ...").
bool parseStealTicks(const std::string& cpu_line, double ticks_per_s, double* steal_s, std::string* error);

/// One process of the stack at the two ends of the window.
struct ProcessCpu {
  int pid = -1;
  double cpu_start_s = 0.0, cpu_end_s = 0.0;
  bool measured = false;  ///< both ends read
  std::string why_not;    ///< when not measured
  /// Share of one core over the window (1.0 = one core busy the whole time).
  double coreShare(double window_s) const { return window_s > 0.0 ? (cpu_end_s - cpu_start_s) / window_s : 0.0; }
};

/// The nodes' CPU over one window of wall-clock time, keyed by node name.
class CpuBudget {
 public:
  /// Opens the window at wall time `t_s` and simulated time `sim_s` (s): reads every process's CPU time now.
  void start(const std::map<std::string, int>& pids, double t_s, double sim_s);
  /// Closes it: reads the processes again (those that started in between count from 0).
  void finish(const std::map<std::string, int>& pids, double t_s, double sim_s);
  /// Wall-clock seconds of the window.
  double window() const { return t_end_ > t_start_ ? t_end_ - t_start_ : 0.0; }
  /// Simulated seconds of the window: a lockstep run slower than real time spends its CPU over more wall time, and
  /// the share of a core the stack needs to keep real time is the CPU time per simulated second.
  double simWindow() const { return sim_end_ > sim_start_ ? sim_end_ - sim_start_ : 0.0; }
  const std::map<std::string, ProcessCpu>& processes() const { return processes_; }
  /// CPU seconds stolen from the machine by its hypervisor over the window, < 0 when not known. On the wall clock
  /// the stack cannot keep real time through it: every thread of the machine, real-time ones included, stalls.
  double platformSteal() const { return steal_end_ >= 0.0 && steal_start_ >= 0.0 ? steal_end_ - steal_start_ : -1.0; }
  /// {"window_s": …, "sim_window_s": …, "nodes": {"/replan/planner": {"pid": …, "cpu_s": …, "core_share": …,
  /// "core_share_real_time": …}, …}, "platform_steal_s": …} (null figures for a process not measured, with "why_not").
  /// core_share is per wall-clock second, core_share_real_time per simulated second.
  std::string toJson() const;

 private:
  std::map<std::string, ProcessCpu> processes_;
  double t_start_ = -1.0, t_end_ = -1.0, sim_start_ = 0.0, sim_end_ = 0.0;
  double steal_start_ = -1.0, steal_end_ = -1.0;
};

}  // namespace sim
}  // namespace replan
