"""Scenario files: locate, parse (TOML) and validate into frozen dataclasses.

``load_scenario(NAME_OR_PATH)``: a bare name is ``scenarios/NAME.toml``; anything with a
path separator or a ``.toml`` suffix is a file. The top-level key ``kind`` picks the parser
from :data:`KIND_PARSERS`; another module adds a kind with :func:`register_kind` (the
robot kind's module is imported on demand, see :data:`KIND_MODULES`).

Every mistake raises :class:`cslearn.errors.ScenarioError` naming the file, the key and,
where there is a closed set, the valid choices. Parsers read their table through
:class:`Table`, which also rejects keys nobody read.

Keys every kind shares: ``kind``, ``description``, ``seed`` (0), ``learners`` (all four),
``window`` (objects without error or description change that confirm convergence),
``max_objects``, and ``[params.LEARNER]`` (learner parameters, e.g. ``d``/``c`` of cs-ibl).
"""

from __future__ import annotations

import importlib
import tomllib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cslearn.domains.synthetic import COST_CONDITIONS, ConceptSyntaxError, parse_concept
from cslearn.domains.table import TableObject
from cslearn.errors import CSHeroError, ScenarioError
from cslearn.features import Feature, Kind
from cslearn.learners import LEARNERS
from hero_sim.paths import SCENARIOS_DIR

_MISSING = object()


class Table:
    """Typed reads from one TOML table that remember which keys were read.

    Args:
        data: the table.
        source: the scenario file (for messages).
        prefix: the dotted path of this table ("" at the top level).
    """

    def __init__(self, data: Mapping[str, Any], source: str, prefix: str = ""):
        self.data, self.source, self.prefix = dict(data), source, prefix
        self.read: set[str] = set()

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name: str | None, problem: str) -> ScenarioError:
        return ScenarioError(self.source, self.key(name) if name else (self.prefix or None), problem)

    def has(self, name: str) -> bool:
        return name in self.data

    def get(self, name: str, types: type | tuple[type, ...], default: Any = _MISSING,
            what: str | None = None) -> Any:
        """The value of ``name``, checked against ``types`` (bool is never an int here)."""
        self.read.add(name)
        if name not in self.data:
            if default is _MISSING:
                raise self.error(name, "is required")
            return default
        value = self.data[name]
        types_t = types if isinstance(types, tuple) else (types,)
        is_bool = isinstance(value, bool)
        ok = isinstance(value, types_t) and (bool in types_t or not is_bool)
        if not ok:
            raise self.error(name, f"must be {what or _type_names(types_t)}, not {value!r}")
        return value

    def integer(self, name: str, default: Any = _MISSING, minimum: int | None = None) -> int:
        v = self.get(name, int, default, "an integer")
        if minimum is not None and v < minimum:
            raise self.error(name, f"must be >= {minimum}, not {v}")
        return v

    def choice(self, name: str, choices, default: Any = _MISSING) -> str:
        v = self.get(name, str, default, "a string")
        if v not in choices:
            raise self.error(name, f"unknown value {v!r}; valid choices: {', '.join(sorted(choices))}")
        return v

    def table(self, name: str, default: Any = _MISSING) -> "Table | None":
        v = self.get(name, dict, default, "a table")
        return None if v is None else Table(v, self.source, self.key(name))

    def finish(self) -> None:
        """Reject keys that no parser read."""
        extra = [k for k in self.data if k not in self.read]
        if extra:
            raise self.error(
                extra[0], f"unknown key; valid keys here: {', '.join(sorted(self.read))}"
            )


def _type_names(types) -> str:
    names = {int: "an integer", float: "a number", str: "a string", bool: "true or false",
             list: "a list", dict: "a table"}
    return " or ".join(names.get(t, t.__name__) for t in types)


# ---- common keys ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Common:
    """Keys shared by every kind of scenario."""

    name: str
    source: str
    kind: str
    description: str = ""
    seed: int = 0
    learners: tuple[str, ...] = ("cs-id3", "id3", "cs-ibl", "ibl")
    params: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    window: int = 100
    max_objects: int = 3000


