"""One case's evidence: loads its folder and draws what the files present allow.

Every figure the page shows is the bench's (summary.json); the plots draw the per-sample files
(telemetry.csv, truth.csv, os_floor.json) as the bench wrote them, and compute no metric.
"""
import pathlib
import traceback
from dataclasses import dataclass, field

import numpy as np

from . import analysis, case_timing, loaders, plots
from .loaders import why_not
from .plots import Plot

TELEMETRY_COLUMNS = ("t_s", "cmd_x", "cmd_y", "cmd_z", "error_norm_deg", "faults") + \
    case_timing.TELEMETRY_COLUMNS
TRUTH_COLUMNS = ("t_s", "x", "y", "z", "az_deg", "el_deg", "site_az_deg", "site_el_deg",
                 "target_az_deg", "target_el_deg", "pointing_error_deg", "active_faults")
SITE_COLUMNS = ("t_s", "site_az_deg", "site_el_deg")  # the true boresight on the sky
TARGET_COLUMNS = ("t_s", "target_az_deg", "target_el_deg")  # the bench's own target
TEXT_FILES = ("plant.yaml", "acu.yaml", "plant.stderr", "controller.stderr")


@dataclass
class CaseData:
    folder: pathlib.Path
    folder_exists: bool
    sources: list = field(default_factory=list)
    plots: list = field(default_factory=list)
    facts: list = field(default_factory=list)  # (label, text) lines about the data
    texts: dict = field(default_factory=dict)  # small artifacts by name (None if missing)
    internal_errors: int = 0
    os_floor: loaders.OsFloor = None


def build(folder, case):
    """Loads `folder` and renders the case's four plots (or says why one is not drawn);
    `case` (loaders.Case) gives the bench's figures the timing plot marks."""
    folder = pathlib.Path(folder)
    data = CaseData(folder, folder.is_dir())
    tel = loaders.read_csv(folder / "telemetry.csv", TELEMETRY_COLUMNS,
                           blank_is_nan=case_timing.BLANK_MEANS_NONE)
    truth = loaders.read_csv(folder / "truth.csv", TRUTH_COLUMNS)
    data.os_floor = floor = loaders.read_os_floor(folder / "os_floor.json")
    data.sources = [tel.source, truth.source, floor.source]
    data.texts = {name: loaders.read_text(folder / name) for name in TEXT_FILES}
    faults = fault_masks(tel, truth, data)
    for title, make in (("Pointing error", lambda: pointing_plot(tel, truth, faults)),
                        ("Target and truth on the sky", lambda: sky_plot(truth, faults)),
                        ("Azimuth and elevation, mount frame",
                         lambda: tracks_plot(tel, truth, faults)),
                        ("Timing", lambda: case_timing.timing_plot(tel, floor, case))):
        data.plots.append(_guarded(title, make, data))
    return data


def _guarded(title, make, data):
    # A bug in one plot must not cost the other plots or the page.
    try:
        return make()
    except Exception as e:  # noqa: BLE001
        data.internal_errors += 1
        loaders.warn(f"{data.folder}: internal error in plot {title!r}:\n"
                     f"{traceback.format_exc()}")
        return Plot(title, "", note=f"internal error while plotting: {e!r}")


def fault_masks(tel, truth, data):
    """Fault intervals for shading, by source, and listed as facts."""
    faults = {}
    for key, table, column in (("truth", truth, "active_faults"), ("telemetry", tel, "faults")):
        if why_not(table, ("t_s", column)):
            continue
        mask = table[column] != 0
        faults[key] = (table["t_s"], mask)
        spans = analysis.runs(table["t_s"], mask)
        text = ", ".join(f"{a:.2f}–{b:.2f} s" for a, b in spans[:8])
        more = f" and {len(spans) - 8} more" if len(spans) > 8 else ""
        data.facts.append((f"{table.source.path.name} {column} ≠ 0",
                           (text + more) if spans else "never"))
    return faults


POINTING_CAPTION = (
    "Pointing error (the verdict's figure, blue): the great-circle angle between the true "
    "boresight on the sky (truth.csv site_x/y/z) and the bench's own target (computed from "
    "the test case, independent of the controller), as the bench wrote it in truth.csv "
    "pointing_error_deg at every truth sample; no line where the bench has no target (before "
    "the trajectory starts). Diagnostic: the controller's own error, its estimated boresight "
    "against its command (telemetry error_norm_deg), as the controller reported it: small "
    "while the pointing error is large means the controller points well at the wrong place. "
    "The figures (RMS, max over each criterion's window) are summary.json's, in the tables "
    "above. Log scale. Shaded: fault intervals.")


