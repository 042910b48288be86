"""Running the table-driven kinds: ``simple`` (section 2.1.1) and ``synthetic`` (2.3).

Each returns the result document of :mod:`hero_sim.experiments.results`. Randomness:
the synthetic domain of run ``r`` in cell (irrelevant ``i``, condition ``k``) draws its
cost order from ``default_rng([seed, i, k, r, 0])`` and its objects from
``default_rng([seed, i, k, r, 1])``, so every learner sees the same objects and a cell can
be rerun alone. With ``[costs]`` the keys are ``[seed, r, 0]`` and ``[seed, r, 1]``.
"""

from __future__ import annotations

import dataclasses
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from cslearn.domains.synthetic import (
    SyntheticDomain, grid_domain, parse_concept,
)
from cslearn.domains.table import TableDomain
from cslearn.features import Feature, Kind
from cslearn.learners import make_learner
from cslearn.runs import RunResult, run_sequence

from . import results as res
from .scenario import SimpleScenario, SyntheticScenario

Progress = Callable[[str], None]


def _learner(scenario, name, features):
    return make_learner(name, features, **dict(scenario.params.get(name, {})))


def run_simple(scenario: SimpleScenario, learners: Sequence[str], seed: int,
               progress: Progress | None = None) -> tuple[dict, dict[str, RunResult]]:
    """One run per learner over the scenario's object order (then its cycle)."""
    domain = TableDomain(scenario.features, scenario.objects)
    runs: dict[str, RunResult] = {}
    blocks = {}
    for name in learners:
        result = run_sequence(
            _learner(scenario, name, domain.features),
            domain.sequence(scenario.order, scenario.cycle),
            window=scenario.window, max_objects=scenario.max_objects,
        )
        runs[name] = result
        blocks[name] = res.learner_block([result])
        if progress:
            progress(f"{name}: {len(result.records)} objects")
    doc = res.document(scenario.name, "simple", seed, blocks)
    return doc, runs


def _synthetic_runs(scenario, learners, make_domain, cell_key, seed, progress, counter,
                    on_run=None):
    out: dict[str, list[RunResult]] = {n: [] for n in learners}
    optimal = []
    for r in range(scenario.runs):
        domain: SyntheticDomain = make_domain(np.random.default_rng([seed, *cell_key, r, 0]))
        optimal.append(domain.optimal_cost())
        for name in learners:
            objects = np.random.default_rng([seed, *cell_key, r, 1])
            result = run_sequence(
                _learner(scenario, name, domain.features),
                lambda i, rng=objects, d=domain: d.probe(rng, name=f"object-{i + 1}"),
                window=scenario.window, max_objects=scenario.max_objects,
            )
            out[name].append(result)
            if on_run is not None:
                cell = "-".join(map(str, cell_key))
                on_run(f"{cell + '/' if cell else ''}{name}/run{r}", result)
            counter[0] += 1
            if progress:
                progress(f"[{counter[0]}/{counter[1]}] {cell_key} run {r + 1} {name}: "
                         f"{len(result.records)} objects")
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
        spec.scenario, spec.learners, lambda rng: grid_domain(concept, irr, cond, rng),
        (irr, cond), spec.seed, None, [0, 0],
    )
    return {"irrelevant": irr, "cost_condition": cond, "optimal_cost": optimal,
            "learners": {n: res.learner_block(runs[n], with_trace=False) for n in spec.learners}}


def first_grid_runs(scenario: SyntheticScenario, learners: Sequence[str], seed: int
                    ) -> dict[str, RunResult]:
    """Run 0 of the grid's first cell for each learner, as the sweep ran it (same seeds):
    what a recording shows when the grid ran in a pool."""
    concept = parse_concept(scenario.concept)
    irr, cond = scenario.irrelevant[0], scenario.cost_conditions[0]
    one = dataclasses.replace(scenario, runs=1)
    kept: dict[str, RunResult] = {}
    _synthetic_runs(one, learners, lambda rng: grid_domain(concept, irr, cond, rng), (irr, cond),
                    seed, None, [0, 0], on_run=lambda key, result: kept.setdefault(key, result))
    return kept


