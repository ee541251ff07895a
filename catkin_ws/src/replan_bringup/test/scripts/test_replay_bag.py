#!/usr/bin/python3
"""A recorded run replayed into the planner alone: the planner replans as in the run, and every trajectory it emits
passes the trajectory audit (collision-free against the replayed obstacles, no jumps, continuous at its splice).

Runs on the bag's clock (/use_sim_time): waits in wall time, never with rospy's sleeps.
Parameters: ~bag, ~goal_x, ~goal_y (the run's last goal; the last plan must end there).
"""
import json
import math
import time
import unittest

import rosbag
import rospy
import rostest
from replan_msgs.msg import Footsteps, LowerBodyTrajectory, PlannerStatus
from rosgraph_msgs.msg import Clock
from std_msgs.msg import String


class ReplayBag(unittest.TestCase):
    def test_replayed_plans_pass_the_audit(self):
        rospy.init_node("test_replay_bag")
        with rosbag.Bag(rospy.get_param("~bag")) as bag:
            t_end = bag.get_end_time()
            duration = t_end - bag.get_start_time()
        state = {"clock": 0.0, "summary": None, "status": None, "footsteps": None, "trajectories": 0}
        rospy.Subscriber("/clock", Clock, lambda m: state.__setitem__("clock", m.clock.to_sec()))
        rospy.Subscriber("/replan/audit/summary", String, lambda m: state.__setitem__("summary", json.loads(m.data)))
        rospy.Subscriber("/replan/planner/status", PlannerStatus, lambda m: state.__setitem__("status", m))
        rospy.Subscriber("/replan/footsteps", Footsteps, lambda m: state.__setitem__("footsteps", m))
        rospy.Subscriber("/replan/planner/trajectory", LowerBodyTrajectory,
                         lambda m: state.__setitem__("trajectories", state["trajectories"] + 1))
        deadline = time.time() + duration + 60.0
        while state["clock"] < t_end - 0.2 and time.time() < deadline:
            time.sleep(0.2)
        self.assertGreaterEqual(state["clock"], t_end - 0.2, "the bag did not play to its end")
        time.sleep(3.0)  # the last trajectories reach the audit
        summary, status = state["summary"], state["status"]
        self.assertIsNotNone(summary, "no audit summary")
        self.assertIsNotNone(status, "no planner status")
        rospy.loginfo("replay: %d trajectories, audit %s, planner state %d, %d replans, %d failures",
                      state["trajectories"], summary, status.state, status.replans, status.failures)
        # The run's start and its goal change: at least a first plan and one spliced into it.
        self.assertGreaterEqual(state["trajectories"], 2)
        self.assertEqual(summary["checked"], state["trajectories"], "the audit missed trajectories")
        self.assertEqual(summary["obstacles"], 2, "the audit did not see the replayed obstacles")
        bad = {k: v for k, v in summary["verdicts"].items() if k != "ok" and v}
        self.assertFalse(bad, "audit failures %s: %s" % (bad, summary["failures"]))
        self.assertEqual(summary["verdicts"]["ok"], state["trajectories"])
        self.assertEqual(status.failures, 0, status.message)
        # The last plan goes to the run's last goal.
        steps = state["footsteps"].steps
        cx = 0.5 * (steps[-1].x + steps[-2].x)
        cy = 0.5 * (steps[-1].y + steps[-2].y)
        self.assertLess(math.hypot(cx - rospy.get_param("~goal_x"), cy - rospy.get_param("~goal_y")), 0.15)


if __name__ == "__main__":
    rostest.rosrun("replan_bringup", "test_replay_bag", ReplayBag)
