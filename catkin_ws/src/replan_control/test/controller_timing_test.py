#!/usr/bin/python3
"""The 200 Hz timing check, shortened to 60 s: the controller loop (bench_controller_timing, the same ControlLoop
as the node) runs while a child process loads every core; no cycle may wake more than 2.5 ms late.

A Firecracker/KVM guest can be descheduled by its host. The benchmark runs an idle reference sleeper on the loop's
CPU; a late cycle during which the reference was stalled too is the platform's, not the loop's. The test fails on
any late cycle the platform does not explain, and reports the platform's share."""
import json
import subprocess
import unittest

import roslib.packages
import rostest

DURATION_S = 60


class ControllerTimingTest(unittest.TestCase):
    def test_no_cycle_later_than_2_5_ms_under_load(self):
        bench = roslib.packages.find_node("replan_control", "bench_controller_timing")
        self.assertTrue(bench, "bench_controller_timing is not built")
        out = subprocess.run([bench[0], "--duration", str(DURATION_S)], capture_output=True, text=True,
                             timeout=DURATION_S + 60)
        result = json.loads(out.stdout)
        print("controller timing: " + out.stdout.strip())
        self.assertGreaterEqual(result["cycles"], 0.99 * DURATION_S * 200)
        self.assertEqual(result["commands_dropped"], 0)
        self.assertEqual(result["trajectories_refused"], 0)
        self.assertEqual(result["late_cycles_without_reference_stall"], 0,
                         "late cycles the platform does not explain: " + json.dumps(result["late_events"]))
        if result["late_cycles_over_2_5ms"]:
            print("WARNING: %d cycles were later than 2.5 ms while the platform stalled an idle reference thread "
                  "(host steal %d ms)" % (result["late_cycles_over_2_5ms"], result["steal_ms"]))


if __name__ == "__main__":
    rostest.rosrun("replan_control", "controller_timing", ControllerTimingTest)
