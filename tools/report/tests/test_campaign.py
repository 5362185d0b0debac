"""The campaign page of zenith-report: the rows, the time and bus, the requirements, xfail and
xpass (report_fixtures' shared run)."""
import html
import json
import re
import tempfile
import unittest

from report_fixtures import (MC_NAME, XFAIL_REASON, XPASS_REASON, PageChecks,
                             SharedFolderChecks, make_results, run_tool)


class CampaignPageTest(SharedFolderChecks):
    """The campaign page of the folder as built (one shared run)."""

    def test_campaign_time_and_bus_and_case_notes(self):
        campaign = self.page()
        self.assertHas(campaign, "<th>time</th><th>bus</th>")
        self.assertHas(campaign, "<td>virtual</td><td>sim</td>")
        self.assertHas(campaign, "<td>realtime</td><td>socketcan:vcan0</td>")
        slew = self.page("slew")
        self.assertHas(slew, '<ul class="notes"><li>controller killed (SIGKILL) at 1.000 s</li>'
                             "<li>&lt;b&gt;raw&lt;/b&gt;</li></ul>")
        self.assertHasNot(self.page("crashed"), 'class="notes"')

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

    def test_a_finished_campaign_says_nothing_of_progress(self):
        self.assertHasNot(self.page(), "campaign-progress")


class UnfinishedCampaignTest(PageChecks):
    def test_the_cases_not_run_yet_are_said(self):
        with tempfile.TemporaryDirectory(prefix="zenith-report-progress-") as tmp:
            self.results = make_results(tmp)
            summary = json.loads((self.results / "summary.json").read_text())
            left = [f"later-{k}" for k in range(12)]
            summary.update({"complete": False, "cases_not_run": left})
            (self.results / "summary.json").write_text(json.dumps(summary))
            run = run_tool(self.results, "--case", "crashed")
            self.assertEqual(run.returncode, 0, run.stderr)
            self.assertHas(self.page(), '<p class="missing campaign-progress">the campaign is not '
                                        "complete (summary.json &quot;complete&quot;: false): 12 "
                                        "not run yet (later-0, later-1, later-2, later-3, "
                                        "later-4, later-5, later-6, later-7, later-8, later-9 "
                                        "and 2 more)</p>")


if __name__ == "__main__":
    unittest.main()
