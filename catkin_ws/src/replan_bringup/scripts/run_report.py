#!/usr/bin/python3
"""Draws the PNG report of one closed-loop run from its bag (and its run JSON, when given).

    run_report.py RUN.bag OUT.png [--json RUN.json] [--scenario SCENE.yaml]

Panels: the walk from above (obstacles, floor zones, footsteps of every plan, the waist path, goals),
the CoM and ZMP references against the measured ZMP, the replanning-latency histogram and the
controller's lateness histogram. Every figure is read from the recorded topics; a panel whose topic
is missing from the bag says so instead of drawing anything.
"""
import argparse
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Patch, Polygon  # noqa: E402

TOPICS = {
    "state": "/replan/measured_state",
    "command": "/replan/joint_command",
    "footsteps": "/replan/footsteps",
    "planner": "/replan/planner/status",
    "controller": "/replan/controller/state",
    "obstacles": "/replan/obstacles_3d",
    "zones": "/replan/floor_zones",
    "goal": "/replan/goal",
}


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def read_bag(path):
    import rosbag

    data = {k: [] for k in TOPICS}
    wanted = {v: k for k, v in TOPICS.items()}
    with rosbag.Bag(path) as bag:
        available = set(bag.get_type_and_topic_info().topics)
        for topic, msg, t in bag.read_messages(topics=[t for t in wanted if t in available]):
            data[wanted[topic]].append((t.to_sec(), msg))
    return data


def rectangle(cx, cy, yaw, length, width):
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for dx, dy in ((1, 1), (-1, 1), (-1, -1), (1, -1)):
        x, y = 0.5 * length * dx, 0.5 * width * dy
        pts.append((cx + c * x - s * y, cy + s * x + c * y))
    return pts


def draw_obstacle(ax, o, alpha, label=None):
    yaw = yaw_of(o.pose.orientation)
    x, y = o.pose.position.x, o.pose.position.y
    if o.shape == 0 and len(o.size) == 3:  # box
        ax.add_patch(Polygon(rectangle(x, y, yaw, o.size[0], o.size[1]), closed=True, fc="0.35", ec="k",
                             alpha=alpha, label=label))
    elif o.shape in (1, 2) and o.size:  # cylinder, sphere
        ax.add_patch(Circle((x, y), o.size[0], fc="0.35", ec="k", alpha=alpha, label=label))
    else:
        ax.plot([x], [y], "ks", alpha=alpha)
    if alpha > 0.5:
        ax.annotate(o.id, (x, y), fontsize=7, ha="center", va="center", color="w")


def panel_top(ax, data, sole_size):
    ax.set_title("Walk from above")
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    if data["zones"]:
        for z in data["zones"][-1][1].zones:
            ax.add_patch(Polygon([(p.x, p.y) for p in z.polygon.points], closed=True, fc="tab:cyan", alpha=0.35))
    if data["obstacles"]:
        first, last = data["obstacles"][0][1], data["obstacles"][-1][1]
        for o in first.obstacles:
            draw_obstacle(ax, o, 0.25)
        for o in last.obstacles:
            draw_obstacle(ax, o, 0.9)
        tracks = {}
        for _, msg in data["obstacles"]:
            for o in msg.obstacles:
                tracks.setdefault(o.id, []).append((o.pose.position.x, o.pose.position.y))
        for pts in tracks.values():
            if math.hypot(pts[-1][0] - pts[0][0], pts[-1][1] - pts[0][1]) > 0.02:
                ax.plot([p[0] for p in pts], [p[1] for p in pts], "k:", lw=1)
    n = len(data["footsteps"])
    for i, (_, msg) in enumerate(data["footsteps"]):
        latest = i == n - 1
        for st in msg.steps:
            color = "tab:blue" if st.side == 0 else "tab:red"
            ax.add_patch(Polygon(rectangle(st.x, st.y, st.yaw, sole_size[0], sole_size[1]), closed=True,
                                 fill=latest, fc=color, ec=color, alpha=0.55 if latest else 0.15, lw=0.6))
    if data["state"]:
        xs = [m.base_pose.position.x for _, m in data["state"]]
        ys = [m.base_pose.position.y for _, m in data["state"]]
        ax.plot(xs, ys, "k-", lw=1.2, label="waist (measured)")
    for _, g in data["goal"]:
        ax.plot([g.x], [g.y], "g*", ms=12)
        ax.arrow(g.x, g.y, 0.25 * math.cos(g.yaw), 0.25 * math.sin(g.yaw), color="g", width=0.01)
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    handles = ax.get_legend_handles_labels()[0]
    if n:
        # Proxies: the footprints themselves are hundreds of patches.
        handles += [Patch(fc="tab:blue", alpha=0.55, label="left foot, last plan"),
                    Patch(fc="tab:red", alpha=0.55, label="right foot, last plan")]
        if n > 1:
            handles.append(Patch(fill=False, ec="0.4", alpha=0.5, label="earlier plans (%d)" % (n - 1)))
    if handles:
        ax.legend(handles=handles, loc="best", fontsize=7)


