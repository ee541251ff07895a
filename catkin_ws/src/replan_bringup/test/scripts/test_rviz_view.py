#!/usr/bin/python3
"""rviz with rviz_configs/demo.rviz on the running stack, under Xvfb.

- every enabled display's topic in the config is published;
- a screenshot shows the robot where the view puts it and the footsteps in their left and right colours, and the
  obstacles' drag handles (the interactive markers' blue rings and arrows) cover little of the view;
- rviz draws frames steadily and cheaply while the robot walks: the frame rate and rviz's CPU time per frame, read
  from a frame counter preloaded into rviz (libreplan_frame_counter.so, test/src/frame_counter.c);
- dragging an obstacle (interactive-marker feedback, as rviz sends it) onto a planned footstep moves it in the
  simulator and the planner replans.

The robot's expected place in the image is computed from the config's orbit view (focal point, distance, yaw,
pitch, field of view; the focal point moves with the view's target frame, the robot's base) and the robot's pose from
tf, so a wrong view, a robot that is not drawn or footsteps that are not drawn all fail the test. Parameters:
~config (the .rviz file), ~screenshot (where the PNG goes), ~walk_time (s of walking before the screenshot),
~rviz_args (more rviz options, as demo.launch gives them), ~max_handle_share (the largest share of the render panel
the handles may cover), ~min_fps (frames per second at least), ~max_cpu_ms_per_frame (rviz's CPU time per frame at
most, ms: it depends less on how busy the machine is than the frame rate, but on the host's speed),
~max_platform_steal_share (a frame rate or cost out of bounds while the hypervisor stole more than this share of the
machine's CPU skips those two checks as inconclusive).
"""
import math
import os
import shlex
import shutil
import subprocess
import tempfile
import time
import unittest

import numpy as np
import rospy
import rostest
import tf2_ros
import yaml
from PIL import Image
from geometry_msgs.msg import Pose
from replan_msgs.msg import Footsteps, Obstacles3D, PlannerStatus
from visualization_msgs.msg import InteractiveMarkerFeedback, InteractiveMarkerInit


def display_topics(displays):
    """(display name, topic) of every enabled display, nested groups included."""
    out = []
    for d in displays or []:
        if not d.get("Enabled", False):
            continue
        for key, value in d.items():
            if key.endswith("Topic") and isinstance(value, str) and value:
                out.append((d.get("Name", d.get("Class")), value))
        out += display_topics(d.get("Displays"))
    return out


def orbit_projection(view, width, height):
    """Projects a map-frame point to pixel coordinates of the render panel for rviz's orbit view."""
    f = np.array([view["Focal Point"]["X"], view["Focal Point"]["Y"], view["Focal Point"]["Z"]], dtype=float)
    yaw, pitch, dist = float(view["Yaw"]), float(view["Pitch"]), float(view["Distance"])
    eye = f + dist * np.array([math.cos(yaw) * math.cos(pitch), math.sin(yaw) * math.cos(pitch), math.sin(pitch)])
    forward = (f - eye) / np.linalg.norm(f - eye)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    fov = float(view.get("Field of View", 0.785398))  # vertical
    focal = 0.5 * height / math.tan(0.5 * fov)

    def project(p):
        d = np.asarray(p, dtype=float) - eye
        z = d.dot(forward)
        return (0.5 * width + focal * d.dot(right) / z, 0.5 * height - focal * d.dot(up) / z)

    return project, focal / dist


def find_library(name):
    """The path of library `name` in LD_LIBRARY_PATH (the workspace's devel/lib is on it), or None."""
    for d in os.environ.get("LD_LIBRARY_PATH", "").split(":"):
        if d and os.path.isfile(os.path.join(d, name)):
            return os.path.join(d, name)
    return None


def cpu_seconds(pid):
    """User and system CPU time (s) of process pid so far."""
    with open("/proc/%d/stat" % pid) as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def machine_steal_seconds():
    """CPU seconds the hypervisor has stolen from this machine so far, all CPUs (/proc/stat); None if not reported."""
    with open("/proc/stat") as f:
        fields = f.readline().split()
    return int(fields[8]) / os.sysconf("SC_CLK_TCK") if fields[0] == "cpu" and len(fields) > 8 else None


