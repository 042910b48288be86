"""The synthetic domain: concept parser, cost conditions, optimal cost, a small cell."""

import numpy as np
import pytest

from cslearn.domains.synthetic import (
    COST_CONDITIONS,
    ConceptSyntaxError,
    grid_domain,
    optimal_tree_cost,
    parse_concept,
)
from cslearn.learners import make_learner
from cslearn.runs import run_sequence


def test_concept_precedence_not_and_or():
    c = parse_concept("not A and B or C")  # ((not A) and B) or C
    assert c.names == ["A", "B", "C"]
    assert bool(c.evaluate({"A": False, "B": True, "C": False}))
    assert not bool(c.evaluate({"A": True, "B": True, "C": False}))
    assert bool(c.evaluate({"A": True, "B": False, "C": True}))
    d = parse_concept("not (A or B)")
    assert not bool(d.evaluate({"A": False, "B": True}))


@pytest.mark.parametrize("text", ["A and", "(A or B", "A B", "and A", "A or )", "", "A & B"])
def test_bad_concepts_are_rejected(text):
    with pytest.raises(ConceptSyntaxError):
        parse_concept(text)


def test_optimal_cost_of_the_paper_concept():
    c = parse_concept("(A and B) or (C and D)")
    # equal costs: test A; A=0 -> C (then D half the time); A=1 -> B, then C, D as needed
    assert optimal_tree_cost(c, dict.fromkeys("ABCD", 10.0)) == pytest.approx(26.25)
    # cheap A, B: 1 + 0.5*1 ... the optimum never exceeds testing everything
    assert optimal_tree_cost(c, {"A": 1, "B": 1, "C": 19, "D": 19}) < 40


def test_grid_domain_costs_follow_the_condition_per_group_of_four():
    c = parse_concept("(A and B) or (C and D)")
    d = grid_domain(c, 4, 3, np.random.default_rng(0))
    assert [f.name for f in d.features] == list("ABCDEFGH")
    assert sorted(f.cost for f in d.relevant) == sorted(COST_CONDITIONS[3])
    assert sorted(f.cost for f in d.irrelevant) == sorted(COST_CONDITIONS[3])
    assert sum(f.cost for f in grid_domain(c, 2, 4, np.random.default_rng(1)).irrelevant) <= 40


@pytest.fixture(scope="module")
def small_cell():
    """Two irrelevant features, condition 3, two runs: every learner on the same objects."""
    c = parse_concept("(A and B) or (C and D)")
    out = {}
    for name in ("cs-id3", "id3", "cs-ibl", "ibl"):
        out[name] = []
        for run in range(2):
            d = grid_domain(c, 2, 3, np.random.default_rng([run, 0]))
            objects = np.random.default_rng([run, 1])
            out[name].append(
                (
                    d,
                    run_sequence(
                        make_learner(name, d.features),
                        lambda i, d=d, r=objects: d.probe(r),
                        window=60,
                        max_objects=1500,
                    ),
                )
            )
    return out


@pytest.mark.slow
def test_small_cell_id3_fewest_errors_and_cs_methods_cheaper(small_cell):
    def mean(name, attr):
        return np.mean([getattr(r, attr) for _, r in small_cell[name]])

    assert mean("id3", "total_errors") < min(mean(n, "total_errors") for n in ("cs-id3", "cs-ibl"))
    assert max(mean(n, "avg_cost") for n in ("cs-id3", "cs-ibl")) < 0.5 * mean("id3", "avg_cost")
    assert mean("id3", "features_per_example") == 6
    for d, r in small_cell["cs-id3"]:
        assert r.converged
        assert r.asymptotic_avg_cost <= 1.3 * d.optimal_cost()


@pytest.mark.slow
def test_same_seed_same_run(small_cell):
    d, r = small_cell["cs-id3"][0]
    objects = np.random.default_rng([0, 1])
    again = run_sequence(
        make_learner("cs-id3", d.features), lambda i: d.probe(objects), window=60, max_objects=1500
    )
    assert [x.cost for x in again.records] == [x.cost for x in r.records]
