"""Requirements traceability: which case's criteria cite which requirement of summary.json.

summary.json (`zenith-bench run --requirements`) lists the requirements at its top level,
`"requirements_source"` (the path of docs/requirements.md) and `"requirements"`, a list of
`{"id", "statement", "bound"}` in the file's order; a criterion may cite one (`"req": "PNT-1"`).
Only a case's own criteria count: a Monte Carlo case's criteria (on its statistic across the
draws) stand for its draws'.
"""
from dataclasses import dataclass, field

from . import loaders


@dataclass
class Requirement:
    id: str
    statement: str = ""
    bound: str = ""


@dataclass
class Citation:
    """The criteria of one case that cite one requirement."""

    case: loaders.Case
    criteria: list = field(default_factory=list)


@dataclass
class Trace:
    listed: bool  # summary.json has a usable "requirements" list
    source: str = ""  # "requirements_source"
    problem: str = ""  # why the list is not usable (absent, not a list)
    requirements: list = field(default_factory=list)  # Requirement, in the file's order
    citing: dict = field(default_factory=dict)  # id -> [Citation], in case order
    uncited: list = field(default_factory=list)  # (case, criterion) citing no requirement
    unknown: list = field(default_factory=list)  # (case, criterion) citing an unlisted id

    @property
    def uncovered(self):
        return [r for r in self.requirements if not self.citing.get(r.id)]

    def ids(self):
        """The requirement ids to show: the list's, else those the criteria cite."""
        if self.listed:
            return [r.id for r in self.requirements]
        return list(self.citing)


def req_of(criterion):
    """The requirement a criterion cites ('' for none)."""
    req = criterion.get("req")
    if req is None:
        return ""
    return str(req).strip()


def read_requirements(doc, path):
    """(listed, source, problem, [Requirement]) of summary.json's top level; warns on bad
    entries (named by their index) and skips them."""
    if not isinstance(doc, dict) or "requirements" not in doc:
        return False, "", "absent", []
    source = doc.get("requirements_source")
    source = source if isinstance(source, str) else ""
    given = doc["requirements"]
    if not isinstance(given, list):
        loaders.warn(f'{path}: "requirements" is {type(given).__name__}, not a list (ignored)')
        return False, source, "not a list", []
    out, seen = [], set()
    for i, entry in enumerate(given):
        if not isinstance(entry, dict) or not isinstance(entry.get("id"), str) or \
                not entry["id"].strip():
            loaders.warn(f"{path}: requirements[{i}] is not an object with an \"id\" string "
                         "(skipped)")
            continue
        rid = entry["id"].strip()
        if rid in seen:
            loaders.warn(f"{path}: requirements[{i}]: {rid} listed twice (the first kept)")
            continue
        seen.add(rid)
        out.append(Requirement(rid, str(entry.get("statement") or ""),
                               str(entry.get("bound") or "")))
    return True, source, "", out


def build(doc, cases, path):
    listed, source, problem, requirements = read_requirements(doc, path)
    trace = Trace(listed, source, problem, requirements)
    if listed:
        trace.citing = {r.id: [] for r in requirements}
    for case in cases:
        mine = {}
        for c in case.criteria:
            rid = req_of(c)
            if not rid:
                trace.uncited.append((case, c))
                continue
            if listed and rid not in trace.citing:
                trace.unknown.append((case, c))
                continue
            mine.setdefault(rid, []).append(c)
        for rid, criteria in mine.items():
            trace.citing.setdefault(rid, []).append(Citation(case, criteria))
    return trace