def panel_com_zmp(ax, data):
    ax.set_title("CoM and ZMP (lateral)")
    if not data["command"]:
        ax.text(0.5, 0.5, "no /replan/joint_command in the bag", ha="center", transform=ax.transAxes)
        return
    t0 = data["command"][0][0]
    t = [s - t0 for s, _ in data["command"]]
    ax.plot(t, [m.zmp_reference.y for _, m in data["command"]], "tab:orange", lw=0.8, label="ZMP reference y")
    ax.plot(t, [m.com_reference.y for _, m in data["command"]], "tab:green", lw=1.2, label="CoM reference y")
    if data["state"]:
        ax.plot([s - t0 for s, _ in data["state"]], [m.zmp.y for _, m in data["state"]], "k", lw=0.4, alpha=0.6,
                label="measured ZMP y")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("y (m)")
    ax.legend(fontsize=7)
    ax.grid(True, lw=0.3)


def panel_latency(ax, data, run):
    ax.set_title("Replanning latency")
    # One sample per new trajectory that answered an update, as the simulator's run result counts them: a replan
    # that sent nothing leaves the previous latency in the status, which must not be counted again. Obstacle
    # updates (the replanning latency) and new goals (a query for a new walk) apart; bags from before the status
    # said which are drawn as obstacle updates.
    environment, goal = [], []
    last_plan = None
    for _, m in data["planner"]:
        if last_plan is not None and m.plan_id != last_plan and m.replan_latency_ms > 0:
            source = getattr(m, "latency_source", None)
            if source == 2:
                goal.append(m.replan_latency_ms)
            elif source != 0:
                environment.append(m.replan_latency_ms)
        last_plan = m.plan_id
    if not environment and not goal:
        ax.text(0.5, 0.5, "no replan in this run", ha="center", transform=ax.transAxes)
        return
    values = environment + goal
    width = max(5.0, max(values) / 60.0)  # ms: 5 ms bins, fewer when a sample is far out
    bins = np.arange(0.0, max(values) + width, width)
    ax.hist([environment, goal], bins=bins, stacked=True, color=["tab:purple", "tab:gray"],
            label=["obstacle update (%d)" % len(environment), "new goal / start (%d)" % len(goal)])
    ax.set_xlabel("update received -> trajectory published (ms)")
    ax.set_ylabel("trajectories")
    ax.legend(fontsize=7)
    if run and "replan_latency_ms" in run:
        r = run["replan_latency_ms"]
        ax.set_title("Replanning latency, obstacle updates:\np50 %.1f, p95 %.1f, max %.1f ms" % (r["p50"], r["p95"],
                                                                                           r["max"]), fontsize=9)


