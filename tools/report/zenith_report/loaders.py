"""Reads a zenith-bench results folder: summary.json, the per-case CSVs and bus.log; for a
replay folder, the candump logs.

Only summary.json is required. Every other file may be missing or partly broken: the loaders
record what became of it in a Source (shown on the page) instead of raising.
"""
import json
import pathlib
import re
import sys
from dataclasses import dataclass, field

import numpy as np

# Malformed lines named one by one (page and stderr); beyond that they are only counted, so a
# corrupted 1 M-line log cannot flood either.
MAX_NAMED = 10

KNOWN_CASE_KEYS = {"name", "verdict", "wall_s", "error", "metrics", "criteria", "notes", "xfail",
                   "monte_carlo", "draws"}
# A Monte Carlo draw's own fields (shown on its page's header, not as unknown case fields).
DRAW_KEYS = {"draw", "plant_seed", "folder"}


class InputError(Exception):
    """RESULTS_DIR or summary.json is missing or unreadable: nothing to report (exit 2)."""


@dataclass
class Source:
    """What became of one input file: loaded, missing or unusable, and the lines skipped."""

    path: pathlib.Path
    status: str = "ok"  # "ok", "missing" or "unusable"
    detail: str = ""
    optional: bool = False  # missing is normal (os_floor.json): not shown as a problem
    rows: int = 0
    malformed: int = 0
    named: list = field(default_factory=list)  # (line number, reason) of the first few

    @property
    def ok(self):
        return self.status == "ok"

    def skip(self, line, reason):
        """A malformed line (`line` its number) or JSON entry (`line` says where) left out."""
        self.malformed += 1
        if len(self.named) < MAX_NAMED:
            self.named.append((line, reason))
            if isinstance(line, int):
                warn(f"{self.path}:{line}: {reason} (line skipped)")
            else:
                warn(f"{self.path}: {line}: {reason} (skipped)")

    def fail(self, status, detail):
        self.status, self.detail = status, detail
        if status != "missing":
            warn(f"{self.path}: {detail}")


@dataclass
class Table:
    """Numeric CSV columns by header name; absent columns are simply not in `columns`."""

    source: Source
    columns: dict = field(default_factory=dict)

    def has(self, *names):
        return all(n in self.columns for n in names)

    def __getitem__(self, name):
        return self.columns[name]

    def __len__(self):
        return self.source.rows


@dataclass
class Case:
    """One entry of summary.json, with the fields the report knows normalised."""

    name: str
    verdict: str
    wall_s: object = None
    error: str = ""
    metrics: dict = field(default_factory=dict)
    criteria: list = field(default_factory=list)
    extra_numbers: dict = field(default_factory=dict)  # unknown keys with numeric values
    extra_text: dict = field(default_factory=dict)  # unknown keys with strings ("time", "bus")
    notes: list = field(default_factory=list)  # "notes": what happened that metrics do not say
    os_floor: object = None  # the "os_floor" object (dict), or None when absent or null
    has_os_floor_key: bool = False  # "os_floor" present, even as null
    xfail: str = ""  # the expected-failure reason (verdicts xfail, xpass)
    index: int = 0  # position in summary.json's "cases" list
    entry: dict = field(default_factory=dict)  # the summary.json entry as it is

    @property
    def is_monte_carlo(self):
        """The bench ran N draws of it ("monte_carlo" and its "draws" list)."""
        return "monte_carlo" in self.entry or "draws" in self.entry


def warn(message):
    print(f"zenith-report: {message}", file=sys.stderr)


def is_number(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def read_summary_doc(results_dir):
    """RESULTS_DIR/summary.json parsed, whatever it holds; raises InputError naming the file."""
    results_dir = pathlib.Path(results_dir)
    if not results_dir.is_dir():
        raise InputError(f"{results_dir}: no such results directory")
    path = results_dir / "summary.json"
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"{path}: missing (is {results_dir} a zenith-bench results folder?)")
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: unreadable: {e}")
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"{path}:{e.lineno}: invalid JSON: {e.msg}")


def replay_of(doc):
    """The "replay" object of a `zenith-bench replay` summary, or None for a campaign's."""
    if isinstance(doc, dict) and isinstance(doc.get("replay"), dict):
        return doc["replay"]
    return None


