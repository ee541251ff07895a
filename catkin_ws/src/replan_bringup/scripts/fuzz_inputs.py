#!/usr/bin/python3
"""Publishes NaN and garbage on every input topic of the stack, for the end-to-end robustness rostest.

Every message is invalid by construction (non-finite values, wrong sizes, unknown enum values, wrong frame,
unknown joint names, non-unit quaternions), sometimes also stamped far in the future or at zero: a node that
validates its inputs rejects all of them and the run goes on as if they had never been sent. A valid-looking
message with false content (a plausible goal, a plausible joint command) is not garbage and is never sent.

Parameters: ~rate (Hz per topic, default 10), ~delay (s before the first message, default 0).
Topics (relative to the node's namespace, /replan in the stack): see TOPICS below.
"""
import random
import struct

import rospy
from geometry_msgs.msg import Point32, PoseStamped
from replan_msgs.msg import (ControllerState, FloorZone, FloorZones, Goal, JointCommand, LowerBodySample,
                             LowerBodyTrajectory, MeasuredState, Obstacle3D, Obstacles3D, PlannerStatus,
                             ServerStatus, StartSignal, Footsteps, Footstep)
from sensor_msgs.msg import PointCloud2, PointField

NAN, INF = float("nan"), float("inf")
BAD_NUMBERS = (NAN, INF, -INF)
LEG_JOINTS = ["l_hip_yaw", "l_hip_roll", "l_hip_pitch", "l_knee", "l_ankle_pitch", "l_ankle_roll",
              "r_hip_yaw", "r_hip_roll", "r_hip_pitch", "r_knee", "r_ankle_pitch", "r_ankle_roll"]


class Fuzzer:
    def __init__(self):
        self.rng = random.Random(rospy.get_param("~seed", 7))
        self.n = 0

    def bad(self):
        return self.rng.choice(BAD_NUMBERS)

    def header(self, msg, valid_frame=True):
        """A header whose stamp is now, zero or far in the future; a wrong frame when not valid_frame."""
        kind = self.n % 3
        msg.header.stamp = rospy.Time.now() if kind == 0 else (rospy.Time(0) if kind == 1 else
                                                                rospy.Time.now() + rospy.Duration(1e5))
        msg.header.frame_id = "map" if valid_frame else self.rng.choice(["", "odom", "garbage"])
        return msg

    def bad_pose(self, pose):
        v = self.n % 3
        if v == 0:
            pose.position.x, pose.position.y, pose.position.z = self.bad(), 0.5, self.bad()
            pose.orientation.w = 1.0
        elif v == 1:
            pose.position.x = 1.0
            pose.orientation.x = pose.orientation.y = pose.orientation.z = pose.orientation.w = 0.0
        else:
            pose.position.x = 1.0
            pose.orientation.w = self.bad()

    # ---- one garbage message per topic ----
    def obstacles(self):
        m = self.header(Obstacles3D(), self.n % 4 != 3)
        o = Obstacle3D(id="fuzz_%d" % (self.n % 5), shape=Obstacle3D.BOX, size=[0.3, 0.3, 0.3])
        v = self.n % 4
        if v == 0:
            self.bad_pose(o.pose)
        elif v == 1:
            o.size = [self.bad(), 0.2, -1.0]
            o.pose.orientation.w = 1.0
        elif v == 2:
            o.shape, o.size = 42, [0.1]
            o.pose.orientation.w = 1.0
        else:
            o.pose.orientation.w = 1.0  # wrong frame
        m.obstacles = [o]
        return m

    def points(self):
        m = self.header(PointCloud2(), self.n % 2 == 0)
        m.height, m.width = 1, 3
        m.fields = [PointField(name=c, offset=4 * i, datatype=PointField.FLOAT32, count=1)
                    for i, c in enumerate("xyz")]
        m.point_step, m.row_step = 12, 36
        m.data = bytes(self.rng.getrandbits(8) for _ in range(17))  # size does not match the fields
        if self.n % 4 == 1:  # right size, NaN coordinates
            m.data = struct.pack("<9f", NAN, 0.0, 0.0, INF, 1.0, 0.0, 1.0, -INF, NAN)
        return m

    def goal(self):
        m = self.header(Goal(), self.n % 3 != 2)
        m.x, m.y, m.yaw = self.bad(), 1.0, self.bad()
        m.tolerance_xy, m.tolerance_yaw = -1.0, NAN
        return m

    def nav_goal(self):
        m = self.header(PoseStamped(), self.n % 2 == 0)
        self.bad_pose(m.pose)
        return m

    def start(self):
        m = self.header(StartSignal())
        m.command = 7 + self.n % 200  # neither START nor STOP
        return m

    def trajectory(self):
        """One defect per message, the rest well-formed, so that each validation path is hit."""
        v = self.n % 6
        m = self.header(LowerBodyTrajectory(), v != 3)
        m.id = 4000000000 + self.n
        m.start_index = 10
        m.dt = 0.005
        m.joint_names = LEG_JOINTS
        s = LowerBodySample()
        s.leg_positions = [0.0] * 12
        s.base_pose.orientation.w = 1.0
        if v == 0:
            m.joint_names = ["x"] * 3
        elif v == 1:
            m.dt = self.rng.choice([NAN, 0.0, -0.005, INF])
        elif v == 2:
            s.leg_positions = [self.bad()] * 12
            s.com.x = self.bad()
        elif v == 4:
            m.start_index = -5  # an empty trajectory (a stop) at a negative cycle
        elif v == 5:
            s.leg_positions = [0.1] * 5
            s.base_pose.orientation.w = 0.0
        m.samples = [] if v == 4 else [s] * (1 + self.n % 3)
        return m

    def controller_state(self):
        m = self.header(ControllerState(), self.n % 4 != 0)
        m.mode = 9 if self.n % 2 else ControllerState.MODE_RUNNING
        m.cycle = -1 - self.n
        m.dt = self.rng.choice([NAN, -0.005, 0.0, INF])
        m.buffer_end = -3
        m.last_sample.leg_positions = [NAN] * 12
        m.last_sample.base_pose.orientation.w = NAN
        return m

    def server_status(self):
        m = self.header(ServerStatus())
        m.trajectory_id = 4000000000 + self.n
        m.verdict = 200
        m.reason = "fuzz"
        return m

    def joint_command(self):
        m = self.header(JointCommand())
        m.cycle = self.rng.choice([-7, 2 ** 62])
        v = self.n % 3
        if v == 0:
            m.name = LEG_JOINTS
            m.position = [self.bad()] * 12
        elif v == 1:
            m.name = ["no_such_joint", "l_knee"]
            m.position = [0.3, 0.3]
        else:
            m.name = LEG_JOINTS
            m.position = [0.0] * 5  # sizes do not match
        return m

    def measured_state(self):
        m = self.header(MeasuredState(), self.n % 3 != 0)
        self.bad_pose(m.base_pose)
        m.zmp.x = self.bad()
        m.left_normal_force = self.bad()
        return m

    def floor_zones(self):
        m = self.header(FloorZones(), self.n % 3 != 0)
        z = FloorZone(id="" if self.n % 2 else "fuzz")
        z.polygon.points = [Point32(x=NAN, y=0.0), Point32(x=1.0, y=INF)] if self.n % 2 else [Point32(x=1.0, y=1.0)]
        m.zones = [z]
        return m

    def footsteps(self):
        m = self.header(Footsteps(), self.n % 2 == 0)
        m.plan_id = 4000000000 + self.n
        f = Footstep(side=5)
        f.x, f.yaw, f.apex_height = self.bad(), self.bad(), -1.0
        m.steps = [f]
        m.first_uncommitted = -5
        return m


