#!/usr/bin/python3
"""rostest of the server with the controller: verdicts on the server status, only accepted trajectories reach the
controller (a late or discontinuous one leaves the current one playing), NaN rejected, relays and markers."""
import copy
import math
import os
import sys
import threading
import unittest

import rospkg
import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Point32
from replan_msgs.msg import (ControllerState, FloorZone, FloorZones, Footstep, Footsteps, Goal, LowerBodyTrajectory,
                             Obstacle3D, Obstacles3D, ServerStatus, StartSignal)
from visualization_msgs.msg import MarkerArray

sys.path.insert(0, os.path.join(rospkg.RosPack().get_path("replan_control"), "test"))
from replan_test_trajectories import ControllerMonitor, bend, leg_joint_names, wait_connected  # noqa: E402

NS = "/replan"
GATE = "replan_server: trajectory gate"


def gate_value(diagnostics, key):
    """The server's diagnostic value `key` of its trajectory gate, or None when this array has not the gate."""
    for status in diagnostics.status:
        if status.name == GATE:
            return {kv.key: kv.value for kv in status.values}.get(key)
    return None


def knows_controller(diagnostics, running):
    """The server's diagnostics say it knows the controller's timeline (and, if `running`, a cycle past idle)."""
    gate = [s for s in diagnostics.status if s.name == GATE]
    if not gate or gate[0].level != DiagnosticStatus.OK:
        return False
    return not running or int(gate_value(diagnostics, "controller cycle (estimated)")) > 0


class Inbox:
    def __init__(self, topic, msg_type):
        self.lock = threading.Lock()
        self.messages = []
        rospy.Subscriber(topic, msg_type, self._on, queue_size=100)

    def _on(self, msg):
        with self.lock:
            self.messages.append(msg)

    def wait(self, predicate, timeout=5.0, what="a message"):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while rospy.Time.now() < end and not rospy.is_shutdown():
            with self.lock:
                for m in self.messages:
                    if predicate(m):
                        return m
            rospy.sleep(0.01)
        raise AssertionError("timed out waiting for " + what)

    def count(self, predicate):
        with self.lock:
            return sum(1 for m in self.messages if predicate(m))


class ServerNodeTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("server_node_test")
        cls.monitor = ControllerMonitor(NS)
        cls.status = Inbox(NS + "/server/status", ServerStatus)
        cls.relayed_obstacles = Inbox(NS + "/obstacles_3d", Obstacles3D)
        cls.relayed_start = Inbox(NS + "/start", StartSignal)
        cls.diagnostics = Inbox("/diagnostics", DiagnosticArray)
        cls.markers = Inbox(NS + "/server/markers", MarkerArray)
        cls.traj_pub = rospy.Publisher(NS + "/planner/trajectory", LowerBodyTrajectory, queue_size=10)
        cls.start_pub = rospy.Publisher(NS + "/start_request", StartSignal, queue_size=10)
        cls.obstacles_pub = rospy.Publisher(NS + "/mocap/obstacles_3d", Obstacles3D, queue_size=10)
        cls.goal_pub = rospy.Publisher(NS + "/goal", Goal, queue_size=10)
        cls.zones_pub = rospy.Publisher(NS + "/floor_zones", FloorZones, queue_size=10)
        cls.footsteps_pub = rospy.Publisher(NS + "/footsteps", Footsteps, queue_size=10)
        cls.names = leg_joint_names()
        cls.monitor.wait(lambda: cls.monitor.state is not None, 20.0, "the controller")
        cls.diagnostics.wait(lambda m: knows_controller(m, False), 20.0, "the server knowing the controller's timeline")
        wait_connected([cls.traj_pub, cls.start_pub, cls.obstacles_pub, cls.goal_pub, cls.zones_pub, cls.footsteps_pub])

    def verdict_of(self, traj_id):
        return self.status.wait(lambda m: m.trajectory_id == traj_id, 5.0, "the verdict on %d" % traj_id)

    def held(self):
        return self.monitor.fresh_state().last_sample

    def test_1_trajectory_before_start_is_rejected(self):
        self.traj_pub.publish(bend(self.held(), 100, 200, 0.1, 1))
        status = self.verdict_of(1)
        self.assertEqual(status.verdict, ServerStatus.REJECTED_NOT_STARTED, status.reason)
        self.assertGreater(len(status.reason), 0)

    def test_2_start_is_relayed_and_starts_the_controller(self):
        msg = StartSignal()
        msg.command = StartSignal.START
        self.start_pub.publish(msg)
        self.relayed_start.wait(lambda m: m.command == StartSignal.START, 5.0, "the relayed start")
        self.monitor.wait(lambda: self.monitor.state.mode != ControllerState.MODE_IDLE, 5.0, "a running controller")
        self.diagnostics.wait(lambda m: knows_controller(m, True), 5.0, "the timeline of a running controller")

    def test_3_late_discontinuous_and_nan_are_rejected_and_the_current_trajectory_kept(self):
        m = self.monitor
        a = bend(self.held(), 0, 1000, 0.15, 10)
        k_a = a.start_index = m.now_cycle() + 60  # the controller holds: any k0 continues it
        self.traj_pub.publish(a)
        self.assertEqual(self.verdict_of(10).verdict, ServerStatus.ACCEPTED, self.verdict_of(10).reason)
        m.wait(lambda: m.arrival[-1] > k_a + 10, 5.0, "trajectory 10 playing")

        late = bend(a.samples[m.now_cycle() - k_a], 0, 200, -0.1, 11)
        now = late.start_index = m.now_cycle()  # starts at the current cycle: no margin
        self.traj_pub.publish(late)
        status = self.verdict_of(11)
        self.assertEqual(status.verdict, ServerStatus.REJECTED_TOO_LATE, status.reason)

        k_jump = m.now_cycle() + 300  # far enough ahead for the time it takes to build it
        start = copy.deepcopy(a.samples[k_jump - k_a])
        start.leg_positions[3] += 0.1  # 0.1 rad jump of the left knee at k0
        self.traj_pub.publish(bend(start, k_jump, 200, 0.0, 12))
        status = self.verdict_of(12)
        self.assertEqual(status.verdict, ServerStatus.REJECTED_DISCONTINUOUS, status.reason)
        self.assertIn(self.names[3], status.reason)

        k_nan = m.now_cycle() + 300
        nan = bend(a.samples[k_nan - k_a], k_nan, 200, 0.05, 13)
        nan.samples[50].leg_positions[7] = float("nan")
        self.traj_pub.publish(nan)
        status = self.verdict_of(13)
        self.assertEqual(status.verdict, ServerStatus.REJECTED_MALFORMED, status.reason)

        # The controller played trajectory 10 all along, through the k0 of every rejected one.
        end = k_a + 1000
        m.wait(lambda: m.arrival[-1] > end + 5, 10.0, "the end of trajectory 10")
        knee = self.names[3]
        for k in range(now, end):
            self.assertAlmostEqual(m.joint(k, knee), a.samples[k - k_a].leg_positions[3], 9, "cycle %d" % k)
        self.assertEqual(m.wait_state_after(end).active_trajectory_id, 10)

        last = self.status.wait(lambda s: s.trajectory_id == 13, 1.0)
        self.assertEqual(last.accepted, 1)
        self.assertEqual(last.rejected_by_verdict[ServerStatus.REJECTED_TOO_LATE], 1)
        self.assertEqual(last.rejected_by_verdict[ServerStatus.REJECTED_DISCONTINUOUS], 1)
        self.assertEqual(last.rejected_by_verdict[ServerStatus.REJECTED_MALFORMED], 1)
        self.assertEqual(last.rejected_by_verdict[ServerStatus.REJECTED_NOT_STARTED], 1)
        self.assertEqual(last.rejected, 4)

    def test_4_a_replacement_continuing_the_buffer_is_accepted(self):
        m = self.monitor
        t = bend(self.held(), 0, 300, 0.1, 20)
        k0 = t.start_index = m.now_cycle() + 60
        self.traj_pub.publish(t)
        self.assertEqual(self.verdict_of(20).verdict, ServerStatus.ACCEPTED, self.verdict_of(20).reason)
        m.wait(lambda: m.arrival[-1] > k0 + 5, 5.0, "trajectory 20")
        self.assertEqual(m.wait_state_after(k0 + 5).active_trajectory_id, 20)

    def test_4b_an_empty_trajectory_through_the_server_stops_the_robot_at_touch_down(self):
        m = self.monitor
        # Start from rest: once trajectory 20 has been played out, the buffer ends in the held posture.
        m.wait(lambda: m.state.mode == ControllerState.MODE_HOLDING, 10.0, "the end of trajectory 20")
        walk = bend(self.held(), 0, 600, 0.1, 30, swing=(100, 300))
        k0 = walk.start_index = m.now_cycle() + 60
        self.traj_pub.publish(walk)
        self.assertEqual(self.verdict_of(30).verdict, ServerStatus.ACCEPTED, self.verdict_of(30).reason)
        m.wait(lambda: m.arrival[-1] > k0 + 150, 10.0, "the swing")
        empty = LowerBodyTrajectory(id=31, dt=0.005, joint_names=self.names)
        empty.header.frame_id = "map"
        empty.start_index = m.now_cycle() + 20
        self.traj_pub.publish(empty)
        self.assertEqual(self.verdict_of(31).verdict, ServerStatus.ACCEPTED, self.verdict_of(31).reason)
        m.wait(lambda: m.arrival[-1] > k0 + 450, 10.0, "after the touch-down")
        knee = self.names[3]
        for k in range(k0 + 300, k0 + 450):
            self.assertAlmostEqual(m.joint(k, knee), walk.samples[300].leg_positions[3], 9, "cycle %d" % k)
        self.assertEqual(m.wait_state_after(k0 + 450).buffer_end, k0 + 301)

    def test_4c_a_walk_from_rest_may_start_where_the_robot_really_stands(self):
        m = self.monitor
        # At rest after trajectory 31: a walk whose base (and CoM) start 12 cm off the held posture, as the planner
        # sends after re-anchoring on the measured feet, is accepted with its reason; the joints continue.
        m.wait(lambda: m.state.mode == ControllerState.MODE_HOLDING, 10.0, "the robot at rest")
        drifted = copy.deepcopy(self.held())
        for p in (drifted.base_pose.position, drifted.com):
            p.x += 0.1
            p.y -= 0.066
        walk = bend(drifted, 0, 400, 0.1, 40)
        k0 = walk.start_index = m.now_cycle() + 60
        self.traj_pub.publish(walk)
        status = self.verdict_of(40)
        self.assertEqual(status.verdict, ServerStatus.ACCEPTED, status.reason)
        self.assertIn("walk from rest re-anchored", status.reason)
        m.wait(lambda: m.arrival[-1] > k0 + 100, 10.0, "trajectory 40")
        self.assertEqual(m.wait_state_after(k0 + 100).active_trajectory_id, 40)
        # The same offset while it plays is a jump of the base: rejected, trajectory 40 kept.
        k1 = m.now_cycle() + 100
        jump = copy.deepcopy(walk.samples[k1 - k0])
        for p in (jump.base_pose.position, jump.com):
            p.x += 0.1
        self.traj_pub.publish(bend(jump, k1, 200, 0.0, 41))
        status = self.verdict_of(41)
        self.assertEqual(status.verdict, ServerStatus.REJECTED_DISCONTINUOUS, status.reason)
        self.assertIn("while walking", status.reason)

    def test_5_obstacles_are_relayed_and_garbage_is_not(self):
        good = Obstacles3D()
        good.header.frame_id = "map"
        o = Obstacle3D(id="box", shape=Obstacle3D.BOX, size=[0.4, 0.4, 0.6])
        o.pose.orientation.w = 1.0
        o.pose.position.x = 3.2
        good.obstacles = [o]
        bad = Obstacles3D()
        bad.header.frame_id = "map"
        b = Obstacle3D(id="nan_box", shape=Obstacle3D.BOX, size=[0.4, 0.4, 0.6])
        b.pose.orientation.w = 1.0
        b.pose.position.y = float("nan")
        bad.obstacles = [b]
        self.obstacles_pub.publish(bad)
        self.obstacles_pub.publish(good)
        self.relayed_obstacles.wait(lambda m: m.obstacles and m.obstacles[0].id == "box", 5.0, "the relayed box")
        rospy.sleep(0.3)
        self.assertEqual(self.relayed_obstacles.count(lambda m: m.obstacles and m.obstacles[0].id == "nan_box"), 0)

    def test_6_goal_zones_and_footsteps_become_markers(self):
        self.goal_pub.publish(Goal(x=5.0, y=0.0, yaw=0.0))
        zone = FloorZone(id="wet")
        zone.polygon.points = [Point32(2.2, -0.6, 0), Point32(2.6, -0.6, 0), Point32(2.6, 0.6, 0)]
        self.zones_pub.publish(FloorZones(zones=[zone]))
        steps = Footsteps(first_uncommitted=2)
        steps.steps = [Footstep(side=Footstep.LEFT, x=0.0, y=0.1), Footstep(side=Footstep.RIGHT, x=0.2, y=-0.1),
                       Footstep(side=Footstep.LEFT, x=0.4, y=0.1)]
        self.footsteps_pub.publish(steps)
        goal = self.markers.wait(lambda a: any(x.ns == "goal" for x in a.markers), 5.0, "the goal marker")
        self.assertAlmostEqual(goal.markers[0].pose.position.x, 5.0)
        zones = self.markers.wait(lambda a: any(x.ns == "floor_zones" for x in a.markers), 5.0, "the zone marker")
        self.assertEqual(len(zones.markers[0].points), 4)  # closed polygon
        feet = self.markers.wait(lambda a: any(x.ns == "footsteps" for x in a.markers), 5.0, "footstep markers")
        self.assertEqual(len([x for x in feet.markers if x.ns == "footsteps"]), 3)
        left, right = feet.markers[0], feet.markers[1]
        self.assertNotEqual((left.color.r, left.color.g), (right.color.r, right.color.g))
        self.assertTrue(math.isclose(left.pose.position.y, 0.1))


if __name__ == "__main__":
    rostest.rosrun("replan_server", "server_node", ServerNodeTest)
