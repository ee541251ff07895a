#!/usr/bin/python3
"""rviz interactive markers that drag the simulator's obstacles.

One interactive marker per tracked obstacle (as the motion capture reports it): drag it in the floor plane, turn it
about the vertical, or lift it. Each move is sent to the simulator as a pose override; the simulator holds the
obstacle there, its motion capture reports the new pose and the planner replans on it.

While an obstacle is not being dragged its marker follows the motion capture (scripted motions show).

Subscribes (relative names, run it in the /replan namespace): mocap/obstacles_3d (Obstacles3D).
Publishes: sim/obstacle_override (Obstacles3D, map frame), obstacle_markers/update[_full] (interactive markers).
Parameters: ~rate (Hz, overrides sent at most this often while dragging, (0, 100]), ~follow_rate (Hz, markers
moved to the motion capture's poses, (0, 50]).
"""
import math
import threading

import rospy
from geometry_msgs.msg import Pose, Quaternion
from interactive_markers.interactive_marker_server import InteractiveMarkerServer
from replan_msgs.msg import Obstacle3D, Obstacles3D
from visualization_msgs.msg import InteractiveMarker, InteractiveMarkerControl, InteractiveMarkerFeedback, Marker

FRAME = "map"


def shape_marker(o):
    """The obstacle's shape as a translucent marker, or None for a shape rviz cannot draw from the message."""
    m = Marker()
    m.color.r, m.color.g, m.color.b, m.color.a = 0.9, 0.75, 0.2, 0.35
    m.pose.orientation.w = 1.0
    if o.shape == Obstacle3D.BOX and len(o.size) == 3:
        m.type = Marker.CUBE
        m.scale.x, m.scale.y, m.scale.z = o.size
    elif o.shape == Obstacle3D.CYLINDER and len(o.size) == 2:
        m.type = Marker.CYLINDER
        m.scale.x = m.scale.y = 2.0 * o.size[0]
        m.scale.z = o.size[1]
    elif o.shape == Obstacle3D.SPHERE and len(o.size) == 1:
        m.type = Marker.SPHERE
        m.scale.x = m.scale.y = m.scale.z = 2.0 * o.size[0]
    elif o.shape == Obstacle3D.MESH and o.mesh_resource:
        m.type = Marker.MESH_RESOURCE
        m.mesh_resource = o.mesh_resource
        m.scale.x = m.scale.y = m.scale.z = o.mesh_scale or 1.0
    else:
        return None
    return m


def control(name, mode, qx, qy, qz):
    """A control oriented by the quaternion (qx, qy, qz, 1), normalized. Controls act along or about their x axis
    (the normal of a plane control); (0, 1, 0, 1) turns it to the vertical."""
    c = InteractiveMarkerControl()
    c.name = name
    c.interaction_mode = mode
    n = math.sqrt(1.0 + qx * qx + qy * qy + qz * qz)
    c.orientation = Quaternion(qx / n, qy / n, qz / n, 1.0 / n)
    return c


def valid_pose(p):
    values = (p.position.x, p.position.y, p.position.z, p.orientation.x, p.orientation.y, p.orientation.z,
              p.orientation.w)
    if not all(math.isfinite(v) for v in values):
        return False
    return abs(math.sqrt(sum(v * v for v in values[3:])) - 1.0) < 1e-3


class ObstacleMarkers:
    def __init__(self):
        self.rate = rospy.get_param("~rate", 20.0)
        self.follow_rate = rospy.get_param("~follow_rate", 5.0)
        if not (0.0 < self.rate <= 100.0 and 0.0 < self.follow_rate <= 50.0):
            raise ValueError("obstacle_markers: ~rate must be in (0, 100] Hz and ~follow_rate in (0, 50] Hz")
        rospy.loginfo("obstacle_markers: ~rate %.1f Hz, ~follow_rate %.1f Hz", self.rate, self.follow_rate)
        self.lock = threading.Lock()
        self.obstacles = {}  # id -> latest Obstacle3D from the motion capture
        self.dragging = set()
        self.last_sent = {}
        self.last_follow = rospy.Time(0)
        self.server = InteractiveMarkerServer("obstacle_markers")
        self.pub = rospy.Publisher("sim/obstacle_override", Obstacles3D, queue_size=10)
        rospy.Subscriber("mocap/obstacles_3d", Obstacles3D, self.on_mocap, queue_size=1)

    def add(self, o):
        im = InteractiveMarker()
        im.header.frame_id = FRAME
        im.name = o.id
        im.description = o.id
        im.pose = o.pose
        size = max(o.size) if o.size else 0.3
        im.scale = max(0.4, 1.5 * size if o.shape == Obstacle3D.BOX else 3.0 * size)
        body = control("drag_xy", InteractiveMarkerControl.MOVE_PLANE, 0.0, 1.0, 0.0)
        body.always_visible = True
        shape = shape_marker(o)
        if shape is not None:
            body.markers.append(shape)
        im.controls.append(body)
        im.controls.append(control("yaw", InteractiveMarkerControl.ROTATE_AXIS, 0.0, 1.0, 0.0))
        im.controls.append(control("lift", InteractiveMarkerControl.MOVE_AXIS, 0.0, 1.0, 0.0))
        self.server.insert(im, self.on_feedback)

    def on_mocap(self, msg):
        if msg.header.frame_id != FRAME:
            return
        now = rospy.Time.now()
        with self.lock:
            changed = False
            for o in msg.obstacles:
                if not valid_pose(o.pose):
                    continue
                if o.id not in self.obstacles:
                    self.add(o)
                    changed = True
                self.obstacles[o.id] = o
            if (now - self.last_follow).to_sec() >= 1.0 / self.follow_rate or changed:
                self.last_follow = now
                for oid, o in self.obstacles.items():
                    if oid not in self.dragging:
                        self.server.setPose(oid, o.pose)
                self.server.applyChanges()

    def on_feedback(self, fb):
        if fb.header.frame_id != FRAME or not valid_pose(fb.pose):
            return
        with self.lock:
            if fb.event_type == InteractiveMarkerFeedback.MOUSE_DOWN:
                self.dragging.add(fb.marker_name)
                return
            final = fb.event_type == InteractiveMarkerFeedback.MOUSE_UP
            if final:
                self.dragging.discard(fb.marker_name)
            elif fb.event_type != InteractiveMarkerFeedback.POSE_UPDATE:
                return
            now = rospy.Time.now()
            last = self.last_sent.get(fb.marker_name, rospy.Time(0))
            if not final and (now - last).to_sec() < 1.0 / self.rate:
                return
            self.last_sent[fb.marker_name] = now
            o = self.obstacles.get(fb.marker_name)
            if o is None:
                return
        override = Obstacle3D(id=o.id, shape=o.shape, size=o.size, pose=fb.pose, mesh_resource=o.mesh_resource,
                              mesh_scale=o.mesh_scale)
        msg = Obstacles3D(obstacles=[override])
        msg.header.stamp = now
        msg.header.frame_id = FRAME
        self.pub.publish(msg)


def main():
    rospy.init_node("obstacle_markers")
    ObstacleMarkers()
    rospy.spin()


if __name__ == "__main__":
    main()
