"""The HTML pages: self-contained (inline CSS, PNGs as base64 data URIs) for offline viewing."""
import base64
import html
import math
import urllib.parse

from . import case_report, monte_carlo, replay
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
             _case_header(case), _expectation(case), _notes(case),
             "<h2>Criteria</h2>", _criteria_table(case),
             "<h2>Metrics</h2>", _metrics_table(case),
             _os_floor(case, data),
             _timing_table(data),
             "<h2>Input files</h2>", _sources(data),
             "<h2>Plots</h2>", _plots(data),
             "<h2>Configuration and logs</h2>", _texts(data)]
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


def _expectation(case):
    text = expectation(case)
    if not text:
        return ""
    cls = "xpass-banner" if case.verdict == "xpass" else "xfail-note"
    return f'<p class="{cls}">{esc(text)}</p>'


def _notes(case):
    if not case.notes:
        return ""
    return ('<h2>Notes</h2>\n<ul class="notes">' +
            "".join(f"<li>{esc(n)}</li>" for n in case.notes) + "</ul>")


# The summary's "os_floor" object, these keys first (the bench's), then any other.
FLOOR_KEYS = ("samples", "p50_us", "p99_us", "p999_us", "max_us")


def _os_floor(case, data):
    """The OS floor figures (summary.json and/or os_floor.json) and the comparison table."""
    floor = data.os_floor
    has_file = floor is not None and floor.source.ok
    if not (case.has_os_floor_key or has_file):
        return ""
    out = ["<h2>OS floor</h2>"]
    rows = []
    if case.os_floor is not None:
        rows.append([cell("summary.json os_floor")] +
                    [cell(case.os_floor.get(k)) for k in FLOOR_KEYS])
    elif case.has_os_floor_key:
        out.append("<p>summary.json: <code>os_floor</code> is null (not measured).</p>")
    if has_file:
        st = data.timing.get("os_floor", (None, None, None))[2]
        rows.append([cell("os_floor.json (cyclictest, computed here)"), cell(floor.cycles)] +
                    ([cell(v) for v in (st.median, st.p99, st.p999)] if st else
                     [cell(None)] * 3) + [cell(floor.max_us)])
    if rows:
        out.append(table(("from", "samples", "p50 (µs)", "p99 (µs)", "p99.9 (µs)", "max (µs)"),
                         rows, ["os-floor-row"] * len(rows)))
    other = {k: v for k, v in (case.os_floor or {}).items() if k not in FLOOR_KEYS}
    if other:
        out.append("<p>Other os_floor fields: " +
                   ", ".join(f"{esc(k)} = {esc(fmt(v))}" for k, v in sorted(other.items())) +
                   "</p>")
    if has_file:
        details = [f"{floor.threads} thread{'' if floor.threads == 1 else 's'}",
                   f"avg {fmt(floor.avg_us)} µs", f"min {fmt(floor.min_us)} µs"]
        if floor.overflows:
            details.append(f"{floor.overflows} cycles beyond the histogram's range, counted at "
                           "the max in the figures above (not drawn)")
        out.append(f"<p>os_floor.json: {esc(', '.join(details))}"
                   + (f"; <code>{esc(floor.cmdline)}</code>" if floor.cmdline else "") + "</p>")
    comparison = case_report.floor_comparison(case, data)
    if comparison:
        _, _, source = case_report.floor_figures(case, data)
        out.append(f"<h3>Controller vs OS floor</h3><p>OS floor from {esc(source)}; ratio = "
                   "controller / OS floor.</p>")
        out.append(table(("figure", "controller (µs)", "from", "OS floor (µs)", "ratio"),
                         [[cell(r.figure), cell(r.value), cell(r.source),
                           cell(f"{r.floor_figure} {fmt(r.floor_value)}"
                                if r.floor_value is not None else None, raw=False),
                           cell(r.ratio)] for r in comparison],
                         ["floor-row"] * len(comparison)))
    return "\n".join(out)


