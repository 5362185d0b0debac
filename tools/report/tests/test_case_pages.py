"""The campaign and case pages of zenith-report, run as a subprocess on the synthetic folder
(report_fixtures): every figure from summary.json, the plots from the per-sample files."""
import base64
import json
import re
import tempfile
import unittest

from report_fixtures import (CYCLES, IMG, OS_FLOOR, SUMMARY, PageChecks,
                             SharedFolderChecks, make_results, run_tool, telemetry_lines,
                             truth_lines, write_lines)

TIMING_PANELS = ("SYNC period − 10 ms (bench: |jitter| p99 2.0, max 3.5); Controller compute "
                 "time (bench: p99 77.7, max 88.8); Input wait (SYNC to last drive TPDO) (no "
                 "bench metric); Controller wake-up latency (wake-up − deadline) (bench: p99 "
                 "31.5, max 1990.0); Encoder-sample age at use (telemetry beta_age_ns) (bench: "
                 "bus p99 9917.5, bus max 9920.5)")


class CasePagesTest(SharedFolderChecks):
    """Checks of the folder as built (one shared run)."""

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
        self.assertHas(slew, f"<code>telemetry.csv</code>: {CYCLES} rows")
        # A lost SYNC (sync_bus_s empty) is no malformed line.
        self.assertHasNot(slew, "malformed line")

    def test_pointing_plot_reads_the_bench_pointing_error(self):
        slew = self.page("slew")
        self.assertHas(slew, 'alt="Pointing error"')
        self.assertHas(slew, "the bench&#x27;s own target (computed from the test case, "
                             "independent of the controller), as the bench wrote it in truth.csv "
                             "pointing_error_deg at every truth sample")
        self.assertHas(slew, "Diagnostic: the controller&#x27;s own error, its estimated "
                             "boresight against its command (telemetry error_norm_deg)")
        self.assertHas(slew, "The figures (RMS, max over each criterion&#x27;s window) are "
                             "summary.json&#x27;s")
        # No figure of the report's own: neither the pointing error's nor a command error.
        for text in ("RMS 0.02°", "max 0.02°", "command error samples", "matched (exact)"):
            self.assertHasNot(slew, text)
        self.assertHasNot(slew, "not recomputed here")
        self.assertHasNot(slew, "the bench had no target")
        self.assertHasNot(slew, "no controller error")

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

    def test_timing_plot_marks_the_bench_figures(self):
        slew = self.page("slew")
        # summary.json's figures, not the samples' (compute p99 is 40.6 µs in the telemetry).
        self.assertHas(slew, f"Panels, with the bench&#x27;s figures: {TIMING_PANELS}.")
        self.assertHasNot(slew, 'class="timing-row"')
        self.assertHasNot(slew, "panel: telemetry.csv has no column")
        # No OS floor anywhere: no such section; os_floor.json is optional, not "missing".
        self.assertHasNot(slew, "<h2>OS floor</h2>")
        self.assertHas(slew, "<code>os_floor.json</code>: not present (optional)")
        crashed = self.page("crashed")
        self.assertHas(crashed, "<code>os_floor</code> is null (not measured)")
        self.assertHasNot(crashed, "Controller vs OS floor")

    def test_error_case_without_files_says_what_is_missing(self):
        crashed = self.page("crashed")
        self.assertEqual(crashed.count(IMG), 0)
        self.assertHas(crashed, "verdict-error")
        self.assertHas(crashed, "does not exist")
        for name in ("telemetry.csv", "truth.csv", "controller.stderr"):
            self.assertHas(crashed, f'<code>{name}</code>: <span class="missing">')
        self.assertEqual(crashed.count("not drawn"), 4)


