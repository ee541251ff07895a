#!/usr/bin/env python3
"""Publishes a robot standing still at its config's nominal posture, for looking at the model in rviz.

Legs straight, upper body at upper_body_posture, base_link at the straight-leg height above map.
It is the model viewer, not a simulation: it shows exactly what the URDF and config describe.
"""
import math
import xml.etree.ElementTree as ET

import rospy
import tf2_ros
import yaml
from geometry_msgs.msg import TransformStamped
from sensor_msgs.msg import JointState


def main():
    rospy.init_node("model_posture_publisher")
    config_path = rospy.get_param("~config")
    with open(config_path) as f:
        config = yaml.safe_load(f)
    urdf = ET.fromstring(rospy.get_param("robot_description"))
    joints = [j.get("name") for j in urdf.findall("joint") if j.get("type") != "fixed"]
    posture = config.get("upper_body_posture") or {}
    # Straight-leg height of the base above the soles: sum of the z offsets of the left leg's joints.
    by_child = {j.find("child").get("link"): j for j in urdf.findall("joint")}
    link, height = config["legs"]["left"]["sole_frame"], 0.0
    link = link["name"] if isinstance(link, dict) else link  # a frame the config adds: robot_description has it
    while link in by_child:
        j = by_child[link]
        origin = j.find("origin")
        height -= float(origin.get("xyz").split()[2]) if origin is not None else 0.0
        link = j.find("parent").get("link")
    rospy.loginfo("model_posture_publisher: %d actuated joints, base at %.3f m", len(joints), height)

    pub = rospy.Publisher("joint_states", JointState, queue_size=1)
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    t = TransformStamped()
    t.header.stamp = rospy.Time.now()
    t.header.frame_id = "map"
    t.child_frame_id = config["base_link"]
    t.transform.translation.z = height
    t.transform.rotation.w = 1.0
    broadcaster.sendTransform(t)
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        msg = JointState()
        msg.header.stamp = rospy.Time.now()
        msg.name = joints
        msg.position = [float(posture.get(n, 0.0)) for n in joints]
        pub.publish(msg)
        rate.sleep()


if __name__ == "__main__":
    main()
