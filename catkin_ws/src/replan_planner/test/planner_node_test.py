#!/usr/bin/python3
"""rostest: the planner node rejects bad input with a reason, keeps running and still plans."""
import math
import struct
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import PoseStamped, TransformStamped
from replan_msgs.msg import (ControllerState, Goal, LowerBodyTrajectory, Obstacle3D, Obstacles3D, PlannerStatus,
                             StartSignal)
from diagnostic_msgs.msg import DiagnosticArray
from sensor_msgs.msg import PointCloud2, PointField
from visualization_msgs.msg import MarkerArray

NS = "/replan/"


class PlannerNodeBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("planner_node_test")
        cls.status = None
        cls.statuses = []
        cls.trajectories = []
        cls.cells = None
        cls.diagnostic = None
        rospy.Subscriber(NS + "planner/status", PlannerStatus, cls._on_status)
        rospy.Subscriber("/diagnostics", DiagnosticArray, cls._on_diagnostics)
        rospy.Subscriber(NS + "planner/trajectory", LowerBodyTrajectory, cls._on_trajectory)
        rospy.Subscriber(NS + "planner/occupied_cells", MarkerArray, cls._on_cells)
        cls.static_tf = tf2_ros.StaticTransformBroadcaster()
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
    def _on_diagnostics(cls, msg):
        for d in msg.status:
            if d.name == "replan_planner: replanning":
                cls.diagnostic = d

    @classmethod
    def _on_trajectory(cls, msg):
        cls.trajectories.append(msg)

    @classmethod
    def _on_cells(cls, msg):
        cls.cells = [p for m in msg.markers for p in m.points]

    def occupied_near(self, x, y, z, tolerance=0.03):
        return any(abs(p.x - x) <= tolerance and abs(p.y - y) <= tolerance and abs(p.z - z) <= tolerance
                   for p in (self.cells or []))

    @staticmethod
    def cloud(frame, points):
        c = PointCloud2()
        c.header.frame_id = frame
        c.header.stamp = rospy.Time.now()
        c.height, c.width = 1, len(points)
        c.fields = [PointField(n, 4 * i, PointField.FLOAT32, 1) for i, n in enumerate("xyz")]
        c.point_step, c.row_step = 12, 12 * len(points)
        c.data = b"".join(struct.pack("fff", *p) for p in points)
        return c

    @staticmethod
    def wait_until(condition, timeout):
        deadline = time.time() + timeout
        while time.time() < deadline and not rospy.is_shutdown():
            if condition():
                return True
            time.sleep(0.05)
        return condition()

    def wait_for(self, predicate, timeout=10.0):
        return self.wait_until(lambda: self.status is not None and predicate(self.status), timeout)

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
        # A message published before the planner's subscriber is connected is lost, and a lost NaN goal is not
        # rejected: wait for every connection (a fixed sleep failed once on a loaded machine).
        pubs = [self.goal_pub, self.nav_pub, self.obstacles_pub, self.cloud_pub, self.start_pub, self.state_pub]
        self.assertTrue(self.wait_until(lambda: all(p.get_num_connections() > 0 for p in pubs), 30.0),
                        "the planner never subscribed to: %s" %
                        [p.resolved_name for p in pubs if p.get_num_connections() == 0])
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
                        "goal in collision not reported: state %d, %s" % (self.status.state, self.status.message))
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

        # A cloud from a camera frame: tf puts it in the map. The camera stands at (3.0, 2.5, 1.0) looking along -y, so
        # its points 1 m ahead and 0.5 m up (a short row along its y) land at y = 1.5, z = 1.5, x = 2.9 .. 3.1. Taken in
        # the map frame, they would lie around (1.0, 0.0, 0.5).
        t = TransformStamped()
        t.header.stamp = rospy.Time.now()
        t.header.frame_id = "map"
        t.child_frame_id = "test_camera"
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = 3.0, 2.5, 1.0
        t.transform.rotation.z, t.transform.rotation.w = -math.sin(math.pi / 4), math.cos(math.pi / 4)
        self.static_tf.sendTransform(t)
        time.sleep(1.0)  # the planner's listener receives the latched static transform
        nan = float("nan")
        row = [(1.0, -0.1 + 0.01 * i, 0.5) for i in range(21)] + [(nan, 0.0, 0.0), (1.0, nan, 0.0)]
        rejected = self.rejected()
        self.cloud_pub.publish(self.cloud("test_camera", row))
        deadline = time.time() + 10.0
        while time.time() < deadline and not self.occupied_near(3.0, 1.5, 1.5):
            time.sleep(0.1)
        self.assertTrue(self.occupied_near(3.0, 1.5, 1.5), "camera cloud not at (3.0, 1.5, 1.5) in the map")
        self.assertTrue(self.occupied_near(2.9, 1.5, 1.5) and self.occupied_near(3.1, 1.5, 1.5),
                        "camera cloud's row not along x in the map")
        self.assertFalse(self.occupied_near(1.0, 0.0, 0.5, 0.15), "camera cloud taken in the map frame")
        self.assertEqual(self.rejected(), rejected, "a camera cloud with NaN points counted as rejected: %s" %
                         self.status.message)

        # A cloud in a frame tf does not know: rejected with the frame's name, counted.
        # Past ~max_cloud_rate's interval (or the cloud is just dropped) and the node's 1 s warm-up after it began
        # listening to tf (in which an unknown frame is waited for).
        time.sleep(1.5)
        self.cloud_pub.publish(self.cloud("nowhere_camera", row))
        self.assertTrue(self.wait_for(lambda s: s.rejected_inputs >= rejected + 1), "unknown cloud frame not rejected")
        self.assertIn("points", self.status.message)
        self.assertIn("nowhere_camera", self.status.message)

        # A flood of point clouds, in the map and in the camera frame: the node drops most and keeps answering.
        wall = [(3.5, -1.5 + 0.01 * i, 0.5) for i in range(100)]
        for i in range(300):
            self.cloud_pub.publish(self.cloud("map", wall) if i % 2 else self.cloud("test_camera", row))

        # A valid goal: a trajectory comes out.
        self.goal_pub.publish(self.goal(1.0, 0.5, 0.0))
        self.assertTrue(self.wait_for(lambda s: s.state == PlannerStatus.STATE_EXECUTING, 30.0),
                        "no plan for a valid goal: %s" % self.status.message)
        deadline = time.time() + 10.0
        while not self.trajectories and time.time() < deadline:
            time.sleep(0.05)
        self.assertTrue(self.trajectories, "no trajectory published")
        # Its latency is a new goal's, which the run results keep apart from the replanning latency.
        self.assertTrue(self.wait_for(lambda s: s.latency_source == PlannerStatus.LATENCY_GOAL, 5.0),
                        "the goal's trajectory reported latency source %d" % self.status.latency_source)
        self.assertGreater(self.status.replan_latency_ms, 0.0)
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
        # The stop answered an obstacle update: that is the replanning latency.
        answered = [s for s in self.statuses[n_status:] if s.plan_id > far_id and "teleported" in s.replan_reason]
        self.assertTrue(answered and answered[0].latency_source == PlannerStatus.LATENCY_ENVIRONMENT and
                        answered[0].replan_latency_ms > 0.0,
                        "the stop after the teleport: %s" % [(s.plan_id, s.latency_source, s.replan_latency_ms)
                                                             for s in answered])
        time.sleep(0.5)  # let a last trajectory arrive
        # Whatever was sent after the teleport stops short of the crate: the waist ends well away from it.
        for t in self.trajectories:
            if t.id <= far_id:
                continue
            end = t.samples[-1].base_pose.position
            self.assertGreater(math.hypot(end.x - 3.0, end.y + 1.2), 0.4,
                               "trajectory %d walks into the teleported crate" % t.id)


    def test_diagnostics(self):
        # After test_bad_input (unittest runs the tests by name): its rejected inputs are on /diagnostics, at 1 Hz.
        self.assertTrue(self.wait_until(lambda: self.diagnostic is not None, 10.0), "no planner diagnostics")
        rejected = self.status.rejected_inputs
        self.assertTrue(self.wait_until(lambda: {v.key: v.value for v in self.diagnostic.values}.get(
            "rejected inputs") == str(rejected), 5.0), "diagnostics' rejected inputs are not the status' %d: %s" %
            (rejected, self.diagnostic.values))
        values = {v.key: v.value for v in self.diagnostic.values}
        for key in ("state", "committed steps saved", "committed steps lost", "last change", "last change: refused"):
            self.assertIn(key, values)
        self.assertEqual(values["committed steps lost"], str(self.status.committed_lost))
        self.assertEqual(self.diagnostic.hardware_id, "hrp2c")


if __name__ == "__main__":
    rostest.rosrun("replan_planner", "planner_node_bad_input", PlannerNodeBadInput)
