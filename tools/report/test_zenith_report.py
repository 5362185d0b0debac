#!/usr/bin/env python3
"""Tests zenith-report end to end on a small synthetic results folder (standard library only).

The folder holds "slew" with every file and a fault interval, "crashed" with verdict error and
no folder at all, an xfail and an xpass case, and the requirements their criteria cite (one
requirement uncovered, one criterion citing none, one an unknown id); the unchanged folder also
has a Monte Carlo case of four draws (one draw folder with every file, two with little, one
missing) whose statistics are worked out by hand; another folder has malformed Monte Carlo
entries. The tool runs as a subprocess, as a user would run it.
The truth has the bench's own target and pointing error (site frame, the azimuth crossing north);
an older truth.csv without those columns gets the missing-column messages. The timing figures
are built with known values: encoder-sample ages, wake-up latencies and an
OS floor (os_floor.json) whose quantiles and ratios can be worked out by hand. Replay folders
(zenith-bench replay --out) are built from a recorded and a replayed candump log that differ
from a known cycle on.
"""
import base64
import html
import json
import math
import pathlib
import re
import subprocess
import sys
import tempfile
import unittest

TOOL = pathlib.Path(__file__).resolve().parent / "zenith-report"
IMG = '<img src="data:image/png;base64,'
CYCLES = 300  # 3 s at 10 ms
HEADING_DEG = 25.0  # the mount's +x, clockwise from north: site az = heading − mount az
TARGET_START_S = 0.1  # the bench's target from then on (nan before)
TARGET_BELOW_DEG = 0.02  # the target is this far below the true boresight: the pointing error

TELEMETRY_HEADER = ("seq,t_s,state,mode,commanded_az_deg,commanded_el_deg,cmd_x,cmd_y,cmd_z,"
                    "est_x,est_y,est_z,est_valid,error_norm_deg,faults,reaction,compute_ns,"
                    "input_wait_ns,wake_latency_ns")
JOINTS = "alpha1_rad,alpha2_rad,alpha3_rad,beta1_rad,beta2_rad,beta3_rad"
TRUTH_HEADER = ("seq,t_s,x,y,z,az_deg,el_deg,site_x,site_y,site_z,site_az_deg,site_el_deg,"
                f"target_az_deg,target_el_deg,pointing_error_deg,{JOINTS},active_faults")
OLD_TRUTH_HEADER = f"seq,t_s,x,y,z,az_deg,el_deg,{JOINTS},active_faults"


def unit(az_deg, el_deg):
    az, el = math.radians(az_deg), math.radians(el_deg)
    return math.cos(el) * math.cos(az), math.cos(el) * math.sin(az), math.sin(el)


def enu(az_deg, el_deg):
    """Site unit vector (east, north, up) of an azimuth clockwise from north."""
    az, el = math.radians(az_deg), math.radians(el_deg)
    return math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el)


def site_az(mount_az_deg):
    return (HEADING_DEG - mount_az_deg) % 360.0


def pose(k):
    """Commanded mount az/el and state of cycle k: init, hold, then a slew, faulted from 2 s.

    The slew turns the mount azimuth from 30° to 10°: on the sky from 355° through north (at
    1.5 s) to 15°."""
    t = k * 0.01
    az = 30.0 - max(0.0, t - 1.0) * 10.0
    el = 80.0 - max(0.0, t - 1.0) * 5.0
    state = 0 if t < 0.1 else 3 if t < 1.0 else 2
    faulted = t >= 2.0
    return t, az, el, 4 if faulted else state, faulted


def wake_latency_ns(k):
    """20..29 µs, ten of each per 100 cycles, cycle 150 a 2 ms outlier instead of 20 µs: by
    nearest rank median 25 (the 150th of 300), p99 29, p99.9 and max 2000 µs."""
    return 2_000_000 if k == 150 else 20_000 + 1000 * (k % 10)


def telemetry_lines(wake=True):
    header = TELEMETRY_HEADER if wake else TELEMETRY_HEADER.rsplit(",", 1)[0]
    yield header
    for k in range(1, CYCLES + 1):
        t, az, el, state, faulted = pose(k)
        cmd = unit(az, el)
        est = unit(az, el + 0.004)
        yield ",".join(
            [str(k - 1), f"{t:.3f}", str(state), "1", f"{site_az(az):.6f}", f"{el:.6f}"]
            + [f"{v:.9f}" for v in cmd + est]
            + ["1", "0.01", "16" if faulted else "0", "3" if faulted else "0",
               str(40000 + 100 * (k % 7)), str(700000 + 1000 * (k % 5))]
            + ([str(wake_latency_ns(k))] if wake else []))


def truth_lines(offset_s=0.0, old=False, target=True):
    """The plant's truth: 0.01° above the command (the command error), the bench's target
    TARGET_BELOW_DEG below the truth from TARGET_START_S on (the pointing error, nan before; nan
    throughout without `target`). `old`: the columns of a bench without its own target."""
    yield OLD_TRUTH_HEADER if old else TRUTH_HEADER
    for k in range(0, CYCLES + 1):
        t, az, el, _, _ = pose(k)
        true_el = el + 0.01  # a constant 0.01° command error
        injected = t >= 1.98
        mount = [f"{v:.9f}" for v in unit(az, true_el)] + [f"{az:.6f}", f"{true_el:.6f}"]
        sky = [f"{v:.9f}" for v in enu(site_az(az), true_el)] + \
            [f"{site_az(az):.6f}", f"{true_el:.6f}"]
        aimed = target and t >= TARGET_START_S
        bench = [f"{site_az(az):.6f}", f"{true_el - TARGET_BELOW_DEG:.6f}",
                 f"{TARGET_BELOW_DEG:.6f}"] if aimed else ["nan"] * 3
        joints = ["0.000000000"] * 6
        yield ",".join([str(k), f"{t + offset_s:.6f}"] + mount + ([] if old else sky + bench)
                       + joints + ["64" if injected else "0"])


ENCODER_OFFSETS_US = {"191": 400, "192": 500, "193": 600}  # after their SYNC
ENCODER_193_LOST = (100, 200)  # cycles whose 193 frame is missing


def sync_us(k):
    return k * 10_000 + (k % 3)  # a little jitter: periods of 10 001, 10 001, 9 998 µs


def bus_lines():
    """Each cycle: SYNC, a drive status, the three encoder positions, the three drive targets.

    Encoder-sample age at SYNC k+1 (the oldest of the three): 191's frame of cycle k, so
    sync(k+1) − sync(k) − 400 µs = 9601 or 9598 µs; after a lost 193 frame (cycles 100, 200),
    193's of cycle k−1: sync(101) − sync(99) − 600 = 19 402 µs and sync(201) − sync(199) − 600
    = 19 399 µs. SYNC 1 precedes every encoder frame: CYCLES − 1 ages.
    """
    for k in range(1, CYCLES + 1):
        sync = sync_us(k)
        frames = [(sync, "080", f"{k % 240 + 1:02X}"), (sync + 300, "181", "371200000000")]
        frames += [(sync + offset, can_id, "B2170000")
                   for can_id, offset in ENCODER_OFFSETS_US.items()
                   if not (can_id == "193" and k in ENCODER_193_LOST)]
        frames += [(sync + 1000, "201", "0F0000000100"), (sync + 1100, "202", "0F0000000100"),
                   (sync + 1200, "203", "0F0000000100")]
        for us, can_id, data in frames:
            yield f"({us // 1_000_000:010d}.{us % 1_000_000:06d}) zenith0 {can_id}#{data}"