# (topic relative to the namespace, message type, generator): every input flow of the stack, by its one name.
TOPICS = [
    ("obstacles_3d", Obstacles3D, Fuzzer.obstacles),
    ("mocap/obstacles_3d", Obstacles3D, Fuzzer.obstacles),
    ("points", PointCloud2, Fuzzer.points),
    ("goal", Goal, Fuzzer.goal),
    ("/move_base_simple/goal", PoseStamped, Fuzzer.nav_goal),
    ("start", StartSignal, Fuzzer.start),
    ("start_request", StartSignal, Fuzzer.start),
    ("trajectory", LowerBodyTrajectory, Fuzzer.trajectory),
    ("planner/trajectory", LowerBodyTrajectory, Fuzzer.trajectory),
    ("controller/state", ControllerState, Fuzzer.controller_state),
    ("server/status", ServerStatus, Fuzzer.server_status),
    ("joint_command", JointCommand, Fuzzer.joint_command),
    ("measured_state", MeasuredState, Fuzzer.measured_state),
    ("floor_zones", FloorZones, Fuzzer.floor_zones),
    ("footsteps", Footsteps, Fuzzer.footsteps),
]


def main():
    rospy.init_node("fuzz_inputs")
    rate_hz = float(rospy.get_param("~rate", 10.0))
    delay = float(rospy.get_param("~delay", 0.0))
    if not (0.1 <= rate_hz <= 200.0 and 0.0 <= delay <= 600.0):
        rospy.logfatal("fuzz_inputs: ~rate must be in [0.1, 200] Hz and ~delay in [0, 600] s")
        return 1
    pubs = [(rospy.Publisher(t, cls, queue_size=10), gen) for t, cls, gen in TOPICS]
    fuzz = Fuzzer()
    rospy.sleep(delay)
    rospy.loginfo("fuzz_inputs: garbage on %d topics at %.1f Hz each", len(pubs), rate_hz)
    rate = rospy.Rate(rate_hz)
    while not rospy.is_shutdown():
        for pub, gen in pubs:
            pub.publish(gen(fuzz))
        fuzz.n += 1
        if fuzz.n % int(10 * rate_hz) == 0:
            rospy.loginfo("fuzz_inputs: %d rounds sent", fuzz.n)
        try:
            rate.sleep()
        except rospy.ROSInterruptException:
            break
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