def _timing_table(data):
    if not data.timing:
        return ""
    rows = []
    for label, source, st in data.timing.values():
        if st.n == 0:
            rows.append([cell(label), cell(source), cell(0)] + [cell(None)] * 5)
        else:
            rows.append([cell(label), cell(source), cell(st.n)] +
                        [cell(v) for v in (st.min, st.median, st.p99, st.p999, st.max)])
    return ("<h2>Timing figures</h2>\n<p>All in µs; quantiles by nearest rank, as the bench's "
            "metrics.</p>\n" +
            table(("series", "from", "n", "min", "median", "p99", "p99.9", "max"), rows,
                  ["timing-row"] * len(rows)))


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
        items.append(f"<li>{_source_line(s)}</li>")
    for label, text in data.facts:
        items.append(f"<li>{esc(label)}: {esc(text)}</li>")
    return "<ul>" + "\n".join(items) + "</ul>"


def _source_line(s, name=None, unit=None):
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


def _plots(data):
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


def _texts(data):
    out = []
    for name, text in data.texts.items():
        if text is None:
            out.append(f'<p><code>{esc(name)}</code>: <span class="missing">missing</span></p>')
        else:
            out.append(f"<details><summary><code>{esc(name)}</code></summary>"
                       f"<pre>{esc(text)}</pre></details>")
    return "\n".join(out)


# ---- campaign page ------------------------------------------------------------------------

def campaign_page(results_dir, cases, extras, linked, trace=None, mcs=None):
    """`linked`: names of the cases whose page exists; `trace` a traceability.Trace; `mcs` the
    Monte Carlo cases' monte_carlo.MonteCarlo by name."""
    mcs = mcs or {}
    counts = {}
    for c in cases:
        counts[c.verdict] = counts.get(c.verdict, 0) + 1
    tally = ", ".join(f"{n} {esc(v)}" for v, n in sorted(counts.items()))
    metrics = [m for m in KEY_METRICS if any(m in c.metrics for c in cases)]
    rows = [_campaign_row(c, metrics, c.name in linked, mcs.get(c.name), bool(mcs))
            for c in cases]
    classes = [ROW_CLASS.get(c.verdict, "failed") for c in cases]
    headers = ["case", "verdict", "time", "bus", "wall (s)"] + (["draws"] if mcs else []) + \
        metrics + ["failed criteria / error"]
    body = ["<h1>Zenith bench campaign</h1>",
            f"<p>Results: <code>{esc(results_dir)}</code>: {len(cases)} case"
            f"{'' if len(cases) == 1 else 's'} ({tally or 'none'}).</p>",
            table(headers, rows, classes),
            _metric_legend(metrics)]
    if mcs:
        body.append("<p>A Monte Carlo case (N draws of one case, each its own mount and noise) "
                    "shows its draws and, in place of a single run's metrics, its criteria's "
                    "statistics across the draws (the bench's verdict is on them).</p>")
    if trace is not None:
        body.append(requirements_section(trace, linked))
    if extras:
        body += ["<h2>Campaign fields</h2>",
                 table(("field", "value"), [[cell(k), cell(v)] for k, v in sorted(extras.items())])]
    return page("Zenith bench campaign", "\n".join(body))


ROW_CLASS = {"pass": "", "xfail": "xfail", "xpass": "xpass"}


def _metric_legend(metrics):
    texts = list(dict.fromkeys(t for t in map(meaning, metrics) if t))
    if not texts:
        return ""
    return '<ul class="metric-legend">' + "".join(f"<li>{esc(t)}</li>" for t in texts) + "</ul>"


def case_href(name, inside=""):
    return esc(urllib.parse.quote(name) + "/" + (urllib.parse.quote(inside) + "/" if inside
                                                 else "") + "report.html")


def _statistic_text(k):
    """A Monte Carlo criterion (monte_carlo.Criterion) in a line: "p95 of metric = value
    (≤ bound) ✔", with the value from the draws here when the summary gives none."""
    c = k.criterion
    bound = f" ({k.sign} {fmt(k.limit)})" if k.sign else ""
    mark = "✔" if c.get("passed") else "✘"
    value = fmt(k.value)
    if not is_number(k.value) and k.recomputed is not None:
        value += (f" (of the {len(k.values) - k.missing} draws with a value: "
                  f"{fmt(k.recomputed)})")
    return f"{k.statistic or '?'} of {k.metric} = {value}{bound} {mark}"


