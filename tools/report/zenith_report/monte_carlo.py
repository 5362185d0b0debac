"""A Monte Carlo case of summary.json: N draws of one case, each its own run and folder.

The entry (bench/run/monte_carlo.cpp, summary_json.cpp):

    {"name", "verdict", "monte_carlo": {"draws": N, "seed": S}, "metrics": {},
     "criteria": [{"metric", "req", "over_draws": "max"|"p95"|"mean"|"min", "max"|"min": bound,
                   "value": the statistic, "passed", "draw_values": [per draw, null: none]}],
     "draws": [{"draw", "plant_seed", "folder", "verdict", "wall_s", "metrics", "criteria",
                "error"}, ...]}

Each draw's files are in RESULTS_DIR/<case>/<folder>/. Whatever is malformed is warned about
(naming summary.json and the case or draw) and left out; nothing here raises. The statistic
across the draws is the bench's ("value"): nothing here recomputes it.
"""
import math
import pathlib
import traceback
from dataclasses import dataclass, field

from . import loaders

STATISTICS = ("max", "p95", "mean", "min")


@dataclass
class Draw:
    position: int  # index in the "draws" list
    number: int  # its "draw" (the position when absent)
    case: loaders.Case  # the draw's entry as a case named "<case> draw N"
    plant_seed: object = None
    folder: str = ""  # its folder name in the case's folder ("" when unusable: no page)
    folder_exists: bool = False


@dataclass
class Criterion:
    """A criterion on a statistic across the draws, with the draws' values."""

    criterion: dict
    sign: str = None  # "≤", "≥" (pages.bound_of), None when unknown
    limit: object = None
    statistic: str = ""  # over_draws as given
    values: list = field(default_factory=list)  # float (NaN: no value), as the histogram has it
    per_draw: list = field(default_factory=list)  # value of Draw k (NaN: none), per draw
    png: bytes = None
    note: str = ""  # why the histogram is not drawn

    @property
    def metric(self):
        return str(self.criterion.get("metric", "?"))

    @property
    def value(self):
        return self.criterion.get("value")

    @property
    def max_bound(self):
        return self.sign is not None and "≤" in self.sign

    def is_beyond(self, v):
        """Whether value `v` is outside the bound (False for no value or no bound)."""
        if not loaders.is_number(v) or not math.isfinite(v) or not loaders.is_number(self.limit):
            return False
        return v > self.limit if self.max_bound else v < self.limit

    def worst(self):
        """The draw positions holding the worst finite value (the largest against a max bound,
        the smallest against a min one), or []."""
        finite = [(v, k) for k, v in enumerate(self.per_draw) if math.isfinite(v)]
        if not finite or self.sign is None:
            return []
        target = max(finite)[0] if self.max_bound else min(finite)[0]
        return [k for v, k in finite if v == target]


@dataclass
class MonteCarlo:
    case: loaders.Case
    planned: object = None  # monte_carlo.draws
    seed: object = None
    draws: list = field(default_factory=list)  # Draw
    draws_usable: bool = False  # "draws" is a list
    criteria: list = field(default_factory=list)  # Criterion
    problems: list = field(default_factory=list)  # the warnings, also shown on the page

    @property
    def failed(self):
        """Draws that failed their own criteria (verdict fail), as the bench counts them."""
        return sum(d.case.verdict == "fail" for d in self.draws)

    @property
    def errors(self):
        return sum(d.case.verdict == "error" for d in self.draws)

    def counts_text(self):
        n = len(self.draws) if self.draws_usable else None
        text = (f"{n} draw{'' if n == 1 else 's'}" if n is not None else "draws unknown")
        if loaders.is_number(self.planned) and n is not None and n != self.planned:
            text += f" of {self.planned}"
        if n is not None:
            text += f", {self.failed} failed their own criteria"
            if self.errors:
                text += f", {self.errors} could not run (error)"
        return text


def default_folder(number, planned):
    """The bench's draw folder name (monte_carlo.cpp draw_folder): draw-00, draw-001, ..."""
    width = max(2, len(str(int(planned) - 1))) if loaders.is_number(planned) and planned > 0 \
        else 2
    return f"draw-{number:0{width}d}"


def _safe(name):
    return isinstance(name, str) and name not in ("", ".", "..") and "/" not in name and \
        "\\" not in name


def parse(case, results_dir, bound_of):
    """The MonteCarlo of a case whose entry has "monte_carlo" or "draws" (see the module doc).

    `bound_of` gives a criterion's (sign, limit) as the pages show it.
    """
    results_dir = pathlib.Path(results_dir)
    summary = results_dir / "summary.json"
    where = f"{summary}: case {case.name!r}"
    mc = MonteCarlo(case)

    def problem(text):
        mc.problems.append(text)
        loaders.warn(f"{where}: {text}")

    spec = case.entry.get("monte_carlo")
    if isinstance(spec, dict):
        mc.planned, mc.seed = spec.get("draws"), spec.get("seed")
        if not (loaders.is_number(mc.planned) and mc.planned >= 1 and
                float(mc.planned).is_integer()):
            problem(f"monte_carlo.draws is {mc.planned!r}, not a count of draws")
            mc.planned = None
    else:
        problem('"monte_carlo" is ' + ("absent" if spec is None else
                                        f"{type(spec).__name__}, not an object") +
                ": draws and seed unknown")
    _parse_draws(mc, results_dir, problem, where)
    expected = len(mc.draws) if mc.draws_usable else mc.planned
    for k, c in enumerate(case.criteria):
        mc.criteria.append(_criterion(mc, k, c, expected, bound_of, problem))
    return mc


