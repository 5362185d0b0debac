"""A replay folder (`zenith-bench replay LOG --out DIR`): the recorded and the replayed
controller output, cut into cycles as bench/replay/cycles.cpp does and paired cycle by cycle as
compare.cpp pairs them, for the plots of the page. The comparison's figures and verdict are the
bench's (summary.json "comparison"): nothing here judges a cycle.

DIR/summary.json holds {"replay": {"log", "frames", "plant_frames_sent", "sdo_answered",
"sdo_unanswered", "malformed_lines", "comparison": {...}}} (compare_report.cpp's to_json); the
recorded log is at "log", the replayed bus in DIR/replay.log.
"""
import pathlib
import traceback
from dataclasses import dataclass, field

import numpy as np

from . import loaders, plots
from .plots import Plot

SYNC_ID = 0x080
DRIVE_IDS = (0x201, 0x202, 0x203)  # RPDO1 (controlword u16, target i32, LE) of drives 1..3
WANTED_IDS = ("080", "201", "202", "203")
TEXT_FILES = ("controller.stderr",)
# The bench's defaults (docs/bench.md), for a summary that does not give its tolerances.
DEFAULT_TOLERANCES = {"target_pu": 1, "controlword_mask": 0xFFFF, "sync_ns": 50_000,
                      "cycles": 1}
KNOWN_KEYS = {"log", "comparison"}


# ---- the controller's cycles (bench/replay/cycles.cpp) -------------------------------------

@dataclass
class Cycles:
    """Per SYNC, each drive's first RPDO1 before the next SYNC: what the drives latch."""

    sync_ns: np.ndarray  # log time of each cycle's SYNC (int64)
    target: list  # per drive: float array, NaN where the drive got no RPDO1 that cycle
    controlword: list  # per drive: int64 array, -1 where none
    refused: int = 0  # SYNC / RPDO1 frames their codec refuses (length, SYNC counter, RTR)
    before_first_sync: int = 0  # good RPDO1s before the first SYNC: in no cycle
    repeated: int = 0  # further RPDO1s to a drive within one cycle: only the first counts

    @property
    def n(self):
        return len(self.sync_ns)

    def seconds_since_sync0(self):
        return (self.sync_ns - self.sync_ns[0]) / 1e9 if self.n else np.array([])


def controller_cycles(frames):
    """Cycles of a CanFrames (SYNC and drive RPDO1 only, in file order)."""
    can_id, rtr, length, data = frames.can_id, frames.rtr, frames.length, frames.data
    counter = data[:, 0].astype(np.int64)
    sync = can_id == SYNC_ID
    # A SYNC has no data or a counter 1..240; a refused one starts no cycle (the drives
    # ignore it too). An RPDO1 is exactly 6 bytes.
    good_sync = sync & ~rtr & ((length == 0) | ((length == 1) & (counter >= 1) &
                                                (counter <= 240)))
    rpdo = np.isin(can_id, DRIVE_IDS)
    good_rpdo = rpdo & ~rtr & (length == 6)
    cycle = np.cumsum(good_sync) - 1
    sync_ns = frames.t_ns[good_sync]
    n = len(sync_ns)
    out = Cycles(sync_ns, [], [],
                 refused=int((sync & ~good_sync).sum() + (rpdo & ~good_rpdo).sum()),
                 before_first_sync=int((good_rpdo & (cycle < 0)).sum()))
    wide = data.astype(np.int64)
    for can in DRIVE_IDS:
        rows = np.flatnonzero(good_rpdo & (can_id == can) & (cycle >= 0))
        ks, first = np.unique(cycle[rows], return_index=True)
        out.repeated += len(rows) - len(ks)
        rows = rows[first]
        target = wide[rows, 2] | wide[rows, 3] << 8 | wide[rows, 4] << 16 | wide[rows, 5] << 24
        target = np.where(target >= 2 ** 31, target - 2 ** 32, target)
        t = np.full(n, np.nan)
        t[ks] = target
        cw = np.full(n, -1, dtype=np.int64)
        cw[ks] = wide[rows, 0] | wide[rows, 1] << 8
        out.target.append(t)
        out.controlword.append(cw)
    return out


# ---- the two sides paired cycle by cycle (bench/replay/compare.cpp), for the plots ----------

@dataclass
class Signal:
    name: str  # "sync.time_ns", "driveN.target_pu", "driveN.controlword"
    tolerance: float  # time: ns; target: pu; controlword: 0 (under mask): the band drawn
    recorded: np.ndarray  # per paired cycle, NaN where missing
    replayed: np.ndarray
    diff: np.ndarray  # replayed − recorded (signed), NaN unless both present
    missing: np.ndarray  # bool: present on one side only (not the last cycle)
    mask: int = 0xFFFF
    bench: dict = field(default_factory=dict)  # the comparison's entry of this signal


