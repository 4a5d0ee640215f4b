"""Runs one pytest file as one ctest test, so that ctest's verdict says what happened.

pytest exits 0 when tests were skipped, so a file whose tests all skip would show as passed.
This runner runs pytest in-process with a plugin that records every outcome, and exits with

- pytest's own non-zero code when anything failed or errored (a failure, an error in a fixture
  or at collection, an internal error, an interrupted run): ctest reports it as failed;
- pytest's 5 ("no tests collected") when the file has no test and nothing was skipped (a file
  without tests is a defect);
- 125 (the test's SKIP_RETURN_CODE) when nothing failed and at least one test (or the whole
  file, e.g. pytest.importorskip) was skipped: ctest reports the test as skipped, and the
  output lists what ran and why each skip happened;
- 0 when every test passed.

125 is chosen only after pytest itself exited 0 (or 5, "no tests collected", with collection
skips and no collection error), and only when the plugin saw no failed report: a failure can
never turn into a skip. Expected failures (xfail) count as passed, unexpected passes of strict
xfails fail (pytest's own rules).

Usage: python3 hybridvr_pytest.py FILE.py [pytest arguments...]
"""
import sys

import pytest

SKIP_RETURN_CODE = 125


class Outcomes:
    """pytest plugin: counts passed, failed and skipped test phases and collection reports."""

    def __init__(self):
        self.passed = []
        self.failed = []
        self.skipped = []  # (node id, reason)

    @staticmethod
    def _reason(report):
        longrepr = report.longrepr
        if isinstance(longrepr, tuple) and len(longrepr) == 3:
            return str(longrepr[2]).replace("Skipped: ", "", 1)
        return str(longrepr)

    def pytest_runtest_logreport(self, report):
        if report.failed:
            self.failed.append(report.nodeid)
        elif report.skipped:
            if hasattr(report, "wasxfail"):
                self.passed.append(report.nodeid)  # an expected failure
            else:
                self.skipped.append((report.nodeid, self._reason(report)))
        elif report.when == "call":
            self.passed.append(report.nodeid)

    def pytest_collectreport(self, report):
        if report.failed:
            self.failed.append(report.nodeid or "<collection>")
        elif report.skipped:
            self.skipped.append((report.nodeid or "<collection>", self._reason(report)))


def verdict(code, outcomes):
    """The runner's exit code from pytest's exit code and the recorded outcomes."""
    code = int(code)
    if outcomes.failed:
        return code if code not in (0, SKIP_RETURN_CODE) else 1
    if code == pytest.ExitCode.NO_TESTS_COLLECTED and outcomes.skipped and not outcomes.passed:
        return SKIP_RETURN_CODE  # the whole file skipped at collection
    if code != 0:
        return code if code != SKIP_RETURN_CODE else 1
    if outcomes.skipped:
        return SKIP_RETURN_CODE
    if not outcomes.passed:
        return 1
    return 0


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    outcomes = Outcomes()
    # No -rs: the skips are listed below, once, as "SKIP: <test>: <reason>".
    code = pytest.main(["-q", "-p", "no:cacheprovider"] + argv[1:], plugins=[outcomes])
    result = verdict(code, outcomes)
    print("hybridvr_pytest: %d passed, %d failed, %d skipped (pytest exit %d) -> %s"
          % (len(outcomes.passed), len(outcomes.failed), len(outcomes.skipped), int(code),
             {0: "passed", SKIP_RETURN_CODE: "skipped"}.get(result, "FAILED")))
    for nodeid, reason in outcomes.skipped:
        print("SKIP: %s: %s" % (nodeid, reason))
    sys.stdout.flush()
    return result


if __name__ == "__main__":
    sys.exit(main(sys.argv))
