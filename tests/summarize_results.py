#!/usr/bin/python3
"""Sums the JUnit XML files that catkin's run_tests writes and prints one closing line.

Exit status 1 when any test failed or errored, when a suite holds no test case, or when no test ran at all.
Each failure is printed with the first lines of its message and the check_run summary lines of its output, so that
a CI log that holds only this summary still says why.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET

# What a rostest prints for a check it skips as inconclusive (check_run.py, test_rviz_view.py), followed by the
# test's name and the reason: rosunit writes a skipped test as a pass.
SKIPPED_PREFIX = "SKIPPED (inconclusive) "


def reason_of(case, width=400):
    """The first lines of a failed case's message, plus the 'check_run:' lines of its output (system tests)."""
    lines = []
    for tag in ("failure", "error"):
        el = case.find(tag)
        if el is None:
            continue
        text = " ".join(filter(None, [el.get("message"), el.text]))
        text = " | ".join(l.strip() for l in text.splitlines() if l.strip())
        if text:
            lines.append(text[:width])
    out = case.find("system-out")
    if out is not None and out.text:
        lines += [l.strip()[:width] for l in out.text.splitlines() if l.strip().startswith("check_run:")]
    return lines


def suite_output(suite):
    out = suite.find("system-out")
    return out.text if out is not None and out.text else ""


def file_seconds(tree):
    """A result file's time in seconds: its root's time, else the sum of its suites' or cases' times."""
    for el in [tree] + tree.findall(".//testsuite"):
        try:
            return float(el.get("time"))
        except (TypeError, ValueError):
            continue
    return sum(float(c.get("time") or 0.0) for c in tree.iter("testcase"))


def print_times(times, root, most=12):
    """Where the test time went: per package folder, and the slowest result files. A rostest leaves two files, its
    own (rostest-*) and its test node's (rosunit-*), whose time lies inside the first: a folder's rosunit files count
    only when it has no rostest file."""
    with_rostest = {os.path.dirname(p) for p, _ in times if os.path.basename(p).startswith("rostest-")}
    times = [(p, t) for p, t in times
             if not (os.path.basename(p).startswith("rosunit-") and os.path.dirname(p) in with_rostest)]
    if not times:
        return
    per_group = {}
    for path, seconds in times:
        group = os.path.relpath(path, root).split(os.sep)[0]
        per_group[group] = per_group.get(group, 0.0) + seconds
    print("test time: %.0f s in %d result files; by package: %s" % (
        sum(t for _, t in times), len(times),
        ", ".join("%s %.0f s" % (g, t) for g, t in sorted(per_group.items(), key=lambda x: -x[1]))))
    for path, seconds in sorted(times, key=lambda x: -x[1])[:most]:
        print("  %6.1f s  %s" % (seconds, os.path.relpath(path, root)))


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "catkin_ws/build/test_results"
    passed = failed = skipped = 0
    failures, skips, times = [], [], []
    for path in sorted(glob.glob(os.path.join(root, "**", "*.xml"), recursive=True)):
        try:
            tree = ET.parse(path).getroot()
        except ET.ParseError as e:
            failed += 1
            failures.append("%s: unreadable result file (%s)" % (path, e))
            continue
        times.append((path, file_seconds(tree)))
        suites = [tree] if tree.tag == "testsuite" else tree.findall(".//testsuite") or [tree]
        for suite in suites:
            for case in suite.findall("testcase"):
                name = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
                if case.find("failure") is not None or case.find("error") is not None:
                    failed += 1
                    failures.append("%s (%s)" % (name, os.path.relpath(path, root)))
                    reasons = reason_of(case)
                    if not reasons:  # rosunit keeps a test node's output on the suite, not the case
                        reasons = [l.strip()[:400] for l in suite_output(suite).splitlines()
                                   if l.strip().startswith("check_run:")]
                    failures += ["    " + r for r in reasons]
                elif case.find("skipped") is not None or case.get("status") == "notrun":
                    skipped += 1
                elif any(l.strip().startswith(SKIPPED_PREFIX + case.get("name", "?") + ": ")
                         for l in suite_output(suite).splitlines()):
                    # the test skipped it as inconclusive (rosunit writes a skip as a pass): said with its reason
                    mark = SKIPPED_PREFIX + case.get("name", "?") + ": "
                    skipped += 1
                    skips += ["SKIPPED: %s (%s)" % (name, os.path.relpath(path, root))] + [
                        "    " + l.strip()[len(mark):][:400] for l in suite_output(suite).splitlines()
                        if l.strip().startswith(mark)]
                else:
                    passed += 1
            if not suite.findall("testcase"):
                # A rostest whose launch ended before its test node reported (a required node exiting, say)
                # leaves a suite without test cases: that is a test that did not run, not a pass.
                failed += 1
                failures.append("%s: suite without test cases (the test did not run)" % os.path.relpath(path, root))
    print_times(times, root)
    for s in skips:
        print(s)
    for f in failures:
        print(f if f.startswith("    ") else "FAILED: " + f)
    print("tests: %d passed, %d failed, %d skipped" % (passed, failed, skipped))
    if passed + failed == 0:
        print("no test ran")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
