"""The random DNF concepts: the documented procedure, and exact optima."""

from __future__ import annotations

import numpy as np
import pytest

from cslearn.domains.dnf import SEEDS, concepts, draw_concept, exact_optimum, positive_share
from cslearn.domains.synthetic import optimal_tree_cost, parse_concept


def test_twenty_concepts_follow_the_procedure():
    drawn = concepts()
    assert [d.seed for d in drawn] == list(range(1000, 1020)) == list(SEEDS)
    for d in drawn:
        n = len(d.costs)
        assert 6 <= n <= 10
        assert all(1 <= c <= 30 and c == int(c) for c in d.costs)
        terms = d.text.split(" or ")
        assert 2 <= len(terms) <= 4
        assert all(2 <= len(t.split(" and ")) <= 3 for t in terms)
        c = d.concept()
        assert 0.1 <= positive_share(c, d.names) <= 0.9
        assert 2 * len(c.names) >= n and set(c.names) <= set(d.names)
    assert draw_concept(1007) == drawn[7]  # the same seed, the same concept


@pytest.mark.parametrize(
    "text, costs, optimum",
    [
        # one feature decides: test it, cost 5
        ("A", {"A": 5.0}, 5.0),
        # A and B: test the cheaper first (A, 1); half the time B (3) is needed: 1 + 1.5
        ("A and B", {"A": 1.0, "B": 3.0}, 2.5),
        # B first would cost 3 + 0.5 * 1 = 3.5: A first is the optimum either way
        ("B and A", {"A": 1.0, "B": 3.0}, 2.5),
    ],
)
def test_exact_optimum_by_hand(text, costs, optimum):
    assert exact_optimum(parse_concept(text), costs) == pytest.approx(optimum)


def test_exact_optimum_agrees_with_the_synthetic_domains_search():
    rng = np.random.default_rng(4)
    for d in concepts((1000, 1007, 1011)):
        c = d.concept()
        costs = {n: float(v) for n, v in zip(d.names, rng.integers(1, 31, len(d.names)))}
        assert exact_optimum(c, costs) == pytest.approx(optimal_tree_cost(c, costs))
