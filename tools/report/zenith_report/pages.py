"""The HTML pages: self-contained (inline CSS, PNGs as base64 data URIs) for offline viewing."""
import base64
import html
import math

from . import case_timing
from .loaders import is_number
from .traceability import req_of

# Shown on the campaign page when at least one case has them, in this order.
KEY_METRICS = ("pointing_error_rms_deg", "pointing_error_max_deg", "command_error_rms_deg",
               "command_error_max_deg", "estimation_error_rms_deg", "settle_time_s",
               "sync_jitter_p99_us", "deadline_misses", "telemetry_lost")

# What an error metric is measured against, by the start of its name: shown beside the metrics
# and criteria, and under the campaign table.
METRIC_MEANINGS = (
    ("pointing_error_", "pointing error: against the bench's own target (the true boresight on "
                        "the sky at every truth sample of the window; the figure the verdict "
                        "uses)"),
    ("command_error_", "command error: against the controller's own command (the true mount "
                       "boresight vs telemetry cmd_x/y/z while holding or tracking; a "
                       "diagnostic)"),
    ("estimation_error_", "estimation error: the controller's estimated boresight against the "
                          "true one (a diagnostic)"),
    ("track_error_", "track error: the controller's commanded site direction against the "
                     "bench's own target"),
    ("settle_time_s", "settle time: from the last command until the pointing error (against "
                      "the bench's own target) stays below 0.02°"),
)

