#!/usr/bin/python3
"""The simulator alone: the robot stands on its weight, the scripted box moves on the motion-capture flow, the
depth camera sees the obstacles, tf has map -> odom -> base_link; a command that moves a welded joint is refused."""
import math
import unittest

import rospy
import rostest
import tf2_ros
from replan_msgs.msg import JointCommand, MeasuredState, Obstacles3D
from sensor_msgs.msg import JointState, PointCloud2

WELDED = "l_elbow"  # hrp2c's upper body is welded at the config's posture (~humanoid/weld_upper_body, default on)
MOVED = "l_knee"


class SimStanding(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_sim_standing")

    def test_flows(self):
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

    def test_welded_joint_commands(self):
        # After test_flows (alphabetical order): the knee target moves 0.03 rad, first with the elbow off its weld.
        start = rospy.wait_for_message("/joint_states", JointState, timeout=20)
        q = dict(zip(start.name, start.position))
        pub = rospy.Publisher("/replan/joint_command", JointCommand, queue_size=10, latch=True)
        rospy.sleep(1.0)  # the simulator subscribes

        def send(cycle, elbow_offset):
            cmd = JointCommand()
            cmd.header.stamp = rospy.Time.now()
            cmd.cycle = cycle
            cmd.name = list(start.name)
            cmd.position = [q[n] + (0.03 if n == MOVED else elbow_offset if n == WELDED else 0.0) for n in cmd.name]
            cmd.velocity = [0.0] * len(cmd.name)
            pub.publish(cmd)
            rospy.sleep(1.0)
            return dict(zip(cmd.name, rospy.wait_for_message("/joint_states", JointState, timeout=10).position))

        refused = send(1, 0.1)
        self.assertAlmostEqual(refused[MOVED], q[MOVED], delta=0.005, msg="a command moving a welded joint was played")
        self.assertEqual(refused[WELDED], q[WELDED])
        accepted = send(2, 0.0)
        self.assertAlmostEqual(accepted[MOVED], q[MOVED] + 0.03, delta=0.005)
        self.assertEqual(accepted[WELDED], q[WELDED])


if __name__ == "__main__":
    rostest.rosrun("replan_bullet_sim", "test_sim_standing", SimStanding)