def run_synthetic(scenario: SyntheticScenario, learners: Sequence[str], seed: int,
                  progress: Progress | None = None, on_run=None, executor=None,
                  jsonl_path=None, resume: bool = False, show_progress: bool = False
                  ) -> tuple[dict, float]:
    """The paper's grid (``cells``) or one domain with fixed costs (``learners``).

    ``on_run(key, result)`` is called with every finished run (for recordings) when the
    runs happen in this process. With an ``executor`` (see
    :mod:`hero_sim.experiments.sweep`), the grid's cells are the runs of a sweep:
    parallel, streamed to ``jsonl_path`` and resumable; ``on_run`` is then not called.
    """
    concept = parse_concept(scenario.concept)
    start = time.perf_counter()
    if scenario.is_grid and executor is not None:
        from .sweep import run_sweep

        specs = [CellSpec(key=f"cell-{irr}-{cond}", scenario=scenario, learners=tuple(learners),
                          seed=seed, irrelevant=irr, cost_condition=cond)
                 for irr in scenario.irrelevant for cond in scenario.cost_conditions]
        cells = run_sweep(specs, synthetic_cell, executor, jsonl_path, resume=resume,
                          progress=show_progress,
                          sweep={"scenario": scenario.name, "seed": seed,
                                 "learners": list(learners)})
        doc = res.document(scenario.name, "synthetic", seed, {}, cells,
                           statements=paper_statements(cells))
        return doc, time.perf_counter() - start
    if scenario.is_grid:
        cells = []
        counter = [0, len(scenario.irrelevant) * len(scenario.cost_conditions)
                   * scenario.runs * len(learners)]
        for irr in scenario.irrelevant:
            for cond in scenario.cost_conditions:
                runs, optimal = _synthetic_runs(
                    scenario, learners,
                    lambda rng, irr=irr, cond=cond: grid_domain(concept, irr, cond, rng),
                    (irr, cond), seed, progress, counter, on_run,
                )
                cells.append({
                    "irrelevant": irr, "cost_condition": cond, "optimal_cost": optimal,
                    "learners": {n: res.learner_block(runs[n], with_trace=False) for n in learners},
                })
        doc = res.document(scenario.name, "synthetic", seed, {}, cells,
                           statements=paper_statements(cells))
    else:
        features = [Feature(name=n, kind=Kind.BOOLEAN, cost=c) for n, c in scenario.costs.items()]
        counter = [0, scenario.runs * len(learners)]
        runs, optimal = _synthetic_runs(
            scenario, learners, lambda rng: SyntheticDomain(concept, features), (), seed,
            progress, counter, on_run,
        )
        blocks = {n: res.learner_block(runs[n]) for n in learners}
        doc = res.document(scenario.name, "synthetic", seed, blocks, optimal_cost=optimal)
    return doc, time.perf_counter() - start


# ---- the paper's qualitative statements ----------------------------------------------------
def _cell(cells, irr, cond):
    for c in cells:
        if c["irrelevant"] == irr and c["cost_condition"] == cond:
            return c
    return None