def panel_lateness(ax, data, run):
    ax.set_title("Controller lateness")
    if not data["controller"]:
        ax.text(0.5, 0.5, "no /replan/controller/state in the bag", ha="center", transform=ax.transAxes)
        return
    last = data["controller"][-1][1]
    counts = list(last.lateness_histogram)
    if not counts or last.histogram_bin_us <= 0:
        ax.text(0.5, 0.5, "empty histogram", ha="center", transform=ax.transAxes)
        return
    edges = [i * last.histogram_bin_us for i in range(len(counts))]
    ax.bar(edges, counts, width=last.histogram_bin_us, align="edge", color="tab:gray", log=True)
    ax.axvline(2500, color="r", lw=1, label="2.5 ms")
    ax.set_xlabel("wake-up lateness (us)")
    ax.set_ylabel("cycles")
    ax.set_title("Controller lateness: %d cycles, %d late, max %.0f us" % (last.cycle, last.late_cycles,
                                                                           last.lateness_max_us), fontsize=10)
    ax.legend(fontsize=7)


# Share of one core each node may use (issue targets for the whole stack on 2 cores).
CPU_TARGETS = {"controller": 0.05, "server": 0.03}


def panel_cpu(ax, run):
    """The CPU budget of the run: each node's share of one core from the start signal to the end."""
    nodes = ((run or {}).get("cpu") or {}).get("nodes") or {}
    # Per simulated second: what the node needs to keep real time (a loaded lockstep run is slower than that).
    shares = sorted((v["core_share_real_time"], n) for n, v in nodes.items() if v.get("core_share_real_time") is not None)
    if not shares:
        ax.text(0.5, 0.5, "no CPU budget in the run result", ha="center", transform=ax.transAxes)
        ax.set_axis_off()
        return
    names = [n for _, n in shares]
    ax.barh(names, [100.0 * s for s, _ in shares], color="tab:blue")
    for i, n in enumerate(names):
        target = CPU_TARGETS.get(n.split("/")[-1])
        if target is not None:
            ax.plot([100.0 * target] * 2, [i - 0.4, i + 0.4], color="r", lw=2)
    ax.set_xlabel("%% of one core per simulated second, over the run's %.0f s (red: target)"
                  % run["cpu"]["sim_window_s"])
    ax.tick_params(axis="y", labelsize=8)
    ax.set_title("CPU per node: %.0f %% of a core in all" % (100.0 * sum(s for s, _ in shares)), fontsize=10)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bag")
    ap.add_argument("out")
    ap.add_argument("--json", help="the run result JSON, for the title")
    ap.add_argument("--sole", nargs=2, type=float, default=(0.24, 0.14), help="sole length and width (m)")
    args = ap.parse_args()
    run = None
    if args.json:
        with open(args.json) as f:
            run = json.load(f)
    data = read_bag(args.bag)
    fig = plt.figure(figsize=(14, 9))
    grid = fig.add_gridspec(3, 3)
    panel_top(fig.add_subplot(grid[0:2, 0:2]), data, args.sole)
    panel_cpu(fig.add_subplot(grid[2, 0:2]), run)
    panel_com_zmp(fig.add_subplot(grid[0, 2]), data)
    lower = grid[1:, 2].subgridspec(2, 1, hspace=0.6)
    panel_latency(fig.add_subplot(lower[0]), data, run)
    panel_lateness(fig.add_subplot(lower[1]), data, run)
    if run:
        t = run.get("time_to_goal_s")
        fig.suptitle("%s: reached_goal=%s fell=%s contacts=%d %s, %d steps, %d replans%s" % (
            run.get("scenario"), run.get("reached_goal"), run.get("fell"), run.get("robot_obstacle_contacts", -1),
            "time to goal %.1f s" % t if t is not None and t >= 0 else "goal not reached",
            run.get("steps_executed", -1), run.get("replans", -1),
            "; ended: " + run["end_reason"] if run.get("end_reason") and not run.get("reached_goal") else ""))
    fig.tight_layout()
    fig.savefig(args.out, dpi=90)
    print("report: wrote %s" % args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
