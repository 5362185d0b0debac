"""The campaign page: a row per case, and the requirements they cite."""
import urllib.parse

from .pages import (KEY_METRICS, bound_of, cell, describe_failure, esc, expectation, fmt,
                    meaning, page, table, verdict_badge)
from .traceability import req_of


# ---- campaign page ------------------------------------------------------------------------

def campaign_page(results_dir, cases, extras, linked, trace=None, mcs=None, progress=""):
    """`linked`: names of the cases whose page exists; `trace` a traceability.Trace; `mcs` the
    Monte Carlo cases' monte_carlo.MonteCarlo by name; `progress` loaders.progress_of's line."""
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
            f'<p class="missing campaign-progress">{esc(progress)}</p>' if progress else "",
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
    (≤ bound) ✔", the value summary.json's."""
    c = k.criterion
    bound = f" ({k.sign} {fmt(k.limit)})" if k.sign else ""
    mark = "✔" if c.get("passed") else "✘"
    return f"{k.statistic or '?'} of {k.metric} = {fmt(k.value)}{bound} {mark}"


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
