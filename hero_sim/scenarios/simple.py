"""The ``simple`` kind: a table domain, as section 2.1.1's stationary robot on an assembly
line (tennis-ball can, coffee cup, beer cup).

Keys (besides the shared ones of :mod:`hero_sim.scenarios.base`): ``[features.NAME]``
(``kind``, ``cost``, ``group``, ``error``, ``low``, ``high``), ``[objects.NAME]`` (``class``
and ``values``), ``order`` (the objects presented first) and ``cycle`` (then repeated until
convergence). One run per learner; no randomness.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from cslearn.domains.table import TableDomain, TableObject
from cslearn.features import Feature, Kind
from cslearn.runs import RunResult, run_sequence
from hero_sim import results as res
from hero_sim.reports import tables
from hero_sim.errors import ScenarioError
from hero_sim.readers import read_name
from hero_sim.results import ScenarioResult

from .base import (
    MAX_ABS_VALUE,
    MAX_COST,
    MAX_LIST,
    Common,
    RunOptions,
    Table,
    finite_number,
    read_common,
)
from .table_common import make_learner_for, record_runs, recorded_note

KIND = "simple"


@dataclass(frozen=True)
class SimpleScenario(Common):
    """A table domain: features, objects with their values and class, an object order."""

    features: tuple[Feature, ...] = ()
    objects: tuple[TableObject, ...] = ()
    order: tuple[str, ...] = ()
    cycle: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        super().__post_init__()
        for key, items, kind in (
            ("features", self.features, Feature),
            ("objects", self.objects, TableObject),
        ):
            if not isinstance(items, tuple) or not items:
                raise ScenarioError(self.source, key, f"needs a non-empty tuple of {kind.__name__}")
            if not all(isinstance(x, kind) for x in items):
                raise ScenarioError(self.source, key, f"holds something that is not a {kind.__name__}")
        names = {o.name for o in self.objects}
        for key, listed in (("order", self.order), ("cycle", self.cycle)):
            if not isinstance(listed, tuple):
                raise ScenarioError(self.source, key, f"must be a tuple of names, not {listed!r}")
            for i, item in enumerate(listed):
                if item not in names:
                    raise ScenarioError(
                        self.source,
                        f"{key}[{i}]",
                        f"unknown object {item!r}; valid choices: {', '.join(sorted(names))}",
                    )
        if not self.order and not self.cycle:
            raise ScenarioError(
                self.source, "order", "is empty and so is 'cycle': no object would be presented"
            )


_VALUE_TYPES = {Kind.BOOLEAN: (bool,), Kind.NUMERIC: (int, float), Kind.NOMINAL: (str,)}


def parse(t: Table, name: str) -> SimpleScenario:
    common = read_common(t, name, "simple", window=6, max_objects=100)
    ft = t.table("features")
    features = []
    if len(ft.data) > MAX_LIST:
        raise ft.error(None, f"has {len(ft.data)} features; at most {MAX_LIST} are allowed")
    for fname in list(ft.data):
        read_name(fname, t.source, ft.key(fname), "a feature name")
        f = ft.table(fname)
        kind = Kind(f.choice("kind", [k.value for k in Kind], "numeric"))
        low = f.number("low", 0.0, -MAX_ABS_VALUE, MAX_ABS_VALUE)
        high = f.number("high", 1.0, -MAX_ABS_VALUE, MAX_ABS_VALUE)
        if low > high:
            raise f.error("low", f"low ({low:g}) is above high ({high:g}); give low <= high")
        features.append(
            Feature(
                name=fname,
                kind=kind,
                cost=f.number("cost", minimum=0.0, maximum=MAX_COST, what="a cost (a number)"),
                group=_group(f),
                error=f.number("error", 0.0, 0.0, MAX_ABS_VALUE),
                low=low,
                high=high,
            )
        )
        f.finish()
    ft.finish()
    if not features:
        raise ft.error(None, "needs at least one feature")
    by_name = {f.name: f for f in features}
    ot = t.table("objects")
    if len(ot.data) > MAX_LIST:
        raise ot.error(None, f"has {len(ot.data)} objects; at most {MAX_LIST} are allowed")
    objects = []
    for oname in list(ot.data):
        read_name(oname, t.source, ot.key(oname), "an object name")
        o = ot.table(oname)
        label = read_name(o.get("class", str), t.source, o.key("class"), "a class name")
        vt = o.table("values")
        for fname in vt.data:
            if fname not in by_name:
                raise vt.error(fname, f"unknown feature; valid choices: {', '.join(by_name)}")
        values = {}
        for feat in features:
            what = f"a {feat.kind.value} value"
            values[feat.name] = vt.get(feat.name, _VALUE_TYPES[feat.kind], what=what)
            if feat.kind is Kind.NUMERIC:
                values[feat.name] = finite_number(
                    vt, feat.name, values[feat.name], -MAX_ABS_VALUE, MAX_ABS_VALUE, what
                )
        vt.finish()
        o.finish()
        objects.append(TableObject(name=oname, values=values, label=label))
    ot.finish()
    if not objects:
        raise ot.error(None, "needs at least one object")
    names = [o.name for o in objects]

    def object_list(key: str, default):
        items = t.get(key, list, default, "a list of object names")
        for i, item in enumerate(items):
            if item not in names:
                raise t.error(
                    f"{key}[{i}]", f"unknown object {item!r}; valid choices: {', '.join(names)}"
                )
        return tuple(items)

    order = object_list("order", names)
    cycle = object_list("cycle", [])
    for key, items in (("order", order), ("cycle", cycle)):
        if len(items) > MAX_LIST:
            raise t.error(key, f"has {len(items)} objects; at most {MAX_LIST} are allowed")
    if not order and not cycle:
        raise t.error("order", "is empty and so is 'cycle': the scenario would present no object")
    t.finish()
    return SimpleScenario(
        **common, features=tuple(features), objects=tuple(objects), order=order, cycle=cycle
    )


def run_runs(
    scenario: SimpleScenario, learners: Sequence[str], seed: int
) -> tuple[dict, dict[str, RunResult]]:
    """One run per learner over the scenario's object order (then its cycle): the result
    document and each learner's run."""
    domain = TableDomain(scenario.features, scenario.objects)
    runs: dict[str, RunResult] = {}
    blocks = {}
    for name in learners:
        result = run_sequence(
            make_learner_for(scenario, name, domain.features),
            domain.sequence(scenario.order, scenario.cycle),
            window=scenario.window,
            max_objects=scenario.max_objects,
        )
        runs[name] = result
        blocks[name] = res.learner_block([result])
    return res.document(scenario.name, KIND, seed, blocks), runs


def run(scenario: SimpleScenario, learners: Sequence[str], options: RunOptions) -> ScenarioResult:
    """Run the scenario: its document and report (see :func:`hero_sim.run_scenario`)."""
    seed = scenario.seed
    doc, runs = run_runs(scenario, learners, seed)
    recordings = record_runs(scenario, seed, runs, options)
    if recordings:
        doc["recordings"] = recordings
    parts = [f"{scenario.name}: {scenario.description}".rstrip(": "), ""]
    for name in learners:
        parts.append(tables.format_trace(name, doc["learners"][name], runs[name].prefix))
        parts.append("")
    parts.append(
        "Prior to convergence (window "
        f"{scenario.window} objects without error or description change):"
    )
    parts.append(tables.format_learners(doc["learners"]))
    text = "\n".join(parts) + recorded_note(doc.get("recordings", []))
    return ScenarioResult(scenario.name, KIND, seed, doc, text)


def _group(f: Table) -> str | None:
    """A feature's ``group`` (features of one group are measured together), or None."""
    group = f.get("group", str, None)
    return None if group is None else read_name(group, f.source, f.key("group"), "a group name")
