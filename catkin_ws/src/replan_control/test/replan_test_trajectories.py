#!/usr/bin/python3
"""Test trajectories for the controller and server rostests: small smooth leg motions that start from the
controller's held posture (ControllerState.last_sample) and end at rest. No gait module needed."""
import math
import os
import threading
import time

import rospkg
import rospy
import yaml
from replan_msgs.msg import ControllerState, JointCommand, LowerBodySample, LowerBodyTrajectory

DT = 0.005


def leg_joint_names(robot="hrp2c"):
    path = os.path.join(rospkg.RosPack().get_path("replan_description"), "config", robot + ".yaml")
    with open(path) as f:
        config = yaml.safe_load(f)
    return list(config["legs"]["left"]["joints"]) + list(config["legs"]["right"]["joints"])


def wait_connected(publishers, timeout=30.0):
    """Waits until every publisher has a subscriber: a message published before that is lost. Raises on timeout,
    naming the topics nobody subscribed to."""
    deadline = time.time() + timeout  # wall time: a test on sim time must not wait for its clock
    while time.time() < deadline and not rospy.is_shutdown():
        if all(p.get_num_connections() > 0 for p in publishers):
            return
        time.sleep(0.02)
    missing = [p.resolved_name for p in publishers if p.get_num_connections() == 0]
    if missing:
        raise AssertionError("nobody subscribed within %.0f s to %s" % (timeout, missing))


def bend(start, k0, n, amplitude, traj_id, joints=(3, 9), rest=30, swing=None):
    """n samples from k0: `joints` move by amplitude * (1 - cos) / 2 and back, then `rest` still samples.
    swing=(begin, end) marks samples [begin, end) as left single support."""
    msg = LowerBodyTrajectory()
    msg.header.frame_id = "map"
    msg.header.stamp = rospy.Time.now()
    msg.id = traj_id
    msg.start_index = k0
    msg.dt = DT
    msg.joint_names = leg_joint_names()
    moving = n - rest
    for i in range(n):
        phase = 0.5 * (1.0 - math.cos(2.0 * math.pi * i / (moving - 1))) if i < moving else 0.0
        q = list(start.leg_positions)
        for j in joints:
            q[j] += amplitude * phase
        single = swing and swing[0] <= i < swing[1]
        # The pose, CoM and ZMP objects are shared between samples: they are only serialized.
        msg.samples.append(LowerBodySample(
            leg_positions=q, base_pose=start.base_pose, com=start.com, zmp=start.zmp,
            support=LowerBodySample.SUPPORT_LEFT if single else LowerBodySample.SUPPORT_DOUBLE,
            step_index=0 if swing and i >= swing[0] else -1))
    return msg


class ControllerMonitor:
    """Records every JointCommand by cycle and the latest ControllerState."""

    def __init__(self, ns="/replan"):
        self.lock = threading.Lock()
        self.commands = {}   # cycle -> JointCommand (started cycles only)
        self.idle_commands = 0
        self.arrival = []    # cycles in arrival order
        self.state = None
        self.names = None
        # No queue limit: a slow test process must lag, never drop a command (the checks count every cycle).
        rospy.Subscriber(ns + "/joint_command", JointCommand, self._on_command, queue_size=None,
                         buff_size=2 ** 24, tcp_nodelay=True)
        rospy.Subscriber(ns + "/controller/state", ControllerState, self._on_state, queue_size=10)

    def _on_command(self, msg):
        with self.lock:
            self.names = msg.name
            if msg.cycle < 0:
                self.idle_commands += 1
                self.last_idle = msg
                return
            self.commands[msg.cycle] = msg
            self.arrival.append(msg.cycle)

    def _on_state(self, msg):
        with self.lock:
            self.state = msg

    def latest_cycle(self):
        """The newest cycle received (may lag behind the controller when this process is slow)."""
        with self.lock:
            return self.arrival[-1] if self.arrival else -1

    def now_cycle(self):
        """The controller's cycle now, extrapolated from the stamp of the newest command received."""
        with self.lock:
            if not self.arrival:
                return -1
            c = self.commands[self.arrival[-1]]
        return c.cycle + int(max(0.0, (rospy.Time.now() - c.header.stamp).to_sec()) / DT)

    def fresh_state(self, timeout=10.0):
        """A controller state published after this call."""
        t = rospy.Time.now()
        self.wait(lambda: self.state is not None and self.state.header.stamp > t, timeout, "a fresh state")
        with self.lock:
            return self.state

    def wait(self, predicate, timeout=10.0, what="condition"):
        end = rospy.Time.now() + rospy.Duration(timeout)
        while not rospy.is_shutdown() and rospy.Time.now() < end:
            with self.lock:
                if predicate():
                    return True
            rospy.sleep(0.01)
        raise AssertionError("timed out waiting for " + what)

    def wait_state_after(self, cycle, timeout=10.0):
        self.wait(lambda: self.state is not None and self.state.cycle > cycle, timeout, "a state after cycle %d" % cycle)
        with self.lock:
            return self.state

    def joint(self, cycle, name):
        with self.lock:
            c = self.commands[cycle]
        return c.position[list(c.name).index(name)]
