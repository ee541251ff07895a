#!/usr/bin/python3
"""Pose overrides of the simulator's obstacles, directly and through the interactive-marker server."""
import math
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Pose
from replan_msgs.msg import Obstacle3D, Obstacles3D
from visualization_msgs.msg import InteractiveMarkerFeedback, InteractiveMarkerInit


def pose(x, y, z, yaw=0.0, qscale=1.0):
    p = Pose()
    p.position.x, p.position.y, p.position.z = x, y, z
    p.orientation.z, p.orientation.w = qscale * math.sin(0.5 * yaw), qscale * math.cos(0.5 * yaw)
    return p


class ObstacleDrag(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_obstacle_drag")
        cls.latest = None
        rospy.Subscriber("/replan/mocap/obstacles_3d", Obstacles3D, lambda m: setattr(cls, "latest", m))
        cls.pub = rospy.Publisher("/replan/sim/obstacle_override", Obstacles3D, queue_size=10)
        cls.feedback = rospy.Publisher("/replan/obstacle_markers/feedback", InteractiveMarkerFeedback, queue_size=10)
        deadline = time.time() + 30
        while cls.latest is None and time.time() < deadline:
            time.sleep(0.1)
        while cls.pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)

    def obstacle(self, oid):
        msg = self.latest
        self.assertIsNotNone(msg, "no motion capture")
        return [o for o in msg.obstacles if o.id == oid][0]

    def override(self, oid, p, frame="map"):
        msg = Obstacles3D(obstacles=[Obstacle3D(id=oid, pose=p)])
        msg.header.stamp = rospy.Time.now()
        msg.header.frame_id = frame
        self.pub.publish(msg)

    def wait_at(self, oid, x, y, z, yaw, timeout=5.0):
        """Waits until the motion capture reports obstacle oid at (x, y, z, yaw); returns the last pose seen."""
        deadline = time.time() + timeout
        while True:
            p = self.obstacle(oid).pose
            got_yaw = 2.0 * math.atan2(p.orientation.z, p.orientation.w)
            if max(abs(p.position.x - x), abs(p.position.y - y), abs(p.position.z - z), abs(got_yaw - yaw)) < 1e-3:
                return p
            if time.time() > deadline:
                self.fail("%s at (%.3f %.3f %.3f, yaw %.3f), expected (%.3f %.3f %.3f, yaw %.3f)"
                          % (oid, p.position.x, p.position.y, p.position.z, got_yaw, x, y, z, yaw))
            time.sleep(0.05)

    def test_1_override_moves_a_static_obstacle(self):
        self.override("ball", pose(2.5, 0.5, 0.6, 0.5))
        self.wait_at("ball", 2.5, 0.5, 0.6, 0.5)

    def test_2_override_holds_a_scripted_obstacle(self):
        self.override("box", pose(1.0, -0.5, 0.15, -0.3))
        self.wait_at("box", 1.0, -0.5, 0.15, -0.3)
        time.sleep(1.0)  # its script would move it 0.4 m in that time
        self.wait_at("box", 1.0, -0.5, 0.15, -0.3, timeout=0.1)

    def test_3_bad_overrides_change_nothing(self):
        self.override("ball", pose(2.2, 0.2, 0.5))
        self.wait_at("ball", 2.2, 0.2, 0.5, 0.0)
        self.override("ball", pose(float("nan"), 0.0, 0.5))
        self.override("ball", pose(1.0, 0.0, float("inf")))
        self.override("ball", pose(1.0, 0.0, 0.5, qscale=1.5))
        self.override("ball", pose(1.0, 0.0, 0.5, qscale=0.0))
        self.override("ball", pose(1.0, 0.0, 0.5), frame="odom")
        self.override("crate", pose(1.0, 0.0, 0.5))
        time.sleep(1.0)
        self.wait_at("ball", 2.2, 0.2, 0.5, 0.0, timeout=0.1)
        self.assertEqual(sorted(o.id for o in self.latest.obstacles), ["ball", "box"])

    def test_4_interactive_marker_drag_moves_the_obstacle(self):
        update = rospy.wait_for_message("/replan/obstacle_markers/update_full", InteractiveMarkerInit, timeout=10)
        handle = [m for m in update.markers if m.name == "ball"]
        self.assertTrue(handle, "no drag handle for the ball")
        # The handle (0.3 m) floats over the ball's top: dragged, the ball goes where it went, lowered by as much.
        ball = self.obstacle("ball")
        lift = handle[0].pose.position.z - ball.pose.position.z
        self.assertGreater(lift, ball.size[0] + 0.15, "the handle is not above the ball")
        self.assertLess(handle[0].scale, 0.5, "the handle is not of the fixed size")
        deadline = time.time() + 10
        while self.feedback.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        for event, x in ((InteractiveMarkerFeedback.MOUSE_DOWN, 2.0), (InteractiveMarkerFeedback.POSE_UPDATE, 1.8),
                         (InteractiveMarkerFeedback.MOUSE_UP, 1.6)):
            fb = InteractiveMarkerFeedback(client_id="test", marker_name="ball", control_name="drag_xy",
                                           event_type=event, pose=pose(x, -0.4, 0.5 + lift, 1.0))
            fb.header.frame_id = "map"
            fb.header.stamp = rospy.Time.now()
            self.feedback.publish(fb)
            time.sleep(0.3)
        self.wait_at("ball", 1.6, -0.4, 0.5, 1.0)


if __name__ == "__main__":
    rostest.rosrun("replan_bringup", "test_obstacle_drag", ObstacleDrag)
