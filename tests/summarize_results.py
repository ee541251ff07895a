#!/usr/bin/python3
"""Sums the JUnit XML files that catkin's run_tests writes and prints one closing line.

Exit status 1 when any test failed or errored, when a suite holds no test case, or when no test ran at all.
"""
import glob
import os
import sys
import xml.etree.ElementTree as ET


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
        print("FAILED: " + f)
    print("tests: %d passed, %d failed, %d skipped" % (passed, failed, skipped))
    if passed + failed == 0:
        print("no test ran")
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
