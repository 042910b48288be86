"""The ``synthetic`` kind: section 2.3's Boolean concept, with fixed ``[costs]`` or the
paper's grid of irrelevant features x cost conditions (figures 2-7).

Randomness: the synthetic domain of run ``r`` in cell (irrelevant ``i``, condition ``k``)
draws its cost order from ``default_rng([seed, i, k, r, 0])`` and its objects from
``default_rng([seed, i, k, r, 1])``, so every learner sees the same objects and a cell can
be rerun alone. With ``[costs]`` the keys are ``[seed, r, 0]`` and ``[seed, r, 1]``.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from cslearn.domains.synthetic import (
    COST_CONDITIONS,
    Concept,
    ConceptSyntaxError,
    SyntheticDomain,
    grid_domain,
    parse_concept,
)
from cslearn.features import Feature, Kind
from cslearn.probe import Probe
from cslearn.runs import RunResult, run_sequence
from hero_sim import results as res
from hero_sim.reports import tables
from hero_sim.reports.paper import synthetic_statements
from hero_sim.errors import ScenarioError
from hero_sim.readers import read_integer, read_name, read_number
from hero_sim.results import ScenarioResult
from hero_sim.sweep import run_sweep, sweep_identity_of
from hero_sim.version import __version__

from .base import (
    MAX_COST,
    MAX_LIST,
    Common,
    RunOptions,
    Table,
    check_work,
    finite_number,
    read_common,
    unique_list,
)
from .table_common import make_learner_for, record_runs, recorded_note

KIND = "synthetic"
MAX_RUNS = 100_000  # runs per domain (cell)
MAX_CONCEPT_CHARS = 2_000
# One object of one synthetic run on one core, an upper estimate (synthetic_costs: about
# 1.4 ms per object on the 2-core CI machine; CS-IBL slows as its library grows): the
# basis of the work estimate that refuses absurd sizes.
SECONDS_PER_OBJECT = 2e-3
# Each run also computes the exact optimum over the concept's features (a dynamic program
# over their partial assignments, at most 3^n of them, for n <= 12): measured 0.08 s for
# n = 6, 1.8 s for n = 9 and 12 s for n = 10 on the loaded 2-core machine, i.e. about
# 100-210 us per state; 2e-4 s per state is the upper estimate.
OPTIMUM_SECONDS_PER_STATE = 2e-4
OPTIMUM_MAX_FEATURES = 12  # above this the optimum is not computed (cslearn returns None)
Progress = Callable[[str], None]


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

    def __post_init__(self) -> None:
        super().__post_init__()
        src = self.source
        if not isinstance(self.concept, str) or not self.concept.strip():
            raise ScenarioError(src, "concept", "must be a concept over feature names")
        read_integer(self.runs, src, "runs", 1, MAX_RUNS)
        if self.costs is not None:
            if not self.costs:
                raise ScenarioError(src, "costs", "needs at least one feature and its cost")
            for name, cost in self.costs.items():
                read_number(cost, src, f"costs.{name}", 0.0, MAX_COST)
            return
        if not self.irrelevant or not self.cost_conditions:
            key = "irrelevant" if not self.irrelevant else "cost_conditions"
            raise ScenarioError(src, key, "must not be empty (or give [costs])")
        for i, n in enumerate(self.irrelevant):
            read_integer(n, src, f"irrelevant[{i}]", 0, 64)
        for i, c in enumerate(self.cost_conditions):
            if isinstance(c, bool) or not isinstance(c, int) or c not in COST_CONDITIONS:
                raise ScenarioError(
                    src,
                    f"cost_conditions[{i}]",
                    f"unknown condition {c!r}; valid choices: "
                    f"{', '.join(map(str, COST_CONDITIONS))}",
                )

    @property
    def is_grid(self) -> bool:
        return self.costs is None


def _concept(t: Table, text: str) -> Concept:
    """The ``concept`` key parsed; too long, too deep or not parsing is refused by key."""
    if len(text) > MAX_CONCEPT_CHARS:
        raise t.error("concept", f"is {len(text)} characters; at most {MAX_CONCEPT_CHARS}")
    try:
        return parse_concept(text)
    except RecursionError:
        raise t.error("concept", "is nested too deeply; use fewer parentheses") from None
    except ConceptSyntaxError as exc:
        raise t.error(
            "concept", f"does not parse: {exc}; use feature names, and, or, not, parentheses"
        ) from None


def parse(t: Table, name: str) -> SyntheticScenario:
    common = read_common(t, name, "synthetic", window=100, max_objects=3000)
    text = t.get("concept", str)
    concept = _concept(t, text)
    runs = t.integer("runs", 5, minimum=1, maximum=MAX_RUNS)
    costs = None
    irrelevant: tuple[int, ...] = ()
    conditions: tuple[int, ...] = ()
    if t.has("costs"):
        for k in ("irrelevant", "cost_conditions"):
            if t.has(k):
                raise t.error(k, "cannot be used together with [costs]; give one or the other")
        ct = t.table("costs")
        if len(ct.data) > MAX_LIST:
            raise ct.error(None, f"has {len(ct.data)} features; at most {MAX_LIST} are allowed")
        costs = {}
        for fname in ct.data:
            read_name(fname, t.source, ct.key(fname), "a feature name")
            c = ct.get(fname, (int, float), what="a cost (a number)")
            costs[fname] = finite_number(ct, fname, c, 0.0, MAX_COST, "a cost (a number)")
        ct.finish()
        if not costs:
            raise ct.error(None, "needs at least one feature and its cost")
        missing = [n for n in concept.names if n not in costs]
        if missing:
            raise t.error(
                "concept",
                f"uses undefined feature {missing[0]!r}; defined in [costs]: "
                f"{', '.join(costs) or '(none)'}",
            )
    else:
        if not (t.has("irrelevant") and t.has("cost_conditions")):
            raise t.error(
                None,
                "needs either a [costs] table or both 'irrelevant' and "
                "'cost_conditions' (the paper's grid)",
            )
        irr = t.get("irrelevant", list, what="a list of integers")
        for i, v in enumerate(irr):
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= 64:
                raise t.error(f"irrelevant[{i}]", f"must be an integer 0..64, not {v!r}")
        cond = t.get("cost_conditions", list, what="a list of cost conditions")
        for i, v in enumerate(cond):
            if isinstance(v, bool) or not isinstance(v, int) or v not in COST_CONDITIONS:
                raise t.error(
                    f"cost_conditions[{i}]",
                    f"unknown condition {v!r}; valid choices: "
                    f"{', '.join(map(str, COST_CONDITIONS))}",
                )
        if not irr or not cond:
            raise t.error("irrelevant" if not irr else "cost_conditions", "must not be empty")
        unique_list(t, "irrelevant", irr, 65)
        unique_list(t, "cost_conditions", cond, len(COST_CONDITIONS))
        irrelevant, conditions = tuple(irr), tuple(cond)
    t.finish()
    cells = len(irrelevant) * len(conditions) if costs is None else 1
    check_work(
        t,
        "runs",
        cells * runs * len(common["learners"]),
        common["max_objects"],
        SECONDS_PER_OBJECT,
        fixed=(cells * runs, optimum_seconds(len(concept.names)), "exact optima"),
    )
    return SyntheticScenario(
        **common,
        concept=text,
        runs=runs,
        costs=costs,
        irrelevant=irrelevant,
        cost_conditions=conditions,
    )


def optimum_seconds(n_features: int) -> float:
    """Upper estimate of one run's exact optimum over ``n_features`` concept features."""
    if n_features > OPTIMUM_MAX_FEATURES:
        return 0.0
    return 3.0**n_features * OPTIMUM_SECONDS_PER_STATE


