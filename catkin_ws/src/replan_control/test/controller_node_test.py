#!/usr/bin/python3
"""rostest of the controller node alone: start, hold on underrun, replacement keeps the past, splicing while the
loop runs loses no cycle, an empty trajectory stops at touch-down, stop finishes the step and holds."""
import os
import sys
import unittest

import rospy
import rostest
from replan_msgs.msg import ControllerState, LowerBodyTrajectory, StartSignal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from replan_test_trajectories import ControllerMonitor, bend, leg_joint_names, wait_connected  # noqa: E402

NS = "/replan"


class ControllerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("controller_node_test")
        cls.monitor = ControllerMonitor(NS)
        cls.traj_pub = rospy.Publisher(NS + "/trajectory", LowerBodyTrajectory, queue_size=100)
        cls.start_pub = rospy.Publisher(NS + "/start", StartSignal, queue_size=10, latch=True)
        cls.names = leg_joint_names()
        cls.monitor.wait(lambda: cls.monitor.state is not None and cls.monitor.idle_commands > 10, 20.0,
                         "the controller")
        wait_connected([cls.traj_pub, cls.start_pub])

    def signal(self, command):
        msg = StartSignal()
        msg.header.stamp = rospy.Time.now()
        msg.command = command
        self.start_pub.publish(msg)

    def held(self):
        state = self.monitor.fresh_state()
        return state.last_sample, state

    def send(self, msg):
        self.traj_pub.publish(msg)

    def test_1_idle_holds_then_start_starts_the_clock_at_zero(self):
        m = self.monitor
        self.assertEqual(m.state.mode, ControllerState.MODE_IDLE)
        self.assertEqual(len(m.commands), 0)
        hold = m.state.last_sample
        for j, name in enumerate(self.names):
            self.assertAlmostEqual(m.last_idle.position[list(m.last_idle.name).index(name)], hold.leg_positions[j], 9)
        self.signal(StartSignal.START)
        m.wait(lambda: len(m.arrival) > 50, 5.0, "started commands")
        self.assertEqual(m.arrival[0], 0)
        self.assertEqual(m.arrival[:50], list(range(50)))
        # Each command is stamped with its cycle's deadline, not with the instant the publisher thread sent it: the
        # stamps lie on the 5 ms grid (the simulator extrapolates a late command over its age).
        with m.lock:
            stamps = [m.commands[k].header.stamp.to_sec() for k in range(50)]
        off_grid = max(abs(s - stamps[0] - 0.005 * k) for k, s in enumerate(stamps))
        self.assertLess(off_grid, 20e-6)

    def test_2_empty_buffer_holds_and_counts_underruns(self):
        m = self.monitor
        hold, state = self.held()
        self.assertEqual(state.mode, ControllerState.MODE_HOLDING)
        self.assertGreater(state.underruns, 0)
        k = m.latest_cycle()
        for j, name in enumerate(self.names):
            self.assertAlmostEqual(m.joint(k, name), hold.leg_positions[j], 9)

    def test_2b_a_trajectory_in_no_frame_or_another_is_refused(self):
        m = self.monitor
        hold, state = self.held()
        applied = state.trajectories_applied
        for i, frame in enumerate(["", "odom"]):
            msg = bend(hold, m.now_cycle() + 40, 100, 0.3, 150 + i)
            msg.header.frame_id = frame
            self.send(msg)
        rospy.sleep(0.8)
        state = m.fresh_state()
        self.assertEqual(state.trajectories_applied, applied)
        self.assertEqual(state.mode, ControllerState.MODE_HOLDING)
        knee = self.names[3]
        self.assertAlmostEqual(m.joint(m.latest_cycle(), knee), hold.leg_positions[3], 9)

    def test_3_replacement_keeps_the_past(self):
        m = self.monitor
        hold, _ = self.held()
        k_a = m.now_cycle() + 40
        a = bend(hold, k_a, 400, 0.15, 101)
        self.send(a)
        rospy.sleep(0.3)
        # Replace from 200 samples into a with a motion continuing a there.
        k_b = k_a + 200
        b = bend(a.samples[200], k_b, 300, -0.1, 102)
        self.assertLess(m.now_cycle() + 20, k_b)
        self.send(b)
        m.wait(lambda: m.arrival and m.arrival[-1] > k_b + 300, 10.0, "the end of b")
        knee = self.names[3]
        for k in range(k_a, k_b):
            self.assertAlmostEqual(m.joint(k, knee), a.samples[k - k_a].leg_positions[3], 9, "cycle %d" % k)
        for k in range(k_b, k_b + 300):
            self.assertAlmostEqual(m.joint(k, knee), b.samples[k - k_b].leg_positions[3], 9, "cycle %d" % k)
        state = m.wait_state_after(k_b + 300)
        self.assertEqual(state.active_trajectory_id, 102)

    def test_4_splicing_while_the_loop_runs_loses_no_cycle(self):
        m = self.monitor
        hold, state = self.held()
        applied_before = state.trajectories_applied
        first = m.latest_cycle()
        start = hold
        # Each splice starts LEAD cycles ahead: 0.5 s, so that a host stalling this process or the controller for a
        # while (vCPU steal) does not make it arrive after its start, which is the controller's refusal, not a loss.
        lead = 100
        for i in range(30):
            k0 = m.now_cycle() + lead
            msg = bend(start, k0, 200, 0.05 * (1 + i % 3), 200 + i)
            self.send(msg)
            rospy.sleep(0.05)
            # The next one continues this one where it will start (about 10 cycles later).
            start = msg.samples[min(len(msg.samples) - 1, m.now_cycle() + lead - k0)]
        last = m.latest_cycle()
        m.wait(lambda: m.arrival[-1] > last + 400, 10.0, "the end of the splices")
        with m.lock:
            window = [c for c in m.arrival if first <= c <= last + 400]
        self.assertEqual(window, list(range(first, last + 401)), "commands missing or repeated")
        state = m.wait_state_after(last + 400)
        self.assertEqual(state.trajectories_applied - applied_before, 30)
        self.assertEqual(state.trajectories_refused, 0)

    def test_5_empty_trajectory_stops_at_the_next_touch_down(self):
        m = self.monitor
        hold, _ = self.held()
        k0 = m.now_cycle() + 40
        walk = bend(hold, k0, 600, 0.1, 300, swing=(100, 300))
        self.send(walk)
        m.wait(lambda: m.arrival[-1] > k0 + 150, 10.0, "the swing")
        empty = LowerBodyTrajectory()
        empty.header.frame_id = "map"
        empty.id = 301
        empty.start_index = m.now_cycle() + 20
        empty.dt = 0.005
        empty.joint_names = self.names
        self.send(empty)
        m.wait(lambda: m.arrival[-1] > k0 + 450, 10.0, "after the touch-down")
        touch_down = k0 + 300
        knee = self.names[3]
        touch_down_knee = walk.samples[300].leg_positions[3]
        self.assertAlmostEqual(m.joint(touch_down, knee), touch_down_knee, 9)
        for k in range(touch_down, k0 + 450):
            self.assertAlmostEqual(m.joint(k, knee), touch_down_knee, 9, "cycle %d" % k)
        state = m.wait_state_after(k0 + 450)
        self.assertEqual(state.buffer_end, touch_down + 1)
        self.assertEqual(state.mode, ControllerState.MODE_HOLDING)

    def test_6_stop_finishes_the_step_holds_and_refuses_until_start(self):
        m = self.monitor
        hold, _ = self.held()
        k0 = m.now_cycle() + 40
        walk = bend(hold, k0, 600, 0.1, 400, swing=(100, 300))
        self.send(walk)
        m.wait(lambda: m.arrival[-1] > k0 + 150, 10.0, "the swing")
        self.signal(StartSignal.STOP)
        m.wait(lambda: m.arrival[-1] > k0 + 450, 10.0, "after the touch-down")
        knee = self.names[3]
        touch_down_knee = walk.samples[300].leg_positions[3]
        for k in range(k0 + 300, k0 + 450):
            self.assertAlmostEqual(m.joint(k, knee), touch_down_knee, 9, "cycle %d" % k)
        state = m.wait_state_after(k0 + 450)
        self.assertEqual(state.mode, ControllerState.MODE_HOLDING)
        applied = state.trajectories_applied
        refused_late = bend(state.last_sample, m.now_cycle() + 40, 100, 0.1, 401)
        self.send(refused_late)
        rospy.sleep(0.5)
        self.assertEqual(m.fresh_state().trajectories_applied, applied)
        self.signal(StartSignal.START)
        rospy.sleep(0.2)
        k1 = m.now_cycle() + 40
        self.send(bend(state.last_sample, k1, 100, 0.1, 402))
        m.wait(lambda: m.arrival[-1] > k1 + 10, 10.0, "the new trajectory")
        self.assertEqual(m.wait_state_after(k1 + 10).active_trajectory_id, 402)


if __name__ == "__main__":
    rostest.rosrun("replan_control", "controller_node", ControllerNodeTest)
