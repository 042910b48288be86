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
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time

import numpy as np

from cslearn.domains.synthetic import SyntheticDomain, grid_domain, parse_concept
from cslearn.features import Feature, Kind
from cslearn.runs import run_sequence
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


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario")
    ap.add_argument("--learner", action="append", help="only this learner (repeatable)")
    ap.add_argument("--cells", nargs="+", help="grid cells as IRRELEVANT/CONDITION")
    args = ap.parse_args(argv)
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