# cyclictest 2.40 --json: 1000 cycles, 980 at 50 µs, 15 at 100 µs, 5 at 400 µs: by nearest rank
# p50 50, p99 100 (the 990th), p99.9 400, max 400.
OS_FLOOR = {
    "file_version": 1, "cmdline:": "cyclictest -q -m -p 80 --policy=fifo -i 10000 -t 1 -D 10 "
    "-h 100000 --json=os_floor.json", "rt_test_version:": "2.40", "num_threads": 1,
    "thread": {"0": {"histogram": {"50": 980, "100": 15, "400": 5}, "cycles": 1000, "min": 50,
                     "max": 400, "avg": 52.7, "cpu": 1, "node": 0}},
}

REQUIREMENTS = [
    {"id": "PNT-1", "statement": "As built, the beam stays on the target",
     "bound": "max ≤ 0.146° (0.1 θ3dB)"},
    {"id": "PNT-5", "statement": "As built, over the tracked part", "bound": "RMS ≤ 0.049°"},
    {"id": "TIM-1", "statement": "SYNC jitter", "bound": "p99 ≤ 50 µs"},
    {"id": "SAF-3", "statement": "In a case without faults the loop never gives up",
     "bound": "0 fault latches"},
    {"id": "SAF-6", "statement": "After a restart the controller is back on the track",
     "bound": "within 10 s"},  # cited by no case
]
XFAIL_REASON = "drive 2's backlash model overshoots"
XPASS_REASON = "encoder dropout not handled yet"

SUMMARY = {
    "requirements_source": "docs/requirements.md",
    "requirements": REQUIREMENTS,
    "cases": [
        {"name": "slew", "verdict": "fail", "wall_s": 3.2, "time": "virtual", "bus": "sim",
         "cpu_temp_c": 41.5, "notes": ["controller killed (SIGKILL) at 1.000 s", "<b>raw</b>"],
         "metrics": {"pointing_error_max_deg": 0.02, "command_error_rms_deg": 0.01,
                     "command_error_max_deg": 0.01, "settle_time_s": None,
                     "sync_jitter_p99_us": 2.0},
         "criteria": [{"metric": "pointing_error_max_deg", "req": "PNT-1", "max": 0.005,
                       "value": 0.02, "passed": False},
                      {"metric": "sync_jitter_p99_us", "max": 50, "value": 2.0,
                       "passed": True}]},
        {"name": "crashed", "verdict": "error", "wall_s": 0.1, "time": "realtime",
         "bus": "socketcan:vcan0", "os_floor": None,
         "error": "zenith-plant exited with status 1", "metrics": {}, "criteria": []},
        {"name": "known-bug", "verdict": "xfail", "xfail": XFAIL_REASON, "wall_s": 1.0,
         "time": "virtual", "bus": "sim", "metrics": {"fault_latches": 1},
         "criteria": [{"metric": "fault_latches", "req": "SAF-3", "max": 0, "value": 1,
                       "passed": False}]},
        {"name": "fixed-meanwhile", "verdict": "xpass", "xfail": XPASS_REASON, "wall_s": 1.0,
         "time": "virtual", "bus": "sim", "metrics": {"pointing_error_max_deg": 0.05},
         "criteria": [{"metric": "pointing_error_max_deg", "req": "PNT-9", "max": 0.146,
                       "value": 0.05, "passed": True}]},
    ]
}

# A Monte Carlo case of 4 draws. Draw 2 could not run (no values, no folder). Pointing error RMS
# [0.02, 0.03, —, 0.06]: over the 3 with a value min 0.02, mean 0.03667, p95 (nearest rank:
# index ⌈0.95·3⌉ − 1 = 2) 0.06, max 0.06; one beyond 0.049. SYNC jitter p99 [3, 5, —, 7]: mean
# 5. Draw 3 fails its own criterion (0.06 > 0.049): 1 draw failed its own criteria.
MC_NAME = "mc-typical"
MC_VALUES = {"pointing_error_rms_deg": [0.02, 0.03, None, 0.06],
             "sync_jitter_p99_us": [3, 5, None, 7]}
MC_VERDICTS = ["pass", "pass", "error", "fail"]


def mc_draw(k):
    rms, jitter = (MC_VALUES[m][k] for m in ("pointing_error_rms_deg", "sync_jitter_p99_us"))
    entry = {"name": f"{MC_NAME} draw {k}", "verdict": MC_VERDICTS[k], "wall_s": 1.5,
             "time": "virtual", "bus": "sim", "draw": k, "plant_seed": 7 + k,
             "folder": f"draw-{k:02d}", "metrics": {}, "criteria": []}
    if rms is None:
        entry["error"] = "zenith-plant exited with status 1"
        return entry
    entry["metrics"] = {"pointing_error_rms_deg": rms, "sync_jitter_p99_us": jitter}
    entry["criteria"] = [{"metric": "pointing_error_rms_deg", "req": "PNT-5", "max": 0.049,
                          "value": rms, "passed": rms <= 0.049},
                         {"metric": "sync_jitter_p99_us", "req": "TIM-1", "max": 50,
                          "value": jitter, "passed": True}]
    return entry


MC_CASE = {
    "name": MC_NAME, "verdict": "fail", "wall_s": 6.0, "time": "virtual", "bus": "sim",
    "monte_carlo": {"draws": 4, "seed": 7}, "metrics": {},
    "notes": ["4 of 4 draws run, 1 failed their own criteria"],
    "criteria": [{"metric": "pointing_error_rms_deg", "req": "PNT-5", "over_draws": "p95",
                  "max": 0.049, "value": 0.06, "passed": False,
                  "draw_values": MC_VALUES["pointing_error_rms_deg"]},
                 {"metric": "sync_jitter_p99_us", "req": "TIM-1", "over_draws": "mean",
                  "max": 50, "value": 5, "passed": True,
                  "draw_values": MC_VALUES["sync_jitter_p99_us"]}],
    "draws": [mc_draw(k) for k in range(4)],
}


def write_lines(path, lines):
    path.write_text("\n".join(lines) + "\n")


def write_case_files(case):
    case.mkdir(parents=True)
    write_lines(case / "telemetry.csv", telemetry_lines())
    write_lines(case / "truth.csv", truth_lines())
    write_lines(case / "bus.log", bus_lines())
    (case / "plant.yaml").write_text("profile: typical\n")
    (case / "controller.stderr").write_text("zenith-acu: shut down\n")


