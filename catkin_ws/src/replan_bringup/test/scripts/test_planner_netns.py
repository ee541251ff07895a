#!/usr/bin/python3
"""The planner on another host: a network namespace joined to this one by a link with 20 ms added delay each way,
over ROS_MASTER_URI and ROS_IP. The rest of the stack runs here. The robot must reach the goal of a short scene and
the server must reject no trajectory for lateness.

The link is a veth pair with `tc netem delay` when the kernel has the netem qdisc, else delay_link.py (two TUN
devices and a userspace delay line). Needs root: without it, or where network namespaces are not permitted, the
test fails and says why; it never passes without having run the planner in the namespace.

This test runs its own master and roslaunch (the stack of demo.launch), not the rostest master: the far end must
reach the master at an address of the link. Parameters: ~scenario, ~planner_config (planner parameters over
config/planner.yaml), ~delay (s, one way), ~timeout (s).
"""
import json
import os
import shutil
import statistics
import subprocess
import tempfile
import time
import unittest
import xmlrpc.client

import rosbag
import rospy
import rostest

LOCAL, REMOTE = "10.213.0.1", "10.213.0.2"
TOO_LATE = 3  # replan_msgs/ServerStatus.REJECTED_TOO_LATE


def run(*cmd):
    return subprocess.run(list(cmd), capture_output=True, text=True)