def read_summary(results_dir, doc=None):
    """The cases of RESULTS_DIR/summary.json (`doc`: already parsed); raises InputError."""
    path = pathlib.Path(results_dir) / "summary.json"
    if doc is None:
        doc = read_summary_doc(results_dir)
    if not isinstance(doc, dict) or not isinstance(doc.get("cases"), list):
        if isinstance(doc, dict) and "replay" in doc:
            raise InputError(f'{path}: "replay" is not an object (nor is there a "cases" list)')
        raise InputError(f'{path}: no "cases" list (nor a "replay" object) at the top level')
    cases = []
    for i, entry in enumerate(doc["cases"]):
        if not isinstance(entry, dict):
            warn(f"{path}: cases[{i}] is not an object (skipped)")
            continue
        cases.append(case_of(entry, i))
    extras = {k: v for k, v in doc.items() if k != "cases" and is_number(v)}
    return cases, extras


def progress_of(doc):
    """'' for a finished campaign, else what summary.json says is left: its "complete" false
    (the bench rewrites it after each case) and "cases_not_run"."""
    if doc.get("complete") is not False:
        return ""
    left = doc.get("cases_not_run")
    left = [str(n) for n in left] if isinstance(left, list) else []
    shown = ", ".join(left[:10]) + (f" and {len(left) - 10} more" if len(left) > 10 else "")
    return (f'the campaign is not complete (summary.json "complete": false): {len(left)} not '
            "run yet" + (f" ({shown})" if left else ""))


def case_of(entry, index, name=None, known_extra=()):
    """A Case of a summary.json entry (a case, or a Monte Carlo draw with `name` given)."""
    metrics = entry.get("metrics")
    criteria = entry.get("criteria")
    notes = entry.get("notes")
    if isinstance(notes, str):
        notes = [notes]
    floor = entry.get("os_floor")
    # An "os_floor" object is shown as such; any other non-null value (a bare number) stays an
    # unknown case field, shown with the metrics.
    known = KNOWN_CASE_KEYS | set(known_extra) | \
        ({"os_floor"} if floor is None or isinstance(floor, dict) else set())
    xfail = entry.get("xfail")
    return Case(
        name=name or str(entry.get("name") or f"case-{index + 1}"),
        verdict=str(entry.get("verdict", "unknown")),
        wall_s=entry.get("wall_s"),
        error=str(entry.get("error") or ""),
        metrics=dict(metrics) if isinstance(metrics, dict) else {},
        criteria=[c for c in criteria if isinstance(c, dict)] if isinstance(criteria, list) else [],
        extra_numbers={k: v for k, v in entry.items() if k not in known and is_number(v)},
        extra_text={k: v for k, v in entry.items() if k not in known and isinstance(v, str)},
        notes=[str(n) for n in notes] if isinstance(notes, list) else [],
        os_floor=dict(floor) if isinstance(floor, dict) else None,
        has_os_floor_key="os_floor" in entry,
        xfail="" if xfail is None else str(xfail),
        index=index,
        entry=entry,
    )


def why_not(table, names):
    """Why `table` cannot give `names`: the file's problem or the absent columns; '' if it can."""
    if not table.source.ok:
        return f"{table.source.path.name} {table.source.detail}"
    if len(table) == 0:
        return f"{table.source.path.name} has no data rows"
    absent = [n for n in names if n not in table.columns]
    return f"{table.source.path.name} has no column {', '.join(absent)}" if absent else ""


def read_csv(path, wanted, blank_is_nan=()):
    """The `wanted` columns of a headed CSV as float arrays, read by header name.

    A row whose field count differs from the header's or whose wanted field is not a number
    is skipped and counted; an empty field of a column in `blank_is_nan` (the bench writes
    none there for "no value") is NaN. The bench writes plain CSV (no quoting), so a split
    suffices and is faster than the csv module on 60 000 rows.
    """
    source = Source(pathlib.Path(path))
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            return _read_csv_lines(f, source, wanted, set(blank_is_nan))
    except FileNotFoundError:
        source.fail("missing", "missing")
    except OSError as e:
        source.fail("unusable", f"unreadable: {e}")
    return Table(source)


