"""Replay folders (zenith-bench replay LOG --out DIR) in zenith-report: built from a recorded and
a replayed candump log that differ from a known cycle on."""
import base64
import json
import pathlib
import re
import tempfile
import unittest

from report_fixtures import IMG, PageChecks, run_tool, write_lines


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
        # The plots' figures are the summary's, which the logs are not checked against here.
        self.assertHas(page, "Drive 2 target (202).</b> Top: the target position")
        self.assertHas(page, f"bench: largest |difference| 5 pu, {REPLAY_CYCLES - 57} cycles "
                             "over the tolerance.</figcaption>")
        self.assertHas(page, "bench: largest |difference| 2.0 µs, 0 cycles over the tolerance.")
        self.assertHasNot(page, "from the logs here")

    def test_plot_figures_are_the_summary_ones(self):
        self.make(self.root / "bus.log")
        summary = json.loads((self.results / "summary.json").read_text())
        drive2 = summary["replay"]["comparison"]["signals"][3]
        self.assertEqual(drive2["signal"], "drive2.target_pu")
        drive2.update(max_abs_diff=7.0, cycles_over_tolerance=99)
        (self.results / "summary.json").write_text(json.dumps(summary))
        run = run_tool(self.results)
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertHas(self.page(), "bench: largest |difference| 7 pu, 99 cycles over the "
                                    "tolerance.</figcaption>")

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
        self.assertHas(page, "bench: largest |difference| 0 pu, 0 cycles over the tolerance.")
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
