"""A replay folder's page: the bench's comparison (summary.json) and the two logs' plots."""
from . import replay
from .loaders import is_number
from .pages import cell, esc, fmt, page, plots_html, source_line, table, texts_html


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
             "<h2>Plots</h2>", plots_html(data),
             "<h2>Logs</h2>", texts_html(data)]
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
        items.append(f"<li>{esc(label)}: {source_line(s, f'<code>{esc(s.path)}</code>', 'frames')}"
                     "</li>")
    for label, text, problem in data.facts:
        cls = ' class="missing"' if problem else ""
        items.append(f"<li{cls}>{esc(label)}: {esc(text)}</li>")
    return "<ul>" + "\n".join(items) + "</ul>"