def _read_csv_lines(f, source, wanted, blank_is_nan):
    header_line = f.readline()
    if not header_line.strip():
        source.fail("unusable", "empty (no header line)")
        return Table(source)
    header = [h.strip() for h in header_line.rstrip("\r\n").split(",")]
    picked = [(name, header.index(name)) for name in wanted if name in header]
    blanks = [i for name, i in picked if name in blank_is_nan]
    values = [[] for _ in picked]
    width = len(header)
    accepted = 0
    for number, line in enumerate(f, start=2):
        fields = line.rstrip("\r\n").split(",")
        if len(fields) == 1 and not fields[0].strip():
            continue  # a blank line (e.g. at the end) carries no sample
        if len(fields) != width:
            source.skip(number, f"{len(fields)} fields, the header has {width}")
            continue
        for i in blanks:
            fields[i] = fields[i] or "nan"
        try:
            row = [float(fields[i]) for _, i in picked]
        except ValueError:
            bad = next(n for n, i in picked if not _parses(fields[i]))
            source.skip(number, f"{bad} is {fields[header.index(bad)]!r}, not a number")
            continue
        for column, v in zip(values, row):
            column.append(v)
        accepted += 1
    source.rows = accepted
    return Table(source, {name: np.array(v, dtype=float) for (name, _), v in zip(picked, values)})