@dataclass
class Paired:
    compared: int
    signals: list  # Signal, in the bench's order

    def signal(self, name):
        return next((s for s in self.signals if s.name == name), None)


def tolerances_of(comparison):
    """The tolerances the bench compared with: {signal name: (tolerance, mask)}, and the
    comparison's signal entries by name."""
    tol = dict(DEFAULT_TOLERANCES)
    given = comparison.get("tolerances") if isinstance(comparison, dict) else None
    if isinstance(given, dict):
        tol.update({k: v for k, v in given.items() if loaders.is_number(v)})
    by_signal = {}
    listed = comparison.get("signals") if isinstance(comparison, dict) else None
    for s in listed if isinstance(listed, list) else []:
        if isinstance(s, dict) and isinstance(s.get("signal"), str):
            by_signal[s["signal"]] = s
    out = {"sync.time_ns": (tol["sync_ns"], 0xFFFF)}
    for d in range(1, 4):
        target = tol.get(f"drive{d}.target_pu", tol["target_pu"])
        mask = tol.get(f"drive{d}.controlword_mask", tol["controlword_mask"])
        out[f"drive{d}.target_pu"] = (target, 0xFFFF)
        out[f"drive{d}.controlword"] = (0, mask)
    for name, s in by_signal.items():  # the signal's own bound is the one it was compared with
        old_tol, old_mask = out.get(name, (0, 0xFFFF))
        out[name] = (s["tolerance"] if loaders.is_number(s.get("tolerance")) else old_tol,
                     int(s["mask"]) if loaders.is_number(s.get("mask")) else old_mask)
    return out, by_signal


def pair(rec, rep, tolerances, bench_signals):
    """Cycle k of each side from its first SYNC, as compare.cpp pairs them."""
    n = min(rec.n, rep.n)
    last = np.arange(n) == n - 1  # the open last cycle: an output there may not have come yet
    signals = []

    def add(name, r, p):
        tol, mask = tolerances[name]
        has_r, has_p = np.isfinite(r), np.isfinite(p)
        missing = (has_r != has_p) & ~last
        diff = np.where(has_r & has_p, p - r, np.nan)
        signals.append(Signal(name, float(tol), r, p, diff, missing, int(mask),
                              bench_signals.get(name, {})))

    add("sync.time_ns", (rec.sync_ns[:n] - rec.sync_ns[0]).astype(float) if n else np.array([]),
        (rep.sync_ns[:n] - rep.sync_ns[0]).astype(float) if n else np.array([]))
    for d in range(3):
        add(f"drive{d + 1}.target_pu", rec.target[d][:n], rep.target[d][:n])
        mask = tolerances[f"drive{d + 1}.controlword"][1]
        r, p = (np.where(c[:n] >= 0, c[:n] & mask, -1).astype(float) for c in
                (rec.controlword[d], rep.controlword[d]))
        add(f"drive{d + 1}.controlword", np.where(r >= 0, r, np.nan),
            np.where(p >= 0, p, np.nan))
    return Paired(n, signals)


# ---- the page's data --------------------------------------------------------------------------

@dataclass
class ReplayData:
    results_dir: pathlib.Path
    replay: dict
    comparison: dict  # {} when the summary has none
    log_path: pathlib.Path = None  # the recorded log as found (or as given, when not found)
    log_note: str = ""  # how the "log" path was resolved
    sources: list = field(default_factory=list)
    facts: list = field(default_factory=list)  # (label, text, problem?)
    plots: list = field(default_factory=list)
    texts: dict = field(default_factory=dict)
    internal_errors: int = 0
    recorded: Cycles = None
    replayed: Cycles = None
    paired: Paired = None

    @property
    def first_divergence(self):
        fd = self.comparison.get("first_divergence")
        return fd if isinstance(fd, dict) else None

    def since_sync0_s(self, cycle):
        """Cycle `cycle`'s SYNC after the recorded SYNC 0 (the replayed one beyond the log)."""
        for side in (self.recorded, self.replayed):
            if side is not None and loaders.is_number(cycle) and 0 <= cycle < side.n:
                return (side.sync_ns[int(cycle)] - side.sync_ns[0]) / 1e9
        return None


def resolve_log(results_dir, given):
    """The recorded log: "log" as given (relative: to the current directory), else relative to
    RESULTS_DIR."""
    path = pathlib.Path(given)
    if path.is_absolute() or path.exists():
        return path, ""
    beside = pathlib.Path(results_dir) / path
    if beside.exists():
        return beside, f"relative to {results_dir}"
    return path, ""


