"""Monte Carlo cases in zenith-report: the case's page (the bench's statistics, histograms of
the draws' values, the draws table), the draw pages, the campaign row, and malformed entries."""
import base64
import html
import json
import pathlib
import re
import tempfile
import unittest

from report_fixtures import (CYCLES, IMG, MC_NAME, PageChecks, SharedFolderChecks, make_results,
                             run_tool)


class MonteCarloPageTest(SharedFolderChecks):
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
        # summary.json's statistic, none of the report's own (no min, mean or count beyond).
        lines = [html.unescape(t) for t in re.findall(r'<p class="mc-summary">(.*?)</p>', mc)]
        self.assertEqual(lines, [
            "pointing_error_rms_deg across 4 draws (3 with a value): the bench's p95 "
            "(summary.json): 0.06 (bound ≤ 0.049)",
            "sync_jitter_p99_us across 4 draws (3 with a value): the bench's mean (summary.json): "
            "5 (bound ≤ 50)"])
        self.assertHas(mc, "dashed: the bench's p95 (summary.json).</figcaption>")
        self.assertHasNot(mc, "beyond the bound")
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
        self.assertHas(first, f"<code>telemetry.csv</code>: {CYCLES} rows")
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


# Malformed Monte Carlo entries: every problem warned about, naming summary.json and the case or
# draw, and every page still written. No "requirements" list in this summary.
BAD_MC_CASES = [
    {"name": "mc-bad", "verdict": "fail", "monte_carlo": {"draws": 4, "seed": 1}, "metrics": {},
     "criteria": [
         # Two values for three draws: the draw table falls back on each draw's own value.
         {"metric": "pointing_error_rms_deg", "req": "PNT-5", "over_draws": "p95",
          "max": 0.049, "value": 0.02, "passed": True, "draw_values": [0.01, 0.02]},
         # A string among the values; the summary's max (9) is not the values' (3): shown as given.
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
        # The summary's max (9), not the draw values' (3): the report recomputes none.
        lines = [html.unescape(t) for t in re.findall(r'<p class="mc-summary">(.*?)</p>', bad)]
        self.assertEqual(lines[1], "sync_jitter_p99_us across 3 draws (2 with a value): the "
                                   "bench's max (summary.json): 9 (bound ≤ 50)")
        self.assertHasNot(bad, "draw values here")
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


if __name__ == "__main__":
    unittest.main()