def read_common(t: Table, name: str, kind: str, window: int, max_objects: int) -> dict:
    """Read the shared keys (robot parsers call this too)."""
    learners = t.get("learners", list, list(Common.learners), "a list of learner names")
    for i, ln in enumerate(learners):
        if ln not in LEARNERS:
            raise t.error(f"learners[{i}]", f"unknown learner {ln!r}; valid choices: "
                          f"{', '.join(sorted(LEARNERS))}")
    if not learners:
        raise t.error("learners", f"needs at least one of {', '.join(sorted(LEARNERS))}")
    params: dict[str, dict] = {}
    pt = t.table("params", None)
    if pt is not None:
        for ln in list(pt.data):
            if ln not in LEARNERS:
                raise pt.error(ln, f"unknown learner; valid choices: {', '.join(sorted(LEARNERS))}")
            lt = pt.table(ln)
            allowed = LEARNERS[ln].PARAMS
            for key in lt.data:
                if key not in allowed:
                    raise lt.error(key, f"unknown parameter of {ln}; valid: "
                                   f"{', '.join(allowed) or '(none)'}")
                lt.get(key, (int, float, str))
                try:  # the learner checks its own values; no features are needed for that
                    LEARNERS[ln]([], **{key: lt.data[key]})
                except (TypeError, ValueError, CSHeroError) as e:
                    raise lt.error(key, str(e)) from None
            params[ln] = dict(lt.data)
        pt.finish()
    return dict(
        name=name, source=t.source, kind=kind,
        description=t.get("description", str, ""),
        seed=t.integer("seed", 0, minimum=0),
        learners=tuple(learners),
        params=params,
        window=t.integer("window", window, minimum=1),
        max_objects=t.integer("max_objects", max_objects, minimum=1),
    )


# ---- simple (table) scenarios ----------------------------------------------------------------
@dataclass(frozen=True)
class SimpleScenario(Common):
    """A table domain: features, objects with their values and class, an object order."""

    features: tuple[Feature, ...] = ()
    objects: tuple[TableObject, ...] = ()
    order: tuple[str, ...] = ()
    cycle: tuple[str, ...] = ()


_VALUE_TYPES = {Kind.BOOLEAN: (bool,), Kind.NUMERIC: (int, float), Kind.NOMINAL: (str,)}


def parse_simple(t: Table, name: str) -> SimpleScenario:
    common = read_common(t, name, "simple", window=6, max_objects=100)
    ft = t.table("features")
    features = []
    for fname in list(ft.data):
        f = ft.table(fname)
        kind = Kind(f.choice("kind", [k.value for k in Kind], "numeric"))
        features.append(Feature(
            name=fname, kind=kind, cost=float(f.get("cost", (int, float))),
            group=f.get("group", str, None), error=float(f.get("error", (int, float), 0.0)),
            low=float(f.get("low", (int, float), 0.0)), high=float(f.get("high", (int, float), 1.0)),
        ))
        f.finish()
    ft.finish()
    if not features:
        raise ft.error(None, "needs at least one feature")
    by_name = {f.name: f for f in features}
    ot = t.table("objects")
    objects = []
    for oname in list(ot.data):
        o = ot.table(oname)
        label = o.get("class", str)
        vt = o.table("values")
        for fname in vt.data:
            if fname not in by_name:
                raise vt.error(fname, f"unknown feature; valid choices: {', '.join(by_name)}")
        values = {}
        for f in features:
            values[f.name] = vt.get(f.name, _VALUE_TYPES[f.kind], what=f"a {f.kind.value} value")
        vt.finish()
        o.finish()
        objects.append(TableObject(name=oname, values=values, label=label))
    ot.finish()
    names = [o.name for o in objects]

    def object_list(key: str, default):
        items = t.get(key, list, default, "a list of object names")
        for i, item in enumerate(items):
            if item not in names:
                raise t.error(f"{key}[{i}]", f"unknown object {item!r}; valid choices: {', '.join(names)}")
        return tuple(items)

    order = object_list("order", names)
    cycle = object_list("cycle", [])
    t.finish()
    return SimpleScenario(**common, features=tuple(features), objects=tuple(objects),
                          order=order, cycle=cycle)


# ---- synthetic scenarios ---------------------------------------------------------------------
@dataclass(frozen=True)
class SyntheticScenario(Common):
    """The synthetic domain: a concept, and either fixed costs or the paper's grid.

    Attributes:
        concept: the concept text.
        runs: random runs per domain (cell).
        costs: feature -> cost (every feature of the domain), or None for the grid.
        irrelevant: numbers of irrelevant features of the grid.
        cost_conditions: cost conditions (1-4) of the grid.
    """

    concept: str = ""
    runs: int = 5
    costs: Mapping[str, float] | None = None
    irrelevant: tuple[int, ...] = ()
    cost_conditions: tuple[int, ...] = ()

    @property
    def is_grid(self) -> bool:
        return self.costs is None


