#!/usr/bin/python3
"""Out-of-range parameters stop the controller at start-up with a message naming the parameter; valid ones are
logged once each with their resolved value."""
import signal
import subprocess
import unittest

import roslib.packages
import rostest


class ControllerParametersTest(unittest.TestCase):
    runs = 0

    def run_controller(self, *params, timeout=8.0):
        """Runs a controller alone; a fresh node name each time, because `_x:=v` leaves x on the parameter server."""
        exe = roslib.packages.find_node("replan_control", "controller")[0]
        ControllerParametersTest.runs += 1
        self.name = "param_check_%d" % ControllerParametersTest.runs
        proc = subprocess.Popen([exe, "__name:=" + self.name, "__ns:=/param_check"] + list(params),
                                stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        try:
            text, _ = proc.communicate(timeout=timeout)
            return proc.returncode, text
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGINT)  # a clean ROS shutdown flushes the log
            text, _ = proc.communicate(timeout=20.0)
            return None, text

    def test_out_of_range_values_are_refused_by_name(self):
        for param, value in (("dt", "0.2"), ("min_lead_cycles", "0"), ("realtime_priority", "150"),
                             ("start_yaw", "7.0"), ("robot", "no_such_robot")):
            code, text = self.run_controller("_%s:=%s" % (param, value))
            self.assertEqual(code, 1, "%s:=%s was accepted:\n%s" % (param, value, text))
            self.assertIn(param if param != "robot" else "no_such_robot", text)

    def test_resolved_values_are_logged_once(self):
        code, text = self.run_controller("_dt:=0.005", "_state_rate:=2.0", timeout=4.0)
        self.assertIsNone(code, "the controller exited:\n" + text)  # still running: killed by the timeout
        prefix = "parameter /param_check/%s/" % self.name
        self.assertEqual(text.count(prefix + "state_rate = 2\x1b"), 1, text)
        self.assertEqual(text.count(prefix + "buffer_duration = 120 (default)"), 1, text)


if __name__ == "__main__":
    rostest.rosrun("replan_control", "controller_parameters", ControllerParametersTest)
