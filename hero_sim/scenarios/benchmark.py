"""The ``benchmark`` kind: every learner x domain x error cost under Turney's protocol
(:mod:`cslearn.protocol`; Turney 1995, JAIR 2).

Keys (besides the shared ``description``, ``seed``, ``learners``, ``[params.LEARNER]``):

``domains``
    any of ``"grid"`` (the paper's synthetic concept (A and B) or (C and D) with
    ``grid_irrelevant`` irrelevant features under ``grid_conditions``, its cost
    conditions 1-4), ``"dnf"`` (the random DNF concepts of :mod:`cslearn.domains.dnf`,
    seeds ``concepts``) and ``"robot"`` (the recorded robot descriptions at ``dataset``,
    a path to the ``STEM`` of ``cshero export-dataset``'s files, relative to this file;
    the robot starts at ``robot_start``, default the dataset's first start).
``error_factors``
    the error costs, as multiples of the mean test cost of the problem (the mean over
    the test objects of every feature's cost from where the robot starts; in the table
    domains, the features' mean cost): default 10, 50, 100, 500, 1000, 5000, 10000.
``runs``, ``train_objects``, ``test_objects``
    seeds per problem, and the objects each run trains on and is tested on.
``error_cost_learners``
    the learners given the error cost E as their ``error_cost`` parameter (they train
    once per error cost); the others train once and are scored at every E. Default
    ``["icet", "mincost", "cs-opt"]``.

Randomness: run r of a problem with key K (``grid-I-C``, ``dnf-S``, ``robot``) draws its
domain (the grid's cost order) from ``default_rng([seed, *K, r, 0])``, its training objects
from ``[seed, *K, r, 1]`` and its test objects from ``[seed, *K, r, 2]`` (K's numbers; the
robot's K is empty), so every learner sees the same objects. Runs go to the sweep
executor (process pool or Ray): the document is the same on either.

The measure: a run's average total cost (test cost + E per misclassified test object)
over Turney's standard cost (T + E x (1 − the best single class's share)); per domain,
learner and error factor the document gives the mean over runs of the mean over the
domain's problems, with a 95 % confidence interval over runs (Student's t), and the mean
test cost and error rate (the Pareto front of errors against test cost).
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

import numpy as np

from cslearn.domains.dnf import SEEDS, draw_concept
from cslearn.domains.recorded import RecordedDomain
from cslearn.domains.synthetic import COST_CONDITIONS, PAPER_CONCEPT, grid_domain, parse_concept
from cslearn.features import Feature
from cslearn.learners import LEARNERS, make_learner
from cslearn.protocol import (
    all_tests_cost,
    best_class_share,
    classify_all,
    mean_ci95,
    standard_cost,
    total_cost,
    train,
)
from hero_sim import results as res
from hero_sim.results import ScenarioResult
from hero_sim.sweep import run_sweep, sweep_identity_of

from . import benchmark_report as report
from .base import (
    Common,
    RunOptions,
    Table,
    check_work,
    read_common,
    require_names,
    unique_list,
)

KIND = "benchmark"
DOMAINS = ("grid", "dnf", "robot")
ERROR_FACTORS = (10.0, 50.0, 100.0, 500.0, 1000.0, 5000.0, 10000.0)
SECONDS_PER_OBJECT = 5e-3


@dataclass(frozen=True)
class BenchmarkScenario(Common):
    """Learners x domains x error costs (see the module doc)."""

    domains: tuple[str, ...] = DOMAINS
    error_factors: tuple[float, ...] = ERROR_FACTORS
    runs: int = 5
    train_objects: int = 200
    test_objects: int = 200
    grid_irrelevant: tuple[int, ...] = (4,)
    grid_conditions: tuple[int, ...] = (1, 2, 3, 4)
    concepts: tuple[int, ...] = SEEDS
    dataset: str = ""
    robot_start: str = ""
    error_cost_learners: tuple[str, ...] = ("icet", "mincost", "cs-opt")

    def planned_runs(self, learners: Sequence[str]) -> int:
        """The sweep's runs: one per problem, learner and seed."""
        return len(self.problems()) * len(learners) * self.runs

    def problems(self) -> list[tuple[str, tuple[int, ...]]]:
        """(domain, key numbers) of every problem, in document order."""
        out: list[tuple[str, tuple[int, ...]]] = []
        if "grid" in self.domains:
            out += [("grid", (i, c)) for i in self.grid_irrelevant for c in self.grid_conditions]
        if "dnf" in self.domains:
            out += [("dnf", (s,)) for s in self.concepts]
        if "robot" in self.domains:
            out.append(("robot", ()))
        return out