# What a test prints for a check it skips as inconclusive, followed by the test's name and the reason: rosunit writes
# a skipped test as a pass, and tests/summarize_results.py counts it as skipped from this line.
SKIPPED_PREFIX = "SKIPPED (inconclusive) "


def frame_times(path):
    """The CLOCK_MONOTONIC times (s) of the frames the counter logged."""
    if not os.path.exists(path):
        return []
    with open(path) as f:
        return [float(line) for line in f if line.strip()]


def longest_run(flags):
    """[begin, end) of the longest run of True."""
    best, start = (0, 0), None
    for i, f in enumerate(list(flags) + [False]):
        if f and start is None:
            start = i
        elif not f and start is not None:
            best = max(best, (start, i), key=lambda r: r[1] - r[0])
            start = None
    return best


def render_area(img, background, tol=6):
    """(x0, y0, x1, y1) of the render panel: the longest runs of columns and rows that are mostly of the background
    colour (what is drawn covers part of it, the other panels have none of it)."""
    mask = np.all(np.abs(img.astype(int) - np.array(background)) <= tol, axis=2)
    x0, x1 = longest_run(mask.mean(axis=0) > 0.25)
    y0, y1 = longest_run(mask[:, x0:x1].mean(axis=1) > 0.25)
    if x1 - x0 < 100 or y1 - y0 < 100:
        return None
    return x0, y0, x1, y1


