"""The case plots, each rendered to PNG bytes (Agg, no display)."""
import io
from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

from . import analysis  # noqa: E402
from .loaders import is_number  # noqa: E402

DPI = 100
LOG_FLOOR_DEG = 1e-6  # errors below this (or exactly 0) are drawn at it on the log axis
# Injected faults shade the full height, latched ones are hatched, so overlaps stay readable.
FAULT_STYLES = {
    "truth": dict(facecolor="tab:red", alpha=0.15, linewidth=0,
                  label="fault injected (truth active_faults ≠ 0)"),
    "telemetry": dict(facecolor="none", edgecolor="tab:purple", hatch="//", alpha=0.5,
                      linewidth=0, label="fault latched (telemetry faults ≠ 0)"),
}


@dataclass
class Plot:
    """A plot of a page: its PNG, or the note saying why it is not drawn."""

    title: str
    caption: str
    png: bytes = None
    note: str = ""  # why it is not drawn


def png(fig):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=DPI)
    return buffer.getvalue()


def shade_faults(ax, faults):
    """Shades each fault source's intervals; `faults` maps a FAULT_STYLES key to (t_s, mask)."""
    limits = ax.get_ylim()  # the shading spans the axes, it must not rescale them
    for key, (t_s, mask) in faults.items():
        if mask.any():
            # One artist for any number of intervals, unlike one axvspan each.
            ax.fill_between(t_s, 0, 1, where=mask, step="post",
                            transform=ax.get_xaxis_transform(), **FAULT_STYLES[key])
    ax.set_ylim(limits)


def at_least(ax, span):
    """Widens the y-axis to `span` around its centre: a constant track must not magnify rounding
    noise into a full-height wiggle with an offset label."""
    low, high = ax.get_ylim()
    if high - low < span:
        centre = (low + high) / 2
        ax.set_ylim(centre - span / 2, centre + span / 2)
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")