def _synthetic_runs(
    scenario, learners, make_domain, cell_key, seed, progress, counter, on_run=None
):
    out: dict[str, list[RunResult]] = {n: [] for n in learners}
    optimal = []
    for r in range(scenario.runs):
        domain: SyntheticDomain = make_domain(np.random.default_rng([seed, *cell_key, r, 0]))
        optimal.append(domain.optimal_cost())
        for name in learners:
            objects = np.random.default_rng([seed, *cell_key, r, 1])

            def probe(i: int, rng=objects, d=domain) -> Probe:
                return d.probe(rng, name=f"object-{i + 1}")

            result = run_sequence(
                make_learner_for(scenario, name, domain.features),
                probe,
                window=scenario.window,
                max_objects=scenario.max_objects,
            )
            out[name].append(result)
            if on_run is not None:
                cell = "-".join(map(str, cell_key))
                on_run(f"{cell + '/' if cell else ''}{name}/run{r}", result)
            counter[0] += 1
            if progress:
                progress(
                    f"[{counter[0]}/{counter[1]}] {cell_key} run {r + 1} {name}: "
                    f"{len(result.records)} objects"
                )
    opt = [o for o in optimal if o is not None]
    return out, (float(np.mean(opt)) if opt else None)


@dataclass(frozen=True)
class CellSpec:
    """One cell of the synthetic grid, as a sweep run (picklable)."""

    key: str
    scenario: SyntheticScenario
    learners: tuple[str, ...]
    seed: int
    irrelevant: int
    cost_condition: int


