"""The case plots, each rendered to PNG bytes (Agg, no display)."""
import io

import matplotlib

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402  (after the backend is chosen)
import numpy as np  # noqa: E402

DPI = 100
LOG_FLOOR_DEG = 1e-6  # errors below this (or exactly 0) are drawn at it on the log axis
# Injected faults shade the full height, latched ones are hatched, so overlaps stay readable.
FAULT_STYLES = {
    "truth": dict(facecolor="tab:red", alpha=0.15, linewidth=0,
                  label="fault injected (truth active_faults ≠ 0)"),
    "telemetry": dict(facecolor="none", edgecolor="tab:purple", hatch="//", alpha=0.5,
                      linewidth=0, label="fault latched (telemetry faults ≠ 0)"),
}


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


def pointing_figure(p, faults):
    """Pointing and estimation error against time, log scale."""
    fig = Figure(figsize=(10, 4.5), layout="constrained")
    ax = fig.add_subplot()
    # The noisier estimation error goes underneath, so the pointing error stays visible.
    for values, label, style in (
            (p.estimation_deg, "estimation error: estimated vs true boresight (estimate valid)",
             dict(color="tab:orange", linewidth=0.6, alpha=0.6)),
            (p.pointing_deg, "pointing error: true vs commanded boresight (holding/tracking)",
             dict(color="tab:blue", linewidth=1.2))):
        if np.isfinite(values).any():
            ax.plot(p.t_s, np.maximum(values, LOG_FLOOR_DEG), label=label, **style)
    ax.set_yscale("log")
    shade_faults(ax, faults)
    ax.set_title("Pointing and estimation error "
                 f"(truth sample matched by t_s: {p.matching.mode})")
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


def _histogram(ax, title, xlabel, series, missing):
    """Histogram of one or more labelled samples; `missing` explains an empty panel."""
    series = [(label, np.asarray(v, dtype=float)) for label, v in series if len(v)]
    if not series:
        ax.set_title(title, fontsize="medium")
        no_data(ax, missing)
        return
    values = np.concatenate([v for _, v in series])
    bins = np.histogram_bin_edges(values, bins=60)
    for label, v in series:
        ax.hist(v, bins=bins, histtype="step" if len(series) > 1 else "stepfilled",
                alpha=0.9 if len(series) > 1 else 0.7, linewidth=1.2, label=label)
    ax.set_yscale("log")  # the rare slow cycles are the point of these plots
    ax.set_xlabel(xlabel)
    ax.set_ylabel("count (log)")
    ax.grid(True, alpha=0.3)
    # Statistics in the title, where they cannot hide a bar.
    ax.set_title(f"{title}\nn={len(values)}, min {values.min():.1f}, median "
                 f"{np.median(values):.1f}, p99 {np.quantile(values, 0.99):.1f}, "
                 f"max {values.max():.1f}", fontsize="medium")
    if len(series) > 1:
        ax.legend(loc="center right", fontsize="small")


def timing_figure(panels):
    """2×2 timing histograms; `panels` is a list of four (title, xlabel, series, missing)."""
    fig = Figure(figsize=(11, 7.5), layout="constrained")
    fig.suptitle("Timing")
    for ax, panel in zip(fig.subplots(2, 2).flat, panels):
        _histogram(ax, *panel)
    return png(fig)
