"""A case's timing plot and its OS floor comparison: the per-cycle series of telemetry.csv and
the cyclictest histogram drawn as written, marked with the bench's own figures (summary.json)."""
from dataclasses import dataclass

import numpy as np

from . import loaders, plots
from .loaders import why_not
from .plots import Plot

# sync_bus_s is empty where the bench's recorder saw no SYNC for the cycle (lost).
TELEMETRY_COLUMNS = ("compute_ns", "input_wait_ns", "wake_latency_ns", "beta_age_ns",
                     "sync_bus_s")
BLANK_MEANS_NONE = ("sync_bus_s",)
# Columns an older results folder lacks: their panel is left out (said so), not drawn empty.
OPTIONAL_COLUMNS = ("wake_latency_ns", "beta_age_ns", "sync_bus_s")
SYNC_PERIOD_US = 10_000

CAPTION = (
    "Per-cycle series of telemetry.csv, every cycle of the case, as written: the SYNC period "
    "minus 10 ms between successive cycles' SYNCs (sync_bus_s, the bench's recorder; a lost "
    "SYNC breaks the pair); the controller's compute time and input wait; its wake-up latency "
    "(wake_latency_ns: wake-up minus deadline); the age of the encoder sample it used "
    "(beta_age_ns); and, when the case has os_floor.json, the OS floor: cyclictest's wake-up "
    "latency on the same machine, drawn with the same bins as the controller's. Log counts. "
    "The figures in each title and the dashed lines are summary.json's (the bench's metrics, "
    "after the first second of the case or over the criterion's window), not computed from "
    "the histogram.")


@dataclass
class Panel:
    """A telemetry column drawn as a histogram, and the bench's metrics that go with it."""

    column: str
    title: str
    xlabel: str
    metrics: tuple  # (label, summary.json metric); the first is the dashed line
    share: str = ""
    symmetric: bool = False  # the line at ± the figure (a deviation against a |jitter|)


PANELS = (
    Panel("sync_bus_s", "SYNC period − 10 ms", "deviation (µs)",
          (("|jitter| p99", "sync_jitter_p99_us"), ("max", "sync_jitter_max_us")),
          symmetric=True),
    Panel("compute_ns", "Controller compute time", "compute (µs)",
          (("p99", "compute_p99_us"), ("max", "compute_max_us"))),
    Panel("input_wait_ns", "Input wait (SYNC to last drive TPDO)", "wait (µs)", ()),
    Panel("wake_latency_ns", "Controller wake-up latency (wake-up − deadline)", "latency (µs)",
          (("p99", "wake_latency_p99_us"), ("max", "wake_latency_max_us")), share="wake"),
    Panel("beta_age_ns", "Encoder-sample age at use (telemetry beta_age_ns)", "age (µs)",
          (("bus p99", "encoder_age_p99_us"), ("bus max", "encoder_age_max_us"))),
)


def bench_figures(case, metrics):
    """'bench: p99 12.8, max 46.5' from summary.json's metrics, and the dashed line's value."""
    shown, line = [], None
    for label, name in metrics:
        value = case.metrics.get(name)
        if loaders.is_number(value):
            shown.append(f"{label} {value:.1f}")
            line = value if line is None else line
    if not metrics:
        return "no bench metric", None
    return ("bench: " + ", ".join(shown)) if shown else "bench: no figure", line


def series_of(tel, panel):
    """The panel's values in µs, as telemetry.csv has them."""
    values = tel[panel.column]
    if panel.column == "sync_bus_s":
        period_us = np.rint(np.diff(values) * 1e6)  # µs stamps: exact periods
        return period_us[np.isfinite(period_us)] - SYNC_PERIOD_US
    return values / 1e3


def timing_plot(tel, floor, case):
    """The timing histograms of the telemetry and os_floor.json, with the bench's figures."""
    plot = Plot("Timing", CAPTION)
    panels, notes = [], []
    for p in PANELS:
        reason = why_not(tel, (p.column,))
        if reason and p.column in OPTIONAL_COLUMNS:
            # Older results folders have no such column: leave the panel out, and say so.
            notes.append(f"no {p.title} panel: {reason}")
            continue
        figures, line = bench_figures(case, p.metrics)
        lines = () if line is None else ((-line, line) if p.symmetric else (line,))
        values = np.array([]) if reason else series_of(tel, p)
        panels.append(plots.Panel(p.title, p.xlabel, [(p.column, values)], reason, p.share,
                                  figures=figures, lines=lines))
    if floor.source.ok:
        panels.append(floor_panel(floor, case))
        if not floor.has_histogram:
            notes.append("os_floor.json has no histogram (cyclictest run without -h)")
    plot.note = "; ".join(notes)
    if not any(p.has_data for p in panels):
        plot.note = "; ".join(dict.fromkeys([p.missing for p in panels] + notes))
        return plot
    shown = "; ".join(f"{p.title} ({p.figures})" if p.figures else p.title for p in panels)
    plot.caption += f" Panels, with the bench's figures: {shown.replace(chr(10), ' ')}."
    plot.png = plots.timing_figure(panels)
    return plot


def floor_panel(floor, case):
    title = "OS floor: cyclictest wake-up latency (os_floor.json)"
    if not floor.has_histogram:
        return plots.Panel(title, "latency (µs)", [],
                           f"os_floor.json has no histogram (cyclictest without -h): "
                           f"{floor.cycles} cycles, max {floor.max_us} µs")
    p99, max_us = floor_of(case)
    shown = ", ".join(f"{k} {v:.1f}" for k, v in (("p99", p99), ("max", max_us))
                      if loaders.is_number(v))
    figures = f"bench: {shown}" if shown else "bench: no figure"
    if floor.overflows:
        figures += (f"\n+{floor.overflows} beyond the histogram, not drawn (cyclictest max "
                    f"{floor.max_us} µs)")
    return plots.Panel(title, "latency (µs)", [("cyclictest", floor.latency_us, floor.counts)],
                       share="wake", figures=figures,
                       lines=(p99,) if loaders.is_number(p99) else ())


def floor_of(case):
    """The OS floor's p99 and max (µs) as the bench gives them: summary.json's "os_floor"
    object, else its os_latency_* metrics."""
    given = case.os_floor or {}
    out = []
    for key, metric in (("p99_us", "os_latency_p99_us"), ("max_us", "os_latency_max_us")):
        value = given.get(key)
        out.append(value if loaders.is_number(value) else case.metrics.get(metric))
    return tuple(v if loaders.is_number(v) else None for v in out)


# The controller's figures set beside the OS floor's (summary.json metrics).
COMPARED = (("SYNC jitter p99", "sync_jitter_p99_us", "p99"),
            ("SYNC jitter max", "sync_jitter_max_us", "max"),
            ("wake-up latency p99", "wake_latency_p99_us", "p99"),
            ("wake-up latency max", "wake_latency_max_us", "max"),
            ("compute p99", "compute_p99_us", "p99"))


def floor_comparison(case):
    """(figure, controller µs, metric, OS floor figure, OS floor µs) rows from summary.json, or
    None when the bench gives no OS floor. The bench's own ratios are its criteria's."""
    p99, max_us = floor_of(case)
    if p99 is None and max_us is None:
        return None
    floor = {"p99": p99, "max": max_us}
    return [(label, case.metrics.get(metric), metric, which, floor[which])
            for label, metric, which in COMPARED]