def paper_statements(cells: Sequence[dict]) -> list[dict]:
    """Check section 2.3's statements on the grid; each ``{"statement", "holds", "detail"}``."""
    out: list[dict] = []
    names = set(cells[0]["learners"]) if cells else set()
    if {"id3", "cs-id3", "cs-ibl", "ibl"} - names:
        return out

    def err(c, n):
        return c["learners"][n]["total_errors"]

    fewest = [c for c in cells if err(c, "id3") <= min(err(c, n) for n in ("cs-id3", "cs-ibl", "ibl"))]
    out.append({
        "statement": "ID3 makes the fewest errors prior to convergence",
        "holds": len(fewest) == len(cells),
        "detail": f"{len(fewest)}/{len(cells)} cells",
    })
    fig2 = _cell(cells, 4, 3)
    if fig2 is not None:
        e = {n: err(fig2, n) for n in ("id3", "ibl", "cs-id3", "cs-ibl")}
        out.append({
            "statement": "Figure 2 (4 irrelevant, condition 3): ID3 fewest errors, IBL second, "
                         "CS-ID3 and CS-IBL behind",
            "holds": e["id3"] < e["ibl"] < min(e["cs-id3"], e["cs-ibl"]),
            "detail": ", ".join(f"{n} {v:.1f}" for n, v in e.items()),
        })
        f = {n: fig2["learners"][n]["features_per_example"] for n in ("id3", "ibl", "cs-id3", "cs-ibl")}
        out.append({
            "statement": "Figure 3: the CS methods measure far fewer features per example, "
                         "CS-ID3 fewer than CS-IBL",
            "holds": f["cs-id3"] < f["cs-ibl"] < min(f["id3"], f["ibl"]),
            "detail": ", ".join(f"{n} {v:.2f}" for n, v in f.items()),
        })
    figure_cells = [c for c in cells if c["irrelevant"] == 4 or c["cost_condition"] == 3] or list(cells)
    ratios = []
    for c in figure_cells:
        cs = max(c["learners"][n]["avg_cost"] for n in ("cs-id3", "cs-ibl"))
        full = min(c["learners"][n]["avg_cost"] for n in ("id3", "ibl"))
        ratios.append(full / cs if cs else float("inf"))
    out.append({
        "statement": "CS-ID3 and CS-IBL are far cheaper per example than ID3 and IBL "
                     "(figures 4 and 6: 4 irrelevant features, or condition 3)",
        "holds": min(ratios) >= 2.0,
        "detail": f"ID3/IBL cost at least {min(ratios):.1f}x the CS methods' in those "
                  f"{len(figure_cells)} cells (median {float(np.median(ratios)):.1f}x)",
    })
    gaps = []
    for c in cells:
        opt = c.get("optimal_cost")
        for n in ("cs-id3", "cs-ibl"):
            a = c["learners"][n]["asymptotic_avg_cost"]
            if opt and a is not None:
                gaps.append(a / opt)
    if gaps:
        out.append({
            "statement": "The CS methods' asymptotic cost is close to the optimal one",
            "holds": max(gaps) <= 1.5,
            "detail": f"asymptotic / optimal between {min(gaps):.2f} and {max(gaps):.2f}",
        })
    irrs = sorted({c["irrelevant"] for c in cells})
    cond = 3 if any(c["cost_condition"] == 3 for c in cells) else cells[0]["cost_condition"]
    lo, hi = _cell(cells, irrs[0], cond), _cell(cells, irrs[-1], cond)
    if lo is not None and hi is not None and irrs[0] != irrs[-1]:
        rise = {n: err(hi, n) - err(lo, n) for n in ("id3", "cs-id3", "ibl", "cs-ibl")}
        holds = min(rise["ibl"], rise["cs-ibl"]) > max(rise["id3"], rise["cs-id3"])
        out.append({
            "statement": "IBL and CS-IBL errors rise sharply with irrelevant features",
            "holds": bool(holds),
            "detail": f"condition {cond}, {irrs[0]} -> {irrs[-1]} irrelevant: error rise "
                      + ", ".join(f"{n} {v:+.1f}" for n, v in rise.items()),
        })
    return out


def stderr_progress() -> Progress | None:
    """A one-line progress display on stderr when it is a terminal, else None."""
    if not sys.stderr.isatty():
        return None
    start = time.perf_counter()

    def show(msg: str) -> None:
        sys.stderr.write(f"\r\x1b[K{time.perf_counter() - start:6.1f}s {msg}")
        sys.stderr.flush()

    return show