def _campaign_row(case, metrics, linked, mc, draws_column):
    name = esc(case.name)
    if linked:
        name = f'<a href="{case_href(case.name)}">{name}</a>'
    failed = [describe_failure(c) for c in case.criteria if not c.get("passed")]
    if case.error:
        failed.append(f"error: {case.error}")
    expected = expectation(case)
    if expected:
        failed.insert(0, expected)
    row = [cell(name, raw=True), cell(verdict_badge(case.verdict), raw=True),
           cell(case.extra_text.get("time", "—")), cell(case.extra_text.get("bus", "—")),
           cell(case.wall_s)]
    if mc is not None:
        statistics = "<br>".join(esc(_statistic_text(k)) for k in mc.criteria) or \
            "no criteria"
        row.append(cell(f'<span class="mc-draws">{esc(mc.counts_text())}</span>'
                        + ("" if metrics else f"<br>{statistics}"), raw=True))
        if metrics:
            row.append(f'<td class="mc-statistics" colspan="{len(metrics)}">'
                       f"statistics across the draws:<br>{statistics}</td>")
    else:
        if draws_column:
            row.append(cell("—"))
        row += [cell(case.metrics.get(m)) for m in metrics]
    text = "<br>".join(esc(f) for f in failed) or "—"
    if case.verdict == "xpass":
        text = f"<b>{text}</b>"
    return row + [cell(text, raw=True)]


# ---- requirements (campaign page) ---------------------------------------------------------

def _criterion_line(case, c):
    """One citing criterion: its value against its bound, passed or not."""
    sign, limit = bound_of(c)
    metric = str(c.get("metric", "?"))
    if c.get("over_draws"):
        metric = f"{c['over_draws']} of {metric} over the draws"
    bound = f" {sign} {fmt(limit)}" if sign else ""
    mark = "✔ pass" if c.get("passed") else "✘ fail"
    return f"{metric} = {fmt(c.get('value'))} (bound{bound or ' ?'}): {mark}"


def _citations(citations, linked):
    items = []
    for cit in citations:
        name = esc(cit.case.name)
        if cit.case.name in linked:
            name = f'<a href="{case_href(cit.case.name)}">{name}</a>'
        lines = "".join(f"<li>{esc(_criterion_line(cit.case, c))}</li>" for c in cit.criteria)
        reason = expectation(cit.case)
        extra = f" <i>{esc(reason)}</i>" if reason else ""
        items.append(f"<li>{name} {verdict_badge(cit.case.verdict)}{extra}"
                     f'<ul class="citing">{lines}</ul></li>')
    return '<ul class="citing">' + "".join(items) + "</ul>"


NOT_COVERED = "not covered by any case"


def requirements_section(trace, linked):
    out = ['<h2 id="requirements">Requirements</h2>']
    if trace.listed:
        covered = len(trace.requirements) - len(trace.uncovered)
        source = f" from <code>{esc(trace.source)}</code>" if trace.source else ""
        out.append(f"<p>{len(trace.requirements)} requirements{source}: {covered} cited by a "
                   f"case's criteria, {len(trace.uncovered)} {NOT_COVERED}.</p>")
        rows, classes = [], []
        for r in trace.requirements:
            citing = trace.citing.get(r.id)
            cases = _citations(citing, linked) if citing else \
                f'<span class="uncovered">{NOT_COVERED.upper()}</span>'
            rows.append([cell(r.id), cell(r.statement), cell(r.bound), cell(cases, raw=True)])
            classes.append("req-row" if citing else "req-row failed")
        out.append(table(("ID", "requirement", "bound", "cases citing it (verdict; each "
                          "criterion's value against its bound)"), rows, classes))
        out.append("<h3>Requirements not covered by any case</h3>")
        if trace.uncovered:
            out.append('<ul class="uncovered-list">' + "".join(
                f'<li><span class="uncovered">{esc(r.id)}: {NOT_COVERED}</span> '
                f"({esc(r.statement)})</li>" for r in trace.uncovered) + "</ul>")
        else:
            out.append("<p>None: every requirement is cited by a case's criteria.</p>")
    else:
        why = "" if trace.problem == "absent" else \
            f' (its "requirements" is {esc(trace.problem)})'
        out.append(f'<p class="no-requirements">summary.json has no requirements list{why}: '
                   "run zenith-bench with --requirements</p>")
        rows = [[cell(rid), cell(_citations(trace.citing[rid], linked), raw=True)]
                for rid in trace.citing]
        if rows:
            out.append("<p>The requirement IDs the criteria cite (not checked against a "
                       "list):</p>")
            out.append(table(("ID", "cases citing it"), rows, ["req-row"] * len(rows)))
        else:
            out.append("<p>No criterion cites a requirement.</p>")
    out.append("<h3>Criteria citing no requirement</h3>")
    if trace.uncited:
        out.append(table(("case", "metric"), [[cell(case.name), cell(_metric_name(c))]
                                              for case, c in trace.uncited],
                         ["uncited-row"] * len(trace.uncited)))
    else:
        out.append("<p>None.</p>")
    if trace.listed:
        out.append("<h3>Criteria citing an unknown requirement</h3>")
        if trace.unknown:
            out.append(table(("case", "metric", "requirement"),
                             [[cell(case.name), cell(_metric_name(c)),
                               cell(f'<span class="unknown-req">{esc(req_of(c))}: unknown '
                                    "requirement</span>", raw=True)]
                              for case, c in trace.unknown],
                             ["unknown-row"] * len(trace.unknown)))
        else:
            out.append("<p>None.</p>")
    return "\n".join(out)


