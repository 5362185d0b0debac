#!/usr/bin/env python3
"""Runs zenith-report's tests (tests/test_*.py, standard library only): the tool as a subprocess
on synthetic results and replay folders, as a user would run it. Exit 0 when all pass."""
import pathlib
import sys
import unittest

TESTS = pathlib.Path(__file__).resolve().parent / "tests"

if __name__ == "__main__":
    sys.path.insert(0, str(TESTS))
    suite = unittest.defaultTestLoader.discover(str(TESTS), pattern="test_*.py",
                                                top_level_dir=str(TESTS))
    result = unittest.TextTestRunner(verbosity=1).run(suite)
    sys.exit(0 if result.wasSuccessful() and result.testsRun else 1)
