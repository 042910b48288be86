"""The exact expected cost of the trees CS-ID3 converges to on a synthetic scenario.

The asymptotic cost of a result document is a sample: the mean over the 100 objects
after convergence, which moves by a few per cent with the objects drawn even when the
tree is the optimal one. On the synthetic domain every feature is a fair coin, so the
expected cost of the tree a run converged to, and its error rate, can be computed exactly.
For each run of each cell (the scenario's seeds, objects and learner parameters, as
``cshero run`` draws them), this reruns the learner, takes its final tree and prints the
sampled asymptotic cost, the tree's exact expected cost and error rate, and the optimal
cost; then the means per cell against the optimum.

Usage: ``python tools/synthetic_tree_costs.py SCENARIO [--learner NAME] [--cells 0/4 2/2]``
(SCENARIO a bundled name or a .toml path; every learner of the scenario by default).

``--dnf`` instead runs the 20 random DNF concepts of :mod:`cslearn.domains.dnf` (seeds
1000-1019; ``--concepts`` for others): each learner ``--runs`` times per concept, run r's
objects from ``default_rng([seed, concept seed, r, 1])`` (``--seed``, default 0), window
100, at most 3000 objects, on ``--workers`` processes (the same rows for any number).
Per learner it prints the ratio of the converged tree's exact expected cost to the
concept's exact optimum: the median and the worst over concepts of each concept's mean
ratio, and the worst run. A tree that errs is not comparable to the optimum (a wrong tree
can be cheap): its rows say so and its ratio is not counted. For ``cs-opt`` a run "holds
its bound" when every decision was searched exactly (no fallback to the lookahead); its
summary is over those runs.

``--explain CONCEPT`` reruns ``cs-opt`` on one DNF concept (run 0) and shows why its
converged tree costs what it does: its exact cost and the concept's optimum, then at the
root, over the library read as rules (``cs-opt``'s reading), every feature's gain, which
are candidates (significant gain), the Q of each candidate and of the optimum's root
test searched exactly over that library, and the root's branches (their frequencies,
entropies and minority weights; a minority of at most ``cslearn.lookahead.NOISE`` is a
leaf there).
"""

from __future__ import annotations

import argparse
import functools
import itertools
import json
import sys
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from cslearn.domains.dnf import SEEDS, draw_concept
from cslearn.domains.synthetic import SyntheticDomain, grid_domain, parse_concept
from cslearn.features import Feature, Kind
from cslearn.learners import make_learner
from cslearn.learners.cs_opt import OptimalSearch
from cslearn.lookahead import Lookahead, PathCosts, expand_wild
from cslearn.runs import run_sequence
from cslearn.tree import gains
from hero_sim.scenarios.registry import load_scenario
from hero_sim.scenarios.table_common import make_learner_for


def exact(node, costs, concept, known=None) -> tuple[float, float]:
    """(expected cost, error rate) of a full tree with uniform Boolean values."""
    known = known or {}
    if node.is_leaf:
        free = [n for n in concept.names if n not in known]
        wrong = 0
        for bits in itertools.product([False, True], repeat=len(free)):
            vals = {**{n: False for n in concept.names}, **known, **dict(zip(free, bits))}
            wrong += ("positive" if concept.evaluate(vals) else "negative") != node.label
        return 0.0, wrong / 2 ** len(free)
    cost, err = costs[node.feature], 0.0
    for v in (False, True):
        child = next((ch for rep, ch in node.branches.values() if rep == v), None)
        if child is None:
            child = node.unknown if node.unknown is not None else type(node)(label=node.label)
        c, e = exact(child, costs, concept, {**known, node.feature: v})
        cost += 0.5 * c
        err += 0.5 * e
    return cost, err


DNF_LEARNERS = ["cs-id3", "cs-id3-la", "eg2", "idx", "cs-opt"]


