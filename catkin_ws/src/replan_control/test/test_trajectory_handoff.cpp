// The lock-free hand-over: superseded and refused buffers, and what new trajectories are spliced onto.
#include <gtest/gtest.h>

#include "replan_control/trajectory_handoff.h"

using namespace replan::control;

namespace {

ControlSample tagged(double value) {
  ControlSample s;
  s.q.fill(value);
  return s;
}

void fill(TrajectoryHandoff* h, TrajectoryBuffer* spare, int64_t k0, double value, uint32_t id) {
  std::vector<ControlSample> samples(20, tagged(value));
  ASSERT_EQ(spare->splice(h->latest(), 0, k0, samples.data(), samples.size(), id, 0.005), SpliceStatus::kOk);
}

}  // namespace

TEST(TrajectoryHandoff, ASupersededPendingBufferIsFreedAndItsSuccessorContinuesTheActiveOne) {
  TrajectoryHandoff h(100);
  h.initialize(0, tagged(0.0));
  TrajectoryBuffer* a = h.acquireSpare();
  fill(&h, a, 5, 1.0, 1);
  h.submit(a);
  TrajectoryBuffer* b = h.acquireSpare();
  fill(&h, b, 10, 2.0, 2);  // spliced onto a, which the loop has not taken
  h.submit(b);
  const TrajectoryBuffer* taken = h.takePending();
  ASSERT_EQ(taken, b);
  EXPECT_TRUE(h.continuesActive(taken));
  h.adopt(taken);
  EXPECT_EQ(h.active().at(7).q[0], 1.0);  // a's samples live on inside b
  EXPECT_EQ(h.active().at(12).q[0], 2.0);
  EXPECT_EQ(h.takePending(), nullptr);
  EXPECT_EQ(h.collect(), 0u);
  // Pool of 4: active b, and three free again (a was freed when superseded, the initial one retired).
  std::vector<TrajectoryBuffer*> spares;
  while (TrajectoryBuffer* s = h.acquireSpare()) spares.push_back(s);
  EXPECT_EQ(spares.size(), 3u);
  for (auto* s : spares) h.release(s);
}

TEST(TrajectoryHandoff, ARefusedBufferAndEverythingSplicedOntoItAreDropped) {
  TrajectoryHandoff h(100);
  h.initialize(0, tagged(0.0));
  TrajectoryBuffer* a = h.acquireSpare();
  fill(&h, a, 5, 1.0, 1);
  h.submit(a);
  const TrajectoryBuffer* taken = h.takePending();
  ASSERT_EQ(taken, a);
  // Meanwhile the command thread splices b onto a (it does not know yet that a will be refused).
  TrajectoryBuffer* b = h.acquireSpare();
  fill(&h, b, 10, 2.0, 2);
  h.submit(b);
  h.refuse(taken);  // e.g. taken after its start index
  const TrajectoryBuffer* next = h.takePending();
  ASSERT_EQ(next, b);
  EXPECT_FALSE(h.continuesActive(next));  // b contains a's refused samples
  h.refuse(next);
  EXPECT_EQ(h.collect(), 2u);
  // New trajectories are spliced onto what the loop really plays.
  EXPECT_EQ(&h.latest(), &h.active());
  EXPECT_TRUE(h.latestIsActive());
  TrajectoryBuffer* c = h.acquireSpare();
  fill(&h, c, 3, 3.0, 3);
  h.submit(c);
  const TrajectoryBuffer* last = h.takePending();
  EXPECT_TRUE(h.continuesActive(last));
  h.adopt(last);
  EXPECT_EQ(h.active().at(1).q[0], 0.0);
  EXPECT_EQ(h.active().at(3).q[0], 3.0);
}