def _int_list(t: Table, key: str, default: Sequence[int], lo: int, hi: int) -> tuple[int, ...]:
    items = t.get(key, list, list(default), "a list of integers")
    for i, v in enumerate(items):
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
            raise t.error(f"{key}[{i}]", f"must be an integer {lo}..{hi}, not {v!r}")
    if not items:
        raise t.error(key, "must not be empty")
    unique_list(t, key, items, hi - lo + 1)
    return tuple(items)


def parse(t: Table, name: str) -> BenchmarkScenario:
    common = read_common(t, name, KIND, window=100, max_objects=100_000)
    domains = t.get("domains", list, list(DOMAINS), "a list of domains")
    require_names(t, "domains", domains)
    for i, d in enumerate(domains):
        if d not in DOMAINS:
            raise t.error(f"domains[{i}]", f"unknown domain {d!r}; valid: {', '.join(DOMAINS)}")
    unique_list(t, "domains", domains, len(DOMAINS))
    factors = t.get("error_factors", list, list(ERROR_FACTORS), "a list of numbers")
    for i, k in enumerate(factors):
        if isinstance(k, bool) or not isinstance(k, (int, float)) or not 0 <= k <= 1e9:
            raise t.error(f"error_factors[{i}]", f"must be a number 0..1e9, not {k!r}")
    if not factors:
        raise t.error("error_factors", "must not be empty")
    given = t.get("error_cost_learners", list, ["icet", "mincost", "cs-opt"], "learner names")
    require_names(t, "error_cost_learners", given)
    for i, ln in enumerate(given):
        if ln not in LEARNERS or "error_cost" not in LEARNERS[ln].PARAMS:
            with_e = sorted(n for n, c in LEARNERS.items() if "error_cost" in c.PARAMS)
            raise t.error(
                f"error_cost_learners[{i}]",
                f"{ln!r} takes no error_cost; valid: {', '.join(with_e)}",
            )
    dataset = t.get("dataset", str, "")
    if "robot" in domains:
        if not dataset:
            raise t.error("dataset", "is required with the robot domain (cshero export-dataset)")
        dataset = str((Path(t.source).parent / dataset).resolve())
        RecordedDomain.load(dataset)  # refuse a missing or malformed dataset now
    sc = BenchmarkScenario(
        **common,
        domains=tuple(domains),
        error_factors=tuple(float(k) for k in factors),
        runs=t.integer("runs", 5, minimum=1, maximum=1000),
        train_objects=t.integer("train_objects", 200, minimum=1, maximum=100_000),
        test_objects=t.integer("test_objects", 200, minimum=1, maximum=100_000),
        grid_irrelevant=_int_list(t, "grid_irrelevant", (4,), 0, 64),
        grid_conditions=_int_list(t, "grid_conditions", (1, 2, 3, 4), 1, len(COST_CONDITIONS)),
        concepts=_int_list(t, "concepts", SEEDS, 0, 2**32 - 1),
        dataset=dataset,
        robot_start=t.get("robot_start", str, ""),
        error_cost_learners=tuple(given),
    )
    t.finish()
    trainings = sum(
        len(sc.error_factors) if ln in sc.error_cost_learners else 1 for ln in sc.learners
    )
    check_work(
        t, "runs", len(sc.problems()) * sc.runs * trainings, sc.train_objects, SECONDS_PER_OBJECT
    )
    return sc


@dataclass(frozen=True)
class BenchSpec:
    """One learner's run r on one problem (a sweep run; picklable)."""

    key: str
    scenario: BenchmarkScenario
    learner: str
    domain: str
    numbers: tuple[int, ...]
    run: int


class Problem:
    """One problem's features and object draws (fresh probes on every call)."""

    def __init__(self, sc: BenchmarkScenario, domain: str, numbers: tuple[int, ...], run: int):
        self.keys = [sc.seed, *numbers, run]
        self.features: list[Feature]
        self._draw: Callable[[np.random.Generator], Any]
        if domain == "grid":
            concept = parse_concept(PAPER_CONCEPT)
            d = grid_domain(concept, numbers[0], numbers[1], np.random.default_rng([*self.keys, 0]))
            self.features, self._draw = d.features, d.probe
        elif domain == "dnf":
            d = draw_concept(numbers[0]).domain()
            self.features, self._draw = d.features, d.probe
        else:
            rd = RecordedDomain.load(sc.dataset)
            self.features = rd.features
            self._draw = partial(rd.draw, start=sc.robot_start or None)

    def objects(self, which: int, n: int) -> list[Any]:
        rng = np.random.default_rng([*self.keys, which])
        return [self._draw(rng) for _ in range(n)]