def _parse_draws(mc, results_dir, problem, where):
    case = mc.case
    given = case.entry.get("draws")
    if not isinstance(given, list):
        problem('"draws" is ' + ("absent" if given is None else
                                  f"{type(given).__name__}, not a list") +
                ": no draw table and no draw pages")
        return
    mc.draws_usable = True
    folder_of_case = results_dir / case.name
    numbers = set()
    for i, entry in enumerate(given):
        if not isinstance(entry, dict):
            problem(f"draws[{i}] is {type(entry).__name__}, not an object (skipped)")
            continue
        number = entry.get("draw", i)
        if not (loaders.is_number(number) and float(number).is_integer() and number >= 0):
            problem(f"draws[{i}]: \"draw\" is {number!r}, not a draw number (taken as {i})")
            number = i
        number = int(number)
        if number in numbers:
            problem(f"draws[{i}]: draw {number} listed twice")
        numbers.add(number)
        name = f"{case.name} draw {number}"
        draw = Draw(i, number, loaders.case_of(entry, i, name=name, known_extra=loaders.DRAW_KEYS),
                    plant_seed=entry.get("plant_seed"))
        if "time" not in draw.case.extra_text and "time" in case.extra_text:
            draw.case.extra_text["time"] = case.extra_text["time"]
        folder = entry.get("folder")
        if folder is None:
            folder = default_folder(number, mc.planned)
            problem(f"draws[{i}] ({name}) has no \"folder\": taken as {folder}")
        if not _safe(folder):
            problem(f"draws[{i}] ({name}): folder {folder!r} is not a folder name: no draw page")
            folder = ""
        draw.folder = folder
        if folder:
            path = folder_of_case / folder
            draw.folder_exists = path.is_dir()
            if not draw.folder_exists:
                mc.problems.append(f"{path}: missing: the folder of {name} (draws[{i}], verdict "
                                   f"{draw.case.verdict}); its page says what is missing")
                loaders.warn(f"{path}: missing: the folder of {name} ({where}, draws[{i}], "
                             f"verdict {draw.case.verdict})")
        mc.draws.append(draw)
    if not mc.draws:
        problem('"draws" lists no draw')


def _number_or_nan(v):
    return float(v) if loaders.is_number(v) else math.nan


def _own_value(draw, k, criterion):
    """Draw `draw`'s value of the case's criterion `k`: its own criterion k when it is the same
    metric (as the bench folds them), else its first of that metric; NaN for none."""
    own = draw.case.criteria
    metric = criterion.get("metric")
    if k < len(own) and own[k].get("metric") == metric:
        return _number_or_nan(own[k].get("value"))
    same = [c for c in own if c.get("metric") == metric]
    return _number_or_nan(same[0].get("value")) if same else math.nan


def _criterion(mc, k, c, expected, bound_of, problem):
    out = Criterion(c)
    out.sign, out.limit = bound_of(c)
    label = f"criteria[{k}] ({out.metric})"
    out.statistic = str(c.get("over_draws") or "")
    if out.statistic not in STATISTICS:
        problem(f"{label}: over_draws is {c.get('over_draws')!r}, not one of "
                f"{', '.join(STATISTICS)}")
    given = c.get("draw_values")
    own = [_own_value(d, k, c) for d in mc.draws]
    if isinstance(given, list):
        values = []
        for j, v in enumerate(given):
            if v is None or loaders.is_number(v):
                values.append(_number_or_nan(v))
            else:
                values.append(math.nan)
                problem(f"{label}: draw_values[{j}] is {v!r}, not a number (taken as no value)")
        if expected is not None and len(given) != expected:
            problem(f"{label}: draw_values has {len(given)} value"
                    f"{'' if len(given) == 1 else 's'} for {expected} draw"
                    f"{'' if expected == 1 else 's'}: the draw table shows each draw's own "
                    "value")
            out.per_draw = own
        else:
            out.per_draw = values if len(values) == len(mc.draws) else own
        out.values = values
    else:
        problem(f"{label}: draw_values is " + ("absent" if given is None else
                                                f"{type(given).__name__}, not a list") +
                ": the values are each draw's own")
        out.values = out.per_draw = own
    return out


def draw_histograms(mc):
    """Renders each criterion's histogram (or says why not); returns the internal errors."""
    from . import plots  # matplotlib only for the pages written, not for the campaign's rows

    errors = 0
    for k in mc.criteria:
        if not any(math.isfinite(v) for v in k.values):
            k.note = "no draw has a value" if k.values else "no draw values"
            continue
        statistic = k.value if loaders.is_number(k.value) and math.isfinite(k.value) else None
        n = len(k.values)
        title = f"{k.metric} across {n} draw{'' if n == 1 else 's'}"
        try:
            k.png = plots.draws_histogram(
                k.metric, k.values,
                (k.sign, k.limit, k.max_bound) if loaders.is_number(k.limit) else None,
                None if statistic is None else
                (f"{k.statistic or 'statistic'} (summary.json)", statistic), title)
        except Exception as e:  # noqa: BLE001 (a plot's bug must not cost the page)
            errors += 1
            loaders.warn(f"{mc.case.name}: internal error in the histogram of {k.metric!r}:\n"
                         f"{traceback.format_exc()}")
            k.note = f"internal error while plotting: {e!r}"
    return errors
