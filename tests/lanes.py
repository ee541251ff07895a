"""Runs jobs in parallel lanes: each lane takes the next job of one shared queue as soon as it is free.

Used by run_package_tests.py (catkin's run_tests targets) and run_system_tests.py (closed-loop rostests).
"""
import math
import os
import threading


def default_lanes(variable="REPLAN_TEST_LANES", per_core=1.0):
    """$<variable>, else `per_core` lanes per core (rounded up); at least 1."""
    cores = os.cpu_count() or 1
    try:
        return max(1, int(os.environ[variable]))
    except (KeyError, ValueError):
        return max(1, math.ceil(per_core * cores))


def run_lanes(jobs, lanes, run_one):
    """Calls run_one(job) for every job, `lanes` at a time, in the order of `jobs`."""
    queue = list(jobs)
    lock = threading.Lock()

    def lane():
        while True:
            with lock:
                if not queue:
                    return
                job = queue.pop(0)
            run_one(job)

    threads = [threading.Thread(target=lane) for _ in range(min(lanes, len(queue)))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
