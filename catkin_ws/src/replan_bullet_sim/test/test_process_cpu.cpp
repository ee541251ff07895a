// The CPU budget of the stack's processes: /proc parsing, the window, processes missing at either end.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cmath>

#include "replan_bullet_sim/process_cpu.h"

using namespace replan::sim;

namespace {

// Busy for `seconds` of this process's CPU time (not wall time: the machine may be loaded).
void burnCpu(double seconds) {
  double start = 0.0, now = 0.0;
  ASSERT_TRUE(processCpuSeconds(getpid(), &start, nullptr));
  volatile double x = 1.0;
  do {
    for (int i = 0; i < 100000; ++i) x = std::sqrt(x + i);
    ASSERT_TRUE(processCpuSeconds(getpid(), &now, nullptr));
  } while (now - start < seconds);
}

}  // namespace

TEST(ProcessCpu, ParsesUtimeAndStimeAfterACommandWithSpacesAndParentheses) {
  // pid (comm) state ppid pgrp session tty tpgid flags minflt cminflt majflt cmajflt utime stime ...
  const std::string stat = "4242 (my (odd) node) S 1 4242 4242 0 -1 4194560 100 0 0 0 250 50 0 0 20 0 3 0 1";
  double cpu = 0.0;
  std::string error;
  ASSERT_TRUE(parseProcStat(stat, 100.0, &cpu, &error)) << error;
  EXPECT_NEAR(cpu, 3.0, 1e-12);  // (250 + 50) ticks at 100 per second
}

TEST(ProcessCpu, RejectsWhatIsNotAStatLine) {
  double cpu = 0.0;
  std::string error;
  EXPECT_FALSE(parseProcStat("garbage", 100.0, &cpu, &error));
  EXPECT_FALSE(error.empty());
  EXPECT_FALSE(parseProcStat("1 (x) S 1 2", 100.0, &cpu, &error));
  EXPECT_FALSE(parseProcStat("1 (x) S 1 1 1 0 -1 0 0 0 0 0 5 5", 0.0, &cpu, &error));
}

TEST(ProcessCpu, StealIsTheEighthFigureOfTheCpuLine) {
  double steal = -1.0;
  std::string error;
  ASSERT_TRUE(parseStealTicks("cpu  2692004 286535 595550 1018066 2486 0 46420 25332 0 0", 100.0, &steal, &error))
      << error;
  EXPECT_DOUBLE_EQ(steal, 253.32);
  EXPECT_FALSE(parseStealTicks("cpu0 1 2 3 4 5 6 7 8", 100.0, &steal, &error));  // one CPU's line, not the total
  EXPECT_FALSE(parseStealTicks("cpu 1 2 3 4 5 6 7", 100.0, &steal, &error));     // a kernel without the column
  EXPECT_NE(error.find("steal"), std::string::npos) << error;
  // This machine's kernel reports it, and it never goes backwards.
  double a = -1.0, b = -1.0;
  ASSERT_TRUE(machineStealSeconds(&a, &error)) << error;
  ASSERT_TRUE(machineStealSeconds(&b, &error)) << error;
  EXPECT_GE(a, 0.0);
  EXPECT_GE(b, a);
}

TEST(ProcessCpu, MissingProcessSaysSo) {
  double cpu = 0.0;
  std::string error;
  EXPECT_FALSE(processCpuSeconds(0x3ffffff0, &cpu, &error));  // above any pid_max
  EXPECT_NE(error.find("no process"), std::string::npos);
  EXPECT_FALSE(processCpuSeconds(-1, &cpu, &error));  // stackProcesses(): a node elsewhere
  EXPECT_NE(error.find("another machine"), std::string::npos);
}

TEST(CpuBudget, CountsTheCpuUsedInsideTheWindow) {
  CpuBudget budget;
  const std::map<std::string, int> pids = {{"/me", getpid()}, {"/gone", -7}};
  budget.start(pids, 100.0, 5.0);
  burnCpu(0.2);
  budget.finish(pids, 102.0, 6.0);
  const ProcessCpu& me = budget.processes().at("/me");
  ASSERT_TRUE(me.measured) << me.why_not;
  EXPECT_GE(me.cpu_end_s - me.cpu_start_s, 0.2 - 1e-9);
  EXPECT_NEAR(me.coreShare(budget.window()), (me.cpu_end_s - me.cpu_start_s) / 2.0, 1e-12);
  EXPECT_FALSE(budget.processes().at("/gone").measured);
  const std::string json = budget.toJson();
  EXPECT_NE(json.find("\"window_s\": 2.000, \"sim_window_s\": 1.000"), std::string::npos) << json;
  // Half as fast as real time: the share at real time is twice the wall-clock one.
  EXPECT_NEAR(me.coreShare(budget.simWindow()), 2.0 * me.coreShare(budget.window()), 1e-12);
  EXPECT_NE(json.find("\"/gone\": {\"pid\": -7, \"cpu_s\": null"), std::string::npos) << json;
  EXPECT_GE(budget.platformSteal(), 0.0);
  EXPECT_NE(json.find("\"platform_steal_s\": "), std::string::npos) << json;
}

TEST(CpuBudget, AProcessRestartedOrEndedInTheWindowIsNotMeasured) {
  CpuBudget budget;
  budget.start({{"/a", getpid()}, {"/b", getpid()}}, 0.0, 0.0);
  budget.finish({{"/a", getppid()}, {"/late", getpid()}}, 1.0, 1.0);
  EXPECT_FALSE(budget.processes().at("/a").measured);
  EXPECT_EQ(budget.processes().at("/a").why_not, "restarted during the run");
  EXPECT_FALSE(budget.processes().at("/b").measured);
  EXPECT_EQ(budget.processes().at("/b").why_not, "ended before the run did");
  // A process that came up after the window opened counts all its CPU time, which was all spent inside it.
  const ProcessCpu& late = budget.processes().at("/late");
  EXPECT_TRUE(late.measured);
  EXPECT_EQ(late.cpu_start_s, 0.0);
}