def no_data(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")
    ax.set_xticks([])
    ax.set_yticks([])


def pointing_figure(bench, own, faults):
    """The bench's pointing error against time, the controller's own error beneath, log scale.

    `bench`: (t_s, degrees) from truth.csv pointing_error_deg (NaN: no target); `own`:
    (t_s, degrees) from telemetry error_norm_deg, or None.
    """
    fig = Figure(figsize=(10, 4.5), layout="constrained")
    ax = fig.add_subplot()
    t_s, error = bench
    # The pointing error first in the legend and on top; the diagnostic underneath.
    curves = [(t_s, error, "pointing error: true boresight on the sky vs the bench's target "
                           "(truth.csv pointing_error_deg)",
               dict(color="tab:blue", linewidth=1.4, zorder=3))]
    if own is not None:
        curves.append((own[0], own[1], "diagnostic: the controller's own error, its estimate "
                                       "vs its command (telemetry error_norm_deg)",
                       dict(color="tab:orange", linewidth=0.7, alpha=0.7, zorder=2)))
    for t, values, label, style in curves:
        if np.isfinite(values).any():
            ax.plot(t, np.maximum(values, LOG_FLOOR_DEG), label=label, **style)
    ax.set_yscale("log")
    shade_faults(ax, faults)
    ax.set_title("Pointing error against the bench's target; the controller's own error")
    ax.set_xlabel("time t_s (s)")
    ax.set_ylabel("angle (deg, log scale)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper right", fontsize="small")
    return png(fig)


def tracks_figure(cmd, true, faults):
    """Commanded and true azimuth/elevation, stacked; `cmd` and `true` are (t_s, az, el) or None.

    Azimuths arrive unwrapped and aligned (see case_report), so the axis may leave [0, 360).
    """
    fig = Figure(figsize=(10, 6), layout="constrained")
    ax_az, ax_el = fig.subplots(2, 1, sharex=True)
    for series, label, style in ((true, "true (plant truth)", dict(color="tab:green",
                                                                    linewidth=1.4)),
                                 (cmd, "commanded (telemetry cmd_x/y/z)",
                                  dict(color="black", linewidth=1.0, linestyle="--"))):
        if series is None:
            continue
        t_s, az, el = series
        ax_az.plot(t_s, az, label=label, **style)
        ax_el.plot(t_s, el, label=label, **style)
    for ax in (ax_az, ax_el):
        at_least(ax, 1.0)
        shade_faults(ax, faults)
        ax.grid(True, alpha=0.3)
    ax_az.legend(loc="best", fontsize="small")
    ax_az.set_title("Azimuth and elevation, mount frame (from the boresight vectors)")
    ax_az.set_ylabel("azimuth, unwrapped (deg)")
    ax_el.set_ylabel("elevation (deg)")
    ax_el.set_xlabel("time t_s (s)")
    return png(fig)


SKY_STYLES = {
    "truth": dict(color="tab:green", linewidth=1.4,
                  label="true boresight on the sky (truth.csv site_az/el_deg)"),
    "target": dict(color="black", linewidth=1.0, linestyle="--",
                   label="the bench's target (truth.csv target_az/el_deg)"),
}
SKY_START_MARKERS = {"truth": dict(marker="o", markersize=7, color="tab:green"),
                     "target": dict(marker="s", markersize=8, markerfacecolor="none",
                                    markeredgecolor="black", markeredgewidth=1.4)}
COMPASS = {0: "N", 90: "E", 180: "S", 270: "W"}


def sky_figure(target, truth, faults):
    """The target and the true boresight on the sky: a polar sky plot (north up, azimuth
    clockwise, radius the zenith angle) and azimuth/elevation against time; `target` and
    `truth` are (t_s, site azimuth [0, 360), elevation) or None; NaN: no sample."""
    fig = Figure(figsize=(11, 6), layout="constrained")
    grid = fig.add_gridspec(2, 2, width_ratios=(1, 1.2))
    sky = fig.add_subplot(grid[:, 0], projection="polar")
    ax_az = fig.add_subplot(grid[0, 1])
    ax_el = fig.add_subplot(grid[1, 1], sharex=ax_az)
    shown = [(key, s) for key, s in (("truth", truth), ("target", target)) if s is not None]
    low = analysis.sky_window(*[s[1] for _, s in shown])
    largest_zenith = 90.0
    for key, (t_s, az, el) in shown:
        style = SKY_STYLES[key]
        # On the sky: cut at north (any edge would do, 0° and 360° are the same direction).
        theta, r = analysis.split_at_wraps(az, 90.0 - el)
        sky.plot(np.radians(theta), r, **{**style, "label": None})
        start = analysis.first_finite(az, el)
        if start is not None:
            sky.plot([np.radians(az[start])], [90.0 - el[start]], linestyle="none",
                     label=f"start: {key}", **SKY_START_MARKERS[key])
        if np.isfinite(r).any():
            largest_zenith = max(largest_zenith, float(np.nanmax(r)))
        # Against time: cut at the range's edge; azimuth not drawn near zenith.
        az_t, t_az = analysis.split_at_wraps(analysis.mask_zenith(az, el), t_s, low=low)
        ax_az.plot(t_az, az_t, **style)
        ax_el.plot(t_s, el, **style)
    sky.set_theta_zero_location("N")
    sky.set_theta_direction(-1)
    sky.set_thetagrids(range(0, 360, 45),
                       [f"{d}° {COMPASS[d]}" if d in COMPASS else f"{d}°"
                        for d in range(0, 360, 45)])
    sky.set_rlim(0.0, largest_zenith)
    rings = [r for r in (15, 30, 45, 60, 75, 90) if r <= largest_zenith]
    sky.set_rgrids(rings, [f"{90 - r}°" for r in rings], fontsize="small", color="0.4")
    sky.set_rlabel_position(67.5)
    sky.set_title("On the sky: zenith at the centre, radius 90° − elevation\n(lines as on "
                  "the right)", fontsize="medium")
    if sky.get_legend_handles_labels()[0]:  # the markers only: the lines are in ax_az's legend
        sky.legend(loc="upper center", bbox_to_anchor=(0.5, -0.05), fontsize="small", ncol=2,
                   frameon=False)
    for ax in (ax_az, ax_el):
        at_least(ax, 1.0)
        shade_faults(ax, faults)
        ax.grid(True, alpha=0.3)
    ax_az.legend(loc="best", fontsize="small")
    ax_az.set_title("Azimuth and elevation, site frame", fontsize="medium")
    ax_az.set_ylabel(f"azimuth from north, cw (deg, {low:g}..{low + 360:g})")
    ax_el.set_ylabel("elevation (deg)")
    ax_el.set_xlabel("time t_s (s)")
    return png(fig)


@dataclass
class Panel:
    """One timing histogram: labelled series (values, and counts when already a histogram)."""

    title: str
    xlabel: str
    series: list  # (label, values) or (label, values, counts)
    missing: str = ""  # shown in the panel when no series has data
    share: str = ""  # panels with the same non-empty key get the same bins (compare them)
    figures: str = ""  # the bench's figures (summary.json), under the title
    lines: tuple = ()  # x values drawn dashed: the bench's p99

    @property
    def has_data(self):
        return any(len(s[1]) for s in self.series)


def _series(panel):
    out = []
    for item in panel.series:
        label, values = item[0], np.asarray(item[1], dtype=float)
        counts = np.asarray(item[2]) if len(item) > 2 and item[2] is not None else None
        if len(values):
            out.append((label, values, counts))
    return out


def _edges(panels):
    """60 common bin edges over the data of `panels` (one panel, or a `share` group)."""
    # The dashed lines too: the bench's figure may lie beyond the samples drawn.
    values = np.concatenate([v for p in panels for _, v, _ in _series(p)] +
                            [np.asarray(p.lines, dtype=float) for p in panels])
    low, high = values.min(), values.max()
    if high - low < 1.0:  # constant (virtual time): a readable 1 µs-wide range
        low, high = low - 0.5, high + 0.5
    return np.linspace(low, high, 61)


def _histogram(ax, panel, edges):
    series = _series(panel)
    if not series:
        ax.set_title(panel.title, fontsize="medium")
        no_data(ax, panel.missing)
        return
    many = len(series) > 1
    for label, v, counts in series:
        ax.hist(v, bins=edges, weights=counts, histtype="step" if many else "stepfilled",
                alpha=0.9 if many else 0.7, linewidth=1.2, label=label)
    for x in panel.lines:
        ax.axvline(x, color="black", linestyle="--", linewidth=0.8)
    ax.set_yscale("log")  # the rare slow cycles are the point of these plots
    ax.set_ylim(bottom=0.5)  # a bucket of a few counts still shows as a bar
    margin = 0.015 * (edges[-1] - edges[0])  # so that a bar at either end stays visible
    ax.set_xlim(edges[0] - margin, edges[-1] + margin)
    ax.set_xlabel(panel.xlabel)
    ax.set_ylabel("count (log)")
    ax.grid(True, alpha=0.3)
    # The bench's figures in the title, where they cannot hide a bar.
    ax.set_title(f"{panel.title}\n{panel.figures}", fontsize="medium")
    if many:
        ax.legend(loc="best", fontsize="small")


def timing_figure(panels):
    """The timing histograms, two per row; an odd last one spans the row."""
    rows = (len(panels) + 1) // 2
    fig = Figure(figsize=(11, 0.4 + 3.1 * rows), layout="constrained")
    fig.suptitle("Timing (all in µs)")
    grid = fig.add_gridspec(rows, 2)
    groups = {}
    for p in panels:
        if p.share and p.has_data:
            groups.setdefault(p.share, []).append(p)
    for i, panel in enumerate(panels):
        row, col = divmod(i, 2)
        last_alone = i == len(panels) - 1 and col == 0
        ax = fig.add_subplot(grid[row, :] if last_alone else grid[row, col])
        edges = None
        if panel.has_data:
            edges = _edges(groups.get(panel.share) or [panel])
        _histogram(ax, panel, edges)
    return png(fig)


# ---- replay pages -----------------------------------------------------------------------------

REPLAY_STYLE = {
    "recorded": dict(color="tab:blue", linewidth=2.6, alpha=0.45, label="recorded (log)"),
    "replayed": dict(color="tab:orange", linewidth=1.0, linestyle="--", label="replayed"),
}


def _divergence_line(ax, x, text):
    ax.axvline(x, color="tab:red", linestyle=":", linewidth=1.4, label=text)


def _difference_panel(ax, x, signal, scale, unit):
    """replayed − recorded (scaled), the tolerance band and the one-sided outputs."""
    diff = signal.diff / scale
    tol = signal.tolerance / scale
    ax.axhspan(-tol, tol, color="tab:green", alpha=0.15, linewidth=0,
               label=f"tolerance ±{tol:g} {unit}")
    ax.axhline(0, color="0.5", linewidth=0.6)
    ax.plot(x, diff, color="black", linewidth=0.9, drawstyle="steps-mid",
            label="replayed − recorded")
    if signal.missing.any():
        ax.plot(x[signal.missing], np.zeros(int(signal.missing.sum())), "x", color="0.4",
                markersize=4, label="on one side only")
    finite = diff[np.isfinite(diff)]
    if not len(finite) or np.abs(finite).max() <= tol:  # the band, with room around it
        half = max(1.5 * tol, 1.0)
        ax.set_ylim(-half, half)
    else:
        low, high = min(float(finite.min()), -tol), max(float(finite.max()), tol)
        margin = 0.1 * (high - low)
        ax.set_ylim(low - margin, high + margin)
    ax.ticklabel_format(axis="y", useOffset=False, style="plain")
    ax.grid(True, alpha=0.3)


def bench_figures(signal, amount):
    """The comparison's figures of `signal` (summary.json): largest |difference|, cycles over
    the tolerance; `amount` formats a difference."""
    given = signal.bench
    largest = given.get("max_abs_diff")
    over = given.get("cycles_over_tolerance")
    if not given:
        return "summary.json has no figures for this signal"
    return (f"bench: largest |difference| {amount(largest) if is_number(largest) else '—'}, "
            f"{over if is_number(over) else '—'} cycles over the tolerance")


def _legend_below(ax, skip=None):
    """The legend under the x-axis label, in one row: over the data it would hide a cycle."""
    handles, labels = ax.get_legend_handles_labels()
    kept = [(h, t) for h, t in zip(handles, labels) if not (skip and t.startswith(skip))]
    ax.legend(*zip(*kept), loc="upper center", bbox_to_anchor=(0.5, -0.22), ncol=len(kept),
              fontsize="small", frameon=False)


def replay_drive_figure(drive, can_id, recorded, replayed, diff_t_s, signal, marker):
    """One drive: recorded and replayed targets (top), replayed − recorded (bottom).

    `recorded`, `replayed`: (seconds after that side's SYNC 0, target per cycle, NaN gaps);
    `diff_t_s` the recorded times of the compared cycles; `signal` a replay.Signal; `marker`
    (t_s, cycle, signal name) of the first divergence, or None.
    """
    fig = Figure(figsize=(10, 6), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True, gridspec_kw={"height_ratios": (1.6, 1)})
    for key, (t_s, target) in (("recorded", recorded), ("replayed", replayed)):
        if np.isfinite(target).any():
            top.plot(t_s, target, **REPLAY_STYLE[key])
    top.ticklabel_format(axis="y", useOffset=False, style="plain")
    top.set_ylabel("target position (pu)")
    top.grid(True, alpha=0.3)
    _difference_panel(bottom, diff_t_s, signal, 1.0, "pu")
    if len(signal.diff) == 0:
        bottom.text(0.5, 0.5, "no cycle on both sides: nothing to compare", ha="center",
                    va="center", transform=bottom.transAxes, color="0.4")
    bottom.set_ylabel("replayed − recorded (pu)")
    bottom.set_xlabel("time after SYNC 0 (s): cycle k's SYNC, each side its own")
    if marker and marker[0] is not None:
        t_s, cycle, name = marker
        for ax in (top, bottom):
            _divergence_line(ax, t_s, f"first divergence: cycle {cycle} ({name})")
        if name == signal.name and 0 <= cycle < len(signal.diff):
            for ax, values in ((top, (signal.recorded[cycle], signal.replayed[cycle])),
                               (bottom, (signal.diff[cycle],))):
                ax.plot([t_s] * len(values), values, "D", color="tab:red", markersize=6,
                        markerfacecolor="none", markeredgewidth=1.5)
    top.set_title(f"Drive {drive} (RPDO1 {can_id}): target position, recorded vs replayed\n"
                  f"{bench_figures(signal, lambda v: f'{v:g} pu')} (tolerance "
                  f"{signal.tolerance:g} pu)")
    top.legend(loc="best", fontsize="small")
    _legend_below(bottom, skip="first divergence")
    return png(fig)


def replay_sync_figure(signal, marker):
    """SYNC k − SYNC 0, replayed minus recorded (µs), against the cycle."""
    fig = Figure(figsize=(10, 3.8), layout="constrained")
    ax = fig.add_subplot()
    cycles = np.arange(len(signal.diff))
    _difference_panel(ax, cycles, signal, 1e3, "µs")
    if marker:
        cycle, name = marker[1], marker[2]
        _divergence_line(ax, cycle, f"first divergence: cycle {cycle} ({name})")
        if name == signal.name and 0 <= cycle < len(signal.diff):
            ax.plot([cycle], [signal.diff[cycle] / 1e3], "D", color="tab:red", markersize=6,
                    markerfacecolor="none", markeredgewidth=1.5)
    ax.set_title("SYNC timing: (replayed SYNC k − SYNC 0) − (recorded SYNC k − SYNC 0)\n"
                 f"{bench_figures(signal, lambda v: f'{v / 1e3:.1f} µs')} (tolerance "
                 f"{signal.tolerance / 1e3:g} µs)")
    ax.set_xlabel("cycle k (from each side's first SYNC)")
    ax.set_ylabel("difference (µs)")
    _legend_below(ax)
    return png(fig)


# ---- Monte Carlo cases ------------------------------------------------------------------------

def draws_histogram(metric, values, bound, statistic, title=""):
    """A criterion's values across the draws (the finite ones), the bound (a line, beyond it
    shaded) and the statistic's value (dashed).

    `bound`: (sign text, limit, max_bound) or None; `statistic`: (name, value) or None.
    """
    values = np.asarray(values, dtype=float)
    finite = values[np.isfinite(values)]
    fig = Figure(figsize=(8, 3.2), layout="constrained")
    ax = fig.add_subplot()
    marks = [v for v in ((bound or (None, None))[1], (statistic or (None, None))[1])
             if v is not None and np.isfinite(v)]
    span = np.concatenate([finite, marks]) if len(marks) else finite
    low, high = float(span.min()), float(span.max())
    if high - low <= 1e-12 * max(1.0, abs(high)):
        pad = 0.05 * abs(high) or 0.5
        low, high = low - pad, high + pad
    bins = np.linspace(low, high, int(min(30, max(8, 2 * np.sqrt(len(finite))))) + 1)
    ax.hist(finite, bins=bins, color="tab:blue", alpha=0.75, edgecolor="white",
            label=f"draws with a value ({len(finite)})")
    margin = 0.05 * (high - low)
    ax.set_xlim(low - margin, high + margin)
    if bound and bound[1] is not None and np.isfinite(bound[1]):
        sign, limit, max_bound = bound
        edge = high + margin if max_bound else low - margin
        ax.axvspan(min(limit, edge), max(limit, edge), color="tab:red", alpha=0.08, linewidth=0)
        ax.axvline(limit, color="tab:red", linewidth=1.6, label=f"bound {sign} {limit:g}")
    if statistic and statistic[1] is not None and np.isfinite(statistic[1]):
        ax.axvline(statistic[1], color="black", linestyle="--", linewidth=1.4, zorder=4,
                   label=f"{statistic[0]} {statistic[1]:.4g}")
    ax.yaxis.get_major_locator().set_params(integer=True)
    ax.set_xlabel(metric)
    ax.set_ylabel("draws")
    if title:
        ax.set_title(title, fontsize="medium")
    ax.grid(True, alpha=0.3)
    _legend_below(ax)  # over the bars it would hide a draw
    return png(fig)
