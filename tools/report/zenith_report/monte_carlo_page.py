"""A Monte Carlo case's page: its criteria on the bench's statistics across the draws, the
draws' values (summary.json) as histograms, and the draws table."""
import base64
import math
import urllib.parse

from .pages import (CAMPAIGN_LINK, cell, esc, expectation_html, fmt, meaning, notes_html, page,
                    table, verdict_badge)
from .traceability import req_of


# ---- Monte Carlo case page ----------------------------------------------------------------

def monte_carlo_page(mc, linked_draws):
    """The page of a Monte Carlo case (monte_carlo.MonteCarlo); `linked_draws`: positions of
    the draws whose page exists."""
    case = mc.case
    parts = [CAMPAIGN_LINK,
             f"<h1>{esc(case.name)} {verdict_badge(case.verdict)}</h1>",
             _mc_header(mc), expectation_html(case), notes_html(case), _mc_problems(mc),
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
    """The criterion's statistic as summary.json gives it, and how many draws have a value."""
    n = len(k.values)
    valued = sum(1 for v in k.values if math.isfinite(v))
    return (f"{k.metric} across {n} draw{'' if n == 1 else 's'} ({valued} with a value): "
            f"the bench's {k.statistic or '?'} (summary.json): {fmt(k.value)} "
            f"(bound {_bound_text(k.sign, k.limit)})")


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
                   f"the bench's {esc(k.statistic or 'statistic')} (summary.json)."
                   "</figcaption></figure>")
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