class PlannerInNetns(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_planner_netns")
        cls.scenario = rospy.get_param("~scenario")
        cls.planner_config = rospy.get_param("~planner_config", "")
        cls.delay = rospy.get_param("~delay", 0.020)
        cls.timeout = rospy.get_param("~timeout", 150.0)
        cls.tmp = tempfile.mkdtemp(prefix="replan_netns_")
        cls.ns = "replan_far_%d" % os.getpid()
        cls.veth = "rpv%d" % (os.getpid() % 100000)
        cls.link = None
        cls.cleanup = []
        cls.launch = None

    @classmethod
    def tearDownClass(cls):
        if cls.launch and cls.launch.poll() is None:
            cls.launch.send_signal(2)
            try:
                cls.launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                cls.launch.kill()
        for step in reversed(cls.cleanup):
            step()
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def make_link(self):
        """The namespace and its delayed link; returns how the delay is made."""
        self.assertEqual(os.geteuid(), 0, "this test needs root (network namespaces, links, tc): run it as root")
        r = run("ip", "netns", "add", self.ns)
        self.assertEqual(r.returncode, 0, "network namespaces are not permitted here: `ip netns add` says: %s"
                         % r.stderr.strip())
        self.cleanup.append(lambda: run("ip", "netns", "del", self.ns))
        ms = "%gms" % (1e3 * self.delay)
        r = run("ip", "link", "add", self.veth + "a", "type", "veth", "peer", "name", self.veth + "b")
        if r.returncode == 0:
            netem = run("tc", "qdisc", "add", "dev", self.veth + "a", "root", "netem", "delay", ms)
            if netem.returncode == 0:
                self.cleanup.append(lambda: run("ip", "link", "del", self.veth + "a"))
                for cmd in (["ip", "link", "set", self.veth + "b", "netns", self.ns],
                            ["ip", "addr", "add", LOCAL + "/30", "dev", self.veth + "a"],
                            ["ip", "link", "set", self.veth + "a", "up"],
                            ["ip", "netns", "exec", self.ns, "ip", "addr", "add", REMOTE + "/30", "dev",
                             self.veth + "b"],
                            ["ip", "netns", "exec", self.ns, "ip", "link", "set", self.veth + "b", "up"],
                            ["ip", "netns", "exec", self.ns, "ip", "link", "set", "lo", "up"],
                            ["ip", "netns", "exec", self.ns, "tc", "qdisc", "add", "dev", self.veth + "b", "root",
                             "netem", "delay", ms]):
                    r = run(*cmd)
                    self.assertEqual(r.returncode, 0, "%s: %s" % (" ".join(cmd), r.stderr.strip()))
                return "veth pair with tc netem delay %s each way" % ms
            run("ip", "link", "del", self.veth + "a")
            rospy.logwarn("netns test: tc netem is not available (%s); using delay_link.py instead",
                          netem.stderr.strip())
        ready = os.path.join(self.tmp, "link_ready")
        tool = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts", "delay_link.py")
        log = open(os.path.join(self.tmp, "delay_link.log"), "w")
        self.link = subprocess.Popen(["/usr/bin/python3", tool, "--netns", self.ns, "--local", LOCAL, "--remote",
                                      REMOTE, "--delay", str(self.delay), "--ready", ready],
                                     stdout=log, stderr=subprocess.STDOUT)
        self.cleanup.append(lambda: (self.link.terminate(), self.link.wait(timeout=10)))
        deadline = time.time() + 10
        while not os.path.exists(ready) and self.link.poll() is None and time.time() < deadline:
            time.sleep(0.1)
        self.assertTrue(os.path.exists(ready), "delay_link.py did not come up: %s"
                        % open(os.path.join(self.tmp, "delay_link.log")).read())
        return "TUN link with delay_link.py, %s each way (no netem qdisc in this kernel)" % ms

    def far_rtt_ms(self, master):
        """Median round trip of an XML-RPC call from the namespace to the master."""
        code = ("import time, xmlrpc.client\n"
                "m = xmlrpc.client.ServerProxy(%r)\n"
                "m.getPid('/rtt')\n"
                "ts = []\n"
                "for _ in range(5):\n"
                "    t = time.time(); m.getPid('/rtt'); ts.append(1e3 * (time.time() - t))\n"
                "print(sorted(ts)[2])\n" % master)
        r = run("ip", "netns", "exec", self.ns, "/usr/bin/python3", "-c", code)
        self.assertEqual(r.returncode, 0, "the namespace cannot reach the master at %s: %s" % (master, r.stderr))
        return float(r.stdout.strip())

    def test_planner_across_the_link(self):
        how = self.make_link()
        port = 20000 + os.getpid() % 20000
        master = "http://%s:%d" % (LOCAL, port)
        env = dict(os.environ, ROS_MASTER_URI=master, ROS_IP=LOCAL, ROS_HOME=self.tmp)
        env.pop("ROS_HOSTNAME", None)
        bag, result = os.path.join(self.tmp, "run.bag"), os.path.join(self.tmp, "run.json")
        prefix = "ip netns exec %s env ROS_IP=%s ROS_MASTER_URI=%s" % (self.ns, REMOTE, master)
        log = open(os.path.join(self.tmp, "launch.log"), "w")
        self.launch = subprocess.Popen(
            ["roslaunch", "-p", str(port), "replan_bringup", "demo.launch", "scenario:=" + self.scenario,
             "record:=true", "bag:=" + bag, "result:=" + result, "rviz:=false", "interactive:=false",
             "planner_prefix:=" + prefix, "planner_config:=" + self.planner_config], env=env, stdout=log, stderr=subprocess.STDOUT)
        proxy = xmlrpc.client.ServerProxy(master)
        deadline = time.time() + 60
        planner_uri = None
        while time.time() < deadline and planner_uri is None and self.launch.poll() is None:
            try:
                code, _, uri = proxy.lookupNode("/test", "/replan/planner")
                planner_uri = uri if code == 1 else None
            except OSError:
                pass
            time.sleep(0.5)
        self.assertIsNotNone(planner_uri, "the planner never registered with the master (see %s)" % log.name)
        self.assertIn(REMOTE, planner_uri, "the planner is not in the namespace: it registered as %s" % planner_uri)
        rtt = self.far_rtt_ms(master)
        rospy.loginfo("netns test: %s; planner at %s; XML-RPC round trip from the namespace %.1f ms", how,
                      planner_uri, rtt)
        self.assertGreater(rtt, 1.8e3 * self.delay, "the link adds no delay: round trip %.1f ms" % rtt)
        try:
            self.launch.wait(timeout=self.timeout)
        except subprocess.TimeoutExpired:
            self.fail("the run did not end within %.0f s (see %s)" % (self.timeout, log.name))
        self.assertTrue(os.path.exists(result), "no run result: %s" % open(log.name).read()[-3000:])
        with open(result) as f:
            res = json.load(f)
        statuses = [m for _, m, _ in rosbag.Bag(bag).read_messages(topics=["/replan/server/status"])]
        self.assertTrue(statuses, "no server status recorded")
        last = statuses[-1]
        too_late = last.rejected_by_verdict[TOO_LATE] if len(last.rejected_by_verdict) > TOO_LATE else 0
        late_reasons = sorted(set(m.reason for m in statuses if m.verdict == TOO_LATE))
        facts = ("reached_goal=%s fell=%s (%s), time_to_goal=%s s; server: %d accepted, %d rejected, %d too late %s"
                 % (res["reached_goal"], res["fell"], res.get("end_reason"), res["time_to_goal_s"], last.accepted,
                    last.rejected, too_late, late_reasons))
        rospy.loginfo("netns test: %s", facts)
        self.assertGreater(last.accepted, 0, facts)
        self.assertEqual(too_late, 0, "trajectories rejected for lateness across the link: " + facts)
        self.assertTrue(res["reached_goal"] and not res["fell"], "the robot did not reach the goal: " + facts)

if __name__ == "__main__":
    rostest.rosrun("replan_bringup", "test_planner_netns", PlannerInNetns)
