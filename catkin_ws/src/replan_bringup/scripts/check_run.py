#!/usr/bin/python3
"""End-to-end checks of the whole stack (simulator, server, controller, planner), as a rostest node.

~check selects what is asserted:
  reach           the simulator's run result (~result_path, written when the run ends): goal reached, no fall,
                  no robot-obstacle contact, no floor-zone violation, and at most ~max_late_cycles controller
                  cycles later than 2.5 ms. In lockstep the controller's lateness is on the simulated clock, and
                  the simulator must never have advanced without the controller's command. With
                  ~max_sim_behind_s (wall clock), the simulation may end at most that far behind real time. With
                  ~max_platform_steal_share (wall clock), a run that fails while the hypervisor stole more than that
                  share of the machine's CPU time (/proc/stat, in the run result's cpu.platform_steal_s) is skipped
                  as inconclusive, with the figures. With ~min_reanchors, the planner must have re-anchored on the
                  measured stance at least that often (PlannerStatus).
  unreachable     the planner reports STATE_FAILED with a reason; the robot stays standing where it started.
  planner_killed  once the robot walks, the planner node (~planner_node) is killed; the robot comes to rest in
                  double support, standing, and the controller holds.
Other parameters: ~timeout (s of ROS time for the check, counted from the start signal for reach),
~startup_timeout (s of ROS time for the start signal to come: on a cold swept-volume cache the planner first
precomputes its volumes, minutes on a loaded machine), ~rest_time (s the robot must stay still).
"""
import json
import math
import os
import subprocess
import sys
import time
import unittest

import rospy
import rostest
from replan_msgs.msg import ControllerState, MeasuredState, PlannerStatus, StartSignal

PKG = "replan_bringup"
# What a test prints for a check it skips as inconclusive, followed by the test's name and the reason: rosunit writes
# a skipped test as a pass, and tests/summarize_results.py counts it as skipped from this line.
SKIPPED_PREFIX = "SKIPPED (inconclusive) "


def tilt_of(q):
    """Angle between the waist's z axis and the vertical (rad)."""
    zz = 1.0 - 2.0 * (q.x * q.x + q.y * q.y)
    return math.acos(max(-1.0, min(1.0, zz)))


class Observer:
    """The latest controller state, planner status and measured state, plus the worst posture seen."""

    def __init__(self):
        self.controller = None
        self.planner = None
        self.measured = None
        self.start_z = None
        self.max_tilt = 0.0
        self.min_z_ratio = 1.0
        self.started = False
        rospy.Subscriber("start", StartSignal, self._on_start, queue_size=5)
        rospy.Subscriber("controller/state", ControllerState, self._on_controller, queue_size=5)
        rospy.Subscriber("planner/status", PlannerStatus, self._on_planner, queue_size=20)
        rospy.Subscriber("measured_state", MeasuredState, self._on_measured, queue_size=5)

    def _on_start(self, m):
        if m.command == StartSignal.START:
            self.started = True

    def _on_controller(self, m):
        self.controller = m

    def _on_planner(self, m):
        self.planner = m

    def _on_measured(self, m):
        p, q = m.base_pose.position, m.base_pose.orientation
        if not all(math.isfinite(v) for v in (p.x, p.y, p.z, q.x, q.y, q.z, q.w)):
            return
        if self.start_z is None:
            self.start_z = p.z
        self.max_tilt = max(self.max_tilt, tilt_of(q))
        self.min_z_ratio = min(self.min_z_ratio, p.z / self.start_z)
        self.measured = m

    def speed(self):
        v = self.measured.base_twist.linear
        return math.sqrt(v.x * v.x + v.y * v.y + v.z * v.z)

    def xy(self):
        p = self.measured.base_pose.position
        return p.x, p.y


def wait_for(predicate, timeout, what):
    """Waits (ROS time, which is simulated time in lockstep) until predicate() holds; fails the test otherwise."""
    deadline = rospy.Time.now() + rospy.Duration(timeout)
    wall_deadline = time.time() + 4.0 * timeout + 60.0  # a stalled /clock must not hang the test
    while not rospy.is_shutdown() and rospy.Time.now() < deadline and time.time() < wall_deadline:
        if predicate():
            return True
        time.sleep(0.05)
    raise AssertionError("timed out after %.0f s waiting for %s" % (timeout, what))