def _parses(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


@dataclass
class OsFloor:
    """A cyclictest --json run: its latency histogram (µs bucket → count) summed over threads."""

    source: Source
    latency_us: np.ndarray = None  # bucket values with a non-zero count, ascending
    counts: np.ndarray = None
    cycles: int = 0
    min_us: object = None
    max_us: object = None
    avg_us: object = None
    overflows: int = 0  # cycles beyond the histogram's range (-h), counted at max_us
    threads: int = 0
    cmdline: str = ""

    @property
    def has_histogram(self):
        return self.counts is not None and self.counts.sum() > 0

    def weighted(self):
        """(latencies, counts) for statistics: the histogram plus its overflows at max_us."""
        if not self.overflows or not is_number(self.max_us):
            return self.latency_us, self.counts
        return (np.append(self.latency_us, float(self.max_us)),
                np.append(self.counts, self.overflows))


def read_os_floor(path):
    """os_floor.json, the `cyclictest --json` output of the case's machine (optional file).

    cyclictest 2.40 writes {"thread": {"0": {"histogram": {"31": 3, ...}, "cycles", "min",
    "max", "avg", ...}}, "cmdline:": ...}: histogram keys are latencies in µs with a non-zero
    count; a run without -h has no histogram. Several threads are merged.
    """
    floor = OsFloor(Source(pathlib.Path(path), optional=True))
    source = floor.source
    try:
        doc = json.loads(pathlib.Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        source.fail("missing", "missing")
        return floor
    except (OSError, UnicodeDecodeError) as e:
        source.fail("unusable", f"unreadable: {e}")
        return floor
    except json.JSONDecodeError as e:
        source.fail("unusable", f"line {e.lineno}: invalid JSON: {e.msg}")
        return floor
    threads = doc.get("thread") if isinstance(doc, dict) else None
    if not isinstance(threads, dict) or not threads:
        source.fail("unusable", 'no "thread" object (not cyclictest --json output?)')
        return floor
    buckets = {}
    mins, maxs, avgs = [], [], []
    for name, t in sorted(threads.items()):
        if not isinstance(t, dict):
            source.skip(f"thread {name}", "not an object")
            continue
        floor.threads += 1
        cycles = t.get("cycles")
        floor.cycles += int(cycles) if is_number(cycles) else 0
        hist = t.get("histogram")
        if isinstance(hist, dict):
            for key, count in hist.items():
                try:
                    value, n = int(key), int(count)
                except (TypeError, ValueError):
                    source.skip(f"thread {name}", f"histogram entry {key!r}: {count!r}")
                    continue
                buckets[value] = buckets.get(value, 0) + n
        for out, key in ((mins, "min"), (maxs, "max"), (avgs, "avg")):
            if is_number(t.get(key)):
                out.append(t[key])
    if floor.threads == 0:
        source.fail("unusable", "no usable thread entry")
        return floor
    floor.min_us = min(mins) if mins else None
    floor.max_us = max(maxs) if maxs else None
    floor.avg_us = sum(avgs) / len(avgs) if avgs else None
    floor.cmdline = str(doc.get("cmdline:") or doc.get("cmdline") or "")
    if buckets:
        order = sorted(buckets)
        floor.latency_us = np.array(order, dtype=float)
        floor.counts = np.array([buckets[v] for v in order], dtype=np.int64)
        floor.overflows = max(0, floor.cycles - int(floor.counts.sum()))
    source.rows = floor.cycles
    return floor


def read_text(path, max_lines=200):
    """The last `max_lines` lines of a small text artifact (stderr, yaml), or None if missing."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            lines = f.readlines()
    except OSError:
        return None
    cut = len(lines) - max_lines
    text = "".join(lines[-max_lines:])
    return f"[... {cut} earlier lines not shown]\n{text}" if cut > 0 else text


# ---- candump -L logs for a replay: every line checked, the wanted frames decoded -----------
#
# As the bench's reader (can_frames/log/log_line.cpp): "(seconds.fraction) interface frame
# [R|T]", the frame "III#DATA" (3 hex digits, 0..7FF) or "IIIIIIII#DATA" (8, extended or error),
# DATA up to 8 hex byte pairs (each optionally after a '.') or "R[len]" (a remote request), an
# optional raw DLC "_X"; blank lines and lines whose first field starts with '#' are skipped.
# The whole file is matched with regular expressions (C speed; each line is matched from the
# newline before it, a literal the engine finds fast), the wanted frames decoded with numpy: a
# 1 M-frame log takes about a second and a half.

# Possessive quantifiers (Python 3.11): a field never gives characters back, which saves the
# engine its backtracking on the many lines that fail a wanted-id pattern.
_TS = rb"\((-?)(\d++)\.(\d{1,9})\)"
_ANY_ID = rb"(?:[0-7][0-9A-Fa-f]{2}|[0-3][0-9A-Fa-f]{7})"
# The raw DLC "_X" only after 8 bytes (or "R8"); captured with the data, dropped when decoding.
_DATA = (rb"([Rr](?:[0-7]|8(?:_[9A-Fa-f])?)?|(?:\.?[0-9A-Fa-f]{2}){8}+\.?(?:_[9A-Fa-f])?"
         rb"|(?:\.?[0-9A-Fa-f]{2}){0,7}+\.?)")
_TAIL = rb"(?:[ \t]++[RrTt])?[ \t\r]*+(?![^\n])"  # then the line's end
_HEAD = rb"\n[ \t]*+" + _TS + rb"[ \t]++\S++[ \t]++"
_VALID = re.compile(_HEAD + _ANY_ID + b"#" + _DATA + _TAIL)
_SKIPPED = re.compile(rb"\n[ \t\r]*+(?:#[^\n]*+)?(?![^\n])")
_HEX = np.zeros(256, dtype=np.uint8)  # ASCII hex digit → value (NUL padding → 0)
for _i, _c in enumerate(b"0123456789abcdef"):
    _HEX[_c] = _HEX[bytes([_c]).upper()[0]] = _i


@dataclass
class CanFrames:
    """The wanted frames of a candump -L log, in file order (the bus's)."""

    source: Source
    start_ns: int = 0  # the log's first frame: the bench counts log time from it
    t_ns: np.ndarray = None  # int64
    can_id: np.ndarray = None  # int64 (standard identifiers only)
    rtr: np.ndarray = None  # bool: a remote request
    length: np.ndarray = None  # data bytes (0 for a remote request)
    data: np.ndarray = None  # (n, 8) uint8, zero-padded


def _id_pattern(can_id):
    return b"".join(b"[" + bytes([c]) + bytes([c]).upper() + b"]" if chr(c).isalpha()
                    else bytes([c]) for c in can_id.lower().encode("ascii"))


def read_can_frames(path, ids):
    """The frames of `ids` (3-digit hex strings, standard frames) of a candump -L log.

    Malformed lines are counted (the first MAX_NAMED named with their number); `source.rows`
    is the number of good frames.
    """
    source = Source(pathlib.Path(path))
    frames = CanFrames(source)
    try:
        data = pathlib.Path(path).read_bytes()
    except FileNotFoundError:
        source.fail("missing", "missing")
        data = None
    except IsADirectoryError:
        source.fail("unusable", "is a directory")
        data = None
    except OSError as e:
        source.fail("unusable", f"unreadable: {e}")
        data = None
    if data is None:
        return _decode(frames, [])
    # Every line, the first too, after a newline; a final newline leaves an empty "line" that
    # _SKIPPED counts: not a line.
    body = b"\n" + data
    final = 1 if data.endswith(b"\n") else 0
    lines = body.count(b"\n") - final
    skipped = sum(1 for _ in _SKIPPED.finditer(body)) - final
    good = _VALID.subn(b"", body)[1]
    source.rows = good
    if lines - skipped - good:
        _name_malformed(body, source)
        source.malformed = lines - skipped - good
    first = _VALID.search(body)
    if first:
        frames.start_ns = int(_stamp_ns([first.group(1)], [first.group(2)],
                                        [first.group(3)])[0])
    wanted = re.compile(_HEAD + b"(" + b"|".join(_id_pattern(i) for i in ids) + b")#" + _DATA +
                        _TAIL)
    return _decode(frames, wanted.findall(body))


def _decode(frames, found):
    """Fills `frames` from the regex groups (sign, seconds, fraction, id, data) of each frame."""
    n = len(found)
    sign, seconds, fraction, ids, payload = (list(c) for c in zip(*found)) if n else ([],) * 5
    frames.t_ns = _stamp_ns(sign, seconds, fraction)
    frames.can_id = np.zeros(n, dtype=np.int64)
    spelled = np.array(ids, dtype="S3")
    for text in set(ids):  # a few spellings ("080", "201", ...): one comparison each
        frames.can_id[spelled == text] = int(text, 16)
    if any(b"." in p or b"_" in p for p in payload):  # byte separators, raw DLC (rare)
        payload = [p.partition(b"_")[0].replace(b".", b"") for p in payload]
    chars = np.frombuffer(np.array(payload, dtype="S16").tobytes(), dtype=np.uint8) \
        .reshape(n, 16)
    frames.rtr = (chars[:, 0] == ord("R")) | (chars[:, 0] == ord("r"))
    frames.length = np.where(frames.rtr, 0, (chars != 0).sum(axis=1) // 2).astype(np.int64)
    nibbles = np.where(frames.rtr[:, None], 0, _HEX[chars])
    frames.data = ((nibbles[:, 0::2] << 4) | nibbles[:, 1::2]).astype(np.uint8)
    return frames


def _stamp_ns(sign, seconds, fraction):
    """Times in integer ns from the timestamp's parts (bytes): exact whatever the log's span."""
    if not len(seconds):
        return np.array([], dtype=np.int64)
    digits = np.frombuffer(np.array(fraction, dtype="S9").tobytes(), dtype=np.uint8) \
        .reshape(len(fraction), 9).astype(np.int64)
    fraction_ns = (np.where(digits > 0, digits - ord("0"), 0) *
                   10 ** np.arange(8, -1, -1, dtype=np.int64)).sum(axis=1)
    ns = np.array(seconds).astype(np.int64) * 1_000_000_000 + fraction_ns
    return np.where(np.array(sign) == b"-", -ns, ns)


def _name_malformed(body, source):
    """Names the first malformed lines (only called when there are some)."""
    for number, line in enumerate(body[1:].split(b"\n"), start=1):
        if len(source.named) >= MAX_NAMED:
            return
        if _SKIPPED.fullmatch(b"\n" + line) or _VALID.fullmatch(b"\n" + line):
            continue
        source.skip(number, _candump_reason(line.decode("ascii", "replace")))


def _candump_reason(line):
    fields = line.split()
    if len(fields) < 3:
        return f"expected '(timestamp) interface frame', found {len(fields)} field" + \
            ("" if len(fields) == 1 else "s")
    if len(fields) > 4:
        return f"unexpected {fields[4]!r} after the frame and direction"
    if not re.fullmatch(_TS.decode(), fields[0]):
        return f"timestamp {fields[0]!r} is not of the form (seconds.fraction)"
    if len(fields) == 4 and fields[3] not in ("R", "r", "T", "t"):
        return f"unexpected {fields[3]!r} after the frame (a direction is R or T)"
    return f"frame {fields[2]!r} is not a classic CAN frame id#data"
