"""Runs jobs in parallel lanes: each lane takes the next job of one shared queue as soon as it is free.

Used by run_package_tests.py (catkin's run_tests targets) and run_system_tests.py (closed-loop rostests).
"""
import os
import threading


def default_lanes():
    """$REPLAN_TEST_LANES (default 2), at most the number of cores."""
    try:
        lanes = int(os.environ.get("REPLAN_TEST_LANES", "2"))
    except ValueError:
        lanes = 2
    return max(1, min(lanes, os.cpu_count() or 1))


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