class ChangedFolderTest(PageChecks):
    """Checks that change the folder first: a fresh one each."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="zenith-report-test-")
        self.results = make_results(self._tmp.name)

    def tearDown(self):
        self._tmp.cleanup()

    def run_ok(self, *args):
        run = run_tool(self.results, *args)
        self.assertEqual(run.returncode, 0, run.stderr)
        return run

    def inject(self, name, after_line, text):
        path = self.results / "slew" / name
        lines = path.read_text().splitlines()
        lines.insert(after_line, text)
        write_lines(path, lines)

    def test_panels_left_out_of_an_older_folder(self):
        write_lines(self.results / "slew" / "telemetry.csv",
                    telemetry_lines(without=("wake_latency_ns", "beta_age_ns", "sync_bus_s")))
        self.run_ok()
        slew = self.page("slew")
        self.assertEqual(slew.count(IMG), 4)
        self.assertHas(slew, "no Controller wake-up latency (wake-up − deadline) panel: "
                             "telemetry.csv has no column wake_latency_ns")
        self.assertHas(slew, "no SYNC period − 10 ms panel: telemetry.csv has no column "
                             "sync_bus_s")
        self.assertHas(slew, "Panels, with the bench&#x27;s figures: Controller compute time "
                             "(bench: p99 77.7, max 88.8); Input wait (SYNC to last drive TPDO) "
                             "(no bench metric).")
        self.assertHasNot(slew, "malformed line")

    def test_older_truth_without_the_bench_target_says_so(self):
        write_lines(self.results / "slew" / "truth.csv", truth_lines(old=True))
        self.run_ok()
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

    def test_truth_without_any_target_draws_the_controller_error_and_truth(self):
        write_lines(self.results / "slew" / "truth.csv", truth_lines(target=False))
        write_lines(self.results / "slew" / "telemetry.csv",
                    telemetry_lines(without=("error_norm_deg",)))
        self.run_ok()
        slew = self.page("slew")
        self.assertEqual(slew.count(IMG), 3)  # no pointing error and no controller error
        self.assertHas(slew, '<b>Pointing error</b>: <span class="missing">not drawn: truth.csv '
                             "pointing_error_deg is nan throughout: the bench had no target; no "
                             "controller error: telemetry.csv has no column error_norm_deg")
        self.assertHas(slew, "(no target drawn: truth.csv target_az_deg/target_el_deg are nan "
                             "throughout: the bench had no target)")

    def test_os_floor_histogram_and_comparison_table(self):
        (self.results / "slew" / "os_floor.json").write_text(json.dumps(OS_FLOOR, indent=2))
        summary = json.loads(json.dumps(SUMMARY))
        summary["cases"][0]["os_floor"] = {"p50_us": 50, "p99_us": 110, "p999_us": 400,
                                           "max_us": 420, "samples": 1000, "cpu": 1}
        summary["cases"][0]["metrics"]["os_latency_p99_us"] = 110
        del summary["cases"][0]["metrics"]["sync_jitter_max_us"]
        (self.results / "summary.json").write_text(json.dumps(summary))
        self.run_ok()
        slew = self.page("slew")
        self.assertEqual(slew.count(IMG), 4)
        self.assertHas(slew, "<h2>OS floor</h2>")
        self.assertHas(slew, "<td>os_latency_p99_us</td>")  # a metric the report does not know
        self.assertHas(slew, "<p>os_floor.json: 1 thread, 1000 cycles, min 50 µs, max 400 µs "
                             "(as cyclictest wrote them)")
        self.assertHas(slew, "Other os_floor fields: cpu = 1")
        self.assertHas(slew, "cyclictest -q -m -p 80")
        # The bench's p99 (110), not the histogram's (100).
        self.assertHas(slew, "; OS floor: cyclictest wake-up latency (os_floor.json) (bench: p99 "
                             "110.0, max 420.0).")
        self.assertEqual(self.rows(slew, "os-floor-row"),
                         {"summary.json os_floor": ["1000", "50", "110", "400", "420"]})
        table = self.rows(slew, "floor-row")
        self.assertEqual(table, {
            "SYNC jitter p99": ["2", "sync_jitter_p99_us", "p99 110"],
            "SYNC jitter max": ["—", "sync_jitter_max_us", "max 420"],
            "wake-up latency p99": ["31.5", "wake_latency_p99_us", "p99 110"],
            "wake-up latency max": ["1990", "wake_latency_max_us", "max 420"],
            "compute p99": ["77.7", "compute_p99_us", "p99 110"]})

    def test_malformed_lines_are_skipped_and_counted(self):
        self.inject("telemetry.csv", 50, "49,0.500,3,1,garbage")
        self.inject("truth.csv", 10, "9,0.090,not-a-number," + ",".join(["0"] * 19))
        # An empty field stands for "no value" in sync_bus_s only: empty compute_ns is malformed.
        row = next(telemetry_lines()).replace("compute_ns", "").split(",")
        self.inject("telemetry.csv", 80, ",".join("" if not c else "1" for c in row))
        run = self.run_ok()
        slew = self.page("slew")
        self.assertEqual(slew.count("1 malformed line skipped"), 1)  # truth.csv
        self.assertEqual(slew.count("2 malformed lines skipped"), 1)  # telemetry.csv
        self.assertHas(slew, "line 51: 5 fields, the header has 21")
        self.assertHas(slew, "line 81: compute_ns is &#x27;&#x27;, not a number")
        self.assertHas(slew, "line 11: x is &#x27;not-a-number&#x27;, not a number")
        self.assertIn("telemetry.csv:51:", run.stderr)
        self.assertIn("truth.csv:11:", run.stderr)
        self.assertEqual(slew.count(IMG), 4)
    def test_case_option_writes_only_that_case(self):
        run = run_tool(self.results, "--case", "crashed")
        self.assertEqual(run.returncode, 0, run.stderr)
        self.assertTrue((self.results / "crashed" / "report.html").is_file())
        self.assertFalse((self.results / "slew" / "report.html").exists())
        self.assertHas(self.page(), "slew")  # the campaign still lists every case

        run = run_tool(self.results, "--case", "nope")
        self.assertEqual(run.returncode, 2)
        self.assertIn("no case nope", run.stderr)

    def test_missing_summary_exits_2_naming_the_file(self):
        (self.results / "summary.json").unlink()
        run = run_tool(self.results)
        self.assertEqual(run.returncode, 2)
        self.assertIn(str(self.results / "summary.json"), run.stderr)
        self.assertIn("missing", run.stderr)
        self.assertFalse((self.results / "report.html").exists())

    def test_unreadable_summary_exits_2_with_the_line(self):
        (self.results / "summary.json").write_text('{"cases": [\n  {"name": }\n]}\n')
        run = run_tool(self.results)
        self.assertEqual(run.returncode, 2)
        self.assertIn("summary.json:2: invalid JSON", run.stderr)

    def test_missing_results_dir_exits_2(self):
        missing = self.results / "nowhere"
        run = run_tool(missing)
        self.assertEqual(run.returncode, 2)
        self.assertIn(str(missing), run.stderr)


if __name__ == "__main__":
    unittest.main()
