#include "replan_bullet_sim/process_cpu.h"

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "replan_core/common/json.h"

namespace replan {
namespace sim {

bool parseProcStat(const std::string& stat, double ticks_per_s, double* cpu_s, std::string* error) {
  // Fields after the command name, which ends at the last ')': state is field 3, utime 14, stime 15 (proc(5)).
  const size_t close = stat.rfind(')');
  if (close == std::string::npos || !(ticks_per_s > 0.0)) {
    if (error) *error = "not a /proc/<pid>/stat line";
    return false;
  }
  std::istringstream fields(stat.substr(close + 1));
  std::string field;
  double utime = -1.0, stime = -1.0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::atof(field.c_str());
    if (i == 15) stime = std::atof(field.c_str());
  }
  if (!(utime >= 0.0 && stime >= 0.0)) {
    if (error) *error = "the stat line has no utime and stime";
    return false;
  }
  *cpu_s = (utime + stime) / ticks_per_s;
  return true;
}

bool processCpuSeconds(int pid, double* cpu_s, std::string* error) {
  if (pid <= 0) {
    if (error) *error = "no pid: on another machine, or the node did not answer";
    return false;
  }
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string stat;
  if (!in || !std::getline(in, stat)) {
    if (error) *error = "no process " + std::to_string(pid) + " on this machine";
    return false;
  }
  return parseProcStat(stat, static_cast<double>(sysconf(_SC_CLK_TCK)), cpu_s, error);
}

bool parseStealTicks(const std::string& cpu_line, double ticks_per_s, double* steal_s, std::string* error) {
  std::istringstream fields(cpu_line);
  std::string name;
  double v[8];
  if (!(fields >> name) || name != "cpu" || !(ticks_per_s > 0.0)) {
    if (error) *error = "not the cpu line of /proc/stat";
    return false;
  }
  for (double& x : v) {
    if (!(fields >> x)) {
      if (error) *error = "the cpu line of /proc/stat has no steal column";
      return false;
    }
  }
  *steal_s = v[7] / ticks_per_s;
  return true;
}

bool machineStealSeconds(double* steal_s, std::string* error) {
  std::ifstream in("/proc/stat");
  std::string line;
  if (!in || !std::getline(in, line)) {
    if (error) *error = "no /proc/stat";
    return false;
  }
  return parseStealTicks(line, static_cast<double>(sysconf(_SC_CLK_TCK)), steal_s, error);
}

void CpuBudget::start(const std::map<std::string, int>& pids, double t_s, double sim_s) {
  processes_.clear();
  t_start_ = t_s;
  t_end_ = -1.0;
  sim_start_ = sim_end_ = sim_s;
  if (!machineStealSeconds(&steal_start_, nullptr)) steal_start_ = -1.0;
  steal_end_ = -1.0;
  for (const auto& [name, pid] : pids) {
    ProcessCpu& p = processes_[name];
    p.pid = pid;
    if (!processCpuSeconds(pid, &p.cpu_start_s, &p.why_not)) p.pid = -1;
  }
}

void CpuBudget::finish(const std::map<std::string, int>& pids, double t_s, double sim_s) {
  t_end_ = t_s;
  sim_end_ = sim_s;
  if (!machineStealSeconds(&steal_end_, nullptr)) steal_end_ = -1.0;
  for (const auto& [name, pid] : pids) {
    ProcessCpu& p = processes_[name];
    if (p.pid >= 0 && p.pid != pid) {
      p.why_not = "restarted during the run";
      p.measured = false;
      continue;
    }
    if (p.pid < 0 && p.why_not.empty()) p.cpu_start_s = 0.0;  // started after the window opened
    p.pid = pid;
    std::string why;
    p.measured = processCpuSeconds(pid, &p.cpu_end_s, &why) && p.why_not.empty();
    if (!why.empty()) p.why_not = why;
  }
  for (auto& [name, p] : processes_) {
    if (!pids.count(name) && p.why_not.empty()) {
      p.measured = false;
      p.why_not = "ended before the run did";
    }
  }
}

std::string CpuBudget::toJson() const {
  std::ostringstream j;
  j << std::fixed << std::setprecision(3) << "{\"window_s\": " << window() << ", \"sim_window_s\": " << simWindow()
    << ", \"nodes\": {";
  bool first = true;
  for (const auto& [name, p] : processes_) {
    j << (first ? "" : ", ") << jsonString(name) << ": {\"pid\": " << p.pid;
    if (p.measured)
      j << ", \"cpu_s\": " << p.cpu_end_s - p.cpu_start_s << ", \"core_share\": " << p.coreShare(window())
        << ", \"core_share_real_time\": " << p.coreShare(simWindow());
    else
      j << ", \"cpu_s\": null, \"core_share\": null, \"core_share_real_time\": null, \"why_not\": "
        << jsonString(p.why_not);
    j << "}";
    first = false;
  }
  j << "}, \"platform_steal_s\": ";
  if (platformSteal() >= 0.0) {
    j << platformSteal();
  } else {
    j << "null";
  }
  j << "}";
  return j.str();
}

}  // namespace sim
}  // namespace replan