STYLE = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1150px; color: #222; }
table { border-collapse: collapse; margin: 0.5em 0 1.2em; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.6em; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
th { background: #f0f0f0; }
.verdict { font-weight: bold; padding: 0.1em 0.5em; border-radius: 0.3em; color: white; }
.verdict-pass { background: #2e7d32; } .verdict-fail { background: #c62828; }
.verdict-error { background: #ef6c00; } .verdict-other { background: #616161; }
.verdict-agree { background: #2e7d32; } .verdict-diverge { background: #c62828; }
.verdict-xfail { background: #6a1b9a; }
.verdict-xpass { background: #d50000; outline: 3px solid #ffab00; letter-spacing: 0.05em; }
tr.failed td { background: #fdecea; } tr.xfail td { background: #f3e5f5; }
tr.xpass td { background: #fff3c4; font-weight: bold; }
.xpass-banner { background: #d50000; color: white; font-weight: bold; padding: 0.5em 0.8em;
  border: 3px solid #ffab00; }
.xfail-note { background: #f3e5f5; border-left: 4px solid #6a1b9a; padding: 0.4em 0.8em; }
.uncovered, .unknown-req { color: #b71c1c; font-weight: bold; }
td.beyond { color: #b71c1c; font-weight: bold; }
ul.citing { margin: 0; padding-left: 1.2em; }
.missing { color: #b71c1c; } .malformed { color: #e65100; font-weight: bold; }
figure { margin: 1em 0 2em; } figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { color: #555; font-size: 0.9em; max-width: 60em; }
pre { background: #f7f7f7; padding: 0.6em; overflow-x: auto; font-size: 0.85em; }
"""


def esc(v):
    return html.escape(str(v), quote=True)


def fmt(v):
    """A metric value for a table: integers as such, others to 4 significant digits."""
    if v is None:
        return "—"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if is_number(v):
        if not math.isfinite(v):
            return str(v)
        return str(int(v)) if float(v).is_integer() and abs(v) < 1e12 else f"{v:.4g}"
    return str(v)


VERDICT_TEXT = {"xfail": "xfail (expected failure)",
                "xpass": "XPASS (passes although expected to fail)"}


def verdict_badge(verdict):
    kind = verdict if verdict in ("pass", "fail", "error", "xfail", "xpass") else "other"
    return (f'<span class="verdict verdict-{kind}">'
            f"{esc(VERDICT_TEXT.get(verdict, verdict))}</span>")


def expectation(case):
    """The xfail / xpass line of a case: what it is expected to do and why ('' for none)."""
    reason = case.xfail or "(no reason given)"
    if case.verdict == "xpass":
        return (f"XPASS: passes although expected to fail (xfail: {reason}): remove its "
                "xfail")
    if case.verdict == "xfail":
        return f"expected to fail (xfail): {reason}"
    if case.xfail:
        return f"expected to fail (xfail): {reason}"
    return ""


def page(title, body):
    return (f'<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            f"<title>{esc(title)}</title><style>{STYLE}</style></head>\n"
            f"<body>\n{body}\n</body></html>\n")


def table(headers, rows, row_classes=None):
    """`rows` hold HTML cells already (see cell()); `row_classes` optional per row."""
    head = "".join(f"<th>{esc(h)}</th>" for h in headers)
    lines = []
    for i, row in enumerate(rows):
        cls = row_classes[i] if row_classes else ""
        lines.append((f'<tr class="{cls}">' if cls else "<tr>") + "".join(row) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>\n" + "\n".join(lines) + \
        "\n</tbody></table>"


def cell(v, raw=False):
    if raw:
        return f"<td>{v}</td>"
    if is_number(v) or v is None or isinstance(v, bool):
        return f'<td class="num">{esc(fmt(v))}</td>'
    return f"<td>{esc(v)}</td>"


def meaning(metric):
    """What `metric` is measured against (METRIC_MEANINGS), or '' for the others."""
    return next((text for prefix, text in METRIC_MEANINGS if str(metric).startswith(prefix)), "")


def bound_of(criterion):
    """('≤', limit) for a max criterion, ('≥', limit) for a min one, else (None, None). Ratio
    criteria (max_ratio, min_ratio against another case, max_ratio_to_os) bound the ratio."""
    for key, sign in (("max", "≤"), ("min", "≥"), ("max_ratio", "ratio ≤"),
                      ("min_ratio", "ratio ≥"), ("max_ratio_to_os", "ratio to OS ≤")):
        if key in criterion:
            return sign, criterion[key]
    return None, None


def describe_failure(criterion):
    sign, limit = bound_of(criterion)
    bound = f" (needs {sign} {fmt(limit)})" if sign else ""
    metric = criterion.get('metric', '?')
    if criterion.get("against") and criterion["against"] != "os":
        metric = f"{metric} / {criterion['against']}'s"
    if criterion.get("over_draws"):
        metric = f"{criterion['over_draws']} of {metric} over the draws"
    return f"{metric} = {fmt(criterion.get('value'))}{bound}"


# ---- case page ----------------------------------------------------------------------------

CAMPAIGN_LINK = '<p><a href="../report.html">← campaign</a></p>'


def draw_links(case_name):
    """A draw page's way back: its Monte Carlo case (one folder up) and the campaign."""
    return (f'<p><a href="../report.html">← {esc(case_name)}</a> · '
            '<a href="../../report.html">campaign</a></p>')


def case_page(case, data, links=CAMPAIGN_LINK):
    parts = [links,
             f"<h1>{esc(case.name)} {verdict_badge(case.verdict)}</h1>",
             _case_header(case), expectation_html(case), notes_html(case),
             "<h2>Criteria</h2>", _criteria_table(case),
             "<h2>Metrics</h2>", _metrics_table(case),
             _os_floor(case, data),
             "<h2>Input files</h2>", _sources(data),
             "<h2>Plots</h2>", plots_html(data),
             "<h2>Configuration and logs</h2>", texts_html(data)]
    parts = [p for p in parts if p]
    return page(f"{case.name}: {case.verdict}", "\n".join(parts))


def _case_header(case):
    items = [f"<li>{esc(label)}: {esc(fmt(case.entry[key]))}</li>"
             for key, label in (("draw", "draw"), ("plant_seed", "plant seed"))
             if key in case.entry]
    items.append(f"<li>wall time: {esc(fmt(case.wall_s))} s</li>")
    items += [f"<li>{esc(k)}: {esc(v)}</li>" for k, v in sorted(case.extra_text.items())]
    if case.error:
        items.append(f'<li class="missing">error: {esc(case.error)}</li>')
    return "<ul>" + "".join(items) + "</ul>"


def expectation_html(case):
    text = expectation(case)
    if not text:
        return ""
    cls = "xpass-banner" if case.verdict == "xpass" else "xfail-note"
    return f'<p class="{cls}">{esc(text)}</p>'


def notes_html(case):
    if not case.notes:
        return ""
    return ('<h2>Notes</h2>\n<ul class="notes">' +
            "".join(f"<li>{esc(n)}</li>" for n in case.notes) + "</ul>")


# The summary's "os_floor" object, these keys first (the bench's), then any other.
FLOOR_KEYS = ("samples", "p50_us", "p99_us", "p999_us", "max_us")


def _os_floor(case, data):
    """The OS floor: summary.json's figures, what os_floor.json says of itself, and the
    controller's figures beside the OS floor's (all summary.json's)."""
    floor = data.os_floor
    has_file = floor is not None and floor.source.ok
    if not (case.has_os_floor_key or has_file):
        return ""
    out = ["<h2>OS floor</h2>"]
    if case.os_floor is not None:
        out.append(table(("from", "samples", "p50 (µs)", "p99 (µs)", "p99.9 (µs)", "max (µs)"),
                         [[cell("summary.json os_floor")] +
                          [cell(case.os_floor.get(k)) for k in FLOOR_KEYS]], ["os-floor-row"]))
    elif case.has_os_floor_key:
        out.append("<p>summary.json: <code>os_floor</code> is null (not measured).</p>")
    other = {k: v for k, v in (case.os_floor or {}).items() if k not in FLOOR_KEYS}
    if other:
        out.append("<p>Other os_floor fields: " +
                   ", ".join(f"{esc(k)} = {esc(fmt(v))}" for k, v in sorted(other.items())) +
                   "</p>")
    if has_file:
        details = [f"{floor.threads} thread{'' if floor.threads == 1 else 's'}",
                   f"{floor.cycles} cycles", f"min {fmt(floor.min_us)} µs",
                   f"max {fmt(floor.max_us)} µs (as cyclictest wrote them)"]
        if floor.overflows:
            details.append(f"{floor.overflows} cycles beyond the histogram's range (not drawn)")
        out.append(f"<p>os_floor.json: {esc(', '.join(details))}"
                   + (f"; <code>{esc(floor.cmdline)}</code>" if floor.cmdline else "") + "</p>")
    comparison = case_timing.floor_comparison(case)
    if comparison:
        out.append("<h3>Controller vs OS floor</h3><p>summary.json's figures; the bench's own "
                   "ratios are those of its criteria (above).</p>")
        out.append(table(("figure", "controller (µs)", "metric", "OS floor (µs)"),
                         [[cell(label), cell(value), cell(metric),
                           cell(f"{which} {fmt(floor_value)}" if floor_value is not None
                                else None)]
                          for label, value, metric, which, floor_value in comparison],
                         ["floor-row"] * len(comparison)))
    return "\n".join(out)


def _criteria_table(case):
    if not case.criteria:
        return "<p>No criteria.</p>"
    rows, classes = [], []
    for c in case.criteria:
        sign, limit = bound_of(c)
        passed = c.get("passed")
        metric = c.get("metric", "?")
        if c.get("against"):
            other = "the OS floor" if c["against"] == "os" else c["against"]
            metric = (f"{metric} / {other} ({fmt(c.get('own_value'))} / "
                      f"{fmt(c.get('other_value'))})")
        rows.append([cell(metric), cell(req_of(c) or "—"),
                     cell(f"{sign} {fmt(limit)}" if sign else "?"),
                     cell(c.get("value")),
                     cell("✔ pass" if passed else "✘ fail"),
                     cell(meaning(c.get("metric", "")))])
        classes.append("criterion" + ("" if passed else " failed"))
    return table(("metric", "requirement", "bound", "value", "pass", "measured against"), rows,
                 classes)


def _metrics_table(case):
    entries = sorted(case.metrics.items()) + \
        [(f"{k} (case field)", v) for k, v in sorted(case.extra_numbers.items())]
    if not entries:
        return "<p>No metrics.</p>"
    return table(("metric", "value", "measured against"),
                 [[cell(k), cell(v), cell(meaning(k))] for k, v in entries],
                 ["metric-row"] * len(entries))


def _sources(data):
    items = []
    if not data.folder_exists:
        items.append(f'<li class="missing">case folder {esc(data.folder)} does not exist: '
                     "no telemetry, truth, bus log or logs</li>")
    for s in data.sources:
        items.append(f"<li>{source_line(s)}</li>")
    for label, text in data.facts:
        items.append(f"<li>{esc(label)}: {esc(text)}</li>")
    return "<ul>" + "\n".join(items) + "</ul>"


def source_line(s, name=None, unit=None):
    name = name or f"<code>{esc(s.path.name)}</code>"
    if s.status == "missing" and s.optional:
        return f"{name}: not present (optional)"
    if s.status == "missing":
        return f'{name}: <span class="missing">missing</span>'
    if not s.ok:
        return f'{name}: <span class="missing">{esc(s.detail)}</span>'
    unit = unit or {"bus.log": "frames", "os_floor.json": "cycles"}.get(s.path.name, "rows")
    line = f"{name}: {s.rows} {unit}"
    if s.malformed:
        one = s.malformed == 1
        what = ("entry" if one else "entries") if s.path.suffix == ".json" else \
            ("line" if one else "lines")
        named = "; ".join(f"{'line ' if isinstance(n, int) else ''}{esc(n)}: {esc(r)}"
                          for n, r in s.named)
        more = f"; {s.malformed - len(s.named)} more" if s.malformed > len(s.named) else ""
        line += (f', <span class="malformed">{s.malformed} malformed {what} skipped'
                 f"</span> ({named}{more})")
    return line


def plots_html(data):
    out = []
    for p in data.plots:
        if p.png is None:
            out.append(f'<p><b>{esc(p.title)}</b>: <span class="missing">not drawn: '
                       f"{esc(p.note)}</span></p>")
            continue
        uri = "data:image/png;base64," + base64.b64encode(p.png).decode("ascii")
        note = f' <span class="missing">({esc(p.note)})</span>' if p.note else ""
        out.append(f'<figure><img src="{uri}" alt="{esc(p.title)}">'
                   f"<figcaption><b>{esc(p.title)}.</b> {esc(p.caption)}{note}</figcaption>"
                   "</figure>")
    return "\n".join(out)


def texts_html(data):
    out = []
    for name, text in data.texts.items():
        if text is None:
            out.append(f'<p><code>{esc(name)}</code>: <span class="missing">missing</span></p>')
        else:
            out.append(f"<details><summary><code>{esc(name)}</code></summary>"
                       f"<pre>{esc(text)}</pre></details>")
    return "\n".join(out)
