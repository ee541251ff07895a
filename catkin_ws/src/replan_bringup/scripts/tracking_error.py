#!/usr/bin/python3
"""Tracking error of a recorded run: the controller's free-flyer reference (joint_command.base_reference, what the
gait planned for that cycle) against the simulated free-flyer (measured_state.base_pose) at the same stamp.

  tracking_error.py RUN.bag [--ns /replan]

Prints JSON: horizontal position error, height error and yaw error (p50, p95, max) over the cycles in which the
controller was running (cycle >= 0), and the number of matched samples.
"""
import argparse
import bisect
import json
import math
import sys

import rosbag


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def summary(values):
    if not values:
        return None
    v = sorted(values)

    def q(p):
        return v[min(len(v) - 1, int(math.ceil(p * len(v))) - 1)]
    return {"p50": round(q(0.5), 5), "p95": round(q(0.95), 5), "max": round(v[-1], 5)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("bag")
    ap.add_argument("--ns", default="/replan")
    a = ap.parse_args()
    refs, meas = [], []
    with rosbag.Bag(a.bag) as bag:
        for topic, m, _ in bag.read_messages(topics=[a.ns + "/joint_command", a.ns + "/measured_state"]):
            if topic.endswith("joint_command"):
                if m.cycle >= 0:
                    refs.append((m.header.stamp.to_sec(), m.base_reference))
            else:
                meas.append((m.header.stamp.to_sec(), m.base_pose))
    if not refs or not meas:
        print(json.dumps({"error": "no joint_command or measured_state in " + a.bag}))
        return 1
    meas.sort(key=lambda x: x[0])
    times = [t for t, _ in meas]
    xy, z, yaw = [], [], []
    for t, ref in refs:
        i = bisect.bisect_left(times, t)
        best = min((j for j in (i - 1, i) if 0 <= j < len(times)), key=lambda j: abs(times[j] - t))
        if abs(times[best] - t) > 0.003:
            continue
        p = meas[best][1]
        xy.append(math.hypot(p.position.x - ref.position.x, p.position.y - ref.position.y))
        z.append(abs(p.position.z - ref.position.z))
        d = yaw_of(p.orientation) - yaw_of(ref.orientation)
        yaw.append(abs(math.atan2(math.sin(d), math.cos(d))))
    print(json.dumps({"samples": len(xy), "base_xy_error_m": summary(xy), "base_z_error_m": summary(z),
                      "base_yaw_error_rad": summary(yaw)}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