def dnf_run(job: tuple[int, str, int, int]) -> dict:
    """One run of one learner on one DNF concept: the converged tree's exact cost."""
    concept_seed, name, r, seed = job
    drawn = draw_concept(concept_seed)
    domain, concept = drawn.domain(), drawn.concept()
    objects = np.random.default_rng([seed, concept_seed, r, 1])
    learner = make_learner(name, domain.features)
    t = time.process_time()
    res = run_sequence(learner, lambda i: domain.probe(objects), window=100, max_objects=3000)
    cost, err = exact(learner.tree(), {f.name: f.cost for f in domain.features}, concept)
    optimum = drawn.optimum()
    decisions = getattr(learner, "decisions", None)
    return dict(
        concept=concept_seed,
        learner=name,
        run=r,
        converged=res.converged,
        objects=len(res.records),
        errors=res.total_errors,
        tree_cost=cost,
        tree_error=err,
        optimal=optimum,
        ratio=cost / optimum,
        bound_held=None if decisions is None else decisions.get("fallback", 0) == 0,
        decisions=decisions,
        cpu_s=round(time.process_time() - t, 1),
    )


def dnf_summary(rows: list[dict], learners: list[str]) -> list[str]:
    """Per learner: median and worst over concepts of the mean ratio (error-free,
    converged runs; cs-opt: runs that held their bound), and the worst run."""
    lines = []
    for name in learners:
        mine = [x for x in rows if x["learner"] == name]
        ok = [x for x in mine if x["converged"] and x["tree_error"] == 0.0]
        if name == "cs-opt":
            ok = [x for x in ok if x["bound_held"]]
        per = {}
        for x in ok:
            per.setdefault(x["concept"], []).append(x["ratio"])
        means = [float(np.mean(v)) for v in per.values()]
        if not means:
            lines.append(f"{name}: no comparable run")
            continue
        lines.append(
            f"{name}: runs {len(ok)}/{len(mine)} comparable over {len(per)} concepts; "
            f"ratio to optimum median {np.median(means):.3f} worst concept {max(means):.3f} "
            f"worst run {max(x['ratio'] for x in ok):.3f}; "
            f"erring trees {sum(x['tree_error'] > 0 for x in mine)}, "
            f"not converged {sum(not x['converged'] for x in mine)}"
        )
    return lines


def optimal_root(concept, costs: dict) -> str:
    """The first test of a minimum expected-cost tree of ``concept`` (uniform values)."""
    names = concept.names

    @functools.cache
    def best(fixed: tuple) -> tuple[float, str | None]:
        known = dict(fixed)
        free = [n for n in names if n not in known]
        truth = {
            concept.evaluate({**known, **dict(zip(free, bits))})
            for bits in itertools.product([False, True], repeat=len(free))
        }
        if len(truth) == 1:
            return 0.0, None
        out: tuple[float, str | None] = (np.inf, None)
        for f in free:
            v = costs[f] + 0.5 * sum(
                best(tuple(sorted({**known, f: b}.items())))[0] for b in (False, True)
            )
            if v < out[0] - 1e-12:
                out = (v, f)
        return out

    return str(best(())[1])


def explain(concept_seed: int, seed: int) -> int:
    """``--explain``: cs-opt's converged tree on one concept against the library's view."""
    drawn = draw_concept(concept_seed)
    domain, concept = drawn.domain(), drawn.concept()
    objects = np.random.default_rng([seed, concept_seed, 0, 1])
    learner = make_learner("cs-opt", domain.features)
    run_sequence(learner, lambda i: domain.probe(objects), window=100, max_objects=3000)
    costs = {f.name: f.cost for f in domain.features}
    cost, err = exact(learner.tree(), costs, concept)
    root = learner.tree().feature
    print(f"concept {concept_seed}: {drawn.text}; costs {costs}")
    print(
        f"converged tree: root {root}, exact cost {cost:.2f} (error {err:.3f}); optimum "
        f"{drawn.optimum():.2f}, root {optimal_root(concept, costs)}"
    )
    lib = learner.library
    search = OptimalSearch(lib, None, 1e12, {})
    rules = np.flatnonzero(~search.fallback_search.refuted())
    cand = np.arange(len(lib.features))
    names = [f.name for f in lib.features]
    path_costs = PathCosts(lib.features, np.array([f.cost for f in lib.features]))
    g = gains(lib, rules, cand)
    pick = np.flatnonzero(Lookahead.significant(g, rules.size))
    known = (lib.codes >= 0).sum(axis=0)
    print(
        f"library: {len(lib)} examples, {rules.size} rules not refuted; per feature, "
        "known in / gain over the rules:"
    )
    print("  " + ", ".join(f"{n} {k} / {x:+.3f}" for n, k, x in zip(names, known, g)))
    opt = lib.index[optimal_root(concept, costs)]
    shown = sorted(set(pick.tolist()) | {opt})
    for col in shown:
        search._memo, search.work = {}, 0.0
        q, _ = search.q_values(rules, np.ones(rules.size), cand, np.array([col]), (), path_costs)
        kind = "candidate" if col in pick else "not a candidate"
        print(f"  Q over the library of {names[col]} ({kind}): {q[0]:.2f}")
    for col in shown:
        codes, p, rows, _, h, _, minority = expand_wild(
            lib, rules, np.ones(rules.size), np.array([col]), cand
        )[0]
        parts = [
            f"{names[col]}={int(c)}: p {pv:.3f}, {len(r)} rules, H {hv:.3f}, minority {m:.3f}"
            for c, pv, r, hv, m in zip(codes, p, rows, h, minority)
        ]
        print("  " + "; ".join(parts))
    return 0