def bench_run(spec: BenchSpec) -> dict:
    """Train and test one learner on one problem, at every error factor (JSON-ready)."""
    sc = spec.scenario
    problem = Problem(sc, spec.domain, spec.numbers, spec.run)
    tests = problem.objects(2, sc.test_objects)
    labels = list(tests[0].labels)
    mean_cost = float(np.mean([np.mean([p.cost(f.name) for f in p.features]) for p in tests]))
    all_tests = float(np.mean([all_tests_cost(p) for p in problem.objects(2, sc.test_objects)]))
    share = best_class_share(problem.objects(2, sc.test_objects), labels)
    per: dict[str, dict] = {}
    outcomes = None
    extra: dict[str, Any] = {}
    for k in sc.error_factors:
        e = k * mean_cost
        if outcomes is None or spec.learner in sc.error_cost_learners:
            learner = bench_learner(sc, spec.learner, problem, e)
            extra["train_errors"] = train(learner, problem.objects(1, sc.train_objects))
            fallback = getattr(learner, "fallback", "unknown")
            outcomes = classify_all(
                learner.tree(), learner, problem.objects(2, sc.test_objects), fallback
            )
            if hasattr(learner, "decisions"):
                extra.setdefault("decisions", {})[f"{k:g}"] = dict(learner.decisions)
        t = total_cost(outcomes, e)
        std = standard_cost(all_tests, share, e)
        per[f"{k:g}"] = {**t, "standard_cost": std, "normalised": t["total_cost"] / std}
    return {
        "domain": spec.domain,
        "problem": spec.key.split("/")[0],
        "learner": spec.learner,
        "run": spec.run,
        "mean_test_cost": mean_cost,
        "all_tests_cost": all_tests,
        "best_class_share": share,
        "factors": per,
        **extra,
    }


def bench_learner(sc: BenchmarkScenario, name: str, problem: Problem, error_cost: float):
    """The learner ``name`` with the scenario's ``[params.NAME]``, the error cost when it
    is one of ``error_cost_learners``, and (ICET) a seed drawn from the run's keys."""
    params = dict(sc.params.get(name, {}))
    if name in sc.error_cost_learners:
        params["error_cost"] = error_cost
    if "seed" in LEARNERS[name].PARAMS and "seed" not in params:
        params["seed"] = int(np.random.default_rng([*problem.keys, 3]).integers(2**31))
    return make_learner(name, problem.features, **params)


def specs_of(sc: BenchmarkScenario, learners: Sequence[str]) -> list[BenchSpec]:
    out = []
    for domain, numbers in sc.problems():
        key = "-".join([domain, *map(str, numbers)])
        for ln in learners:
            for r in range(sc.runs):
                out.append(BenchSpec(f"{key}/{ln}/run{r}", sc, ln, domain, numbers, r))
    return out


def summarise(sc: BenchmarkScenario, learners: Sequence[str], rows: list[dict]) -> dict:
    """Per domain, learner and error factor: means over runs with 95 % intervals."""
    out: dict[str, dict] = {}
    for domain in sc.domains:
        block: dict[str, dict] = {}
        for ln in learners:
            mine = [x for x in rows if x["domain"] == domain and x["learner"] == ln]
            cells = {}
            for k in sc.error_factors:
                f = f"{k:g}"
                by_run: dict[int, list[dict[str, float]]] = {}
                for x in mine:
                    by_run.setdefault(x["run"], []).append(x["factors"][f])
                norm = [float(np.mean([c["normalised"] for c in v])) for v in by_run.values()]
                test = [float(np.mean([c["test_cost"] for c in v])) for v in by_run.values()]
                err = [float(np.mean([c["error_rate"] for c in v])) for v in by_run.values()]
                m, ci = mean_ci95(norm)
                cells[f] = {
                    "normalised": m,
                    "ci95": ci,
                    "test_cost": float(np.mean(test)),
                    "error_rate": float(np.mean(err)),
                }
            block[ln] = cells
        out[domain] = block
    return out


def run(
    scenario: BenchmarkScenario, learners: Sequence[str], options: RunOptions
) -> ScenarioResult:
    """Run every spec on the options' executor (in-process with ``workers = 1``)."""
    start = time.perf_counter()
    specs = specs_of(scenario, learners)
    opts = options.sweep
    content = {
        f.name: getattr(scenario, f.name)
        for f in dataclasses.fields(scenario)
        if f.name not in ("name", "source", "description", "seed", "learners")
    }
    rows = run_sweep(
        specs,
        bench_run,
        opts.make_executor(),
        options.stream,
        resume=opts.resume,
        progress=not opts.quiet,
        sweep=sweep_identity_of(
            {"scenario": content, "seed": scenario.seed, "learners": list(learners)}
        ),
    )
    summary = summarise(scenario, learners, rows)
    doc = res.document(
        scenario.name,
        KIND,
        scenario.seed,
        {},
        error_factors=list(scenario.error_factors),
        benchmark=summary,
        statements=report.statements(summary, list(learners)),
        runs=rows,
        wall_seconds=time.perf_counter() - start,
    )
    text = report.format_benchmark(scenario, summary, doc["statements"])
    return ScenarioResult(scenario.name, KIND, scenario.seed, doc, text)