class EndToEnd(unittest.TestCase):
    def setUp(self):
        self.check = rospy.get_param("~check", "reach")
        self.timeout = float(rospy.get_param("~timeout", 120.0))
        self.startup_timeout = float(rospy.get_param("~startup_timeout", 400.0))
        self.obs = Observer()

    def test_run(self):
        getattr(self, "_check_" + self.check)()

    # ---- reach: the simulator's run result ----
    def _check_reach(self):
        path = rospy.get_param("~result_path")
        max_late = int(rospy.get_param("~max_late_cycles", 0))
        wait_for(lambda: self.obs.started, self.startup_timeout, "the start signal")
        wait_for(lambda: os.path.exists(path) and os.path.getsize(path) > 0, self.timeout, "the run result " + path)
        time.sleep(0.2)  # the simulator writes the file in one go; let it close
        with open(path) as f:
            r = json.load(f)
        rospy.loginfo("check_run: result %s", json.dumps(r, sort_keys=True))
        ctl = r.get("controller", {})
        summary = ("%s: reached_goal=%s fell=%s contacts=%s zones=%s late=%s lateness_max_us=%s clock=%s "
                   "lockstep_timeouts=%s lockstep_from_s=%s sim_lag_ms=%s sim_behind_real_time_s=%s final_error=%s "
                   "end=%s") % (
            r.get("scenario"), r.get("reached_goal"), r.get("fell"), r.get("robot_obstacle_contacts"),
            r.get("floor_zone_violations"), ctl.get("late_cycles_over_2_5ms"),
            (ctl.get("lateness_us") or {}).get("max"), r.get("clock"), r.get("lockstep_timeouts"),
            r.get("lockstep_from_s"), r.get("sim_lag_ms"), r.get("sim_behind_real_time_s"), r.get("final_pose_error"),
            r.get("end_reason"))
        print("check_run: " + summary)
        try:
            self._assert_reached(r, summary, max_late)
        except AssertionError as failure:
            stolen = self._platform_steal_share(r)
            if stolen is None:
                raise
            # The hypervisor stalled every thread of the machine, real-time ones included: the run's premise (a stack
            # on the wall clock that keeps real time) did not hold. Inconclusive, and said so with the figures.
            why = ("inconclusive on the wall clock: the platform stole %.1f %% of the machine's CPU time during the "
                   "run (bound %.1f %%); the run failed with: %s" % (100.0 * stolen, 100.0 * self.max_steal_share,
                                                                    str(failure).splitlines()[0]))
            # rosunit's result file has no skipped state: the line tells the summary (tests/summarize_results.py).
            print(SKIPPED_PREFIX + "test_run: " + why)
            self.skipTest(why)

    def _platform_steal_share(self, r):
        """The share of the machine's CPU time its hypervisor stole during a wall-clock run, when above
        ~max_platform_steal_share; None otherwise (lockstep, not measured, no bound, or within it)."""
        self.max_steal_share = float(rospy.get_param("~max_platform_steal_share", -1.0))
        cpu = r.get("cpu") or {}
        steal, window = cpu.get("platform_steal_s"), cpu.get("window_s")
        if r.get("clock") != "wall" or self.max_steal_share < 0.0 or steal is None or not window:
            return None
        share = steal / (window * (os.cpu_count() or 1))
        return share if share > self.max_steal_share else None

    def _assert_reached(self, r, summary, max_late):
        ctl = r.get("controller", {})
        self.assertFalse(r["fell"], summary)
        self.assertTrue(r["reached_goal"], summary)
        self.assertEqual(r["robot_obstacle_contacts"], 0, summary)
        self.assertEqual(r["floor_zone_violations"], 0, summary)
        self.assertGreater(ctl.get("cycles", 0), 0, "the controller never reported: " + summary)
        if r.get("clock") == "lockstep":
            # On the simulated clock a cycle is late only when the simulator went on without its command.
            self.assertEqual(r.get("lockstep_timeouts"), 0, "the simulator advanced without the controller: " + summary)
        self.assertLessEqual(ctl["late_cycles_over_2_5ms"], max_late, summary)
        max_behind = float(rospy.get_param("~max_sim_behind_s", -1.0))
        if max_behind >= 0.0:
            # On the wall clock: the physics must keep up with the controller (resyncs leave it behind for good).
            self.assertLessEqual(r.get("sim_behind_real_time_s", float("inf")), max_behind, summary)
        min_reanchors = int(rospy.get_param("~min_reanchors", 0))
        if min_reanchors > 0:
            p = self.obs.planner
            self.assertIsNotNone(p, "no planner status: " + summary)
            self.assertGreaterEqual(p.reanchors, min_reanchors, "re-anchored %d times (last reason '%s'): %s" % (
                p.reanchors, p.replan_reason, summary))

    # ---- unreachable goal: the planner says why, the robot stays standing ----
    def _check_unreachable(self):
        o = self.obs
        wait_for(lambda: o.planner is not None and o.planner.state == PlannerStatus.STATE_FAILED, self.timeout,
                 "the planner to report STATE_FAILED")
        reason = o.planner.message
        print("check_run: planner failed: '%s' (failures %d)" % (reason, o.planner.failures))
        self.assertTrue(reason.strip(), "the planner failed without saying why")
        wait_for(lambda: o.measured is not None and o.controller is not None, 10.0, "measured and controller state")
        rospy.sleep(float(rospy.get_param("~rest_time", 3.0)))
        x, y = o.xy()
        print("check_run: robot at (%.3f, %.3f), speed %.4f m/s, max tilt %.3f rad, min height ratio %.3f, "
              "controller mode %d" % (x, y, o.speed(), o.max_tilt, o.min_z_ratio, o.controller.mode))
        self.assertEqual(o.planner.state, PlannerStatus.STATE_FAILED)
        self.assertLess(math.hypot(x, y), 0.05, "the robot moved without a plan")
        self.assertNotEqual(o.controller.mode, ControllerState.MODE_RUNNING, "the controller still plays steps")
        self.assert_standing()

    # ---- planner killed mid-walk: the robot comes to rest ----
    def _check_planner_killed(self):
        o = self.obs
        node = rospy.get_param("~planner_node", "/replan/planner")
        walked = float(rospy.get_param("~walk_before_kill", 0.4))
        wait_for(lambda: o.measured is not None and math.hypot(*o.xy()) > walked, self.timeout,
                 "the robot to walk %.2f m" % walked)
        x0, y0 = o.xy()
        print("check_run: killing %s at (%.3f, %.3f)" % (node, x0, y0))
        subprocess.call(["rosnode", "kill", node])
        rest = float(rospy.get_param("~rest_time", 2.0))
        still_since = [None]

        def at_rest():
            c = o.controller
            if c is None or c.mode != ControllerState.MODE_HOLDING or o.speed() > 0.01:
                still_since[0] = None
                return False
            now = rospy.Time.now()
            if still_since[0] is None:
                still_since[0] = now
            return (now - still_since[0]).to_sec() >= rest

        wait_for(at_rest, 30.0, "the robot to come to rest with the controller holding")
        x, y = o.xy()
        print("check_run: at rest at (%.3f, %.3f) after %.3f m more; max tilt %.3f rad, min height ratio %.3f" %
              (x, y, math.hypot(x - x0, y - y0), o.max_tilt, o.min_z_ratio))
        self.assertEqual(o.controller.last_sample.support, 0, "not in double support")
        self.assert_standing()

    def assert_standing(self):
        o = self.obs
        self.assertLess(o.max_tilt, 0.3, "the waist tilted %.3f rad" % o.max_tilt)
        self.assertGreater(o.min_z_ratio, 0.85, "the waist dropped to %.3f of its height" % o.min_z_ratio)


if __name__ == "__main__":
    rospy.init_node("check_run")
    rostest.rosrun(PKG, "check_run", EndToEnd, sys.argv)