def build(results_dir, replay):
    results_dir = pathlib.Path(results_dir)
    comparison = replay.get("comparison")
    data = ReplayData(results_dir, replay, comparison if isinstance(comparison, dict) else {})
    if not isinstance(comparison, dict):
        data.facts.append(("comparison", 'summary.json has no "comparison" object: no verdict '
                           "and no first divergence; the plots' bands are the bench's default "
                           "tolerances", True))
    data.texts = {name: loaders.read_text(results_dir / name) for name in TEXT_FILES}
    given = replay.get("log")
    if isinstance(given, str) and given:
        data.log_path, data.log_note = resolve_log(results_dir, given)
        recorded = loaders.read_can_frames(data.log_path, WANTED_IDS)
    else:
        recorded = loaders.CanFrames(loaders.Source(pathlib.Path("(recorded log)")))
        recorded.source.fail("missing", 'summary.json gives no "log" path')
    replayed = loaders.read_can_frames(results_dir / "replay.log", WANTED_IDS)
    data.sources = [("recorded log", recorded.source), ("replayed bus", replayed.source)]
    missing = [f"{label} {s.path} {s.detail}" for label, s in data.sources if not s.ok]
    if missing:
        note = "; ".join(missing)
        data.plots = [Plot(t, "", note=note) for t in plot_titles()]
        return data
    data.recorded, data.replayed = controller_cycles(recorded), controller_cycles(replayed)
    tolerances, bench_signals = tolerances_of(data.comparison)
    data.paired = pair(data.recorded, data.replayed, tolerances, bench_signals)
    for d in range(3):
        data.plots.append(_guarded(plot_titles()[d], lambda d=d: drive_plot(data, d), data))
    data.plots.append(_guarded(plot_titles()[3], lambda: sync_plot(data), data))
    return data


def plot_titles():
    return [f"Drive {d} target ({DRIVE_IDS[d - 1]:03X})" for d in range(1, 4)] + \
        ["SYNC timing"]


def _guarded(title, make, data):
    try:
        return make()
    except Exception as e:  # noqa: BLE001 (a plot's bug must not cost the page)
        data.internal_errors += 1
        loaders.warn(f"{data.results_dir}: internal error in plot {title!r}:\n"
                     f"{traceback.format_exc()}")
        return Plot(title, "", note=f"internal error while plotting: {e!r}")


# ---- plots ------------------------------------------------------------------------------------

def _marker(data):
    """(time after recorded SYNC 0 in s, cycle, signal) of summary.json's first divergence, or
    None."""
    fd = data.first_divergence
    if not (fd and loaders.is_number(fd.get("cycle"))):
        return None
    cycle, signal = int(fd["cycle"]), str(fd.get("signal", ""))
    t = data.since_sync0_s(cycle)
    return (t, cycle, signal) if t is not None else (None, cycle, signal)


def drive_plot(data, d):
    name = f"drive{d + 1}.target_pu"
    can = f"{DRIVE_IDS[d]:03X}"
    plot = Plot(plot_titles()[d],
                f"Top: the target position (pu) of drive {d + 1} (RPDO1 {can}: the first in each "
                "cycle, as the drive latches it), recorded and replayed, each against its own "
                "cycle k's SYNC time after its SYNC 0. Bottom: replayed − recorded per cycle, "
                "against the recorded time; shaded: the tolerance; grey crosses: an output on "
                "one side only. Dotted line: summary.json's first divergence; the figures in "
                "the title are its comparison's.")
    rec, rep = data.recorded, data.replayed
    if not (np.isfinite(rec.target[d]).any() or np.isfinite(rep.target[d]).any()):
        plot.note = f"no RPDO1 {can} in a cycle of either log"
        return plot
    s = data.paired.signal(name)
    plot.caption += f" {plots.bench_figures(s, lambda v: f'{v:g} pu')}."
    plot.png = plots.replay_drive_figure(
        d + 1, can, (rec.seconds_since_sync0(), rec.target[d]),
        (rep.seconds_since_sync0(), rep.target[d]), rec.seconds_since_sync0()[:len(s.diff)], s,
        _marker(data))
    return plot


def sync_plot(data):
    plot = Plot(plot_titles()[3],
                "Replayed SYNC k − SYNC 0 minus recorded SYNC k − SYNC 0 (µs), against the cycle "
                "k: the replay's SYNC timing, cumulative, against the log's. Shaded: the "
                "tolerance. Dotted line: summary.json's first divergence; the figures in the "
                "title are its comparison's.")
    s = data.paired.signal("sync.time_ns")
    if data.paired.compared < 1:
        plot.note = "no SYNC (080) on one side or both"
        return plot
    plot.caption += f" {plots.bench_figures(s, lambda v: f'{v / 1e3:.1f} µs')}."
    plot.png = plots.replay_sync_figure(s, _marker(data))
    return plot