def make_results(root, monte_carlo=False):
    """The synthetic results folder under `root`: summary.json and the "slew" case's files;
    with `monte_carlo` also MC_CASE: draw-00 with every file, draw-01 and draw-03 with a file
    each, draw-02 (which could not run) without a folder."""
    results = pathlib.Path(root) / "run"
    write_case_files(results / "slew")
    summary = json.loads(json.dumps(SUMMARY))
    if monte_carlo:
        summary["cases"].append(MC_CASE)
        write_case_files(results / MC_NAME / "draw-00")
        (results / MC_NAME / "draw-01").mkdir()
        (results / MC_NAME / "draw-01" / "plant.yaml").write_text("profile: typical\n")
        (results / MC_NAME / "draw-03").mkdir()
        (results / MC_NAME / "draw-03" / "controller.stderr").write_text("zenith-acu: done\n")
    (results / "summary.json").write_text(json.dumps(summary))
    return results


def run_tool(*args):
    return subprocess.run([str(TOOL), *map(str, args)], capture_output=True, text=True,
                          timeout=120)


class PageChecks(unittest.TestCase):
    results = None

    def page(self, *parts):
        return self.results.joinpath(*parts, "report.html").read_text(encoding="utf-8")

    def assertHas(self, page, text):
        # assertIn would print the whole page, base64 images included.
        self.assertTrue(text in page, f"{text!r} not in the page")

    def assertHasNot(self, page, text):
        self.assertFalse(text in page, f"{text!r} in the page")

    def rows(self, page, css_class):
        """The cells (text) of the table rows of `css_class`, first cell as the key."""
        out = {}
        for row in re.findall(rf'<tr class="{css_class}">(.*?)</tr>', page):
            cells = [html.unescape(re.sub(r"<[^>]+>", "", c))
                     for c in re.findall(r"<td[^>]*>(.*?)</td>", row)]
            out[cells[0]] = cells[1:]
        return out


