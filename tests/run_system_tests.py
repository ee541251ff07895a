#!/usr/bin/python3
"""Runs the system tests (closed-loop rostests, tests/system/*.test) in parallel lanes and says how each went.

A lockstep walk waits for real time most of the time (the simulator paces it at real time) and needs about 0.6 of a
core (the run result's `cpu`); walks side by side keep their outcome, because lockstep makes the physics wait for
the controller and a loaded machine only slows the simulated clock down. So 1.5 walks per core run at once
($REPLAN_SYSTEM_TEST_LANES overrides): 3 on 2 cores, where each kept a real-time factor of 0.85 to 1.0 and its
outcome with the machine loaded besides. Tests that measure the stack on the wall clock
(`wall_clock_*.test`) need the machine to themselves: they run after the others, one at a time.

Each rostest starts its own master on a free port and writes its result files under --results; its output goes to
<--logs>/<name>.log. One line per test as it ends; exit status 1 when any test failed or left no result.
Usage: run_system_tests.py --results DIR --logs DIR [--lanes N] TEST_FILE...
"""
import argparse
import os
import re
import subprocess
import sys
import threading
import time

from lanes import default_lanes, run_lanes

ALONE_PREFIX = "wall_clock_"


def ran_no_test(log):
    """rostest exits 0 when its test node left no result file it could read (" * TESTS: 0" in its summary)."""
    with open(log, errors="replace") as f:
        counts = re.findall(r"^ \* TESTS: (\d+)", f.read(), re.MULTILINE)
    return not counts or int(counts[-1]) == 0


class Runner:
    def __init__(self, args):
        self.args = args
        self.lock = threading.Lock()
        self.failed = []

    def run_one(self, test):
        name = os.path.splitext(os.path.basename(test))[0]
        log = os.path.join(self.args.logs, name + ".log")
        t0 = time.monotonic()
        with open(log, "w") as out:
            rc = subprocess.call(["rostest", "--results-base-dir=" + self.args.results, "--pkgdir=" + self.args.pkgdir,
                                  "--package=system", test], stdout=out, stderr=subprocess.STDOUT)
        verdict = "passed" if rc == 0 else "FAILED (exit %d)" % rc
        if rc == 0 and ran_no_test(log):
            verdict = "FAILED (no test result: rostest read none, see the log)"
        with self.lock:
            print("system test %s: %s in %.0f s" % (name, verdict, time.monotonic() - t0), flush=True)
            if verdict != "passed":
                self.failed.append(name)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--results", required=True)
    p.add_argument("--logs", required=True)
    p.add_argument("--pkgdir", required=True, help="the folder rostest takes as the 'system' package")
    p.add_argument("--lanes", type=int, default=default_lanes("REPLAN_SYSTEM_TEST_LANES", per_core=1.5))
    p.add_argument("tests", nargs="*")
    args = p.parse_args()
    if args.lanes < 1:
        p.error("--lanes must be at least 1")
    os.makedirs(args.logs, exist_ok=True)
    alone = [t for t in args.tests if os.path.basename(t).startswith(ALONE_PREFIX)]
    shared = [t for t in args.tests if t not in alone]
    print("system tests: %d in %d lanes, then %d alone" % (len(shared), args.lanes, len(alone)), flush=True)
    runner = Runner(args)
    t0 = time.monotonic()
    run_lanes(shared, args.lanes, runner.run_one)
    run_lanes(alone, 1, runner.run_one)
    print("system tests: %d of %d passed in %.0f s%s" % (
        len(args.tests) - len(runner.failed), len(args.tests), time.monotonic() - t0,
        "; failed: " + ", ".join(runner.failed) if runner.failed else ""), flush=True)
    return 1 if runner.failed else 0


if __name__ == "__main__":
    sys.exit(main())
