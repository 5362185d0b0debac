"""zenith_report.analysis's azimuth wraps and sky window, run in the interpreter the tool uses:
no line across the plot at 359° → 0°."""
import json
import math
import pathlib
import subprocess
import sys
import unittest

from report_fixtures import TOOL


def analysis_call(expression):
    """`expression` (of zenith_report.analysis, as `a`) evaluated by the interpreter the tool
    uses, its arrays as lists with None for NaN."""
    code = ("import json, sys; import numpy as np; sys.path.insert(0, sys.argv[1]); "
            "from zenith_report import analysis as a; r = " + expression + "; "
            "out = [list(x) for x in r] if isinstance(r, tuple) else r; "
            "print(json.dumps(out, allow_nan=True))")
    python = sys.executable
    probe = subprocess.run([python, "-c", "import numpy"], capture_output=True)
    if probe.returncode != 0 and pathlib.Path("/usr/bin/python3").exists():
        python = "/usr/bin/python3"  # as zenith-report does when the first python3 lacks numpy
    run = subprocess.run([python, "-c", code, str(TOOL.parent)], capture_output=True, text=True,
                         timeout=60)
    if run.returncode != 0:
        raise AssertionError(run.stderr)
    return json.loads(run.stdout)


def with_none(values):
    return [None if isinstance(v, float) and math.isnan(v) else v for v in values]


class AzimuthWrapTest(unittest.TestCase):
    """analysis.split_at_wraps and sky_window: no line across the plot at 359° → 0°."""

    def test_wraps_are_cut_and_closed_at_the_edges(self):
        az, t, el = analysis_call("a.split_at_wraps([350, 355, 359, 1, 5, float('nan'), 3, 358, "
                                  "357], [0, 1, 2, 3, 4, 5, 6, 7, 8], [10, 10, 10, 20, 20, 20, "
                                  "20, 30, 30])")
        # Up through north between 359° and 1° (half way), down through it between 3° and 358°
        # (3/5 of the way); the NaN sample stays a gap, with no cut around it.
        self.assertEqual(with_none(az), [350, 355, 359, 360, None, 0, 1, 5, None, 3, 0, None,
                                         360, 358, 357])
        self.assertEqual(with_none(t), [0, 1, 2, 2.5, None, 2.5, 3, 4, 5, 6, 6.6, None, 6.6, 7,
                                        8])
        self.assertEqual(with_none(el), [10, 10, 10, 15, None, 15, 20, 20, 20, 20, 26, None, 26,
                                         30, 30])
        finite = [v for v in with_none(az) if v is not None]
        self.assertTrue(all(0 <= v <= 360 for v in finite))

    def test_no_cut_without_a_wrap_and_a_moved_edge(self):
        az, t = analysis_call("a.split_at_wraps([170, 190, 359.5, 370], [0, 1, 2, 3])")
        # 190 → 359.5 is a real step the short way (169.5°); 370 is 10° and follows 359.5 the
        # short way up through north.
        self.assertEqual(with_none(az), [170, 190, 359.5, 360, None, 0, 10])
        self.assertEqual(with_none(t)[:3] + with_none(t)[5:], [0, 1, 2, 2 + 0.5 / 10.5, 3])
        az, _ = analysis_call("a.split_at_wraps([350, 10, 170, 190], [0, 1, 2, 3], low=-180)")
        self.assertEqual(with_none(az), [-10, 10, 170, 180, None, -180, -170])

    def test_window_is_cut_away_from_the_track(self):
        self.assertEqual(analysis_call("a.sky_window([350, 10], [355])"), -180.0)
        self.assertEqual(analysis_call("a.sky_window([170, 200])"), 0.0)
        self.assertEqual(analysis_call("a.sky_window([float('nan')])"), 0.0)


if __name__ == "__main__":
    unittest.main()
