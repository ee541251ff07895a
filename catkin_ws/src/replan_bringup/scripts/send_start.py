#!/usr/bin/python3
"""Sends the start signal once the stack is up: the controller reports its state and the planner its status.

Parameters: ~delay (s, minimum wait after start-up), ~timeout (s, give up waiting for the nodes and start anyway),
~relay_timeout (s, wall clock, how long to wait for the server's relay before exiting).
The planner reports only once its swept volumes are loaded; on a cold cache it precomputes them first, which takes
one to several minutes, so the timeout is long: starting before the planner is ready eats the run's time limit.
Publishes replan_msgs/StartSignal START on start_request (the server relays it on start), latched, and exits once the
server has relayed it (or after ~relay_timeout s): an idle node under use_sim_time would still pay for every /clock
message (200 a second in lockstep).
"""
import threading
import time

import rospy
from replan_msgs.msg import ControllerState, PlannerStatus, StartSignal


def main():
    rospy.init_node("starter")
    delay = rospy.get_param("~delay", 4.0)
    timeout = rospy.get_param("~timeout", 900.0)
    relay_timeout = rospy.get_param("~relay_timeout", 30.0)
    if not (0.0 <= delay <= 600.0 and 0.0 < timeout <= 3600.0 and 0.0 < relay_timeout <= 3600.0):
        rospy.logfatal("starter: ~delay must be in [0, 600] s, ~timeout and ~relay_timeout in (0, 3600] s")
        return 1
    rospy.loginfo("starter: delay %.1f s, timeout %.1f s, relay_timeout %.1f s", delay, timeout, relay_timeout)
    seen = {"controller": False, "planner": False}
    subs = [rospy.Subscriber("controller/state", ControllerState, lambda m: seen.__setitem__("controller", True)),
            rospy.Subscriber("planner/status", PlannerStatus, lambda m: seen.__setitem__("planner", True))]
    pub = rospy.Publisher("start_request", StartSignal, queue_size=1, latch=True)
    t0 = rospy.Time.now()
    rate = rospy.Rate(10)
    while not rospy.is_shutdown():
        waited = (rospy.Time.now() - t0).to_sec()
        if waited >= delay and all(seen.values()):
            break
        if waited >= timeout:
            rospy.logwarn("starter: still waiting for %s after %.0f s; starting anyway",
                          [k for k, v in seen.items() if not v], waited)
            break
        rate.sleep()
    msg = StartSignal()
    msg.header.stamp = rospy.Time.now()
    msg.header.frame_id = "map"
    msg.command = StartSignal.START
    pub.publish(msg)
    rospy.loginfo("starter: start signal sent")
    for sub in subs:
        sub.unregister()
    relayed = threading.Event()
    relay_sub = rospy.Subscriber("start", StartSignal, lambda m: relayed.set() if m.command == StartSignal.START else None)
    deadline = time.monotonic() + relay_timeout  # wall time: a stalled /clock must not keep the node
    while not relayed.wait(0.1) and not rospy.is_shutdown() and time.monotonic() < deadline:
        pass
    if relayed.is_set():
        rospy.loginfo("starter: the server relayed the start signal; done")
    elif not rospy.is_shutdown():
        rospy.logwarn("starter: no relay of the start signal on %s after %.0f s; done", relay_sub.resolved_name,
                      relay_timeout)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