class UnchangedFolderTest(PageChecks):
    """Checks of one run on the folder as built: the tool runs once for all of them (speed)."""

    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="zenith-report-test-")
        cls.results = make_results(cls._tmp.name, monte_carlo=True)
        cls.tool_run = run_tool(cls.results, "--draw-pages", "all")

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def setUp(self):
        self.assertEqual(self.tool_run.returncode, 0, self.tool_run.stderr)

    def test_campaign_and_case_pages(self):
        campaign = self.page()
        self.assertHas(campaign, 'href="slew/report.html"')
        self.assertHas(campaign, 'href="crashed/report.html"')
        self.assertHas(campaign, "verdict-fail")
        self.assertHas(campaign, "verdict-error")
        self.assertHas(campaign, "pointing_error_max_deg = 0.02 (needs ≤ 0.005)")
        self.assertHas(campaign, "zenith-plant exited with status 1")

        slew = self.page("slew")
        images = re.findall(re.escape(IMG) + r'([A-Za-z0-9+/=]+)"', slew)
        self.assertEqual(len(images), 4)
        for data in images:
            self.assertTrue(base64.b64decode(data).startswith(b"\x89PNG\r\n\x1a\n"))
        self.assertEqual(len(re.findall(r'<tr class="criterion', slew)), 2)
        self.assertEqual(len(re.findall(r'<tr class="criterion failed"', slew)), 1)
        self.assertHas(slew, "cpu_temp_c (case field)")
        self.assertHas(slew, "active_faults ≠ 0: 1.98–")
        self.assertHas(slew, "faults ≠ 0: 2.00–")
        self.assertHas(slew, f"{CYCLES} of {CYCLES} telemetry samples matched (exact)")
        self.assertHasNot(slew, "malformed line")

    def test_pointing_plot_reads_the_bench_pointing_error(self):
        slew = self.page("slew")
        self.assertHas(slew, 'alt="Pointing error"')
        self.assertHas(slew, "the bench&#x27;s own target (computed from the test case, "
                             "independent of the controller), as the bench wrote it in truth.csv "
                             "pointing_error_deg at every truth sample")
        self.assertHas(slew, "the command error (truth vs the controller&#x27;s own command), "
                             "the true mount boresight (truth.csv x, y, z) against the "
                             "controller&#x27;s commanded one (telemetry cmd_x/y/z)")
        self.assertHas(slew, "estimation error, the controller&#x27;s estimated boresight")
        # The bench's figure, every truth sample from the target's start (k = 10..300): read,
        # 0.02°; the command error computed here, the 0.01° offset, over cycles 10..199.
        self.assertHas(slew, "pointing error (truth.csv pointing_error_deg, against the "
                             "bench&#x27;s target): 291 of 301 truth samples with a target, "
                             "max 0.02°, RMS 0.02° over the whole case")
        self.assertHas(slew, "command error samples (against the controller&#x27;s command): "
                             "190 holding/tracking, max 0.01°, RMS 0.01°")
        self.assertHasNot(slew, "not recomputed here")
        self.assertHasNot(slew, "the bench had no target")

    def test_sky_plot_with_target_and_truth(self):
        slew = self.page("slew")
        self.assertHas(slew, 'alt="Target and truth on the sky"')
        self.assertHas(slew, "<b>Target and truth on the sky.</b> The bench&#x27;s own target "
                             "(truth.csv target_az_deg/target_el_deg, dashed) and the true "
                             "boresight on the sky (truth.csv site_az_deg/site_el_deg)")
        self.assertHas(slew, "north at the top and east to the right (azimuth clockwise from "
                             "north), the radius the zenith angle (90° − elevation")
        self.assertHas(slew, 'alt="Azimuth and elevation, mount frame"')
        self.assertHasNot(slew, "no target drawn")
        # In page order: the pointing error, the sky, the mount-frame tracks, the timing.
        alts = re.findall(r'<img src="data:image/png;base64,[A-Za-z0-9+/=]+" alt="([^"]+)"', slew)
        self.assertEqual(alts, ["Pointing error", "Target and truth on the sky",
                                "Azimuth and elevation, mount frame", "Timing"])

    def test_command_error_metrics_say_what_they_are_measured_against(self):
        campaign = self.page()
        self.assertHas(campaign, "<th>pointing_error_max_deg</th><th>command_error_rms_deg</th>"
                                 "<th>command_error_max_deg</th>")
        legend = re.search(r'<ul class="metric-legend">(.*?)</ul>', campaign)
        self.assertIsNotNone(legend)
        self.assertHas(legend.group(1), "<li>pointing error: against the bench&#x27;s own "
                                        "target")
        self.assertHas(legend.group(1), "<li>command error: against the controller&#x27;s own "
                                        "command")
        metrics = self.rows(self.page("slew"), "metric-row")
        self.assertEqual(metrics["command_error_max_deg"][0], "0.01")
        self.assertTrue(metrics["command_error_max_deg"][1].startswith(
            "command error: against the controller's own command"))
        self.assertTrue(metrics["pointing_error_max_deg"][1].startswith(
            "pointing error: against the bench's own target"))
        self.assertEqual(metrics["sync_jitter_p99_us"], ["2", ""])
        criteria = self.rows(self.page("slew"), "criterion failed")
        self.assertEqual(criteria["pointing_error_max_deg"][:4], ["PNT-1", "≤ 0.005", "0.02",
                                                                  "✘ fail"])
        self.assertEqual(self.rows(self.page("slew"), "criterion")["sync_jitter_p99_us"][0], "—")
        self.assertTrue(criteria["pointing_error_max_deg"][4].startswith(
            "pointing error: against the bench's own target"))

    def test_campaign_time_and_bus_and_case_notes(self):
        campaign = self.page()
        self.assertHas(campaign, "<th>time</th><th>bus</th>")
        self.assertHas(campaign, "<td>virtual</td><td>sim</td>")
        self.assertHas(campaign, "<td>realtime</td><td>socketcan:vcan0</td>")
        slew = self.page("slew")
        self.assertHas(slew, '<ul class="notes"><li>controller killed (SIGKILL) at 1.000 s</li>'
                             "<li>&lt;b&gt;raw&lt;/b&gt;</li></ul>")
        self.assertHasNot(self.page("crashed"), 'class="notes"')

    def test_timing_figures_with_encoder_age_and_wake_latency(self):
        slew = self.page("slew")
        timing = self.rows(slew, "timing-row")
        # n, min, median, p99, p99.9, max (see bus_lines)
        self.assertEqual(timing["Encoder-sample age at SYNC (oldest of 3)"][1:],
                         [str(CYCLES - 1), "9598", "9601", "9601", "19402", "19402"])
        self.assertHas(slew, "encoder-sample age: 299 SYNCs; 1 SYNC before every encoder had "
                             "sent left out")
        self.assertEqual(timing["Controller wake-up latency"][1:],
                         [str(CYCLES), "20", "25", "29", "2000", "2000"])
        self.assertHas(slew, "Panels: SYNC period − 10 ms; Drive target after SYNC; Controller "
                             "compute time; Input wait (SYNC to last drive TPDO); Controller "
                             "wake-up latency (wake-up − deadline); Encoder-sample age at SYNC")
        self.assertHasNot(slew, "no wake-up latency panel")
        # No OS floor anywhere: no such section; os_floor.json is optional, not "missing".
        self.assertHasNot(slew, "<h2>OS floor</h2>")
        self.assertHas(slew, "<code>os_floor.json</code>: not present (optional)")
        crashed = self.page("crashed")
        self.assertHas(crashed, "<code>os_floor</code> is null (not measured)")
        self.assertHasNot(crashed, "Controller vs OS floor")

    def test_requirements_table_with_uncovered_uncited_and_unknown(self):
        campaign = self.page()
        self.assertHas(campaign, "5 requirements from <code>docs/requirements.md</code>: 4 cited "
                                 "by a case's criteria, 1 not covered by any case.")
        covered = self.rows(campaign, "req-row")
        # In the file's order: ID, statement, bound, the citing cases with each criterion.
        self.assertEqual(list(covered), ["PNT-1", "PNT-5", "TIM-1", "SAF-3"])
        self.assertEqual(covered["PNT-1"][:2], ["As built, the beam stays on the target",
                                                "max ≤ 0.146° (0.1 θ3dB)"])
        self.assertEqual(covered["PNT-1"][2], "slew failpointing_error_max_deg = 0.02 (bound ≤ "
                                              "0.005): ✘ fail")
        self.assertEqual(covered["PNT-5"][2], f"{MC_NAME} failp95 of pointing_error_rms_deg over "
                                              "the draws = 0.06 (bound ≤ 0.049): ✘ fail")
        self.assertEqual(covered["TIM-1"][2], f"{MC_NAME} failmean of sync_jitter_p99_us over the "
                                              "draws = 5 (bound ≤ 50): ✔ pass")
        self.assertTrue(covered["SAF-3"][2].startswith(
            "known-bug xfail (expected failure) expected to fail (xfail): " + XFAIL_REASON))
        self.assertTrue(covered["SAF-3"][2].endswith("fault_latches = 1 (bound ≤ 0): ✘ fail"))
        row = re.search(r'<tr class="req-row"><td>PNT-1</td>.*?</tr>', campaign).group(0)
        self.assertHas(row, '<a href="slew/report.html">slew</a> '
                            '<span class="verdict verdict-fail">fail</span>')
        uncovered = self.rows(campaign, "req-row failed")
        self.assertEqual(uncovered, {"SAF-6": ["After a restart the controller is back on the "
                                               "track", "within 10 s",
                                               "NOT COVERED BY ANY CASE"]})
        listed = re.search(r'<ul class="uncovered-list">(.*?)</ul>', campaign).group(1)
        self.assertEqual(re.findall(r"<li>(.*?)</li>", listed),
                         ['<span class="uncovered">SAF-6: not covered by any case</span> (After '
                          "a restart the controller is back on the track)"])
        self.assertEqual(self.rows(campaign, "uncited-row"), {"slew": ["sync_jitter_p99_us"]})
        self.assertEqual(self.rows(campaign, "unknown-row"),
                         {"fixed-meanwhile": ["pointing_error_max_deg",
                                              "PNT-9: unknown requirement"]})
        self.assertHasNot(campaign, "has no requirements list")

    def test_xfail_and_xpass_show_distinctly_with_their_reason(self):
        campaign = self.page()
        self.assertHas(campaign, '<tr class="xfail"><td><a href="known-bug/report.html">')
        self.assertHas(campaign, '<tr class="xpass"><td><a href="fixed-meanwhile/report.html">')
        self.assertHas(campaign, '<span class="verdict verdict-xfail">xfail (expected '
                                 "failure)</span>")
        self.assertHas(campaign, '<span class="verdict verdict-xpass">XPASS (passes although '
                                 "expected to fail)</span>")
        self.assertHas(campaign, f"<td>expected to fail (xfail): {html.escape(XFAIL_REASON)}"
                                 "<br>fault_latches = 1 (needs ≤ 0)</td>")
        self.assertHas(campaign, "<td><b>XPASS: passes although expected to fail (xfail: "
                                 f"{XPASS_REASON}): remove its xfail</b></td>")
        known = self.page("known-bug")
        self.assertHas(known, '<p class="xfail-note">expected to fail (xfail): '
                              f"{html.escape(XFAIL_REASON)}</p>")
        self.assertHas(known, "verdict-xfail")
        self.assertHasNot(known, '<p class="xpass-banner"')
        fixed = self.page("fixed-meanwhile")
        self.assertHas(fixed, '<p class="xpass-banner">XPASS: passes although expected to fail '
                              f"(xfail: {XPASS_REASON}): remove its xfail</p>")
        self.assertHas(fixed, "verdict-xpass")
        self.assertEqual(self.rows(fixed, "criterion")["pointing_error_max_deg"][0], "PNT-9")

    def test_monte_carlo_page_statistics_histograms_and_draws(self):
        mc = self.page(MC_NAME)
        self.assertHas(mc, "verdict-fail")
        self.assertHas(mc, "<li>Monte Carlo: 4 draws, seed 7 ")
        self.assertHas(mc, '<li class="mc-counts">4 draws, 1 failed their own criteria, 1 could '
                           "not run (error)</li>")
        criteria = self.rows(mc, "mc-criterion failed")
        self.assertEqual(criteria["pointing_error_rms_deg"][:5],
                         ["PNT-5", "p95", "≤ 0.049", "0.06", "✘ fail"])
        self.assertEqual(self.rows(mc, "mc-criterion")["sync_jitter_p99_us"][:5],
                         ["TIM-1", "mean", "≤ 50", "5", "✔ pass"])
        images = re.findall(re.escape(IMG) + r'([A-Za-z0-9+/=]+)" alt="([^"]+)"', mc)
        self.assertEqual([alt for _, alt in images],
                         ["pointing_error_rms_deg (p95 over the draws)",
                          "sync_jitter_p99_us (mean over the draws)"])
        for data, _ in images:
            self.assertTrue(base64.b64decode(data).startswith(b"\x89PNG\r\n\x1a\n"))
        lines = [html.unescape(t) for t in re.findall(r'<p class="mc-summary">(.*?)</p>', mc)]
        self.assertEqual(lines, [
            "pointing_error_rms_deg across 4 draws: min 0.02, mean 0.03667, p95 0.06, max 0.06; "
            "1 without a value; 1 beyond the bound (≤ 0.049); the criterion's p95: 0.06",
            "sync_jitter_p99_us across 4 draws: min 3, mean 5, p95 7, max 7; 1 without a value; "
            "0 beyond the bound (≤ 50); the criterion's mean: 5"])
        self.assertHas(mc, "1 draw beyond the bound.</figcaption>")
        draws = {**self.rows(mc, "draw-row"), **self.rows(mc, "draw-row failed")}
        self.assertEqual(draws, {
            "0": ["7", "pass", "0.02", "3", "draw-00"],
            "1": ["8", "pass", "0.03", "5", "draw-01"],
            "2": ["9", "error", "—", "—", "draw-02"],
            "3": ["10", "fail", "0.06 ◀ worst", "7 ◀ worst", "draw-03"]})
        self.assertHas(mc, '<td class="num beyond">0.06 ◀ worst</td>')
        for k in range(4):
            self.assertHas(mc, f'<a href="draw-{k:02d}/report.html">draw-{k:02d}</a>')
        self.assertIn(f"{self.results / MC_NAME / 'draw-02'}: missing: the folder of {MC_NAME} "
                      "draw 2", self.tool_run.stderr)
        self.assertHas(mc, "missing: the folder of mc-typical draw 2 (draws[2], verdict error)")

    def test_by_default_only_the_notable_draws_get_a_page(self):
        # The worst draw of each criterion (draw 3 for both) and the draws that did not pass
        # (2: an error, 3): a page per draw costs a second or two of plotting.
        with tempfile.TemporaryDirectory(prefix="zenith-report-notable-") as tmp:
            results = make_results(tmp, monte_carlo=True)
            run = run_tool(results, "--case", MC_NAME)
            self.assertEqual(run.returncode, 0, run.stderr)
            have = sorted(p.parent.name for p in (results / MC_NAME).glob("draw-*/report.html"))
            self.assertEqual(have, ["draw-02", "draw-03"])
            mc = (results / MC_NAME / "report.html").read_text(encoding="utf-8")
            self.assertHas(mc, "draw-00: no page (--draw-pages all)")
            self.assertHas(mc, '<a href="draw-03/report.html">draw-03</a>')

    def test_monte_carlo_draw_pages_are_case_pages_of_their_folders(self):
        first = self.page(MC_NAME, "draw-00")
        self.assertHas(first, f"<h1>{MC_NAME} draw 0 ")
        self.assertHas(first, f'<a href="../report.html">← {MC_NAME}</a> · '
                              '<a href="../../report.html">campaign</a>')
        self.assertHas(first, "<li>plant seed: 7</li>")
        self.assertEqual(first.count(IMG), 4)  # every file there: the four plots
        self.assertEqual(self.rows(first, "criterion")["pointing_error_rms_deg"][:4],
                         ["PNT-5", "≤ 0.049", "0.02", "✔ pass"])
        self.assertEqual(self.rows(first, "metric-row")["sync_jitter_p99_us"][0], "3")
        self.assertHas(first, f"{CYCLES} of {CYCLES} telemetry samples matched (exact)")
        second = self.page(MC_NAME, "draw-01")
        self.assertEqual(second.count(IMG), 0)
        self.assertHas(second, '<code>telemetry.csv</code>: <span class="missing">missing')
        self.assertHasNot(second, "does not exist")
        crashed = self.page(MC_NAME, "draw-02")
        self.assertHas(crashed, "does not exist")
        self.assertHas(crashed, "error: zenith-plant exited with status 1")
        self.assertEqual(self.rows(self.page(MC_NAME, "draw-03"), "criterion failed")
                         ["pointing_error_rms_deg"][:4], ["PNT-5", "≤ 0.049", "0.06", "✘ fail"])

    def test_campaign_row_of_a_monte_carlo_case(self):
        campaign = self.page()
        self.assertHas(campaign, "<th>wall (s)</th><th>draws</th><th>pointing_error_max_deg</th>")
        row = re.search(rf'<tr class="failed"><td><a href="{MC_NAME}/report.html">.*?</tr>',
                        campaign).group(0)
        self.assertHas(row, '<span class="mc-draws">4 draws, 1 failed their own criteria, 1 '
                            "could not run (error)</span>")
        self.assertHas(row, '<td class="mc-statistics" colspan="5">statistics across the '
                            "draws:<br>p95 of pointing_error_rms_deg = 0.06 (≤ 0.049) ✘<br>mean "
                            "of sync_jitter_p99_us = 5 (≤ 50) ✔</td>")
        self.assertHas(row, "p95 of pointing_error_rms_deg over the draws = 0.06 (needs ≤ "
                            "0.049)")
        self.assertHas(campaign, "<td>—</td><td class=\"num\">0.02</td>")  # slew: no draws

    def test_error_case_without_files_says_what_is_missing(self):
        crashed = self.page("crashed")
        self.assertEqual(crashed.count(IMG), 0)
        self.assertHas(crashed, "verdict-error")
        self.assertHas(crashed, "does not exist")
        for name in ("telemetry.csv", "truth.csv", "bus.log", "controller.stderr"):
            self.assertHas(crashed, f'<code>{name}</code>: <span class="missing">')
        self.assertEqual(crashed.count("not drawn"), 4)