def _metric_name(c):
    metric = str(c.get("metric", "?"))
    return f"{metric} ({c['over_draws']} over the draws)" if c.get("over_draws") else metric


# ---- Monte Carlo case page ----------------------------------------------------------------

def monte_carlo_page(mc, linked_draws):
    """The page of a Monte Carlo case (monte_carlo.MonteCarlo); `linked_draws`: positions of
    the draws whose page exists."""
    case = mc.case
    parts = [CAMPAIGN_LINK,
             f"<h1>{esc(case.name)} {verdict_badge(case.verdict)}</h1>",
             _mc_header(mc), _expectation(case), _notes(case), _mc_problems(mc),
             "<h2>Criteria (statistics across the draws)</h2>", _mc_criteria_table(mc),
             "<h2>Across the draws</h2>", _mc_histograms(mc),
             "<h2>Draws</h2>", _mc_draws_table(mc, linked_draws)]
    return page(f"{case.name}: {case.verdict}", "\n".join(p for p in parts if p))


def _mc_header(mc):
    case = mc.case
    planned = fmt(mc.planned) if mc.planned is not None else "unknown"
    items = [f"<li>Monte Carlo: {esc(planned)} draws, seed {esc(fmt(mc.seed))} (draw k's "
             "plant seed is the seed + k)</li>",
             f'<li class="mc-counts">{esc(mc.counts_text())}</li>',
             f"<li>wall time: {esc(fmt(case.wall_s))} s (all draws)</li>"]
    items += [f"<li>{esc(k)}: {esc(v)}</li>" for k, v in sorted(case.extra_text.items())]
    if case.error:
        items.append(f'<li class="missing">error: {esc(case.error)}</li>')
    return "<ul>" + "".join(items) + "</ul>"


def _mc_problems(mc):
    if not mc.problems:
        return ""
    return ('<h2>Problems in summary.json or the draw folders</h2>\n<ul class="mc-problems">' +
            "".join(f'<li class="missing">{esc(p)}</li>' for p in mc.problems) + "</ul>")


def _bound_text(sign, limit):
    return f"{sign} {fmt(limit)}" if sign else "?"


def _mc_criteria_table(mc):
    if not mc.criteria:
        return "<p>No criteria.</p>"
    rows, classes = [], []
    for k in mc.criteria:
        c = k.criterion
        rows.append([cell(k.metric), cell(req_of(c) or "—"), cell(k.statistic or "?"),
                     cell(_bound_text(k.sign, k.limit)), cell(k.value),
                     cell("✔ pass" if c.get("passed") else "✘ fail"),
                     cell(meaning(k.metric))])
        classes.append("mc-criterion" + ("" if c.get("passed") else " failed"))
    return ("<p>Each criterion bounds a statistic of its metric across the draws (over draws: "
            "max, p95, mean or min; the p95 by nearest rank, the value at index ⌈0.95·n⌉ − 1 "
            "of the sorted values).</p>\n" +
            table(("metric", "requirement", "over draws", "bound", "value", "pass",
                   "measured against"), rows, classes))


def summary_line(k):
    """min, mean, p95 and max across the draws, the draws without a value and beyond the
    bound."""
    n = len(k.values)
    text = f"{k.metric} across {n} draw{'' if n == 1 else 's'}: "
    if k.stats:
        text += ", ".join(f"{name} {fmt(k.stats[name])}" for name in ("min", "mean", "p95",
                                                                      "max"))
    else:
        text += "no value"
    text += f"; {k.missing} without a value; {k.beyond} beyond the bound " \
        f"({_bound_text(k.sign, k.limit)}); the criterion's {k.statistic or '?'}: {fmt(k.value)}"
    differs = monte_carlo.agreement(k)
    return text + (f" ({differs})" if differs else "")