class RvizView(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_rviz_view")
        cls.config_path = rospy.get_param("~config")
        cls.shot = rospy.get_param("~screenshot", "/tmp/replan_rviz_view.png")
        cls.walk_time = rospy.get_param("~walk_time", 12.0)
        cls.rviz_args = shlex.split(rospy.get_param("~rviz_args", "--disable-anti-aliasing"))
        cls.max_handle_share = rospy.get_param("~max_handle_share", 0.03)
        cls.min_fps = rospy.get_param("~min_fps", 3.0)
        cls.max_cpu_ms_per_frame = rospy.get_param("~max_cpu_ms_per_frame", 50.0)
        cls.max_steal_share = rospy.get_param("~max_platform_steal_share", 0.02)
        with open(cls.config_path) as f:
            cls.config = yaml.safe_load(f)
        cls.tmp = tempfile.mkdtemp(prefix="replan_rviz_")
        cls.procs = []
        display = None
        for n in range(90, 140):  # a display nobody uses
            if not os.path.exists("/tmp/.X11-unix/X%d" % n) and not os.path.exists("/tmp/.X%d-lock" % n):
                display = ":%d" % n
                break
        assert display, "no free X display number"
        geometry = cls.config["Window Geometry"]
        screen = "%dx%dx24" % (int(geometry["Width"]) + 40, int(geometry["Height"]) + 40)
        cls.procs.append(subprocess.Popen(["Xvfb", display, "-screen", "0", screen, "-nolisten", "tcp"],
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        cls.env = dict(os.environ, DISPLAY=display)
        for _ in range(50):
            if subprocess.call(["xdpyinfo"], env=cls.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) == 0:
                break
            time.sleep(0.2)
        else:
            raise AssertionError("Xvfb did not come up on " + display)
        cls.rviz_log = open(os.path.join(cls.tmp, "rviz.log"), "w")
        counter = find_library("libreplan_frame_counter.so")
        assert counter, "libreplan_frame_counter.so is not in LD_LIBRARY_PATH (is the workspace built with tests?)"
        cls.frame_log = os.path.join(cls.tmp, "frames.log")
        rviz_env = dict(cls.env, LD_PRELOAD=counter, REPLAN_FRAME_LOG=cls.frame_log)
        cls.view_origin = cls.target_frame_at_load()
        # rosrun execs rviz: the process is rviz itself (its CPU time is read from /proc).
        cls.procs.append(subprocess.Popen(["rosrun", "rviz", "rviz", "-d", cls.config_path] + cls.rviz_args +
                                          ["__name:=rviz_under_test"], env=rviz_env, stdout=cls.rviz_log,
                                          stderr=subprocess.STDOUT))

    @classmethod
    def target_frame_at_load(cls):
        """Where the view's target frame is as rviz loads the config, (0, 0, 0) for a view on the fixed frame.

        rviz's orbit view moves its focal point by minus the target frame's position when the frame is set while tf
        has it (as the view keeps the camera in place): the config's focal point is then relative to where the frame
        was at load time. rviz is started only once tf has the frame, so that it is always so; the robot has not
        walked far (a few steps at most) when rviz loads, well inside the tolerance around the projected base."""
        view = cls.config["Visualization Manager"]["Views"]["Current"]
        fixed = cls.config["Visualization Manager"]["Global Options"]["Fixed Frame"]
        if view.get("Target Frame", fixed) == fixed:
            return np.zeros(3)
        cls.tf = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf)
        t = cls.tf.lookup_transform(fixed, view["Target Frame"], rospy.Time(0), rospy.Duration(60.0)).transform
        return np.array([t.translation.x, t.translation.y, t.translation.z])

    @classmethod
    def tearDownClass(cls):
        for p in reversed(cls.procs):
            p.terminate()
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def rviz_said(self):
        self.rviz_log.flush()
        with open(self.rviz_log.name) as f:
            return f.read()[-2000:]

    def test_1_every_display_topic_is_published(self):
        topics = display_topics(self.config["Visualization Manager"]["Displays"])
        self.assertGreaterEqual(len(topics), 6, "the config lost its displays: %s" % topics)
        seen = {}
        subs = [rospy.Subscriber(t, rospy.AnyMsg, lambda m, t=t: seen.__setitem__(t, True)) for _, t in topics]
        deadline = time.time() + 60.0
        while time.time() < deadline and len(seen) < len(set(t for _, t in topics)):
            time.sleep(0.2)
        for s in subs:
            s.unregister()
        missing = ["%s (%s)" % (n, t) for n, t in topics if t not in seen]
        self.assertFalse(missing, "displays whose topic is not published: %s" % ", ".join(missing))

    def test_3_screenshot_shows_robot_and_footsteps(self):
        footsteps = rospy.wait_for_message("/replan/footsteps", Footsteps, timeout=60)
        self.assertGreater(len(footsteps.steps), 2)
        rviz = self.procs[-1]
        # The window measures rviz drawing the walk, not rviz starting: it opens once rviz has drawn a few frames
        # (on a loaded machine rviz takes longer than the window to load its displays).
        deadline = time.time() + 90.0
        while len(frame_times(self.frame_log)) < 5 and time.time() < deadline and rviz.poll() is None:
            time.sleep(0.2)
        self.assertGreaterEqual(len(frame_times(self.frame_log)), 5,
                                "rviz drew fewer than 5 frames in 90 s; it said: %s" % self.rviz_said())
        cpu0, frames0, wall0 = cpu_seconds(rviz.pid), len(frame_times(self.frame_log)), time.time()
        steal0 = machine_steal_seconds()
        time.sleep(self.walk_time)  # walking: the footsteps are drawn, the robot is between them
        self.assertIsNone(rviz.poll(), "rviz exited; see its log")
        cpu1, frames1, wall1 = cpu_seconds(rviz.pid), len(frame_times(self.frame_log)), time.time()
        steal1 = machine_steal_seconds()
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        base = buf.lookup_transform("map", "base_link", rospy.Time(0), rospy.Duration(10.0)).transform.translation
        subprocess.check_call(["import", "-window", "root", self.shot], env=self.env)
        img = np.asarray(Image.open(self.shot).convert("RGB"))
        self.assertGreater(img.std(), 10.0, "blank screenshot; rviz said: %s" % self.rviz_said())
        options = self.config["Visualization Manager"]["Global Options"]
        background = [int(v) for v in str(options["Background Color"]).split(";")]
        area = render_area(img, background)
        self.assertIsNotNone(area, "no render panel of the background colour %s in the screenshot" % background)
        x0, y0, x1, y1 = area
        panel = img[y0:y1, x0:x1].astype(int)
        r, g, b = panel[..., 0], panel[..., 1], panel[..., 2]
        # Footsteps: shaded left (0.1, 0.8, 0.2) green and right (0.9, 0.2, 0.2) red cubes.
        green = (g > 90) & (g > 1.6 * r) & (g > 1.6 * b)
        red = (r > 110) & (r > 2.0 * g) & (r > 2.0 * b)
        self.assertGreater(int(green.sum()), 30, "no left (green) footsteps in the screenshot")
        self.assertGreater(int(red.sum()), 30, "no right (red) footsteps in the screenshot")
        # The robot: white, grey and dark links, around where the view projects the base.
        view = dict(self.config["Visualization Manager"]["Views"]["Current"])
        if view.get("Target Frame", options.get("Fixed Frame")) != options.get("Fixed Frame"):
            # The view follows its target frame: the focal point moves with it from where it was at load time.
            target = buf.lookup_transform(options["Fixed Frame"], view["Target Frame"], rospy.Time(0),
                                          rospy.Duration(5.0)).transform.translation
            f = np.array([view["Focal Point"][k] for k in "XYZ"], dtype=float) - self.view_origin
            f += [target.x, target.y, target.z]
            view["Focal Point"] = dict(zip("XYZ", f))
        project, px_per_m = orbit_projection(view, x1 - x0, y1 - y0)
        u, v = project([base.x, base.y, base.z])
        u_feet, v_feet = project([base.x, base.y, 0.0])
        half = max(8, int(0.6 * px_per_m))  # the robot's reach around its base, standing or fallen
        self.assertTrue(0 <= u < x1 - x0 and 0 <= v < y1 - y0, "the view does not show the robot at %.2f %.2f (%d %d)"
                        % (base.x, base.y, u, v))
        top, bottom = int(min(v, v_feet) - half), int(max(v, v_feet) + half)
        box = panel[max(0, top):bottom, max(0, int(u - half)):int(u + half)]
        # The robot's white and grey links: bright neutral pixels. The grid lines are darker, the swept volumes
        # blue, the occupied cells coloured; an empty floor of this size has almost none (measured: 2 in 40000).
        neutral = (np.abs(box[..., 0] - box[..., 2]) < 25) & (np.abs(box[..., 1] - box[..., 2]) < 25)
        robot_pixels = int((neutral & (box.mean(axis=2) > 125)).sum())
        self.assertGreater(robot_pixels, 150, "no robot where the view projects its base (%d, %d): %d bright grey "
                           "pixels in %s" % (u, v, robot_pixels, box.shape[:2]))
        # The drag handles: rviz draws the rings and arrows of controls about and along the vertical in translucent
        # blue. Nothing else in the view is of that colour but a band of the occupied cells' height colours.
        handles = (b > 100) & (b > 2.5 * r) & (b > 1.8 * g)
        handle_share = float(handles.mean())
        self.assertLess(handle_share, self.max_handle_share, "the drag handles cover %.1f %% of the view"
                        % (100 * handle_share))
        # The frame rate while walking, and what a frame costs rviz.
        fps = (frames1 - frames0) / (wall1 - wall0)
        cpu_ms = 1e3 * (cpu1 - cpu0) / max(1, frames1 - frames0)
        rospy.loginfo("rviz view: %.1f frames per second over %.0f s of walking, %.0f ms of rviz CPU per frame (%.0f %% "
                      "of a core)", fps, wall1 - wall0, cpu_ms, 100 * (cpu1 - cpu0) / (wall1 - wall0))
        steal = (steal1 - steal0) / ((wall1 - wall0) * (os.cpu_count() or 1)) if steal0 is not None else 0.0
        try:
            self.assertGreater(fps, self.min_fps, "rviz drew %.1f frames per second" % fps)
            self.assertLess(cpu_ms, self.max_cpu_ms_per_frame, "a frame costs rviz %.0f ms of CPU" % cpu_ms)
        except AssertionError as failure:
            if self.max_steal_share < 0.0 or steal <= self.max_steal_share:
                raise
            # A contended host stalls rviz and makes the same frame cost more CPU time: the figures say nothing then.
            why = ("the platform stole %.1f %% of the machine's CPU time while rviz was measured (bound %.1f %%): %s"
                   % (100.0 * steal, 100.0 * self.max_steal_share, failure))
            print(SKIPPED_PREFIX + "test_3_screenshot_shows_robot_and_footsteps: " + why)
            self.skipTest(why)
        rospy.loginfo("rviz view: render panel %s, robot at (%d, %d) with %d grey pixels, %d green and %d red "
                      "footstep pixels, handles %.2f %% of the view, screenshot %s", area, u, v, robot_pixels,
                      green.sum(), red.sum(), 100 * handle_share, self.shot)

    def test_2_dragging_an_obstacle_onto_the_path_makes_the_planner_replan(self):
        # While the robot walks a plan with steps to go (the footsteps are latched: they may be of a finished walk).
        deadline = time.time() + 60
        while time.time() < deadline:
            status = rospy.wait_for_message("/replan/planner/status", PlannerStatus, timeout=10)
            if status.state == PlannerStatus.STATE_EXECUTING and status.steps_remaining >= 5:
                break
            time.sleep(0.2)
        self.assertEqual(status.state, PlannerStatus.STATE_EXECUTING, "the planner is not walking a plan")
        footsteps = rospy.wait_for_message("/replan/footsteps", Footsteps, timeout=30)
        free = [s for i, s in enumerate(footsteps.steps) if i >= max(2, footsteps.first_uncommitted)]
        self.assertTrue(free, "no uncommitted step left to block")
        target = free[len(free) // 2]  # far enough ahead to stay uncommitted while the test runs
        pub = rospy.Publisher("/replan/obstacle_markers/feedback", InteractiveMarkerFeedback, queue_size=10)
        deadline = time.time() + 10
        while pub.get_num_connections() == 0 and time.time() < deadline:
            time.sleep(0.1)
        # The handle floats above the box: drag it at its height (the box lands on the floor, under it).
        handles = rospy.wait_for_message("/replan/obstacle_markers/update_full", InteractiveMarkerInit, timeout=10)
        handle = [m for m in handles.markers if m.name == "box"]
        self.assertTrue(handle, "no drag handle for the box")
        mocap = rospy.wait_for_message("/replan/mocap/obstacles_3d", Obstacles3D, timeout=5)
        box_z = [o for o in mocap.obstacles if o.id == "box"][0].pose.position.z
        self.assertGreater(handle[0].pose.position.z, box_z + 0.15, "the box's handle is not above its top")
        p = Pose()
        p.position.x, p.position.y, p.position.z = target.x, target.y, handle[0].pose.position.z
        p.orientation.w = 1.0
        for event in (InteractiveMarkerFeedback.MOUSE_DOWN, InteractiveMarkerFeedback.POSE_UPDATE,
                      InteractiveMarkerFeedback.MOUSE_UP):
            fb = InteractiveMarkerFeedback(client_id="test_rviz_view", marker_name="box", control_name="drag_xy",
                                           event_type=event, pose=p)
            fb.header.frame_id = "map"
            fb.header.stamp = rospy.Time.now()
            pub.publish(fb)
            time.sleep(0.2)
        deadline = time.time() + 20
        moved = avoided = False
        box = None
        while time.time() < deadline and not (moved and avoided):
            mocap = rospy.wait_for_message("/replan/mocap/obstacles_3d", Obstacles3D, timeout=5)
            box = [o for o in mocap.obstacles if o.id == "box"][0].pose.position
            moved = moved or (math.hypot(box.x - target.x, box.y - target.y) < 1e-3 and abs(box.z - box_z) < 1e-3)
            latest = rospy.wait_for_message("/replan/footsteps", Footsteps, timeout=5)
            # A new plan whose feet keep off the box (0.3 m square): the planner replanned around it.
            avoided = latest.plan_id != footsteps.plan_id and all(
                max(abs(s.x - target.x), abs(s.y - target.y)) > 0.15 for s in latest.steps)
        status = rospy.wait_for_message("/replan/planner/status", PlannerStatus, timeout=5)
        self.assertTrue(moved, "the dragged box is not where it was dropped (%.2f %.2f, at its height %.2f): at %s"
                        % (target.x, target.y, box_z, box))
        self.assertTrue(avoided, "no new plan around the box dropped on step (%.2f %.2f) of plan %d (%d steps, first "
                        "uncommitted %d); latest plan %d; planner: state %d, %d replans, %s %s"
                        % (target.x, target.y, footsteps.plan_id, len(footsteps.steps), footsteps.first_uncommitted,
                           latest.plan_id, status.state, status.replans, status.replan_reason, status.message))
        rospy.loginfo("rviz view: box dropped on (%.2f, %.2f); plan %d -> %d; planner: %s", target.x, target.y,
                      footsteps.plan_id, latest.plan_id, status.replan_reason or status.message)

if __name__ == "__main__":
    rostest.rosrun("replan_bringup", "test_rviz_view", RvizView)
