"""The check harness of the tools' tests: check(cond, what) counts and names failures, finish()
prints the tally and exits 1 if anything failed (ctest reads the exit code)."""
import sys

_tally = {"passed": 0, "failed": 0}


def check(cond, what):
    if cond:
        _tally["passed"] += 1
    else:
        _tally["failed"] += 1
        print("FAILED:", what)


def finish():
    print(f"{_tally['passed']} passed, {_tally['failed']} failed")
    sys.exit(1 if _tally["failed"] else 0)