def dnf_main(args) -> int:
    learners = args.learner or DNF_LEARNERS
    jobs = [(c, n, r, args.seed) for c in args.concepts for n in learners for r in range(args.runs)]
    rows = []
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        for row in pool.map(dnf_run, jobs):
            rows.append(row)
            print(json.dumps(row), flush=True)
    for line in dnf_summary(rows, learners):
        print("SUMMARY " + line, flush=True)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?")
    ap.add_argument("--dnf", action="store_true", help="the random DNF concepts instead")
    ap.add_argument("--concepts", type=int, nargs="+", default=list(SEEDS))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--learner", action="append", help="only this learner (repeatable)")
    ap.add_argument("--cells", nargs="+", help="grid cells as IRRELEVANT/CONDITION")
    ap.add_argument("--explain", type=int, metavar="CONCEPT", help="cs-opt on one concept")
    args = ap.parse_args(argv)
    if args.explain is not None:
        return explain(args.explain, args.seed)
    if args.dnf:
        return dnf_main(args)
    if args.scenario is None:
        ap.error("give a SCENARIO, or --dnf")
    sc = load_scenario(args.scenario)
    concept = parse_concept(sc.concept)
    learners = args.learner or list(sc.learners)
    if sc.is_grid:
        cells = [(i, c) for i in sc.irrelevant for c in sc.cost_conditions]
        if args.cells:
            cells = [tuple(map(int, s.split("/"))) for s in args.cells]
    else:
        feats = [Feature(n, Kind.BOOLEAN, cost=float(c)) for n, c in sc.costs.items()]
        cells = [()]
    for cell in cells:
        for name in learners:
            rows = []
            for r in range(sc.runs):
                if cell:
                    domain = grid_domain(
                        concept, cell[0], cell[1], np.random.default_rng([sc.seed, *cell, r, 0])
                    )
                else:
                    domain = SyntheticDomain(concept, feats)
                objects = np.random.default_rng([sc.seed, *cell, r, 1])
                learner = make_learner_for(sc, name, domain.features)
                t = time.process_time()
                res = run_sequence(
                    learner,
                    lambda i, d=domain, o=objects: d.probe(o),
                    window=sc.window,
                    max_objects=sc.max_objects,
                )
                costs = {f.name: f.cost for f in domain.features}
                cost, err = exact(learner.tree(), costs, concept)
                row = dict(
                    cell="/".join(map(str, cell)),
                    learner=name,
                    run=r,
                    converged=res.converged,
                    objects=len(res.records),
                    errors=res.total_errors,
                    asymptotic=res.asymptotic_avg_cost,
                    tree_cost=cost,
                    tree_error=err,
                    optimal=domain.optimal_cost(),
                    cpu_s=round(time.process_time() - t, 1),
                )
                rows.append(row)
                print(json.dumps(row), flush=True)
            conv = [x for x in rows if x["converged"]]
            opt = float(np.mean([x["optimal"] for x in rows]))
            asym = [x["asymptotic"] for x in conv if x["asymptotic"] is not None]
            a = float(np.mean(asym)) if asym else float("nan")
            e = float(np.mean([x["tree_cost"] for x in conv])) if conv else float("nan")
            print(
                f"CELL {'/'.join(map(str, cell)) or '-'} {name}: converged {len(conv)}/{len(rows)}"
                f" optimal {opt:.2f} asymptotic {a:.2f} ({a / opt:.3f}) tree {e:.2f}"
                f" ({e / opt:.3f})",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
