#!/usr/bin/python3
"""The simulator refuses bad scenario files: it exits non-zero, names the file, line and key, and advertises
nothing before that."""
import os
import re
import subprocess
import unittest

import rosgraph
import rospkg
import rostest

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data")


def run_sim(scenario):
    exe = os.path.join(rospkg.RosPack().get_path("replan_bullet_sim"), "..", "..", "devel", "lib", "replan_bullet_sim",
                       "bullet_sim")
    if not os.path.exists(exe):
        import roslib.packages
        exe = roslib.packages.find_node("replan_bullet_sim", "bullet_sim")[0]
    name = "bad_sim_" + os.path.splitext(os.path.basename(scenario))[0]
    p = subprocess.run([exe, "__name:=" + name, "_scenario:=" + scenario], capture_output=True, text=True, timeout=60)
    return p, name


class BadScenario(unittest.TestCase):
    def check(self, filename, line, *words):
        path = os.path.join(DATA, filename)
        p, name = run_sim(path)
        self.assertNotEqual(p.returncode, 0, "the simulator started on " + filename)
        err = p.stderr
        # "<file>:<line>: '<key>': <reason>"
        self.assertRegex(err, re.escape(filename) + ":%d: '" % line)
        for w in words:
            self.assertIn(w, err, "message does not mention %r: %s" % (w, err))
        # Nothing advertised: the node never got past loading.
        pubs, _, _ = rosgraph.Master("/test_bad_scenario").getSystemState()
        self.assertFalse([t for t, nodes in pubs if any(name in n for n in nodes)])

    def test_unknown_key(self):
        self.check("unknown_key.yaml", 9, "colour", "unknown key")

    def test_bad_value(self):
        self.check("bad_value.yaml", 5, "time_limit", "-5")

    def test_missing_mesh(self):
        self.check("missing_mesh.yaml", 8, "file", "no_such_chair.stl", "not found")

    def test_nan(self):
        self.check("nan_value.yaml", 4, "goal.x", "finite")


if __name__ == "__main__":
    rostest.rosrun("replan_bullet_sim", "test_bad_scenario", BadScenario)
