#!/usr/bin/python3
"""rviz interactive markers that drag the simulator's obstacles.

One interactive marker per tracked obstacle (as the motion capture reports it): drag its body in the floor plane,
turn it with the ring about its vertical axis, or lift it with the arrows. Each move is sent to the simulator as a
pose override; the simulator holds the obstacle there, its motion capture reports the new pose and the planner
replans on it.

The ring and arrows are of one fixed size (~handle_size) whatever the obstacle's size, so that a long bar's do not
cover the view, and float just above the obstacle's top, so that neither the obstacle nor its OctoMap cells hide
them. The marker's pose is therefore the obstacle's pose raised by handle_lift(); its body is drawn lowered by as
much. A mesh's height is not in the message: its handles float at the mesh's origin plus the handle's size.

While an obstacle is not being dragged its marker follows the motion capture (scripted motions show); a marker is
only updated when its obstacle moved (rviz redraws every update).

Subscribes (relative names, run it in the /replan namespace): mocap/obstacles_3d (Obstacles3D).
Publishes: sim/obstacle_override (Obstacles3D, map frame), obstacle_markers/update[_full] (interactive markers).
Parameters: ~rate (Hz, overrides sent at most this often while dragging, (0, 100]), ~follow_rate (Hz, markers
moved to the motion capture's poses, (0, 50]), ~handle_size (m, the ring's diameter and the arrows' span, (0, 2]).
"""
import math
import threading

import rospy
from geometry_msgs.msg import Pose, Quaternion
from interactive_markers.interactive_marker_server import InteractiveMarkerServer
from replan_msgs.msg import Obstacle3D, Obstacles3D
from visualization_msgs.msg import InteractiveMarker, InteractiveMarkerControl, InteractiveMarkerFeedback, Marker

FRAME = "map"
MOVED_M = 1e-3  # a marker follows its obstacle once it moved this far (m) or turned by about this much (rad)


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


def rotation_z_row(q):
    """The third row of the rotation matrix of the unit quaternion q: how each body axis projects onto the vertical."""
    return (2.0 * (q.x * q.z - q.w * q.y), 2.0 * (q.y * q.z + q.w * q.x), 1.0 - 2.0 * (q.x * q.x + q.y * q.y))


def half_height(o, q):
    """Half the vertical extent (m) of obstacle o turned by the unit quaternion q; 0 for a mesh (unknown)."""
    row = rotation_z_row(q)
    if o.shape == Obstacle3D.BOX and len(o.size) == 3:
        return 0.5 * sum(abs(r) * s for r, s in zip(row, o.size))
    if o.shape == Obstacle3D.CYLINDER and len(o.size) == 2:
        cos = min(1.0, abs(row[2]))
        return 0.5 * o.size[1] * cos + o.size[0] * math.sqrt(1.0 - cos * cos)
    if o.shape == Obstacle3D.SPHERE and len(o.size) == 1:
        return o.size[0]
    return 0.0


def handle_lift(o, q, handle_size):
    """How far (m, along the map's vertical) the handle's centre floats above the obstacle's centre: over its top by
    half the handle (the lower arrow) and a margin."""
    return half_height(o, q) + 0.5 * handle_size + 0.05


def raised(pose, dz):
    p = Pose()
    p.position.x, p.position.y, p.position.z = pose.position.x, pose.position.y, pose.position.z + dz
    p.orientation = pose.orientation
    return p


def in_body_frame(q, v):
    """The map-frame vector v in the frame turned by the unit quaternion q (q^-1 v q)."""
    x, y, z = v
    # t = 2 (q_v x v) with q conjugated; v' = v + w t + q_v x t.
    qx, qy, qz, w = -q.x, -q.y, -q.z, q.w
    tx, ty, tz = 2.0 * (qy * z - qz * y), 2.0 * (qz * x - qx * z), 2.0 * (qx * y - qy * x)
    return (x + w * tx + qy * tz - qz * ty, y + w * ty + qz * tx - qx * tz, z + w * tz + qx * ty - qy * tx)