def _mc_histograms(mc):
    if not mc.criteria:
        return "<p>No criteria: nothing to draw.</p>"
    out = []
    for k in mc.criteria:
        title = f"{k.metric} ({k.statistic or '?'} over the draws)"
        out.append(f"<h3>{esc(title)}</h3>")
        out.append(f'<p class="mc-summary">{esc(summary_line(k))}</p>')
        if k.png is None:
            out.append(f'<p><span class="missing">histogram not drawn: {esc(k.note)}</span></p>')
            continue
        uri = "data:image/png;base64," + base64.b64encode(k.png).decode("ascii")
        out.append(f'<figure><img src="{uri}" alt="{esc(title)}"><figcaption>The values of '
                   f"{esc(k.metric)} across the draws (one per draw with a value); red: the "
                   f"bound ({esc(_bound_text(k.sign, k.limit))}), beyond it shaded; dashed: "
                   f"the {esc(k.shown_statistic()[0])}. {k.beyond} draw"
                   f"{'' if k.beyond == 1 else 's'} beyond the bound.</figcaption></figure>")
    return "\n".join(out)


def _mc_draws_table(mc, linked_draws):
    if not mc.draws_usable:
        return '<p class="missing">summary.json has no usable "draws" list.</p>'
    if not mc.draws:
        return "<p>No draws.</p>"
    same = {}
    for k in mc.criteria:
        same[k.metric] = same.get(k.metric, 0) + 1
    headers = ["draw", "plant seed", "verdict"] + \
        [k.metric if same[k.metric] == 1 else f"{k.metric} ({_bound_text(k.sign, k.limit)})"
         for k in mc.criteria] + ["page"]
    worst = [set(k.worst()) for k in mc.criteria]
    rows, classes = [], []
    for i, d in enumerate(mc.draws):
        row = [cell(d.number), cell(d.plant_seed), cell(verdict_badge(d.case.verdict), raw=True)]
        for k, w in zip(mc.criteria, worst):
            v = k.per_draw[i] if i < len(k.per_draw) else None
            shown = fmt(None if v is None or (isinstance(v, float) and math.isnan(v)) else v)
            cls = "num beyond" if k.is_beyond(v) else "num"
            mark = " ◀ worst" if i in w else ""
            row.append(f'<td class="{cls}">{esc(shown + mark)}</td>')
        if i in linked_draws:
            row.append(cell(f'<a href="{esc(urllib.parse.quote(d.folder))}/report.html">'
                            f"{esc(d.folder)}</a>", raw=True))
        else:
            row.append(cell(f"{d.folder or 'no folder'}: no page (--draw-pages all)"
                            if d.folder else "no folder: no page"))
        rows.append(row)
        classes.append("draw-row" + ("" if d.case.verdict == "pass" else " failed"))
    return ("<p>In draw order; ◀ worst: the worst value of the criterion across the draws (the "
            "largest against a max bound, the smallest against a min one); red: beyond its "
            "bound. A draw's verdict is on its own criteria.</p>\n" +
            table(headers, rows, classes))


# ---- replay page ------------------------------------------------------------------------------

def _kind(signal):
    if signal == "cycles":
        return "cycles"
    if signal.endswith(".controlword"):
        return "controlword"
    if signal.endswith(".target_pu"):
        return "target"
    return "time"


def _amount(kind, v):
    """A difference or tolerance as the bench prints it: "2 pu", "12.0 µs"."""
    if not is_number(v):
        return "—"
    if kind == "time":
        return f"{v / 1e3:.1f} µs"
    if kind == "cycles":
        return f"{v:.0f} cycle{'' if v == 1 else 's'}"
    return f"{v:.0f} pu"


def _value(kind, v):
    """A signal's value: a controlword in hex, a SYNC time after SYNC 0 in ms, a target in pu."""
    if v is None:
        return "missing"
    if not is_number(v):
        return str(v)
    if kind == "controlword":
        return f"0x{int(v):04X}"
    if kind == "time":
        return f"{v / 1e6:.3f} ms"
    return f"{v:.0f}"


def _seconds(ns):
    return f"{ns / 1e9:.3f} s" if is_number(ns) else "—"


