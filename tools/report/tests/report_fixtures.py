#!/usr/bin/env python3
"""The synthetic results folder the report's tests run on, and the checks they share.

The folder holds "slew" with every file and a fault interval, "crashed" with verdict error and
no folder at all, an xfail and an xpass case, and the requirements their criteria cite (one
requirement uncovered, one criterion citing none, one an unknown id); with `monte_carlo` also a
Monte Carlo case of four draws (one draw folder with every file, two with little, one missing).
The truth has the bench's own target and pointing error (site frame, the azimuth crossing
north). summary.json's timing figures differ on purpose from what the telemetry's samples
would give: a page that shows them took them from summary.json.
"""
import atexit
import html
import json
import math
import pathlib
import re
import subprocess
import tempfile
import unittest

TOOL = pathlib.Path(__file__).resolve().parent.parent / "zenith-report"
IMG = '<img src="data:image/png;base64,'
CYCLES = 300  # 3 s at 10 ms
HEADING_DEG = 25.0  # the mount's +x, clockwise from north: site az = heading − mount az
TARGET_START_S = 0.1  # the bench's target from then on (nan before)
TARGET_BELOW_DEG = 0.02  # the target is this far below the true boresight: the pointing error

TELEMETRY_COLUMNS = ("seq,t_s,state,mode,commanded_az_deg,commanded_el_deg,cmd_x,cmd_y,cmd_z,"
                     "est_x,est_y,est_z,est_valid,error_norm_deg,faults,reaction,compute_ns,"
                     "input_wait_ns,wake_latency_ns,beta_age_ns,sync_bus_s").split(",")
LOST_SYNC_CYCLE = 120  # the bench's recorder saw no SYNC for it: sync_bus_s empty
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


def telemetry_lines(without=()):
    """The telemetry, the columns in `without` left out (an older results folder)."""
    columns = [c for c in TELEMETRY_COLUMNS if c not in without]
    yield ",".join(columns)
    for k in range(1, CYCLES + 1):
        t, az, el, state, faulted = pose(k)
        cmd = unit(az, el)
        est = unit(az, el + 0.004)
        sync_s = "" if k == LOST_SYNC_CYCLE else f"{sync_us(k) / 1e6:.6f}"
        fields = ([str(k - 1), f"{t:.3f}", str(state), "1", f"{site_az(az):.6f}", f"{el:.6f}"]
                  + [f"{v:.9f}" for v in cmd + est]
                  + ["1", "0.004", "16" if faulted else "0", "3" if faulted else "0",
                     str(40000 + 100 * (k % 7)), str(700000 + 1000 * (k % 5)),
                     str(wake_latency_ns(k)), str(9_600_000 + 1000 * (k % 3)), sync_s])
        yield ",".join(f for c, f in zip(TELEMETRY_COLUMNS, fields) if c not in without)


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


def sync_us(k):
    return k * 10_000 + (k % 3)  # a little jitter: periods of 10 001, 10 001, 9 998 µs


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
                     "sync_jitter_p99_us": 2.0, "sync_jitter_max_us": 3.5,
                     "compute_p99_us": 77.7, "compute_max_us": 88.8,
                     "wake_latency_p99_us": 31.5, "wake_latency_max_us": 1990,
                     "encoder_age_p99_us": 9917.5, "encoder_age_max_us": 9920.5},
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
# [0.02, 0.03, —, 0.06], the bench's p95 0.06, one beyond 0.049; SYNC jitter p99 [3, 5, —, 7],
# the bench's mean 5. Draw 3 fails its own criterion (0.06 > 0.049): 1 draw failed its own
# criteria.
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


_SHARED = {}


def shared_run():
    """(results folder, the tool's run) of the folder as built, with the Monte Carlo case and
    every draw page: made once for all the checks that only read it (the tool takes seconds)."""
    if not _SHARED:
        tmp = tempfile.TemporaryDirectory(prefix="zenith-report-test-")
        atexit.register(tmp.cleanup)
        results = make_results(tmp.name, monte_carlo=True)
        _SHARED["run"] = (results, run_tool(results, "--draw-pages", "all"))
    return _SHARED["run"]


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


class SharedFolderChecks(PageChecks):
    """Checks of the one shared run (shared_run)."""

    @classmethod
    def setUpClass(cls):
        cls.results, cls.tool_run = shared_run()

    def setUp(self):
        self.assertEqual(self.tool_run.returncode, 0, self.tool_run.stderr)
