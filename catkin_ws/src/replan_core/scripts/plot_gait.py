#!/usr/bin/python3
"""Plots a walk written by replan_gait_csv: CoM and ZMP over the footprints and support polygons seen from above,
foot heights over time, and the leg joint angles over time.

usage: plot_gait.py walk.csv [--out walk.png]   (reads walk_footsteps.csv next to it)
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return rows


def sole_corners(x, y, yaw, length, width):
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for dx, dy in ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)):
        px, py = dx * length, dy * width
        pts.append((x + c * px - s * py, y + s * px + c * py))
    return pts


def convex_hull(points):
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


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv")
    ap.add_argument("--out", default=None)
    ap.add_argument("--title", default=None)
    args = ap.parse_args()
    rows = read_csv(args.csv)
    if not rows:
        sys.exit("no samples in " + args.csv)
    base = args.csv[:-4] if args.csv.endswith(".csv") else args.csv
    fs_path = base + "_footsteps.csv"
    length = width = None
    robot = "?"
    with open(fs_path) as f:
        header = f.readline().split()
        if header[:1] == ["#"]:
            meta = dict(zip(header[1::2], header[2::2]))
            length, width, robot = float(meta["sole_length"]), float(meta["sole_width"]), meta.get("robot", "?")
    steps = read_csv(fs_path)
    out = args.out or base + ".png"

    col = {k: [float(r[k]) for r in rows] for k in rows[0].keys()}
    t = col["t"]
    fig = plt.figure(figsize=(15, 10))
    grid = fig.add_gridspec(2, 2, height_ratios=[1.1, 1.0])
    ax = fig.add_subplot(grid[0, :])

    # Support polygons: the single-support soles (light), the double-support hulls (lighter), from the samples.
    seen = set()
    phase_start = 0
    for i in range(1, len(rows) + 1):
        if i < len(rows) and rows[i]["support"] == rows[phase_start]["support"] and \
                rows[i]["step_index"] == rows[phase_start]["step_index"]:
            continue
        r = rows[phase_start]
        support = int(r["support"])
        lf = (float(r["lf_x"]), float(r["lf_y"]), float(r["lf_yaw"]))
        rf = (float(r["rf_x"]), float(r["rf_y"]), float(r["rf_yaw"]))
        if support == 0:
            poly = convex_hull(sole_corners(*lf, length, width) + sole_corners(*rf, length, width))
            colour, alpha = "tab:green", 0.08
        else:
            poly = sole_corners(*(lf if support == 1 else rf), length, width)
            colour, alpha = "tab:orange", 0.15
        key = tuple(round(c, 4) for p in poly for c in p)
        if key not in seen:
            seen.add(key)
            ax.add_patch(Polygon(poly, closed=True, facecolor=colour, edgecolor=colour, alpha=alpha, lw=0.8))
        phase_start = i
    # Footprints, numbered in the order they are taken.
    for s in steps:
        x, y, yaw = float(s["x"]), float(s["y"]), float(s["yaw"])
        colour = "tab:blue" if s["side"] == "left" else "tab:red"
        ax.add_patch(Polygon(sole_corners(x, y, yaw, length, width), closed=True, fill=False, edgecolor=colour,
                             lw=1.4))
        idx = int(s["index"])
        ax.text(x, y, "S" if idx < 2 else str(idx - 1), color=colour, fontsize=8, ha="center", va="center")
    ax.plot(col["zmp_ref_x"], col["zmp_ref_y"], color="k", lw=1.0, ls="--", label="ZMP reference")
    ax.plot(col["zmp_cart_x"], col["zmp_cart_y"], color="tab:purple", lw=1.0, label="ZMP cart-table")
    ax.plot(col["zmp_multibody_x"], col["zmp_multibody_y"], color="tab:gray", lw=0.6, alpha=0.8,
            label="ZMP multibody (all links)")
    ax.plot(col["com_x"], col["com_y"], color="tab:green", lw=2.0, label="CoM (planned)")
    ax.plot(col["wb_com_x"], col["wb_com_y"], color="y", lw=0.8, ls=":", label="CoM (whole body, after IK)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", fontsize=8, ncol=3)
    ax.set_title(args.title or "%s: %s, %d steps, %.1f s  (blue left, red right; orange single support, green "
                 "double support)" % (robot, os.path.basename(args.csv), len(steps) - 2, t[-1] - t[0] + (t[1] - t[0])))

    ax2 = fig.add_subplot(grid[1, 0])
    ax2.plot(t, col["lf_z"], color="tab:blue", label="left sole z")
    ax2.plot(t, col["rf_z"], color="tab:red", label="right sole z")
    for s in steps[2:]:
        if s["swing_begin"]:
            k0 = float(rows[0]["k"])
            dt = t[1] - t[0]
            a = t[0] + (float(s["swing_begin"]) - k0) * dt
            b = t[0] + (float(s["swing_end"]) - k0) * dt
            ax2.axvspan(a, b, color="tab:blue" if s["side"] == "left" else "tab:red", alpha=0.07)
    ax2b = ax2.twinx()
    ax2b.plot(t, col["com_vx"], color="tab:green", lw=0.8, ls="--", label="CoM vx")
    ax2b.plot(t, col["com_vy"], color="tab:olive", lw=0.8, ls="--", label="CoM vy")
    ax2b.set_ylabel("CoM velocity (m/s)")
    ax2.set_xlabel("t (s)")
    ax2.set_ylabel("sole height (m)")
    ax2.grid(alpha=0.3)
    lines = ax2.get_legend_handles_labels()
    lines2 = ax2b.get_legend_handles_labels()
    ax2.legend(lines[0] + lines2[0], lines[1] + lines2[1], fontsize=8, loc="upper right")
    ax2.set_title("foot heights (swings shaded) and CoM velocity")

    ax3 = fig.add_subplot(grid[1, 1])
    joint_names = list(rows[0].keys())[list(rows[0].keys()).index("base_yaw") + 1:]
    cmap = plt.get_cmap("tab20")
    for j, name in enumerate(joint_names):
        ax3.plot(t, col[name], color=cmap(j % 20), lw=1.0, ls="-" if j < 6 else "--", label=name)
    ax3.set_xlabel("t (s)")
    ax3.set_ylabel("joint angle (rad)")
    ax3.grid(alpha=0.3)
    ax3.legend(fontsize=6, ncol=2, loc="upper right")
    ax3.set_title("leg joints (left solid, right dashed)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