def replay_verdict(comparison):
    agree = comparison.get("agree")
    return "agree" if agree is True else "diverge" if agree is False else "unknown"


def _replay_badge(verdict):
    kind = verdict if verdict in ("agree", "diverge") else "other"
    return f'<span class="verdict verdict-{kind}">{esc(verdict)}</span>'


def replay_page(data):
    c = data.comparison
    verdict = replay_verdict(c)
    parts = [f"<h1>Replay {_replay_badge(verdict)}</h1>",
             f'<p class="replay-summary">{esc(_replay_sentence(data))}</p>',
             _replay_header(data),
             "<h2>First divergence</h2>", _first_divergence(data),
             "<h2>Signals</h2>", _signals_table(data),
             "<h2>Counts</h2>", _counts_table(data),
             "<h2>Input files</h2>", _replay_sources(data),
             "<h2>Plots</h2>", _plots(data),
             "<h2>Logs</h2>", _texts(data)]
    return page(f"replay: {verdict}", "\n".join(p for p in parts if p))


def _replay_sentence(data):
    c = data.comparison
    if not c:
        return "summary.json has no comparison: no verdict."
    fd = data.first_divergence
    compared = c.get("compared_cycles")
    if c.get("agree") is True:
        text = f"The outputs agree over {fmt(compared)} cycles"
        if c.get("recorded_cycles") != c.get("replayed_cycles"):
            text += (f" (the log has {fmt(c.get('recorded_cycles'))}, the replay "
                     f"{fmt(c.get('replayed_cycles'))}: within the slack at the end)")
        return text + "."
    if not fd:
        return "The outputs diverge (summary.json gives no first divergence)."
    if not is_number(fd.get("cycle")) or not isinstance(fd.get("signal"), str):
        return ("The outputs diverge (summary.json's first divergence has no cycle or signal: "
                f"{fd}).")
    kind = _kind(str(fd.get("signal", "")))
    after = data.since_sync0_s(fd.get("cycle"))
    where = (f"first divergence at cycle {fmt(fd.get('cycle'))} "
             f"({_seconds(fd.get('recorded_ns'))} in the log"
             + (f", {after:.3f} s after SYNC 0" if after is not None else "") + ")")
    if kind == "cycles":
        what = (f"the log has {fmt(fd.get('recorded'))} cycles, the replay "
                f"{fmt(fd.get('replayed'))}")
    elif fd.get("recorded") is None or fd.get("replayed") is None:
        side = "the replay" if fd.get("replayed") is None else "the log"
        what = f"{fd.get('signal')} missing in {side}"
    else:
        what = (f"{fd.get('signal')}: recorded {_value(kind, fd.get('recorded'))}, replayed "
                f"{_value(kind, fd.get('replayed'))}, difference {_amount(kind, fd.get('diff'))}"
                if kind != "controlword" else
                f"{fd.get('signal')}: recorded {_value(kind, fd.get('recorded'))}, replayed "
                f"{_value(kind, fd.get('replayed'))}")
    return f"The outputs diverge: {where}: {what}; {fmt(compared)} cycles compared."


def _replay_header(data):
    r, c = data.replay, data.comparison
    log = r.get("log")
    items = [f"<li>recorded log: <code>{esc(log if log else '(none given)')}</code>"
             + (f" (found {esc(data.log_note)}: <code>{esc(data.log_path)}</code>)"
                if data.log_note else "") + "</li>",
             f"<li>replayed bus: <code>{esc(data.results_dir / 'replay.log')}</code></li>"]
    tol = c.get("tolerances")
    if isinstance(tol, dict) and tol:
        shown = []
        for k, v in sorted(tol.items()):
            if "mask" in k and is_number(v):
                shown.append(f"{k} = 0x{int(v):04X}")
            elif k == "sync_ns" and is_number(v):
                shown.append(f"sync_ns = {fmt(v)} ({v / 1e3:g} µs)")
            else:
                shown.append(f"{k} = {fmt(v)}")
        items.append(f"<li>tolerances: {esc(', '.join(shown))}</li>")
    return '<ul class="replay-header">' + "".join(items) + "</ul>"