def parse_synthetic(t: Table, name: str) -> SyntheticScenario:
    common = read_common(t, name, "synthetic", window=100, max_objects=3000)
    text = t.get("concept", str)
    try:
        concept = parse_concept(text)
    except ConceptSyntaxError as exc:
        raise t.error("concept", f"does not parse: {exc}; use feature names, and, or, not, "
                                 f"parentheses") from None
    runs = t.integer("runs", 5, minimum=1)
    costs = None
    irrelevant: tuple[int, ...] = ()
    conditions: tuple[int, ...] = ()
    if t.has("costs"):
        for k in ("irrelevant", "cost_conditions"):
            if t.has(k):
                raise t.error(k, "cannot be used together with [costs]; give one or the other")
        ct = t.table("costs")
        costs = {}
        for fname in ct.data:
            c = ct.get(fname, (int, float), what="a cost (a number)")
            if c < 0:
                raise ct.error(fname, "a cost must be >= 0")
            costs[fname] = float(c)
        ct.finish()
        missing = [n for n in concept.names if n not in costs]
        if missing:
            raise t.error("concept", f"uses undefined feature {missing[0]!r}; defined in [costs]: "
                                     f"{', '.join(costs) or '(none)'}")
    else:
        if not (t.has("irrelevant") and t.has("cost_conditions")):
            raise t.error(None, "needs either a [costs] table or both 'irrelevant' and "
                                "'cost_conditions' (the paper's grid)")
        irr = t.get("irrelevant", list, what="a list of integers")
        for i, v in enumerate(irr):
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 64:
                raise t.error(f"irrelevant[{i}]", f"must be an integer 0..64, not {v!r}")
        cond = t.get("cost_conditions", list, what="a list of cost conditions")
        for i, v in enumerate(cond):
            if v not in COST_CONDITIONS or isinstance(v, bool):
                raise t.error(f"cost_conditions[{i}]", f"unknown condition {v!r}; valid choices: "
                                                        f"{', '.join(map(str, COST_CONDITIONS))}")
        if not irr or not cond:
            raise t.error("irrelevant" if not irr else "cost_conditions", "must not be empty")
        irrelevant, conditions = tuple(irr), tuple(cond)
    t.finish()
    return SyntheticScenario(**common, concept=text, runs=runs, costs=costs,
                             irrelevant=irrelevant, cost_conditions=conditions)


# ---- dispatch ----------------------------------------------------------------------------------
Parser = Callable[[Table, str], Any]
KIND_PARSERS: dict[str, Parser] = {"simple": parse_simple, "synthetic": parse_synthetic}
# Kinds whose parser lives in another module: importing it calls register_kind.
KIND_MODULES: dict[str, str] = {"robot": "hero_sim.experiments.robot_scenario"}


def register_kind(kind: str, parser: Parser) -> None:
    """Add (or replace) the parser of scenario kind ``kind``: ``parser(table, name)``."""
    KIND_PARSERS[kind] = parser


def _parser_for(kind: str, t: Table) -> Parser:
    if kind not in KIND_PARSERS and kind in KIND_MODULES:
        try:
            importlib.import_module(KIND_MODULES[kind])
        except ModuleNotFoundError as exc:
            if exc.name != KIND_MODULES[kind]:
                raise
    if kind not in KIND_PARSERS:
        valid = sorted(set(KIND_PARSERS) | set(KIND_MODULES))
        raise t.error("kind", f"unknown or unavailable kind {kind!r}; valid choices: {', '.join(valid)}")
    return KIND_PARSERS[kind]


def available() -> list[str]:
    """Names of the shipped scenarios."""
    return sorted(p.stem for p in SCENARIOS_DIR.glob("*.toml"))


def locate(name_or_path: str) -> Path:
    """The file of a scenario: a bare name is ``scenarios/NAME.toml``."""
    text = str(name_or_path)
    if "/" in text or "\\" in text or text.endswith(".toml"):
        path = Path(text)
        if not path.is_file():
            raise ScenarioError(text, None, "no such scenario file")
        return path
    path = SCENARIOS_DIR / f"{text}.toml"
    if not path.is_file():
        raise ScenarioError(text, None, f"no such scenario; valid choices: {', '.join(available())}"
                                        f" (or a path to a .toml file)")
    return path


def read_toml(path: str | Path) -> dict:
    """The parsed TOML of a scenario file; a missing or unreadable file, or bad TOML, is a
    :class:`ScenarioError` naming the file."""
    source = str(path)
    try:
        return tomllib.loads(Path(path).read_text())
    except FileNotFoundError:
        raise ScenarioError(source, None, "no such scenario file") from None
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(source, None, f"not valid TOML: {exc}") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(source, None, f"cannot be read: {exc}") from None


def load_scenario(name_or_path: str):
    """Locate, parse and validate a scenario (see the module doc)."""
    path = locate(name_or_path)
    source = str(path)
    data = read_toml(path)
    t = Table(data, source)
    if "kind" not in data:
        raise t.error("kind", f"is required; valid choices: "
                              f"{', '.join(sorted(set(KIND_PARSERS) | set(KIND_MODULES)))}")
    kind = t.get("kind", str)
    parser = _parser_for(kind, t)
    return parser(t, path.stem)