class ZenithReportTest(PageChecks):
    """Checks that change the folder first: a fresh one each."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="zenith-report-test-")
        self.results = make_results(self._tmp.name)

    def tearDown(self):
        self._tmp.cleanup()

    def run_tool(self, *args):
        return run_tool(*args)

    def inject(self, name, after_line, text):
        path = self.results / "slew" / name
        lines = path.read_text().splitlines()
        lines.insert(after_line, text)
        write_lines(path, lines)

    def test_wake_latency_panel_left_out_of_an_older_folder(self):
        write_lines(self.results / "slew" / "telemetry.csv", telemetry_lines(wake=False))
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertEqual(slew.count(IMG), 4)
        self.assertHas(slew, "no wake-up latency panel: telemetry.csv has no column "
                             "wake_latency_ns")
        self.assertHas(slew, "Input wait (SYNC to last drive TPDO); Encoder-sample age at SYNC")
        self.assertNotIn("Controller wake-up latency", self.rows(slew, "timing-row"))
        self.assertHasNot(slew, "malformed line")

    def test_older_truth_without_the_bench_target_says_so(self):
        write_lines(self.results / "slew" / "truth.csv", truth_lines(old=True))
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertHas(slew, '<b>Pointing error</b>: <span class="missing">not drawn: truth.csv '
                             "has no column pointing_error_deg (an older results folder): the "
                             "pointing error is the bench&#x27;s own figure, against its own "
                             "target, and is not recomputed here</span>")
        self.assertHas(slew, '<b>Target and truth on the sky</b>: <span class="missing">not '
                             "drawn: truth.csv has no column site_az_deg, site_el_deg (an older "
                             "results folder: no boresight on the sky)</span>")
        self.assertHasNot(slew, 'alt="Pointing error"')
        self.assertHasNot(slew, 'alt="Target and truth on the sky"')
        self.assertEqual(slew.count(IMG), 2)  # the mount-frame tracks and the timing
        self.assertHas(slew, 'alt="Azimuth and elevation, mount frame"')
        self.assertHasNot(slew, "malformed line")

    def test_truth_without_any_target_draws_the_diagnostics_and_truth(self):
        write_lines(self.results / "slew" / "truth.csv", truth_lines(target=False))
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertEqual(slew.count(IMG), 4)
        self.assertHas(slew, "(truth.csv pointing_error_deg is nan throughout: the bench had no "
                             "target)")
        self.assertHas(slew, "(no target drawn: truth.csv target_az_deg/target_el_deg are nan "
                             "throughout: the bench had no target)")
        self.assertHas(slew, "0 of 301 truth samples with a target")
        self.assertHasNot(slew, "0 of 301 truth samples with a target, max")

    def test_os_floor_histogram_and_comparison_table(self):
        (self.results / "slew" / "os_floor.json").write_text(json.dumps(OS_FLOOR, indent=2))
        summary = json.loads(json.dumps(SUMMARY))
        summary["cases"][0]["os_floor"] = {"p50_us": 50, "p99_us": 100, "p999_us": 400,
                                           "max_us": 400, "samples": 1000, "cpu": 1}
        summary["cases"][0]["metrics"]["os_latency_p99_us"] = 100
        (self.results / "summary.json").write_text(json.dumps(summary))
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertEqual(slew.count(IMG), 4)
        self.assertHas(slew, "<h2>OS floor</h2>")
        self.assertHas(slew, "<td>os_latency_p99_us</td>")  # a metric the report does not know
        self.assertHas(slew, "<code>os_floor.json</code>: 1000 cycles")
        self.assertHas(slew, "Other os_floor fields: cpu = 1")
        self.assertHas(slew, "cyclictest -q -m -p 80")
        self.assertHas(slew, "wake-up latency (wake-up − deadline); OS floor: cyclictest")
        floor_rows = self.rows(slew, "os-floor-row")
        self.assertEqual(floor_rows["os_floor.json (cyclictest, computed here)"],
                         ["1000", "50", "100", "400", "400"])
        self.assertEqual(floor_rows["summary.json os_floor"], ["1000", "50", "100", "400", "400"])
        self.assertEqual(self.rows(slew, "timing-row")["OS floor: cyclictest wake-up latency"][1:],
                         ["1000", "50", "50", "100", "400", "400"])
        # controller (µs), from, OS floor, ratio = controller / OS floor
        table = self.rows(slew, "floor-row")
        self.assertEqual(table["SYNC jitter p99"],
                         ["2", "summary.json sync_jitter_p99_us", "p99 100", "0.02"])
        self.assertEqual(table["SYNC jitter max"], ["2", "bus.log 080", "max 400", "0.005"])
        self.assertEqual(table["wake-up latency p99"],
                         ["29", "telemetry.csv wake_latency_ns", "p99 100", "0.29"])
        self.assertEqual(table["wake-up latency max"],
                         ["2000", "telemetry.csv wake_latency_ns", "max 400", "5"])
        self.assertEqual(table["compute p99"],
                         ["40.6", "telemetry.csv compute_ns", "p99 100", "0.406"])

    def test_malformed_lines_are_skipped_and_counted(self):
        self.inject("telemetry.csv", 50, "49,0.500,3,1,garbage")
        self.inject("truth.csv", 10, "9,0.090,not-a-number," + ",".join(["0"] * 19))
        self.inject("bus.log", 7, "this is not candump")
        run = self.run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        slew = self.page("slew")
        self.assertEqual(slew.count("1 malformed line skipped"), 3)
        self.assertHas(slew, "line 51: 5 fields, the header has 19")
        self.assertHas(slew, "line 11: x is &#x27;not-a-number&#x27;, not a number")
        self.assertIn("telemetry.csv:51:", run.stderr)
        self.assertIn("bus.log:8:", run.stderr)
        self.assertEqual(slew.count(IMG), 4)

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
        self.assertEqual(slew.count(IMG), 4)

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


# Malformed Monte Carlo entries: every problem warned about, naming summary.json and the case or
# draw, and every page still written. No "requirements" list in this summary.
BAD_MC_CASES = [
    {"name": "mc-bad", "verdict": "fail", "monte_carlo": {"draws": 4, "seed": 1}, "metrics": {},
     "criteria": [
         # Two values for three draws: the draw table falls back on each draw's own value.
         {"metric": "pointing_error_rms_deg", "req": "PNT-5", "over_draws": "p95",
          "max": 0.049, "value": 0.02, "passed": True, "draw_values": [0.01, 0.02]},
         # A string among the values; the summary's max (9) is not the values' (3).
         {"metric": "sync_jitter_p99_us", "over_draws": "max", "max": 50, "value": 9,
          "passed": True, "draw_values": [1, "abc", 3]}],
     "draws": [
         "not a draw",
         {"draw": 1, "plant_seed": 2, "verdict": "pass",  # no "folder": the bench's name
          "criteria": [{"metric": "pointing_error_rms_deg", "max": 0.049, "value": 0.011,
                        "passed": True}]},
         {"draw": 2, "plant_seed": 3, "folder": "draw-02", "verdict": "pass"},  # not there
         {"draw": 3, "plant_seed": 4, "folder": "../escape", "verdict": "pass"}]},
    {"name": "mc-broken", "verdict": "error", "monte_carlo": 5, "draws": {"0": {}},
     "criteria": [{"metric": "settle_time_s", "req": "PNT-3", "over_draws": "p99", "max": 6,
                   "value": 1, "passed": True, "draw_values": "nope"}]},
]


class MonteCarloInputTest(PageChecks):
    """Bad Monte Carlo input warns and still writes the pages; no requirements list."""

    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="zenith-report-mc-")
        cls.results = pathlib.Path(cls._tmp.name) / "run"
        (cls.results / "mc-bad" / "draw-01").mkdir(parents=True)
        (cls.results / "mc-bad" / "draw-01" / "plant.yaml").write_text("profile: typical\n")
        (cls.results / "summary.json").write_text(json.dumps({"cases": BAD_MC_CASES}))
        cls.tool_run = run_tool(cls.results, "--draw-pages", "all")
        cls.summary = cls.results / "summary.json"

    @classmethod
    def tearDownClass(cls):
        cls._tmp.cleanup()

    def test_each_problem_is_named_with_the_file_and_the_case_or_draw(self):
        self.assertEqual(self.tool_run.returncode, 0, self.tool_run.stderr)
        bad, broken = f"{self.summary}: case 'mc-bad'", f"{self.summary}: case 'mc-broken'"
        for text in (f"{bad}: draws[0] is str, not an object (skipped)",
                     f'{bad}: draws[1] (mc-bad draw 1) has no "folder": taken as draw-01',
                     f"{self.results / 'mc-bad' / 'draw-02'}: missing: the folder of mc-bad "
                     f"draw 2 ({bad}, draws[2], verdict pass)",
                     f"{bad}: draws[3] (mc-bad draw 3): folder '../escape' is not a folder name",
                     f"{bad}: criteria[0] (pointing_error_rms_deg): draw_values has 2 values for "
                     "3 draws",
                     f"{bad}: criteria[1] (sync_jitter_p99_us): draw_values[1] is 'abc', not a "
                     "number",
                     f'{broken}: "monte_carlo" is int, not an object',
                     f'{broken}: "draws" is dict, not a list',
                     f"{broken}: criteria[0] (settle_time_s): over_draws is 'p99', not one of",
                     f"{broken}: criteria[0] (settle_time_s): draw_values is str, not a list"):
            self.assertIn(text, self.tool_run.stderr)
        self.assertNotIn("Traceback", self.tool_run.stderr)

    def test_pages_are_still_written(self):
        bad = self.page("mc-bad")
        self.assertHas(bad, '<ul class="mc-problems">')
        self.assertHas(bad, "draw_values has 2 values for 3 draws: the draw table shows each "
                            "draw&#x27;s own value")
        # Three draws (the string skipped). The pointing error: each draw's own value (draw 1's
        # only); the jitter: draw_values, the string none; draw 3 has no page.
        draws = self.rows(bad, "draw-row")
        self.assertEqual(draws["1"], ["2", "pass", "0.011 ◀ worst", "1", "draw-01"])
        self.assertEqual(draws["2"], ["3", "pass", "—", "—", "draw-02"])
        self.assertEqual(draws["3"], ["4", "pass", "—", "3 ◀ worst", "no folder: no page"])
        self.assertTrue((self.results / "mc-bad" / "draw-01" / "report.html").is_file())
        self.assertTrue((self.results / "mc-bad" / "draw-02" / "report.html").is_file())
        self.assertFalse((self.results / "escape").exists())
        self.assertEqual(bad.count(IMG), 2)  # the histograms of what values there are
        lines = [html.unescape(t) for t in re.findall(r'<p class="mc-summary">(.*?)</p>', bad)]
        self.assertEqual(lines[1], "sync_jitter_p99_us across 3 draws: min 1, mean 2, p95 3, "
                                   "max 3; 1 without a value; 0 beyond the bound (≤ 50); the "
                                   "criterion's max: 9 (summary.json gives 9; the max of the "
                                   "draw values here is 3)")
        broken = self.page("mc-broken")
        self.assertHas(broken, 'summary.json has no usable "draws" list')
        self.assertHas(broken, "histogram not drawn: no draw values")
        campaign = self.page()
        self.assertHas(campaign, 'href="mc-bad/report.html"')
        self.assertHas(campaign, 'href="mc-broken/report.html"')
        self.assertHas(campaign, "3 draws of 4, 0 failed their own criteria")

    def test_without_a_requirements_list_the_cited_ids_are_listed(self):
        campaign = self.page()
        self.assertHas(campaign, '<p class="no-requirements">summary.json has no requirements '
                                 "list: run zenith-bench with --requirements</p>")
        cited = self.rows(campaign, "req-row")
        self.assertEqual(list(cited), ["PNT-5", "PNT-3"])
        self.assertTrue(cited["PNT-5"][0].startswith("mc-bad fail"))
        self.assertTrue(cited["PNT-3"][0].startswith("mc-broken error"))
        self.assertEqual(self.rows(campaign, "uncited-row"),
                         {"mc-bad": ["sync_jitter_p99_us (max over the draws)"]})
        self.assertHasNot(campaign, "unknown requirement")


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


# ---- replay folders (zenith-bench replay LOG --out DIR) ------------------------------------

REPLAY_CYCLES = 200
REPLAY_DIVERGES = 57  # drive 2's replayed target is 5 pu off from this cycle on
REPLAY_OFFSET_US = 3_000_000  # the replay runs on another clock: only times after SYNC 0 count


def replay_target(drive, k):
    return 100_000 * drive - 37 * k  # a slow slew, negative steps (the i32 is signed)


def replay_bus_lines(replayed, diverge=True):
    """A recorded or replayed bus: per cycle SYNC, encoder positions, the three RPDO1s.

    The replay's SYNC k is 2 µs late on odd cycles (within the 50 µs tolerance); from cycle
    REPLAY_DIVERGES on its drive 2 target is 5 pu higher (over the 1 pu tolerance).
    """
    base = REPLAY_OFFSET_US if replayed else 0
    yield f"({base // 1_000_000:010d}.{base % 1_000_000:06d}) zenith0 000#0100"  # NMT start
    for k in range(REPLAY_CYCLES):
        sync = base + 10_000 + k * 10_000 + (2 if replayed and k % 2 else 0)
        frames = [(sync, "080", f"{k % 240 + 1:02X}"),
                  (sync + 400, "191", "B2170000"), (sync + 500, "192", "B2170000")]
        for drive in (1, 2, 3):
            target = replay_target(drive, k)
            if replayed and diverge and drive == 2 and k >= REPLAY_DIVERGES:
                target += 5
            data = (0x000F).to_bytes(2, "little") + target.to_bytes(4, "little", signed=True)
            frames.append((sync + 1000 + 100 * drive, f"20{drive}", data.hex().upper()))
        for us, can_id, data in frames:
            yield f"({us // 1_000_000:010d}.{us % 1_000_000:06d}) zenith0 {can_id}#{data}"


def replay_signal(name, tolerance=None, **fields):
    entry = {"signal": name, "max_abs_diff": 0.0, "at_cycle": None, "at_recorded_ns": 0,
             "cycles_over_tolerance": 0, "missing_cycles": 0, "first_over_cycle": None,
             "recorded_at_max": None, "replayed_at_max": None}
    entry.update({"mask": 65535} if tolerance is None else {"tolerance": float(tolerance)})
    entry.update(fields)
    return entry


def replay_summary(log, diverge=True):
    """summary.json as zenith-bench replay writes it for replay_bus_lines (log time counts from
    the log's first frame, the NMT at 0: cycle k's SYNC is at 10 ms + k·10 ms)."""
    k = REPLAY_DIVERGES
    signals = [replay_signal("sync.time_ns", 50000, max_abs_diff=2000.0, at_cycle=1,
                             at_recorded_ns=20_000_000, recorded_at_max=10_000_000,
                             replayed_at_max=10_002_000)]
    for drive in (1, 2, 3):
        target = replay_signal(f"drive{drive}.target_pu", 1)
        if drive == 2 and diverge:
            target.update(max_abs_diff=5.0, at_cycle=k, at_recorded_ns=10_000_000 * (k + 1),
                          cycles_over_tolerance=REPLAY_CYCLES - k, first_over_cycle=k,
                          recorded_at_max=replay_target(2, k),
                          replayed_at_max=replay_target(2, k) + 5)
        signals += [target, replay_signal(f"drive{drive}.controlword")]
    first = {"cycle": k, "diff": 5.0, "recorded": replay_target(2, k),
             "recorded_ns": 10_000_000 * (k + 1), "replayed": replay_target(2, k) + 5,
             "signal": "drive2.target_pu"} if diverge else None
    return {"replay": {
        "log": str(log), "frames": 1 + 6 * REPLAY_CYCLES, "plant_frames_sent": 2 * REPLAY_CYCLES,
        "sdo_answered": 0, "sdo_unanswered": 0, "malformed_lines": 1 if diverge else 0,
        "comparison": {"agree": not diverge, "compared_cycles": REPLAY_CYCLES,
                       "recorded_cycles": REPLAY_CYCLES, "replayed_cycles": REPLAY_CYCLES,
                       "first_divergence": first, "signals": signals,
                       "tolerances": {"controlword_mask": 65535, "cycles": 1,
                                      "sync_ns": 50000, "target_pu": 1}}}}


class ReplayPageTest(PageChecks):
    """A replay folder: summary.json with a "replay" object, replay.log, the recorded log."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="zenith-report-replay-")
        self.root = pathlib.Path(self._tmp.name)
        self.results = self.root / "replay"
        self.results.mkdir()

    def tearDown(self):
        self._tmp.cleanup()

    def make(self, log, diverge=True, malformed=False):
        recorded = list(replay_bus_lines(False))
        replayed = list(replay_bus_lines(True, diverge))
        if malformed:
            recorded.insert(10, "not-candump garbage")
            replayed.insert(20, "(0000000003.1) zenith0 201#0F00zz")
        write_lines(log, recorded)
        write_lines(self.results / "replay.log", replayed)
        summary = replay_summary(log if log.parent != self.results else log.name, diverge)
        (self.results / "summary.json").write_text(json.dumps(summary))

    def test_diverging_replay_names_the_cycle_and_draws_each_drive(self):
        self.make(self.root / "bus.log", malformed=True)
        run = run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        page = self.page()
        self.assertHas(page, 'class="verdict verdict-diverge"')
        self.assertHas(page, f"first divergence at cycle {REPLAY_DIVERGES} (0.580 s in the log, "
                             "0.570 s after SYNC 0)")
        first = self.rows(page, "first-divergence")
        self.assertEqual(first[str(REPLAY_DIVERGES)],
                         ["0.580 s", "0.570 s", "drive2.target_pu", str(replay_target(2, 57)),
                          str(replay_target(2, 57) + 5), "5 pu", "1 pu"])
        signals = self.rows(page, "signal-row failed")
        self.assertEqual(list(signals), ["drive2.target_pu"])
        self.assertEqual(signals["drive2.target_pu"][:2], ["5 pu", str(REPLAY_DIVERGES)])
        images = re.findall(re.escape(IMG) + r'([A-Za-z0-9+/=]+)"', page)
        self.assertEqual(len(images), 4)  # three drives and the SYNC timing
        for data in images:
            self.assertTrue(base64.b64decode(data).startswith(b"\x89PNG\r\n\x1a\n"))
        self.assertEqual(page.count("1 malformed line skipped"), 2)
        self.assertHas(page, "line 11: expected &#x27;(timestamp) interface frame&#x27;")
        self.assertIn("bus.log:11:", run.stderr)
        self.assertIn("replay.log:21:", run.stderr)
        # The logs, cut into cycles here, give the summary's divergence.
        self.assertHas(page, f"first divergence from the logs here: cycle {REPLAY_DIVERGES} "
                             f"(drive2.target_pu); summary.json: cycle {REPLAY_DIVERGES}")

    def test_agreeing_replay_says_agree(self):
        self.make(self.results / "recorded.log", diverge=False)  # "log" relative to the folder
        run = run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        page = self.page()
        self.assertHas(page, 'class="verdict verdict-agree"')
        self.assertHasNot(page, 'class="verdict verdict-diverge"')
        self.assertHas(page, f"The outputs agree over {REPLAY_CYCLES} cycles.")
        self.assertHas(page, "None: every compared cycle is within tolerance")
        self.assertEqual(page.count(IMG), 4)
        self.assertHas(page, "first divergence from the logs here: none; summary.json: none")
        self.assertHasNot(page, "malformed line skipped")
        self.assertEqual(self.rows(page, "signal-row failed"), {})

    def test_missing_logs_are_named_and_nothing_is_drawn(self):
        self.make(self.root / "bus.log")
        (self.root / "bus.log").unlink()
        (self.results / "replay.log").unlink()
        run = run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        page = self.page()
        self.assertHas(page, 'class="verdict verdict-diverge"')  # the summary's verdict stands
        self.assertHas(page, f"first divergence at cycle {REPLAY_DIVERGES}")
        self.assertEqual(page.count(IMG), 0)
        for label, path in (("recorded log", self.root / "bus.log"),
                            ("replayed bus", self.results / "replay.log")):
            self.assertHas(page, f'{label}: <code>{path}</code>: <span class="missing">missing')
        self.assertEqual(page.count("not drawn: recorded log"), 4)
        self.assertHas(page, "replay.log missing")


if __name__ == "__main__":
    unittest.main()