def _first_divergence(data):
    fd = data.first_divergence
    if not data.comparison:
        return "<p>No comparison in summary.json.</p>"
    if fd is None:
        return '<p class="no-divergence">None: every compared cycle is within tolerance.</p>'
    signal = str(fd.get("signal", "?"))
    kind = _kind(signal)
    after = data.since_sync0_s(fd.get("cycle"))
    tolerance = next((s for s in data.comparison.get("signals") or []
                      if isinstance(s, dict) and s.get("signal") == signal), {})
    if kind == "controlword":
        bound = f"mask 0x{int(tolerance['mask']):04X}" if is_number(tolerance.get("mask")) \
            else "—"
    else:
        bound = _amount(kind, tolerance.get("tolerance")) if kind != "cycles" else \
            _amount("cycles", data.comparison.get("tolerances", {}).get("cycles"))
    row = [cell(fd.get("cycle")), cell(_seconds(fd.get("recorded_ns"))),
           cell(f"{after:.3f} s" if after is not None else None), cell(signal),
           cell(_value(kind, fd.get("recorded"))), cell(_value(kind, fd.get("replayed"))),
           cell(_amount(kind, fd.get("diff")) if kind != "controlword" else "differs"),
           cell(bound)]
    return table(("cycle", "time in the log", "after SYNC 0", "signal", "recorded", "replayed",
                  "difference", "tolerance"), [row], ["first-divergence"])


def _signals_table(data):
    signals = [s for s in data.comparison.get("signals") or [] if isinstance(s, dict)]
    if not signals:
        return "<p>No signals in summary.json.</p>"
    rows, classes = [], []
    for s in signals:
        name = str(s.get("signal", "?"))
        kind = _kind(name)
        at = s.get("at_cycle")
        rec, rep = s.get("recorded_at_max"), s.get("replayed_at_max")
        values = f"{_value(kind, rec)} / {_value(kind, rep)}" if at is not None else "—"
        if kind == "controlword":
            largest = "differs" if at is not None else "equal"
            bound = f"mask 0x{int(s['mask']):04X}" if is_number(s.get("mask")) else "—"
        else:
            largest = _amount(kind, s.get("max_abs_diff"))
            bound = f"±{_amount(kind, s.get('tolerance'))}"
        over = s.get("cycles_over_tolerance")
        rows.append([cell(name), cell(largest), cell(at),
                     cell(_seconds(s.get("at_recorded_ns")) if at is not None else None),
                     cell(values), cell(over), cell(s.get("missing_cycles")),
                     cell(s.get("first_over_cycle")), cell(bound)])
        classes.append("signal-row" + (" failed" if is_number(over) and over > 0 else ""))
    return ("<p>Largest |recorded − replayed| per signal over the compared cycles, where it is "
            "first reached (cycle and its time in the log) and the two values there; cycles over "
            "the tolerance include those with the value on one side only (missing).</p>\n" +
            table(("signal", "max |diff|", "at cycle", "at (log time)", "recorded / replayed",
                   "cycles over tolerance", "missing", "first over", "tolerance"),
                  rows, classes))


COUNT_KEYS = (("frames", "frames replayed (the log's)"),
              ("plant_frames_sent", "plant frames sent"),
              ("sdo_answered", "SDO requests answered"),
              ("sdo_unanswered", "SDO requests unanswered"),
              ("malformed_lines", "malformed lines in the recorded log (bench)"))


def _counts_table(data):
    r, c = data.replay, data.comparison
    rows = [[cell(f"cycles: {k}"), cell(c.get(f"{k}_cycles"))]
            for k in ("recorded", "replayed", "compared") if f"{k}_cycles" in c]
    rows += [[cell(label), cell(r.get(key))] for key, label in COUNT_KEYS if key in r]
    known = {k for k, _ in COUNT_KEYS} | replay.KNOWN_KEYS
    rows += [[cell(f"{k} (summary field)"), cell(v)] for k, v in sorted(r.items())
             if k not in known and (is_number(v) or isinstance(v, str))]
    classes = ["count-row" + (" failed" if r.get("malformed_lines") and "malformed" in row[0]
                              else "") for row in rows]
    return table(("count", "value"), rows, classes) if rows else "<p>No counts.</p>"


def _replay_sources(data):
    items = []
    for label, s in data.sources:
        items.append(f"<li>{esc(label)}: {_source_line(s, f'<code>{esc(s.path)}</code>', 'frames')}"
                     "</li>")
    for label, text, problem in data.facts:
        cls = ' class="missing"' if problem else ""
        items.append(f"<li{cls}>{esc(label)}: {esc(text)}</li>")
    return "<ul>" + "\n".join(items) + "</ul>"
