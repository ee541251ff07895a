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


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "catkin_ws/build/test_results"
    passed = failed = skipped = 0
    failures = []
    for path in sorted(glob.glob(os.path.join(root, "**", "*.xml"), recursive=True)):
        try:
            tree = ET.parse(path).getroot()
        except ET.ParseError as e:
            failed += 1
            failures.append("%s: unreadable result file (%s)" % (path, e))
            continue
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
                else:
                    passed += 1
            if not suite.findall("testcase"):
                # A rostest whose launch ended before its test node reported (a required node exiting, say)
                # leaves a suite without test cases: that is a test that did not run, not a pass.
                failed += 1
                failures.append("%s: suite without test cases (the test did not run)" % os.path.relpath(path, root))
    for f in failures:
        print(f if f.startswith("    ") else "FAILED: " + f)
    print("tests: %d passed, %d failed, %d skipped" % (passed, failed, skipped))
    if passed + failed == 0:
        print("no test ran")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
