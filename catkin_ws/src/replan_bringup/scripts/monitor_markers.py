#!/usr/bin/python3
"""rviz monitoring markers that no single node owns.

- the planned CoM and ZMP paths of the accepted trajectory (server -> controller), and the support polygon
  now (the weight-bearing soles from tf, in the support phase of the sample the controller plays now);
- the planner, server and controller status as text above the robot (in its base frame, so that it stays in a view
  that follows the robot).

The paths go out once per accepted trajectory on their own latched topic: rviz rebuilds a line strip on every
message, and the text and the polygon change 5 times a second. tf comes in at the joint-state rate (the simulator's
base and robot_state_publisher's links, 50 Hz each) with some 30 transforms a message; deserializing each into a tf buffer costs this Python node a fifth of a
core, so it keeps the latest raw messages of each tf publisher and reads them only when it draws (LatestTransforms).

Subscribes (relative names, run it in the /replan namespace): trajectory (LowerBodyTrajectory),
planner/status (PlannerStatus), server/status (ServerStatus), controller/state (ControllerState, its timeline),
/tf and /tf_static.
Publishes monitor/markers (the status text and the support polygon) and monitor/paths (the CoM and ZMP paths),
visualization_msgs/MarkerArray, latched.
Parameters: ~robot_config (the robot config YAML: base and sole frames, sole size), ~path_stride (samples between
path points, >= 1), ~text_x, ~text_y, ~text_z (where the status text floats, m in the robot's base frame).
"""
import math

import rospy
import yaml
from geometry_msgs.msg import Point
from replan_msgs.msg import ControllerState, LowerBodySample, LowerBodyTrajectory, PlannerStatus, ServerStatus
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

PLANNER_STATES = {0: "idle", 1: "planning", 2: "executing", 3: "stopping", 4: "goal reached", 5: "failed"}
CONTROLLER_MODES = {0: "idle", 1: "running", 2: "holding", 3: "stopping"}
VERDICTS = {0: "accepted", 1: "malformed", 2: "joint limits", 3: "too late", 4: "discontinuous", 5: "not at rest",
            6: "not started"}


def convex_hull(points):
    """Andrew's monotone chain; counter-clockwise, no repeated first point."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def yaw_of(q):
    """Yaw (rad) of the quaternion q = (x, y, z, w)."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def compose(a, b):
    """The rigid transform a * b; a transform is ((x, y, z), (qx, qy, qz, qw))."""
    (ax, ay, az), (x1, y1, z1, w1) = a
    (bx, by, bz), (x2, y2, z2, w2) = b
    # b's translation turned by a's rotation: v + w t + q x t, t = 2 q x v.
    tx, ty, tz = 2.0 * (y1 * bz - z1 * by), 2.0 * (z1 * bx - x1 * bz), 2.0 * (x1 * by - y1 * bx)
    rx = bx + w1 * tx + y1 * tz - z1 * ty
    ry = by + w1 * ty + z1 * tx - x1 * tz
    rz = bz + w1 * tz + x1 * ty - y1 * tx
    q = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
         w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
    return (ax + rx, ay + ry, az + rz), q


class LatestTransforms:
    """The latest transform of every frame, read from /tf only when asked (lookup()).

    /tf arrives as raw messages (rospy.AnyMsg: not deserialized); the latest few of each publisher are kept, since a
    publisher may send different frames in turn (the simulator its base, robot_state_publisher the joints). /tf_static
    is read as it comes (latched, rare)."""

    KEPT = 4  # raw messages kept per publisher

    def __init__(self):
        self.raw = {}  # callerid -> latest raw /tf messages, oldest first
        self.static = {}  # child frame -> (parent frame, transform)
        rospy.Subscriber("/tf", rospy.AnyMsg, self.on_tf, queue_size=50, tcp_nodelay=True)
        rospy.Subscriber("/tf_static", TFMessage, self.on_static, queue_size=10)

    def on_tf(self, msg):
        kept = self.raw.setdefault(msg._connection_header.get("callerid", ""), [])
        kept.append(msg._buff)
        del kept[:-self.KEPT]

    def on_static(self, msg):
        for t in msg.transforms:
            self.static[t.child_frame_id] = (t.header.frame_id, t.transform)

    def tree(self, kept_messages):
        """The latest transform of every frame in the static ones and the newest `kept_messages` of each publisher."""
        tree = dict(self.static)
        for kept in list(self.raw.values()):
            for buff in list(kept)[-kept_messages:]:
                for t in TFMessage().deserialize(buff).transforms:
                    tree[t.child_frame_id] = (t.header.frame_id, t.transform)
        return tree

    def lookup(self, target, frames):
        """The transforms from `target` to each of `frames` (latest of each link of the chain), or None when a chain
        does not reach `target` or a transform is not finite. The newest message of each publisher usually holds all
        its frames (deserializing a message costs this node most of its CPU); the older kept ones are read only when
        a chain does not close without them."""
        return self.chains(self.tree(1), target, frames) or self.chains(self.tree(self.KEPT), target, frames)

    @staticmethod
    def chains(tree, target, frames):
        out = []
        for frame in frames:
            pose, seen = ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), set()
            while frame != target:
                if frame not in tree or frame in seen:
                    return None
                seen.add(frame)
                parent, t = tree[frame]
                link = ((t.translation.x, t.translation.y, t.translation.z),
                        (t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w))
                pose, frame = compose(link, pose), parent.lstrip("/")
            if not all(math.isfinite(v) for v in pose[0] + pose[1]):
                return None
            out.append(pose)
        return out


