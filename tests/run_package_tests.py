#!/usr/bin/python3
"""Runs the packages' unit tests and rostests (catkin's run_tests_* targets) in parallel lanes.

CMake's top-level Makefile is .NOTPARALLEL: `make -j2 target...` runs its targets one after the other, so the
targets are run here, each by a make of its own, `--lanes` at a time. Each runs as `_<target>/fast`: the test's
command alone, without a walk of its dependencies (seconds per target on a loaded machine); the test executables
are built before (`catkin_make tests`). The longest go first, by the durations the
last run wrote to <build>/.test_durations.json (without them, the rostests before the gtests). Targets that match
`--alone` (the tests that measure real time) run after the others, one at a time. Each target's output goes to
<--logs>/<target>.log; one line per target as it ends. A failed test does not fail its make target (catkin reads
the results from the JUnit files); the exit status is 1 only when a make failed.
Usage: run_package_tests.py --build DIR --logs DIR [--lanes N] [--alone REGEX]
"""
import argparse
import json
import os
import re
import subprocess
import sys
import threading
import time

from lanes import default_lanes, run_lanes

TARGET = re.compile(r"^\.\.\. (run_tests_[a-z0-9_]*_(gtest|rostest)_\S+)$", re.MULTILINE)


def list_targets(build):
    out = subprocess.run(["make", "-C", build, "help"], check=True, capture_output=True, text=True).stdout
    return [m.group(1) for m in TARGET.finditer(out)]


def load_durations(path):
    try:
        with open(path) as f:
            return {k: float(v) for k, v in json.load(f).items()}
    except (OSError, ValueError, AttributeError):
        return {}


def longest_first(targets, durations):
    """By the last run's durations, longest first. Targets without one go before them (new tests), the rostests
    first (a rostest starts a master and nodes: the rostests are the long ones); sorted() keeps make's order
    among equals."""
    def key(t):
        if t in durations:
            return (1, -durations[t])
        return (0, 0 if "_rostest_" in t else 1)
    return sorted(targets, key=key)


class Runner:
    def __init__(self, args):
        self.args = args
        self.lock = threading.Lock()
        self.failed = []
        self.durations = {}

    def run_one(self, target):
        log = os.path.join(self.args.logs, target + ".log")
        t0 = time.monotonic()
        with open(log, "w") as out:
            rc = subprocess.call(["make", "-C", self.args.build, "_%s/fast" % target], stdout=out,
                                 stderr=subprocess.STDOUT)
        took = time.monotonic() - t0
        with self.lock:
            self.durations[target] = round(took, 1)
            print("package test %s: %s in %.0f s" % (target[len("run_tests_"):], "ran" if rc == 0 else
                                                      "make FAILED (exit %d)" % rc, took), flush=True)
            if rc != 0:
                self.failed.append(target)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--build", required=True, help="the catkin build folder")
    p.add_argument("--logs", required=True)
    p.add_argument("--lanes", type=int, default=default_lanes())
    p.add_argument("--alone", default="", help="regular expression of the targets that run alone, after the others")
    args = p.parse_args()
    if args.lanes < 1:
        p.error("--lanes must be at least 1")
    os.makedirs(args.logs, exist_ok=True)
    targets = list_targets(args.build)
    alone = [t for t in targets if args.alone and re.search(args.alone, t)]
    history = os.path.join(args.build, ".test_durations.json")
    shared = longest_first([t for t in targets if t not in alone], load_durations(history))
    runner = Runner(args)
    t0 = time.monotonic()
    run_lanes(shared, args.lanes, runner.run_one)
    run_lanes(alone, 1, runner.run_one)
    print("package tests: %d in %d lanes, then %d alone, in %.0f s" % (len(shared), args.lanes, len(alone),
                                                                        time.monotonic() - t0), flush=True)
    with open(history, "w") as f:
        json.dump(runner.durations, f, indent=0, sort_keys=True)
    return 1 if runner.failed else 0


if __name__ == "__main__":
    sys.exit(main())
