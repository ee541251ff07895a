#!/usr/bin/python3
"""rostest of the controller under use_sim_time, with this node as the lockstep simulator: at each 5 ms boundary it
sends the measured state, then the /clock tick, and waits for the command of that boundary before the next one.
Checks that the loop sends exactly one command per tick, stamped with the tick's time to the nanosecond (the
simulator takes a command for its boundary only when its stamp is not before it), never one ahead of the clock,
none while the clock stands still however long that lasts on the wall clock, and that it receives the measured
state while it follows the clock (a bad one is counted in its diagnostics)."""
import threading
import time
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray
from replan_msgs.msg import JointCommand, MeasuredState
from rosgraph_msgs.msg import Clock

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
        cls.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        cls.measured_pub = rospy.Publisher(NS + "/measured_state", MeasuredState, queue_size=10)
        rospy.Subscriber(NS + "/joint_command", JointCommand, cls.on_command, queue_size=None, tcp_nodelay=True)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls.on_diagnostics, queue_size=20)
        cls.wait_until(lambda: cls.clock_pub.get_num_connections() > 0 and cls.measured_pub.get_num_connections() > 0,
                       30.0, "the controller's subscriptions")
        cls.now_ns = T0_NS
        cls.tick(cls.now_ns)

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
    def measured(cls, valid=True):
        m = MeasuredState()
        m.header.stamp = rospy.Time(0, cls.now_ns)
        m.header.frame_id = "map"
        m.base_pose.position.z = 0.6
        m.base_pose.orientation.w = 1.0 if valid else float("nan")
        m.left_normal_force = m.right_normal_force = 270.0
        cls.measured_pub.publish(m)

    @classmethod
    def tick(cls, t_ns):
        msg = Clock()
        msg.clock = rospy.Time(t_ns // 1000000000, t_ns % 1000000000)
        cls.clock_pub.publish(msg)

    def step(self, valid=True):
        """One boundary: the measured state, the tick, then the command stamped with the tick's time."""
        self.__class__.now_ns += DT_NS
        self.measured(valid)
        self.tick(self.now_ns)
        self.wait_until(lambda: self.count_at(self.now_ns) > 0, 5.0, "command for t = %d ns" % self.now_ns)

    def count_at(self, t_ns):
        with self.lock:
            return self.stamps.count(t_ns)

    def test_1_one_command_per_tick_stamped_with_its_boundary(self):
        first = self.now_ns + DT_NS
        for _ in range(200):
            self.step()
        time.sleep(0.2)
        with self.lock:
            stamps = [s for s in self.stamps if s >= first]
        expected = list(range(first, self.now_ns + 1, DT_NS))
        self.assertEqual(stamps, expected)  # one each, in order, exactly on the boundary, none ahead of the clock

    def test_2_no_command_while_the_clock_stands_still(self):
        self.step()
        with self.lock:
            before = len(self.stamps)
        time.sleep(0.5)  # 100 periods of wall time
        with self.lock:
            self.assertEqual(len(self.stamps), before)
        self.step()
        with self.lock:
            self.assertEqual(len(self.stamps), before + 1)

    def test_3_the_measured_state_is_received_while_following_the_clock(self):
        self.wait_until(lambda: self.rejected is not None, 10.0, "controller diagnostics")
        with self.lock:
            rejected = self.rejected
        self.step(valid=False)
        for _ in range(20):
            self.step()
        self.wait_until(lambda: self.rejected is not None and self.rejected > rejected, 10.0,
                        "count of the rejected measured state")


if __name__ == "__main__":
    rostest.rosrun("replan_control", "controller_lockstep", ControllerLockstepTest)
