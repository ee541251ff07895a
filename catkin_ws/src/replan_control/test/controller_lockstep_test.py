#!/usr/bin/python3
"""rostest of the controller under use_sim_time, with this node as the lockstep simulator: at each 5 ms boundary it
sends the measured state of that boundary, which is the loop's tick (no /clock: the loop does not need it), and waits
for the command of that boundary before the next one. Checks that the loop sends exactly one command per boundary,
stamped with its time to the nanosecond (the simulator takes a command for its boundary only when its stamp is not
before it), never one ahead, none while no boundary comes however long that lasts on the wall clock, that a state
with a bad payload still ticks (the simulator must not be left waiting) and is counted, and that a state whose stamp
is not the next boundary (far ahead, or back in time) ticks nothing and is counted."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from replan_msgs.msg import JointCommand, MeasuredState

NS = "/replan"
DT_NS = 5000000
T0_NS = 1000000000  # the simulator's clock starts at 1 s (ros::Time(0) means "unset")


class ControllerLockstepTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("controller_lockstep_test")
        cls.lock = threading.Lock()
        cls.stamps = []  # ns, in arrival order
        cls.rejected = None
        cls.measured_pub = rospy.Publisher(NS + "/measured_state", MeasuredState, queue_size=10)
        rospy.Subscriber(NS + "/joint_command", JointCommand, cls.on_command, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics, queue_size=20)
        cls.wait_until(lambda: cls.measured_pub.get_num_connections() > 0, 30.0, "the controller's subscription")
        cls.now_ns = T0_NS
        cls.measured()

    @classmethod
    def on_command(cls, msg):
        with cls.lock:
            cls.stamps.append(msg.header.stamp.to_nsec())

    @classmethod
    def on_diagnostics(cls, msg):
        for status in msg.status:
            if status.name.startswith("replan_control"):
                for kv in status.values:
                    if kv.key == "measured_states_rejected":
                        with cls.lock:
                            cls.rejected = int(kv.value)

    @staticmethod
    def wait_until(condition, timeout, what):
        deadline = time.time() + timeout  # wall time: this node is the clock
        while not condition():
            if time.time() > deadline or rospy.is_shutdown():
                raise AssertionError("no %s within %.0f s" % (what, timeout))
            time.sleep(0.001)

    @classmethod
    def measured(cls, valid=True, stamp_ns=None):
        m = MeasuredState()
        m.header.stamp = rospy.Time(0, cls.now_ns if stamp_ns is None else stamp_ns)
        m.header.frame_id = "map"
        m.base_pose.position.z = 0.6
        m.base_pose.orientation.w = 1.0 if valid else float("nan")
        m.left_normal_force = m.right_normal_force = 270.0
        cls.measured_pub.publish(m)

    def step(self, valid=True):
        """One boundary: its measured state, then the command stamped with its time."""
        self.__class__.now_ns += DT_NS
        self.measured(valid)
        self.wait_until(lambda: self.count_at(self.now_ns) > 0, 5.0, "command for t = %d ns" % self.now_ns)

    def count_at(self, t_ns):
        with self.lock:
            return self.stamps.count(t_ns)

    def test_1_one_command_per_boundary_stamped_with_it(self):
        first = self.now_ns + DT_NS
        for _ in range(200):
            self.step()
        time.sleep(0.2)
        with self.lock:
            stamps = [s for s in self.stamps if s >= first]
        expected = list(range(first, self.now_ns + 1, DT_NS))
        self.assertEqual(stamps, expected)  # one each, in order, exactly on the boundary, none ahead of the clock

    def test_2_no_command_while_no_boundary_comes(self):
        self.step()
        with self.lock:
            before = len(self.stamps)
        time.sleep(0.5)  # 100 periods of wall time
        with self.lock:
            self.assertEqual(len(self.stamps), before)
        self.step()
        with self.lock:
            self.assertEqual(len(self.stamps), before + 1)

    def rejected_now(self):
        self.wait_until(lambda: self.rejected is not None, 10.0, "controller diagnostics")
        with self.lock:
            return self.rejected

    def test_3_a_bad_state_still_ticks_and_is_counted(self):
        rejected = self.rejected_now()
        self.step(valid=False)  # waits for the command of that boundary
        for _ in range(20):
            self.step()
        self.wait_until(lambda: self.rejected > rejected, 10.0, "count of the rejected measured state")

    def test_4_a_stamp_that_is_not_the_next_boundary_ticks_nothing(self):
        rejected = self.rejected_now()
        self.step()
        with self.lock:
            before = list(self.stamps)
        self.measured(stamp_ns=self.now_ns + 100000 * 1000000000)  # far ahead: another publisher, a corrupt header
        self.measured(stamp_ns=self.now_ns - 10 * DT_NS)  # back in time
        time.sleep(0.3)
        with self.lock:
            self.assertEqual(self.stamps, before)  # no command for either
        for _ in range(20):
            self.step()  # the boundaries go on
        with self.lock:
            self.assertLessEqual(max(self.stamps), self.now_ns)
        self.wait_until(lambda: self.rejected >= rejected + 2, 10.0, "count of the two rejected states")


if __name__ == "__main__":
    rostest.rosrun("replan_control", "controller_lockstep", ControllerLockstepTest)