def synthetic_cell(spec: CellSpec) -> dict:
    """Every run of one grid cell, for every learner: the cell's block (JSON-ready)."""
    concept = parse_concept(spec.scenario.concept)
    irr, cond = spec.irrelevant, spec.cost_condition
    runs, optimal = _synthetic_runs(
        spec.scenario,
        spec.learners,
        lambda rng: grid_domain(concept, irr, cond, rng),
        (irr, cond),
        spec.seed,
        None,
        [0, 0],
    )
    return {
        "irrelevant": irr,
        "cost_condition": cond,
        "optimal_cost": optimal,
        "learners": {n: res.learner_block(runs[n], with_trace=False) for n in spec.learners},
    }


def synthetic_identity(scenario: SyntheticScenario, learners: Sequence[str], seed: int) -> dict:
    """The identity of a grid sweep: a digest of the scenario's parsed content (concept,
    runs, window, max_objects, parameters, grid; not its name), the seed, the learners and
    the package version."""
    content = {
        f.name: getattr(scenario, f.name)
        for f in dataclasses.fields(scenario)
        if f.name not in ("name", "source", "description", "seed", "learners")
    }
    return sweep_identity_of(
        {"scenario": content, "seed": seed, "learners": list(learners), "version": __version__}
    )


def first_grid_runs(
    scenario: SyntheticScenario, learners: Sequence[str], seed: int
) -> dict[str, RunResult]:
    """Run 0 of the grid's first cell for each learner, as the sweep ran it (same seeds):
    what a recording shows when the grid ran in a pool."""
    concept = parse_concept(scenario.concept)
    irr, cond = scenario.irrelevant[0], scenario.cost_conditions[0]
    one = dataclasses.replace(scenario, runs=1)
    kept: dict[str, RunResult] = {}
    _synthetic_runs(
        one,
        learners,
        lambda rng: grid_domain(concept, irr, cond, rng),
        (irr, cond),
        seed,
        None,
        [0, 0],
        on_run=lambda key, result: kept.setdefault(key, result),
    )
    return kept


def run_grid_or_domain(
    scenario: SyntheticScenario,
    learners: Sequence[str],
    seed: int,
    progress: Progress | None = None,
    on_run=None,
    executor=None,
    jsonl_path=None,
    resume: bool = False,
    show_progress: bool = False,
) -> tuple[dict, float]:
    """The paper's grid (``cells``) or one domain with fixed costs (``learners``).

    ``on_run(key, result)`` is called with every finished run (for recordings) when the
    runs happen in this process. With an ``executor`` (see
    :mod:`hero_sim.sweep.executors`), the grid's cells are the runs of a sweep:
    parallel, streamed to ``jsonl_path`` and resumable; ``on_run`` is then not called.
    """
    start = time.perf_counter()
    if scenario.is_grid and executor is not None:
        doc = _grid_sweep(scenario, learners, seed, executor, jsonl_path, resume, show_progress)
    elif scenario.is_grid:
        doc = _grid_here(scenario, learners, seed, progress, on_run)
    else:
        doc = _domain_here(scenario, learners, seed, progress, on_run)
    return doc, time.perf_counter() - start


def _grid_sweep(
    scenario: SyntheticScenario,
    learners: Sequence[str],
    seed: int,
    executor,
    jsonl_path,
    resume: bool,
    show_progress: bool,
) -> dict:
    """The grid's cells as the runs of a sweep on ``executor``."""
    specs = [
        CellSpec(
            key=f"cell-{irr}-{cond}",
            scenario=scenario,
            learners=tuple(learners),
            seed=seed,
            irrelevant=irr,
            cost_condition=cond,
        )
        for irr in scenario.irrelevant
        for cond in scenario.cost_conditions
    ]
    cells = run_sweep(
        specs,
        synthetic_cell,
        executor,
        jsonl_path,
        resume=resume,
        progress=show_progress,
        sweep=synthetic_identity(scenario, learners, seed),
    )
    return res.document(
        scenario.name, "synthetic", seed, {}, cells, statements=synthetic_statements(cells)
    )


