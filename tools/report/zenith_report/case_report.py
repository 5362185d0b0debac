"""One case's evidence: loads its folder and draws what the files present allow."""
import pathlib
import traceback
from dataclasses import dataclass, field

import numpy as np

from . import analysis, loaders, plots

TELEMETRY_COLUMNS = ("t_s", "state", "cmd_x", "cmd_y", "cmd_z", "est_x", "est_y", "est_z",
                     "est_valid", "faults", "compute_ns", "input_wait_ns")
TRUTH_COLUMNS = ("t_s", "x", "y", "z", "az_deg", "el_deg", "active_faults")
TEXT_FILES = ("plant.yaml", "acu.yaml", "plant.stderr", "controller.stderr")
BUS_IDS = (analysis.SYNC_ID,) + analysis.TARGET_IDS


@dataclass
class Plot:
    title: str
    caption: str
    png: bytes = None
    note: str = ""  # why it is not drawn


@dataclass
class CaseData:
    folder: pathlib.Path
    folder_exists: bool
    sources: list = field(default_factory=list)
    plots: list = field(default_factory=list)
    facts: list = field(default_factory=list)  # (label, text) lines about the data
    texts: dict = field(default_factory=dict)  # small artifacts by name (None if missing)
    internal_errors: int = 0


def build(folder, time_mode=None):
    """Loads `folder` and renders the case's three plots (or says why one is not drawn)."""
    folder = pathlib.Path(folder)
    data = CaseData(folder, folder.is_dir())
    tel = loaders.read_csv(folder / "telemetry.csv", TELEMETRY_COLUMNS)
    truth = loaders.read_csv(folder / "truth.csv", TRUTH_COLUMNS)
    bus_source, bus = loaders.read_bus_log(folder / "bus.log", BUS_IDS)
    data.sources = [tel.source, truth.source, bus_source]
    data.texts = {name: loaders.read_text(folder / name) for name in TEXT_FILES}
    faults = fault_masks(tel, truth, data)
    mode = time_mode if time_mode in ("virtual", "realtime") else None
    for title, make in (("Pointing error", lambda: pointing_plot(tel, truth, faults, mode, data)),
                        ("Azimuth and elevation", lambda: tracks_plot(tel, truth, faults)),
                        ("Timing", lambda: timing_plot(tel, bus_source, bus))):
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


def missing_columns(table, names):
    return [n for n in names if n not in table.columns]


def why_not(table, names):
    """Why `table` cannot give `names`: the file's problem or the absent columns; '' if it can."""
    if not table.source.ok:
        return f"{table.source.path.name} {table.source.detail}"
    if len(table) == 0:
        return f"{table.source.path.name} has no data rows"
    absent = missing_columns(table, names)
    return f"{table.source.path.name} has no column {', '.join(absent)}" if absent else ""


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


def pointing_plot(tel, truth, faults, mode, data):
    plot = Plot("Pointing error",
                "Angle between the true boresight (truth.csv x, y, z) and the commanded one "
                "(telemetry cmd_x/y/z) while holding or tracking, and between the estimated and "
                "the true boresight where est_valid. Shaded: fault intervals.")
    reason = why_not(tel, ("t_s", "state", "cmd_x", "cmd_y", "cmd_z")) or \
        why_not(truth, ("t_s", "x", "y", "z"))
    if reason:
        plot.note = reason
        return plot
    p = analysis.pointing(tel, truth, mode)
    judged = np.isfinite(p.pointing_deg)
    data.facts.append(("truth matching", f"{p.matching.matched.sum()} of {len(tel)} telemetry "
                                         f"samples matched ({p.matching.mode})"))
    data.facts.append(("pointing samples", f"{judged.sum()} holding/tracking"
                       + (f", max {np.nanmax(p.pointing_deg):.4g}°, "
                          f"RMS {np.sqrt(np.nanmean(p.pointing_deg ** 2)):.4g}°"
                          if judged.any() else "")))
    if not judged.any() and not np.isfinite(p.estimation_deg).any():
        plot.note = (f"no telemetry sample holding/tracking or with a valid estimate has a "
                     f"truth sample (matched {p.matching.mode})")
        return plot
    plot.png = plots.pointing_figure(p, faults)
    return plot


def tracks_plot(tel, truth, faults):
    plot = Plot("Azimuth and elevation",
                "Commanded (telemetry cmd_x/y/z) and true (truth.csv) pointing in the mount "
                "frame: azimuth counter-clockwise from the mount's +x, as truth.csv az_deg. "
                "(telemetry commanded_az/el_deg are in the site frame and not comparable.) "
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


def timing_plot(tel, bus_source, bus):
    plot = Plot("Timing",
                "SYNC period deviation from 10 ms (intervals between successive 080 frames in "
                "bus.log); drive-target latency (from each SYNC to each 201/202/203 frame before "
                "the next SYNC); controller compute time and input wait (telemetry). Log counts.")
    bus_missing = None if bus_source.ok else f"bus.log {bus_source.detail}"
    sync = bus[analysis.SYNC_ID]
    latency = [(f"{i} (drive {i[-1]})", analysis.target_latency_us(sync, bus[i]))
               for i in analysis.TARGET_IDS]
    panels = [
        ("SYNC period − 10 ms", "deviation (µs)",
         [("SYNC", analysis.sync_deviation_us(sync))],
         bus_missing or "fewer than two SYNC (080) frames in bus.log"),
        ("Drive target after SYNC", "latency (µs)", latency,
         bus_missing or "no 201/202/203 frame after a SYNC in bus.log"),
        _telemetry_panel(tel, "compute_ns", "Controller compute time", "compute (µs)"),
        _telemetry_panel(tel, "input_wait_ns", "Input wait (SYNC to last drive TPDO)",
                         "wait (µs)"),
    ]
    if not any(len(v) for _, _, series, _ in panels for _, v in series):
        plot.note = "; ".join(dict.fromkeys(missing for *_, missing in panels))
        return plot
    plot.png = plots.timing_figure(panels)
    return plot


def _telemetry_panel(tel, column, title, xlabel):
    reason = why_not(tel, (column,))
    values = [] if reason else tel[column] / 1e3
    return title, xlabel, [(column, values)], reason