def clip(text, width=100):
    """One status line that fits the view: a tf error message alone is a few hundred characters."""
    text = " ".join(text.split())
    return text if len(text) <= width else text[:width - 3] + "..."


class Monitor:
    def __init__(self):
        config = rospy.get_param("~robot_config")
        with open(config) as f:
            robot = yaml.safe_load(f)
        self.sole = (float(robot["sole"]["length"]), float(robot["sole"]["width"]))
        # A sole frame is a URDF link's name, or {name, parent, xyz, rpy} where the config adds it.
        frames = [robot["legs"][side]["sole_frame"] for side in ("left", "right")]
        self.soles = [f["name"] if isinstance(f, dict) else f for f in frames]
        self.base_frame = robot["base_link"]
        # The support phase the controller plays now, from the accepted trajectories and its timeline (the 200 Hz
        # joint commands would say it too, at a cost this node does not need to pay 5 times a second).
        self.played = []  # (start_index, supports) of the accepted trajectories, newest last
        self.timeline = None  # (cycle, stamp, dt, mode) of the last controller state
        self.stride = int(rospy.get_param("~path_stride", 4))
        self.text_pos = (rospy.get_param("~text_x", 0.0), rospy.get_param("~text_y", 0.0),
                         rospy.get_param("~text_z", 1.3))
        if min(self.sole) <= 0 or self.stride < 1 or not all(math.isfinite(v) for v in self.text_pos):
            raise ValueError("monitor_markers: the sole size must be > 0 and ~path_stride >= 1")
        rospy.loginfo("monitor_markers: sole %.3f x %.3f m, path stride %d, status text at %s in %s", self.sole[0],
                      self.sole[1], self.stride, self.text_pos, self.base_frame)
        self.pub = rospy.Publisher("monitor/markers", MarkerArray, queue_size=2, latch=True)
        self.paths_pub = rospy.Publisher("monitor/paths", MarkerArray, queue_size=2, latch=True)
        self.texts = {"planner": "planner: no status yet", "server": "server: no status yet",
                      "controller": "controller: no state yet"}
        rospy.Subscriber("trajectory", LowerBodyTrajectory, self.on_trajectory, queue_size=2)
        rospy.Subscriber("planner/status", PlannerStatus, self.on_planner, queue_size=5)
        rospy.Subscriber("server/status", ServerStatus, self.on_server, queue_size=5)
        rospy.Subscriber("controller/state", ControllerState, self.on_controller, queue_size=5)
        self.tf = LatestTransforms()
        rospy.Timer(rospy.Duration(0.2), lambda _: self.publish())

    def marker(self, ns, mid, mtype, frame="map"):
        m = Marker()
        m.header.frame_id = frame
        m.header.stamp = rospy.Time.now()
        m.ns, m.id, m.type, m.action = ns, mid, mtype, Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = m.scale.y = m.scale.z = 1.0
        m.color.a = 1.0
        return m

    def on_trajectory(self, msg):
        if not msg.samples or msg.header.frame_id not in ("map", ""):
            return
        self.on_accepted(msg)
        com = self.marker("com_path", 0, Marker.LINE_STRIP, msg.header.frame_id or "map")
        zmp = self.marker("zmp_path", 0, Marker.LINE_STRIP, msg.header.frame_id or "map")
        com.scale.x, zmp.scale.x = 0.012, 0.008
        com.color.r, com.color.g, com.color.b = 0.1, 0.9, 0.3
        zmp.color.r, zmp.color.g, zmp.color.b = 1.0, 0.6, 0.0
        for s in msg.samples[:: self.stride]:
            if all(math.isfinite(v) for v in (s.com.x, s.com.y, s.zmp.x, s.zmp.y)):
                com.points.append(Point(s.com.x, s.com.y, 0.01))
                zmp.points.append(Point(s.zmp.x, s.zmp.y, 0.005))
        self.paths_pub.publish(MarkerArray(markers=[com, zmp]))

    def on_accepted(self, msg):
        supports = [s.support for s in msg.samples]
        if supports:
            # Replacement semantics: a trajectory replaces what is buffered from its start index on.
            self.played = [p for p in self.played if p[0] < msg.start_index][-3:] + [(msg.start_index, supports)]

    def support_now(self):
        """The support phase of the sample the controller plays at this moment, None when unknown."""
        if self.timeline is None or not self.played:
            return None
        cycle, stamp, dt, mode = self.timeline
        if mode == ControllerState.MODE_IDLE or dt <= 0:
            return None
        k = cycle + int((rospy.Time.now() - stamp).to_sec() / dt) if mode != ControllerState.MODE_HOLDING else cycle
        for start, supports in reversed(self.played):
            if k >= start:
                return supports[min(k - start, len(supports) - 1)]
        return None

    def support_marker(self):
        """The support polygon now: the weight-bearing soles (from tf), their convex hull in double support."""
        marker = self.marker("support_polygon", 0, Marker.LINE_STRIP)
        marker.scale.x = 0.008
        marker.color.r, marker.color.g, marker.color.b = 0.95, 0.95, 0.95
        support = self.support_now()
        if support is None:
            return None
        frames = {LowerBodySample.SUPPORT_LEFT: [self.soles[0]], LowerBodySample.SUPPORT_RIGHT: [self.soles[1]]}.get(
            support, self.soles)
        poses = self.tf.lookup("map", frames)
        if poses is None:
            return None
        corners = []
        for (x, y, _), q in poses:
            yaw = yaw_of(q)
            c, s = math.cos(yaw), math.sin(yaw)
            for dx, dy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
                px, py = 0.5 * self.sole[0] * dx, 0.5 * self.sole[1] * dy
                corners.append((x + c * px - s * py, y + s * px + c * py))
        hull = convex_hull(corners)
        marker.points = [Point(x, y, 0.004) for x, y in hull + hull[:1]]
        return marker

    def on_planner(self, m):
        state = PLANNER_STATES.get(m.state, str(m.state))
        text = "planner: %s, plan %d, %d replans, last %.1f ms" % (state, m.plan_id, m.replans, m.planning_time_ms)
        if m.replan_reason:
            text += "\n  why: " + clip(m.replan_reason)
        if m.message:
            text += "\n  " + clip(m.message)
        self.texts["planner"] = text

    def on_server(self, m):
        self.texts["server"] = "server: trajectory %d %s (%d accepted, %d rejected)%s" % (
            m.trajectory_id, VERDICTS.get(m.verdict, str(m.verdict)), m.accepted, m.rejected,
            ("\n  " + clip(m.reason)) if m.verdict and m.reason else "")

    def on_controller(self, m):
        self.timeline = (m.cycle, m.header.stamp, m.dt, m.mode)
        self.texts["controller"] = "controller: %s, k=%d, %d late, %d underruns, max %.0f us%s" % (
            CONTROLLER_MODES.get(m.mode, str(m.mode)), m.cycle, m.late_cycles, m.underruns, m.lateness_max_us,
            "" if m.realtime_scheduling else " (no SCHED_FIFO)")

    def publish(self):
        t = self.marker("status_text", 0, Marker.TEXT_VIEW_FACING, self.base_frame)
        t.header.stamp = rospy.Time(0)  # drawn at the latest base pose, whatever the stamp of this message
        t.pose.position.x, t.pose.position.y, t.pose.position.z = self.text_pos
        t.scale.z = 0.07
        t.color.r = t.color.g = t.color.b = 1.0
        t.text = "\n".join(self.texts[k] for k in ("planner", "server", "controller"))
        markers = [t]
        support = self.support_marker()
        if support is not None:
            markers.append(support)
        self.pub.publish(MarkerArray(markers=markers))


def main():
    rospy.init_node("monitor_markers")
    Monitor()
    rospy.spin()


if __name__ == "__main__":
    main()