def pointing_plot(tel, truth, faults):
    plot = Plot("Pointing error", POINTING_CAPTION)
    reason = why_not(truth, ("t_s", "pointing_error_deg"))
    if reason:
        if truth.source.ok and len(truth):
            reason += (" (an older results folder): the pointing error is the bench's own "
                       "figure, against its own target, and is not recomputed here")
        plot.note = reason
        return plot
    error = truth["pointing_error_deg"]
    targeted = np.isfinite(error).any()
    notes = []
    if not targeted:
        notes.append("truth.csv pointing_error_deg is nan throughout: the bench had no target")
    own = None
    own_reason = why_not(tel, ("t_s", "error_norm_deg"))
    if own_reason:
        notes.append(f"no controller error: {own_reason}")
    else:
        own = (tel["t_s"], tel["error_norm_deg"])
    plot.note = "; ".join(notes)
    if not targeted and own is None:
        return plot
    plot.png = plots.pointing_figure((truth["t_s"], error), own, faults)
    return plot


SKY_CAPTION = (
    "The bench's own target (truth.csv target_az_deg/target_el_deg, dashed) and the true "
    "boresight on the sky (truth.csv site_az_deg/site_el_deg), site frame. Left: the sky, "
    "north at the top and east to the right (azimuth clockwise from north), the radius the "
    "zenith angle "
    "(90° − elevation: the zenith at the centre, the horizon at the outer circle); the markers "
    "show where each starts. Right: azimuth and elevation against time. No target line where "
    "the bench has no target (before the trajectory starts). Azimuth is cut where it crosses "
    "the edge of its range (no line across the plot) and, against time, not drawn within "
    f"{analysis.ZENITH_MASK_DEG}° of zenith, where it is undefined. Shaded: fault intervals.")


def sky_plot(truth, faults):
    plot = Plot("Target and truth on the sky", SKY_CAPTION)
    reason = why_not(truth, SITE_COLUMNS)
    if reason:
        if truth.source.ok and len(truth):
            reason += " (an older results folder: no boresight on the sky)"
        plot.note = reason
        return plot
    true = (truth["t_s"], truth["site_az_deg"], truth["site_el_deg"])
    target_reason = why_not(truth, TARGET_COLUMNS)
    target = None
    if not target_reason:
        target = (truth["t_s"], truth["target_az_deg"], truth["target_el_deg"])
        if analysis.first_finite(target[1], target[2]) is None:
            target_reason = ("truth.csv target_az_deg/target_el_deg are nan throughout: the "
                             "bench had no target")
            target = None
    if target_reason:
        plot.note = f"no target drawn: {target_reason}"
    plot.png = plots.sky_figure(target, true, faults)
    return plot


def tracks_plot(tel, truth, faults):
    plot = Plot("Azimuth and elevation, mount frame",
                "Commanded (telemetry cmd_x/y/z) and true (truth.csv x, y, z) pointing in the "
                "mount frame: azimuth counter-clockwise from the mount's +x, as truth.csv "
                "az_deg. (telemetry commanded_az/el_deg are in the site frame and not "
                "comparable; the site frame is the sky plot's.) "
                f"Azimuth is unwrapped and not drawn within {analysis.ZENITH_MASK_DEG}° of "
                "zenith, where it is undefined.")
    cmd_reason = why_not(tel, ("t_s", "cmd_x", "cmd_y", "cmd_z"))
    true_reason = why_not(truth, ("t_s", "az_deg", "el_deg")) and \
        why_not(truth, ("t_s", "x", "y", "z"))
    if cmd_reason and true_reason:
        plot.note = f"{cmd_reason}; {true_reason}"
        return plot
    cmd = None if cmd_reason else _track(tel["t_s"], *analysis.az_el_deg(
        tel["cmd_x"], tel["cmd_y"], tel["cmd_z"]))
    if true_reason:
        true = None
    elif truth.has("az_deg", "el_deg"):
        true = _track(truth["t_s"], truth["az_deg"], truth["el_deg"])
    else:
        true = _track(truth["t_s"], *analysis.az_el_deg(truth["x"], truth["y"], truth["z"]))
    if cmd is not None and true is not None:
        true = (true[0], _align_turns(true, cmd), true[2])
    plot.note = "; ".join(r for r in (cmd_reason, true_reason) if r)
    plot.png = plots.tracks_figure(cmd, true, faults)
    return plot


def _track(t_s, az, el):
    return t_s, analysis.unwrap_deg(analysis.mask_zenith(az, el)), el


def _align_turns(true, cmd):
    """The true azimuth shifted by whole turns to overlay the commanded one."""
    t_true, az_true, _ = true
    t_cmd, az_cmd, _ = cmd
    at_cmd = np.interp(t_cmd, t_true, az_true) if len(t_true) else np.array([])
    gap = at_cmd - az_cmd
    gap = gap[np.isfinite(gap)]
    if len(gap) == 0:
        return az_true
    return az_true - 360.0 * np.round(np.median(gap) / 360.0)
