#!/usr/bin/python3
"""The simulator alone: the robot stands on its weight, the scripted box moves on the motion-capture flow, the
depth camera sees the obstacles, tf has map -> odom -> base_link."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from replan_msgs.msg import MeasuredState, Obstacles3D
from sensor_msgs.msg import PointCloud2


class SimStanding(unittest.TestCase):
    def test_flows(self):
        rospy.init_node("test_sim_standing")
        state = rospy.wait_for_message("/replan/measured_state", MeasuredState, timeout=20)
        total = state.left_normal_force + state.right_normal_force
        self.assertAlmostEqual(total, 57.8 * 9.81, delta=0.05 * 57.8 * 9.81)
        self.assertAlmostEqual(state.base_pose.position.z, 0.70, delta=0.02)
        first = rospy.wait_for_message("/replan/mocap/obstacles_3d", Obstacles3D, timeout=10)
        self.assertEqual(sorted(o.id for o in first.obstacles), ["ball", "box"])
        self.assertEqual(first.header.frame_id, "map")
        rospy.sleep(2.0)
        later = rospy.wait_for_message("/replan/mocap/obstacles_3d", Obstacles3D, timeout=10)
        box0 = [o for o in first.obstacles if o.id == "box"][0].pose.position.y
        box1 = [o for o in later.obstacles if o.id == "box"][0].pose.position.y
        self.assertLess(box1, box0 - 0.2, "the scripted box does not move")
        cloud = rospy.wait_for_message("/replan/points", PointCloud2, timeout=10)
        self.assertEqual(cloud.header.frame_id, "head_camera")
        self.assertGreater(cloud.width * cloud.height, 0)
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t = buf.lookup_transform("map", "base_link", rospy.Time(0), rospy.Duration(10.0))
        self.assertAlmostEqual(t.transform.translation.z, 0.70, delta=0.02)
        self.assertTrue(math.isfinite(t.transform.rotation.w))


if __name__ == "__main__":
    rostest.rosrun("replan_bullet_sim", "test_sim_standing", SimStanding)
