#!/usr/bin/env python3
"""The bench judges pointing on the sky, against its own target (zenith-bench end to end):

- a controller told a mount heading of 20 deg that the mount does not have, and one told of a
  0.2 deg levelling error the mount does not have, both fail leo-pass-overhead on
  pointing_error_rms_deg, with the error the geometry predicts (a rotation of the sky by the
  misalignment) to within 5 %;
- ephemeris-pass's pointing error, recomputed from truth.csv's site columns against the case's
  own table by tools/recompute-pointing (no bench code), matches the bench's figure to 1 %.

Usage: oracle_judge_test.py ZENITH_BENCH SOURCE_DIR WORK_DIR
"""
import json
import math
import os
import shutil
import subprocess
import sys
import unittest

BENCH, SOURCE, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
CATALOGUE = os.path.join(SOURCE, "test_cases")


def run_case(name, case_text, extra_files=()):
    folder = os.path.join(WORK, name)
    shutil.rmtree(folder, ignore_errors=True)
    os.makedirs(folder)
    path = os.path.join(folder, f"{name}.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(case_text)
    for extra in extra_files:
        shutil.copy(extra, folder)
    out = os.path.join(folder, "out")
    proc = subprocess.run([BENCH, "run", path, "--out", out, "--no-report"],
                          capture_output=True, text=True, timeout=900)
    with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    result = summary["cases"][0]
    return proc, result, os.path.join(out, result["name"])


def catalogue_case(name):
    with open(os.path.join(CATALOGUE, f"{name}.yaml"), encoding="utf-8") as f:
        return f.read()


def truth_rows(folder, window):
    with open(os.path.join(folder, "truth.csv"), encoding="utf-8") as f:
        header = f.readline().strip().split(",")
        col = {n: i for i, n in enumerate(header)}
        for line in f:
            v = line.strip().split(",")
            t = float(v[col["t_s"]])
            if window[0] <= t < window[1]:
                yield {n: float(v[i]) for n, i in col.items() if v[i] != ""}


def enu(az_deg, el_deg):
    az, el = math.radians(az_deg), math.radians(el_deg)
    return (math.cos(el) * math.sin(az), math.cos(el) * math.cos(az), math.sin(el))


def criterion(result, metric):
    return next(c for c in result["criteria"] if c["metric"] == metric)


class MisalignedControllerFailsOnTheSky(unittest.TestCase):
    WINDOW = (20.0, 60.0)  # the catalogue case's pointing window

    def misaligned(self, name, alignment, predicted_deg):
        text = catalogue_case("leo-pass-overhead").replace(
            "name: leo-pass-overhead", f"name: {name}")
        text += f"controller:\n  config:\n    control: {{alignment: {alignment}}}\n"
        proc, result, folder = run_case(name, text)
        self.assertEqual(proc.returncode, 1, proc.stdout + proc.stderr)
        self.assertEqual(result["verdict"], "fail")
        rms = criterion(result, "pointing_error_rms_deg")
        self.assertFalse(rms["passed"])
        # The geometry's prediction at each truth sample: the target moved by the rotation the
        # controller wrongly assumes; the servo's own error (hundredths of a degree) is small.
        squares = [predicted_deg(enu(r["target_az_deg"], r["target_el_deg"])) ** 2
                   for r in truth_rows(folder, self.WINDOW)]
        predicted_rms = math.sqrt(sum(squares) / len(squares))
        self.assertGreater(predicted_rms, 0.1)
        self.assertAlmostEqual(rms["value"] / predicted_rms, 1.0, delta=0.05,
                               msg=f"bench {rms['value']:.4f} deg, predicted {predicted_rms:.4f}")

    def test_a_heading_of_20_deg_the_mount_does_not_have(self):
        # Rotating a direction by 20 deg about the vertical moves it by 2 asin(cos el sin 10°).
        self.misaligned("heading-20", "{heading_deg: 20}",
                        lambda v: math.degrees(2 * math.asin(math.hypot(v[0], v[1])
                                                             * math.sin(math.radians(10)))))

    def test_a_levelling_error_of_0_2_deg_the_mount_does_not_have(self):
        # A rotation by 0.2 deg about the mount's x axis (north, heading 0) moves a direction by
        # 2 asin(|v x north| sin 0.1°).
        self.misaligned("tilt-0-2", "{tilt_about_x_deg: 0.2}",
                        lambda v: math.degrees(2 * math.asin(math.hypot(v[0], v[2])
                                                             * math.sin(math.radians(0.1)))))


class PointingRecomputedFromTheEvidence(unittest.TestCase):
    def test_ephemeris_pass_matches_an_independent_recomputation(self):
        table = os.path.join(CATALOGUE, "ephemeris-pass.csv")
        proc, result, folder = run_case("ephemeris-pass", catalogue_case("ephemeris-pass"),
                                        [table])
        rms = criterion(result, "pointing_error_rms_deg")
        window = (80.0, 398.0)
        again = subprocess.run(
            [os.path.join(SOURCE, "tools", "recompute-pointing"),
             os.path.join(folder, "truth.csv"), table, "--from", str(window[0]), "--to",
             str(window[1]), "--json"], capture_output=True, text=True, check=True)
        independent = json.loads(again.stdout)
        self.assertGreater(independent["samples"], 1000)
        self.assertAlmostEqual(independent["rms_deg"] / rms["value"], 1.0, delta=0.01,
                               msg=f"bench {rms['value']:.6f}, recomputed {independent}")


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0], "-v"])
