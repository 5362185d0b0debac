#!/usr/bin/env python3
"""Tests zenith-report end to end on a small synthetic results folder (standard library only).

The folder holds two cases: "slew" with every file and a fault interval, and "crashed" with
verdict error and no folder at all. The tool runs as a subprocess, as a user would run it.
"""
import base64
import json
import math
import pathlib
import re
import subprocess
import tempfile
import unittest

TOOL = pathlib.Path(__file__).resolve().parent / "zenith-report"
IMG = '<img src="data:image/png;base64,'
CYCLES = 300  # 3 s at 10 ms

TELEMETRY_HEADER = ("seq,t_s,state,mode,commanded_az_deg,commanded_el_deg,cmd_x,cmd_y,cmd_z,"
                    "est_x,est_y,est_z,est_valid,error_norm_deg,faults,reaction,compute_ns,"
                    "input_wait_ns")
TRUTH_HEADER = "seq,t_s,x,y,z,az_deg,el_deg,active_faults"


def unit(az_deg, el_deg):
    az, el = math.radians(az_deg), math.radians(el_deg)
    return math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)


def pose(k):
    """Commanded mount az/el and state of cycle k: init, hold, then a slew, faulted from 2 s."""
    t = k * 0.01
    el = 80.0 - max(0.0, t - 1.0) * 5.0
    state = 0 if t < 0.1 else 3 if t < 1.0 else 2
    faulted = t >= 2.0
    return t, 30.0, el, 4 if faulted else state, faulted


def telemetry_lines():
    yield TELEMETRY_HEADER
    for k in range(1, CYCLES + 1):
        t, az, el, state, faulted = pose(k)
        cmd = unit(az, el)
        est = unit(az, el + 0.004)
        yield ",".join(
            [str(k - 1), f"{t:.3f}", str(state), "1", f"{360 - az:.6f}", f"{el:.6f}"]
            + [f"{v:.9f}" for v in cmd + est]
            + ["1", "0.01", "16" if faulted else "0", "3" if faulted else "0",
               str(40000 + 100 * (k % 7)), str(700000 + 1000 * (k % 5))])


def truth_lines(offset_s=0.0):
    yield TRUTH_HEADER
    for k in range(0, CYCLES + 1):
        t, az, el, _, _ = pose(k)
        true_el = el + 0.01  # a constant 0.01° pointing error
        injected = t >= 1.98
        yield ",".join([str(k), f"{t + offset_s:.3f}"] + [f"{v:.9f}" for v in unit(az, true_el)]
                       + [f"{az:.6f}", f"{true_el:.6f}", "64" if injected else "0"])


def bus_lines():
    for k in range(1, CYCLES + 1):
        sync = k * 10_000 + (k % 3)  # µs, a little jitter
        frames = [(sync, "080", f"{k % 240 + 1:02X}"), (sync + 300, "181", "371200000000"),
                  (sync + 1000, "201", "0F0000000100"), (sync + 1100, "202", "0F0000000100"),
                  (sync + 1200, "203", "0F0000000100")]
        for us, can_id, data in frames:
            yield f"({us // 1_000_000:010d}.{us % 1_000_000:06d}) zenith0 {can_id}#{data}"


SUMMARY = {
    "cases": [
        {"name": "slew", "verdict": "fail", "wall_s": 3.2, "time": "virtual", "os_floor": 12.5,
         "metrics": {"pointing_error_max_deg": 0.01, "settle_time_s": None,
                     "sync_jitter_p99_us": 2.0},
         "criteria": [{"metric": "pointing_error_max_deg", "max": 0.005, "value": 0.01,
                       "passed": False},
                      {"metric": "sync_jitter_p99_us", "max": 50, "value": 2.0,
                       "passed": True}]},
        {"name": "crashed", "verdict": "error", "wall_s": 0.1,
         "error": "zenith-plant exited with status 1", "metrics": {}, "criteria": []},
    ]
}


def write_lines(path, lines):
    path.write_text("\n".join(lines) + "\n")


class ZenithReportTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="zenith-report-test-")
        self.results = pathlib.Path(self._tmp.name) / "run"
        case = self.results / "slew"
        case.mkdir(parents=True)
        (self.results / "summary.json").write_text(json.dumps(SUMMARY))
        write_lines(case / "telemetry.csv", telemetry_lines())
        write_lines(case / "truth.csv", truth_lines())
        write_lines(case / "bus.log", bus_lines())
        (case / "plant.yaml").write_text("profile: typical\n")
        (case / "controller.stderr").write_text("zenith-acu: shut down\n")

    def tearDown(self):
        self._tmp.cleanup()

    def run_tool(self, *args):
        return subprocess.run([str(TOOL), *map(str, args)], capture_output=True, text=True,
                              timeout=120)

    def page(self, *parts):
        return self.results.joinpath(*parts, "report.html").read_text(encoding="utf-8")

    def assertHas(self, page, text):
        # assertIn would print the whole page, base64 images included.
        self.assertTrue(text in page, f"{text!r} not in the page")

    def assertHasNot(self, page, text):
        self.assertFalse(text in page, f"{text!r} in the page")

    def inject(self, name, after_line, text):
        path = self.results / "slew" / name
        lines = path.read_text().splitlines()
        lines.insert(after_line, text)
        write_lines(path, lines)

    def test_campaign_and_case_pages(self):
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        campaign = self.page()
        self.assertHas(campaign, 'href="slew/report.html"')
        self.assertHas(campaign, 'href="crashed/report.html"')
        self.assertHas(campaign, "verdict-fail")
        self.assertHas(campaign, "verdict-error")
        self.assertHas(campaign, "pointing_error_max_deg = 0.01 (needs ≤ 0.005)")
        self.assertHas(campaign, "zenith-plant exited with status 1")

        slew = self.page("slew")
        images = re.findall(re.escape(IMG) + r'([A-Za-z0-9+/=]+)"', slew)
        self.assertEqual(len(images), 3)
        for data in images:
            self.assertTrue(base64.b64decode(data).startswith(b"\x89PNG\r\n\x1a\n"))
        self.assertEqual(len(re.findall(r'<tr class="criterion', slew)), 2)
        self.assertEqual(len(re.findall(r'<tr class="criterion failed"', slew)), 1)
        self.assertHas(slew, "os_floor (case field)")
        self.assertHas(slew, "active_faults ≠ 0: 1.98–")
        self.assertHas(slew, "faults ≠ 0: 2.00–")
        self.assertHas(slew, f"{CYCLES} of {CYCLES} telemetry samples matched (exact)")
        self.assertHasNot(slew, "malformed line")

    def test_error_case_without_files_says_what_is_missing(self):
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        crashed = self.page("crashed")
        self.assertEqual(crashed.count(IMG), 0)
        self.assertHas(crashed, "verdict-error")
        self.assertHas(crashed, "does not exist")
        for name in ("telemetry.csv", "truth.csv", "bus.log", "controller.stderr"):
            self.assertHas(crashed, f'<code>{name}</code>: <span class="missing">')
        self.assertEqual(crashed.count("not drawn"), 3)

    def test_malformed_lines_are_skipped_and_counted(self):
        self.inject("telemetry.csv", 50, "49,0.500,3,1,garbage")
        self.inject("truth.csv", 10, "9,0.090,not-a-number,0,1,0,90,0")
        self.inject("bus.log", 7, "this is not candump")
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertEqual(slew.count("1 malformed line skipped"), 3)
        self.assertHas(slew, "line 51: 5 fields, the header has 18")
        self.assertHas(slew, "line 11: x is &#x27;not-a-number&#x27;, not a number")
        self.assertIn("telemetry.csv:51:", run.stderr)
        self.assertIn("bus.log:8:", run.stderr)
        self.assertEqual(slew.count(IMG), 3)

    def test_realtime_run_matches_nearest_truth_sample(self):
        write_lines(self.results / "slew" / "truth.csv", truth_lines(offset_s=0.003))
        summary = json.loads(json.dumps(SUMMARY))
        del summary["cases"][0]["time"]  # the tool must notice that times differ by itself
        (self.results / "summary.json").write_text(json.dumps(summary))
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertHas(slew, f"{CYCLES} of {CYCLES} telemetry samples matched "
                             "(nearest within 10 ms)")
        self.assertEqual(slew.count(IMG), 3)

    def test_case_option_writes_only_that_case(self):
        run = self.run_tool(self.results, "--case", "crashed")
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertTrue((self.results / "crashed" / "report.html").is_file())
        self.assertFalse((self.results / "slew" / "report.html").exists())
        self.assertHas(self.page(), "slew")  # the campaign still lists every case

        run = self.run_tool(self.results, "--case", "nope")
        self.assertEqual(run.returncode, 2)
        self.assertIn("no case nope", run.stderr)

    def test_missing_summary_exits_2_naming_the_file(self):
        (self.results / "summary.json").unlink()
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 2)
        self.assertIn(str(self.results / "summary.json"), run.stderr)
        self.assertIn("missing", run.stderr)
        self.assertFalse((self.results / "report.html").exists())

    def test_unreadable_summary_exits_2_with_the_line(self):
        (self.results / "summary.json").write_text('{"cases": [\n  {"name": }\n]}\n')
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 2)
        self.assertIn("summary.json:2: invalid JSON", run.stderr)

    def test_missing_results_dir_exits_2(self):
        missing = self.results / "nowhere"
        run = self.run_tool(missing)
        self.assertEqual(run.returncode, 2)
        self.assertIn(str(missing), run.stderr)


if __name__ == "__main__":
    unittest.main()