def _grid_here(
    scenario: SyntheticScenario,
    learners: Sequence[str],
    seed: int,
    progress: Progress | None,
    on_run,
) -> dict:
    """The grid's cells, one after another in this process."""
    concept = parse_concept(scenario.concept)
    cells = []
    counter = [
        0,
        len(scenario.irrelevant) * len(scenario.cost_conditions) * scenario.runs * len(learners),
    ]
    for irr in scenario.irrelevant:
        for cond in scenario.cost_conditions:
            runs, optimal = _synthetic_runs(
                scenario,
                learners,
                lambda rng, irr=irr, cond=cond: grid_domain(concept, irr, cond, rng),
                (irr, cond),
                seed,
                progress,
                counter,
                on_run,
            )
            cells.append(
                {
                    "irrelevant": irr,
                    "cost_condition": cond,
                    "optimal_cost": optimal,
                    "learners": {n: res.learner_block(runs[n], with_trace=False) for n in learners},
                }
            )
    return res.document(
        scenario.name, "synthetic", seed, {}, cells, statements=synthetic_statements(cells)
    )


def _domain_here(
    scenario: SyntheticScenario,
    learners: Sequence[str],
    seed: int,
    progress: Progress | None,
    on_run,
) -> dict:
    """One domain with the scenario's fixed costs, in this process."""
    concept = parse_concept(scenario.concept)
    costs = scenario.costs or {}
    features = [Feature(name=n, kind=Kind.BOOLEAN, cost=c) for n, c in costs.items()]
    counter = [0, scenario.runs * len(learners)]
    runs, optimal = _synthetic_runs(
        scenario,
        learners,
        lambda rng: SyntheticDomain(concept, features),
        (),
        seed,
        progress,
        counter,
        on_run,
    )
    blocks = {n: res.learner_block(runs[n]) for n in learners}
    return res.document(scenario.name, "synthetic", seed, blocks, optimal_cost=optimal)


def stderr_progress() -> Progress | None:
    """A one-line progress display on stderr when it is a terminal, else None."""
    if not sys.stderr.isatty():
        return None
    start = time.perf_counter()

    def show(msg: str) -> None:
        sys.stderr.write(f"\r\x1b[K{time.perf_counter() - start:6.1f}s {msg}")
        sys.stderr.flush()

    return show


def run(
    scenario: SyntheticScenario, learners: Sequence[str], options: RunOptions
) -> ScenarioResult:
    """Run the scenario: its document and report (see :func:`hero_sim.run_scenario`).

    The grid's cells go to the options' executor (a sweep, streamed to ``options.stream``
    and resumable) unless ``workers`` is 1; the results are the same either way.
    """
    seed = scenario.seed
    first: dict = {}  # run key -> RunResult, in run order (the recording policy picks)

    def keep(key, result):
        first.setdefault(key, result)

    opts = options.sweep
    executor, stream = None, None
    if scenario.is_grid and (opts.workers or 0) != 1:
        executor = opts.make_executor()
        stream = options.stream
    progress = None if executor is not None or opts.quiet else stderr_progress()
    doc, seconds = run_grid_or_domain(
        scenario,
        learners,
        seed,
        progress,
        on_run=keep,
        executor=executor,
        jsonl_path=stream,
        resume=opts.resume,
        show_progress=not opts.quiet,
    )
    if executor is not None and opts.record:
        first = first_grid_runs(scenario, learners, seed)  # the pool kept no records
    recordings = record_runs(scenario, seed, first, options)
    if recordings:
        doc["recordings"] = recordings
    if progress:
        sys.stderr.write("\n")
    parts = [
        f"{scenario.name}: {scenario.description}".rstrip(": "),
        f"concept {scenario.concept}; {scenario.runs} runs per cell; means over runs; "
        f"window {scenario.window}, max {scenario.max_objects} objects",
        "",
    ]
    if "cells" in doc:
        parts.append(tables.format_cells(doc["cells"]))
        parts.append("")
        for s in doc.get("statements", []):
            parts.append(f"[{'holds' if s['holds'] else 'FAILS'}] {s['statement']}: {s['detail']}")
    else:
        parts.append(tables.format_learners(doc["learners"], doc.get("optimal_cost")))
    parts.append(f"wall time {seconds:.1f} s")
    text = "\n".join(parts) + recorded_note(doc.get("recordings", []))
    return ScenarioResult(scenario.name, KIND, seed, doc, text)
