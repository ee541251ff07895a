#!/usr/bin/python3
"""rostest: the planner node rejects bad input with a reason, keeps running and still plans."""
import math
import struct
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import PoseStamped
from replan_msgs.msg import (ControllerState, Goal, LowerBodyTrajectory, Obstacle3D, Obstacles3D, PlannerStatus,
                             StartSignal)
from sensor_msgs.msg import PointCloud2, PointField

NS = "/replan/"


class PlannerNodeBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("planner_node_test")
        cls.status = None
        cls.statuses = []
        cls.trajectories = []
        rospy.Subscriber(NS + "planner/status", PlannerStatus, cls._on_status)
        rospy.Subscriber(NS + "planner/trajectory", LowerBodyTrajectory, cls._on_trajectory)
        cls.goal_pub = rospy.Publisher(NS + "goal", Goal, queue_size=10)
        cls.nav_pub = rospy.Publisher("/move_base_simple/goal", PoseStamped, queue_size=10)
        cls.obstacles_pub = rospy.Publisher(NS + "obstacles_3d", Obstacles3D, queue_size=10)
        cls.cloud_pub = rospy.Publisher(NS + "points", PointCloud2, queue_size=100)
        cls.start_pub = rospy.Publisher(NS + "start", StartSignal, queue_size=1, latch=True)
        cls.state_pub = rospy.Publisher(NS + "controller/state", ControllerState, queue_size=10)
        # The node loads (or on a fresh machine precomputes) its swept volumes before it publishes a status.
        deadline = time.time() + 500.0
        while cls.status is None and time.time() < deadline and not rospy.is_shutdown():
            time.sleep(0.2)

    @classmethod
    def _on_status(cls, msg):
        cls.status = msg
        cls.statuses.append(msg)

    @classmethod
    def _on_trajectory(cls, msg):
        cls.trajectories.append(msg)

    def wait_for(self, predicate, timeout=10.0):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            if self.status is not None and predicate(self.status):
                return True
            time.sleep(0.05)
        return False

    def rejected(self):
        return self.status.rejected_inputs

    def goal(self, x, y, yaw, frame="map"):
        g = Goal()
        g.header.frame_id = frame
        g.header.stamp = rospy.Time.now()
        g.x, g.y, g.yaw = x, y, yaw
        return g

    def box(self, oid, x, y, z, size=(0.3, 0.3, 0.6), q=(0.0, 0.0, 0.0, 1.0)):
        o = Obstacle3D()
        o.id = oid
        o.shape = Obstacle3D.BOX
        o.size = list(size)
        o.pose.position.x, o.pose.position.y, o.pose.position.z = x, y, z
        o.pose.orientation.x, o.pose.orientation.y, o.pose.orientation.z, o.pose.orientation.w = q
        return o

    def obstacles(self, *obs, frame="map"):
        m = Obstacles3D()
        m.header.frame_id = frame
        m.header.stamp = rospy.Time.now()
        m.obstacles = list(obs)
        return m

    def start(self):
        s = StartSignal()
        s.header.frame_id = "map"
        s.header.stamp = rospy.Time.now()
        s.command = StartSignal.START
        self.start_pub.publish(s)
        st = ControllerState()
        st.header.stamp = rospy.Time.now()
        st.mode = ControllerState.MODE_RUNNING
        st.cycle = 100
        st.dt = 0.005
        self.state_pub.publish(st)

    def test_bad_input(self):
        self.assertIsNotNone(self.status, "planner status never arrived")
        time.sleep(0.5)  # let the publishers connect
        self.start()
        before = self.rejected()
        # NaN, inf, unknown frame, a non-unit quaternion, a rotated 2D Nav Goal.
        self.goal_pub.publish(self.goal(float("nan"), 0.0, 0.0))
        self.assertTrue(self.wait_for(lambda s: s.rejected_inputs >= before + 1), "NaN goal not rejected")
        self.assertIn("goal", self.status.message)
        self.goal_pub.publish(self.goal(1.0, float("inf"), 0.0))
        self.goal_pub.publish(self.goal(1.0, 0.0, 0.0, frame="odom"))
        self.assertTrue(self.wait_for(lambda s: s.rejected_inputs >= before + 3), "inf / unknown frame not rejected")
        self.assertIn("frame_id", self.status.message)
        nav = PoseStamped()
        nav.header.frame_id = "map"
        nav.header.stamp = rospy.Time.now()
        nav.pose.orientation.w = 2.0  # not a unit quaternion
        self.nav_pub.publish(nav)
        self.obstacles_pub.publish(self.obstacles(self.box("nan_box", float("nan"), 0.0, 0.3)))
        self.obstacles_pub.publish(self.obstacles(self.box("q_box", 1.0, 1.0, 0.3, q=(0.0, 0.0, 0.5, 0.5))))
        self.assertTrue(self.wait_for(lambda s: s.rejected_inputs >= before + 6), "bad poses not all rejected")
        self.assertEqual(len(self.trajectories), 0, "a trajectory was sent on bad input")

        # Goal in collision, then outside the map: FAILED with a reason, nothing sent.
        self.obstacles_pub.publish(self.obstacles(self.box("crate", 2.0, 0.0, 0.3)))
        time.sleep(0.3)
        self.goal_pub.publish(self.goal(2.0, 0.0, 0.0))
        self.assertTrue(self.wait_for(lambda s: s.state == PlannerStatus.STATE_FAILED and "goal" in s.message, 10.0),
                        "goal in collision not reported")
        self.goal_pub.publish(self.goal(10.0, 0.0, 0.0))
        self.assertTrue(self.wait_for(lambda s: "outside the map" in s.message, 10.0), "goal outside map not reported")
        self.assertEqual(len(self.trajectories), 0)

        # A start in collision: a box where the robot stands. FAILED with a reason, nothing sent.
        self.obstacles_pub.publish(self.obstacles(self.box("crate", 2.0, 0.0, 0.3), self.box("on_feet", 0.0, 0.0, 0.3)))
        time.sleep(0.3)
        self.goal_pub.publish(self.goal(1.0, 0.5, 0.0))
        self.assertTrue(self.wait_for(lambda s: s.state == PlannerStatus.STATE_FAILED and "start" in s.message, 10.0),
                        "start in collision not reported: %s" % self.status.message)
        self.assertEqual(len(self.trajectories), 0)
        self.obstacles_pub.publish(self.obstacles(self.box("crate", 2.0, 0.0, 0.3)))
        time.sleep(0.3)

        # A flood of point clouds: the node drops most and keeps answering.
        cloud = PointCloud2()
        cloud.header.frame_id = "map"
        cloud.height, cloud.width = 1, 100
        cloud.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
        cloud.point_step, cloud.row_step = 12, 1200
        cloud.data = b"".join(struct.pack("fff", 3.5, -1.5 + 0.01 * i, 0.5) for i in range(100))
        for _ in range(300):
            cloud.header.stamp = rospy.Time.now()
            self.cloud_pub.publish(cloud)

        # A valid goal: a trajectory comes out.
        self.goal_pub.publish(self.goal(1.0, 0.5, 0.0))
        self.assertTrue(self.wait_for(lambda s: s.state == PlannerStatus.STATE_EXECUTING, 30.0),
                        "no plan for a valid goal: %s" % self.status.message)
        deadline = time.time() + 10.0
        while not self.trajectories and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(self.trajectories, "no trajectory published")
        t = self.trajectories[-1]
        self.assertEqual(len(t.joint_names), 12)
        self.assertGreater(len(t.samples), 100)
        self.assertTrue(all(math.isfinite(v) for s in t.samples[:50] for v in s.leg_positions))

        # A far goal (a walk of many seconds), then the crate teleports onto it in one update: the node says so, and
        # sends nothing but a stop.
        plan_id = self.status.plan_id
        self.goal_pub.publish(self.goal(3.0, -1.2, 0.0))
        self.assertTrue(self.wait_for(lambda s: s.plan_id > plan_id and s.state == PlannerStatus.STATE_EXECUTING, 30.0),
                        "no plan for the far goal: %s" % self.status.message)
        far_id = self.status.plan_id
        deadline = time.time() + 10.0
        while not any(t.id >= far_id for t in self.trajectories) and time.time() < deadline:
            time.sleep(0.05)
        n_status = len(self.statuses)
        self.obstacles_pub.publish(self.obstacles(self.box("crate", 3.0, -1.2, 0.3)))
        deadline = time.time() + 10.0
        while time.time() < deadline and not any("teleported" in s.replan_reason for s in self.statuses[n_status:]):
            time.sleep(0.05)
        self.assertTrue(any("teleported" in s.replan_reason for s in self.statuses[n_status:]),
                        "teleport not in any replan reason: %s" % [s.replan_reason for s in self.statuses[n_status:]])
        self.assertTrue(self.wait_for(lambda s: s.state in (PlannerStatus.STATE_STOPPING, PlannerStatus.STATE_FAILED),
                                      10.0), "walking on towards a goal in collision: %s" % self.status.message)
        time.sleep(0.5)  # let a last trajectory arrive
        # Whatever was sent after the teleport stops short of the crate: the waist ends well away from it.
        for t in self.trajectories:
            if t.id <= far_id:
                continue
            end = t.samples[-1].base_pose.position
            self.assertGreater(math.hypot(end.x - 3.0, end.y + 1.2), 0.4,
                               "trajectory %d walks into the teleported crate" % t.id)


if __name__ == "__main__":
    rostest.rosrun("replan_core", "planner_node_bad_input", PlannerNodeBadInput)