def moved(a, b):
    pa, pb, qa, qb = a.position, b.position, a.orientation, b.orientation
    if max(abs(pa.x - pb.x), abs(pa.y - pb.y), abs(pa.z - pb.z)) > MOVED_M:
        return True
    dot = abs(qa.x * qb.x + qa.y * qb.y + qa.z * qb.z + qa.w * qb.w)
    return 2.0 * math.acos(min(1.0, dot)) > MOVED_M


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
        self.handle_size = rospy.get_param("~handle_size", 0.3)
        if not (0.0 < self.rate <= 100.0 and 0.0 < self.follow_rate <= 50.0 and 0.0 < self.handle_size <= 2.0):
            raise ValueError("obstacle_markers: ~rate must be in (0, 100] Hz, ~follow_rate in (0, 50] Hz and "
                             "~handle_size in (0, 2] m")
        rospy.loginfo("obstacle_markers: ~rate %.1f Hz, ~follow_rate %.1f Hz, ~handle_size %.2f m", self.rate,
                      self.follow_rate, self.handle_size)
        self.lock = threading.Lock()
        self.obstacles = {}  # id -> latest Obstacle3D from the motion capture
        self.shown = {}  # id -> the obstacle pose its marker shows
        self.dragging = set()
        self.last_sent = {}
        self.last_follow = rospy.Time(0)  # when the motion capture was last read
        self.server = InteractiveMarkerServer("obstacle_markers")
        self.pub = rospy.Publisher("sim/obstacle_override", Obstacles3D, queue_size=10)
        # The motion capture comes at the simulator's rate (100 Hz); deserialized only at ~follow_rate (rospy.AnyMsg
        # keeps the raw bytes), it costs this Python node a fraction of what it would.
        rospy.Subscriber("mocap/obstacles_3d", rospy.AnyMsg, self.on_mocap_raw, queue_size=1)

    def add(self, o):
        im = InteractiveMarker()
        im.header.frame_id = FRAME
        im.name = o.id
        im.description = o.id
        lift = handle_lift(o, o.pose.orientation, self.handle_size)
        im.pose = raised(o.pose, lift)
        im.scale = self.handle_size
        body = control("drag_xy", InteractiveMarkerControl.MOVE_PLANE, 0.0, 1.0, 0.0)
        body.always_visible = True
        shape = shape_marker(o)
        if shape is not None:
            # The body sits below the handle, in the marker's (the obstacle's turned) frame.
            shape.pose.position.x, shape.pose.position.y, shape.pose.position.z = in_body_frame(
                o.pose.orientation, (0.0, 0.0, -lift))
            body.markers.append(shape)
        im.controls.append(body)
        im.controls.append(control("yaw", InteractiveMarkerControl.ROTATE_AXIS, 0.0, 1.0, 0.0))
        im.controls.append(control("lift", InteractiveMarkerControl.MOVE_AXIS, 0.0, 1.0, 0.0))
        self.server.insert(im, self.on_feedback)
        self.shown[o.id] = o.pose

    def on_mocap_raw(self, raw):
        now = rospy.Time.now()
        if 0.0 <= (now - self.last_follow).to_sec() < 1.0 / self.follow_rate:  # (a clock that went back reads now)
            return
        self.last_follow = now
        self.on_mocap(Obstacles3D().deserialize(raw._buff))

    def on_mocap(self, msg):
        """Adds a marker for every new obstacle and moves the markers of the obstacles that moved."""
        if msg.header.frame_id != FRAME:
            return
        with self.lock:
            changed = False
            for o in msg.obstacles:
                if not valid_pose(o.pose):
                    continue
                if o.id not in self.obstacles:
                    self.add(o)
                    changed = True
                self.obstacles[o.id] = o
            for oid, o in self.obstacles.items():
                if oid not in self.dragging and moved(o.pose, self.shown[oid]):
                    self.server.setPose(oid, raised(o.pose, handle_lift(o, o.pose.orientation, self.handle_size)))
                    self.shown[oid] = o.pose
                    changed = True
            if changed:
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
        # The handle floats above the obstacle: the obstacle goes where the handle went, lowered by as much.
        pose = raised(fb.pose, -handle_lift(o, fb.pose.orientation, self.handle_size))
        override = Obstacle3D(id=o.id, shape=o.shape, size=o.size, pose=pose, mesh_resource=o.mesh_resource,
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
