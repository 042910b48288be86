"""The classic test-cost learners on examples small enough to compute by hand.

The library of every test (``four``, optionally repeated) has two Boolean features, X of
cost 10 and Y of cost 1:

    X  Y  class
    T  T  pos
    T  T  pos
    F  T  neg
    F  F  neg

H(S) = 1 bit. X separates the classes: ΔI(X) = 1. Y = F holds one neg, Y = T holds
{pos, pos, neg} of entropy H(1/3) = 0.9183, so ΔI(Y) = 1 - 3/4 * 0.9183 = 0.3113.
Within Y = T, X separates the three: ΔI = 0.9183.
"""

from __future__ import annotations

import numpy as np
import pytest

from cslearn import Example, Feature, Kind, TableProbe, make_learner, run_object
from cslearn.domains.dnf import draw_concept
from cslearn.errors import InvalidValueError
from cslearn.learners import LEARNERS
from cslearn.learners.cs_opt import OptimalSearch
from cslearn.learners.eg2 import EG2Measure
from cslearn.learners.icet import walk
from cslearn.learners.idx import NortonSearch
from cslearn.library import Library
from cslearn.lookahead import Lookahead, PathCosts
from cslearn.measures import tan
from cslearn.runs import run_sequence
from cslearn.tree import Node, classify, gains

FEATURES = [Feature("X", Kind.BOOLEAN, cost=10.0), Feature("Y", Kind.BOOLEAN, cost=1.0)]
ROWS = [(True, True, "pos"), (True, True, "pos"), (False, True, "neg"), (False, False, "neg")]
LABELS = ["neg", "pos"]


def four(times: int = 1) -> list[Example]:
    return [Example({"X": x, "Y": y}, label) for _ in range(times) for x, y, label in ROWS]


def first_test(name: str, times: int = 1, **params) -> str | None:
    """The root test of the tree ``name`` builds from the library (None: a leaf), and the
    first feature it measures on a new object (X = T, Y = T): the same."""
    learner = make_learner(name, FEATURES, **params)
    for e in four(times):
        learner.library.add(e)
    root = learner.tree().feature
    probe = TableProbe(FEATURES, {"X": True, "Y": True}, "pos", LABELS)
    rec = run_object(learner, probe)
    if root is not None:
        assert rec.measurements[0].feature == root
    else:
        assert rec.predicted is not None and not rec.attempts[0].guessed
    return root


def test_eg2_icf_by_hand():
    # ICF = (2^I - 1) / (C + 1)^w. w = 1: X (2 - 1) / 11 = 0.0909, Y (2^0.3113 - 1) / 2
    # = (1.2408 - 1) / 2 = 0.1204; w = 0: X 1, Y 0.2408.
    icf = EG2Measure(1.0)(np.array([1.0, 0.3113]), np.array([10.0, 1.0]))
    assert icf == pytest.approx([0.0909, 0.1204], abs=2e-4)
    assert EG2Measure(0.0)(np.array([1.0, 0.3113]), np.array([10.0, 1.0])) == pytest.approx(
        [1.0, 0.2408], abs=2e-4
    )


def test_eg2_chooses_the_cheap_test_where_cs_id3_does_not():
    # CS-ID3's I^2/C: X 1/10 = 0.1 > Y 0.0969. EG2 (w = 1): Y 0.1204 > X 0.0909.
    # EG2 with w = 0 ignores cost: X.
    assert tan(np.array([1.0, 0.3113]), np.array([10.0, 1.0]))[0] > 0.0969
    assert first_test("cs-id3", tie_tolerance=0.0) == "X"
    assert first_test("eg2", tie_tolerance=0.0) == "Y"
    assert first_test("eg2", omega=0.0, tie_tolerance=0.0) == "X"


def test_idx_subtree_ratio_by_hand():
    # Depth 2. X: pure children, G = 1, K = 10 (ratio 0.1). Y: G = 0.3113 + 3/4 * 0.9183
    # = 1.0, K = 1 + 3/4 * 10 = 8.5 (ratio 0.1176): Y. Depth 1: I/C, X 0.1, Y 0.311: Y.
    lib = Library(FEATURES, four())
    costs = PathCosts(FEATURES, np.array([10.0, 1.0]))
    pick, g, k = NortonSearch(lib, 2).subtree(np.arange(4), np.arange(2), (), costs, 2)
    by = {int(p): (gg, kk) for p, gg, kk in zip(pick, g, k)}
    assert by[0] == pytest.approx((1.0, 10.0), abs=1e-3)
    assert by[1] == pytest.approx((1.0, 8.5), abs=1e-3)
    assert first_test("idx", depth=2, tie_tolerance=0.0) == "Y"
    assert first_test("idx", depth=1, tie_tolerance=0.0) == "Y"


@pytest.mark.parametrize(
    "error_cost, expected",
    [
        # L(S) = E * 2. T(X) = 10 * 4 + 0; T(Y) = 1 * 4 + E * 1 (the neg under Y = T).
        (100.0, "X"),  # reductions: X 200 - 40 = 160, Y 200 - 104 = 96
        (10.0, "Y"),  # X 20 - 40 < 0, Y 20 - 14 = 6
        (1.0, None),  # X 2 - 40, Y 2 - 5: nothing pays, a leaf (no test measured)
    ],
)
def test_mincost_total_cost_reduction_by_hand(error_cost, expected):
    assert first_test("mincost", error_cost=error_cost, tie_tolerance=0.0) == expected


@pytest.mark.parametrize(
    "error_cost, expected",
    [
        # The library four times over (16 examples: every gain significant, G >= 3.84).
        # No error cost: Q(X) = 10; Q(Y) = 1 + 3/4 * 10 (X under Y = T) = 8.5: Y,
        # where greedy I^2/C takes X.
        (None, "Y"),
        # E = 12: under Y = T stopping costs 12 * 1/3 = 4 < 10, Q(Y) = 1 + 3/4 * 4 = 4;
        # a leaf at the root costs 12 * 1/2 = 6 > 4: Y.
        (12.0, "Y"),
        # E = 3: Q(Y) = 1 + 3/4 * 1 = 1.75 > the root leaf 3 * 1/2 = 1.5: no test.
        (3.0, None),
    ],
)
def test_cs_opt_minimum_expected_cost_by_hand(error_cost, expected):
    assert first_test("cs-id3", times=4, tie_tolerance=0.0) == "X"
    assert first_test("cs-opt", times=4, error_cost=error_cost, tie_tolerance=0.0) == expected


def test_cs_opt_past_its_bound_falls_back_to_the_lookahead_and_says_so():
    learner = make_learner("cs-opt", FEATURES, max_work=1.0)
    for e in four(4):
        learner.library.add(e)
    rec = run_object(learner, TableProbe(FEATURES, {"X": True, "Y": True}, "pos", LABELS))
    assert learner.decisions["fallback"] >= 1 and learner.decisions["exact"] == 0
    # the lookahead's own choice on the same node
    la = Lookahead(Library(FEATURES, four(4)), 2)
    pos = la.choose(np.arange(16), np.arange(2), PathCosts(FEATURES, np.array([10.0, 1.0])))
    assert rec.measurements[0].feature == FEATURES[pos].name
    exact = make_learner("cs-opt", FEATURES)
    for e in four(4):
        exact.library.add(e)
    run_object(exact, TableProbe(FEATURES, {"X": True, "Y": True}, "pos", LABELS))
    assert exact.decisions["exact"] >= 1 and exact.decisions["fallback"] == 0


def test_icet_fitness_by_hand():
    # Plain EG2 (biases 1, w = 1) grows Y at the root (0.1204 > 0.0909), then X under
    # Y = T. Scored on (T, T, pos): Y + X = 11, right; (F, F, neg): Y = 1, right; mean 6.
    # Bias 1/16 on X (log2 -4): X costs 0.625 to the measure, ICF 1 / 1.625 = 0.615 >
    # Y's 0.120, so X alone: each scored example pays 10; mean 10. A wrong class adds E.
    learner = make_learner("icet", FEATURES, error_cost=100.0)
    grow = Library(FEATURES, four())
    score = [Example({"X": True, "Y": True}, "pos"), Example({"X": False, "Y": False}, "neg")]
    assert learner.fitness(np.array([0.0, 0.0, 1.0]), grow, score) == pytest.approx(6.0)
    assert learner.fitness(np.array([-4.0, 0.0, 1.0]), grow, score) == pytest.approx(10.0)
    wrong = [Example({"X": True, "Y": True}, "neg")]
    assert learner.fitness(np.array([-4.0, 0.0, 1.0]), grow, wrong) == pytest.approx(110.0)


def test_icet_search_is_seeded_and_never_worse_than_eg2():
    rng = np.random.default_rng(3)
    rows = rng.integers(0, 2, (40, 2)).astype(bool)
    lib = Library(
        FEATURES, [Example({"X": x, "Y": y}, "pos" if x else "neg") for x, y in rows.tolist()]
    )
    a = make_learner("icet", FEATURES, population=6, generations=3, seed=5)
    b = make_learner("icet", FEATURES, population=6, generations=3, seed=5)
    bias_a, omega_a, fit_a = a.evolve(lib)
    bias_b, omega_b, fit_b = b.evolve(lib)
    assert np.array_equal(bias_a, bias_b) and omega_a == omega_b and fit_a == fit_b
    # the first individual is plain EG2 and the best is kept: fitness at most EG2's
    r = np.random.default_rng([5, len(lib)])
    order = r.permutation(len(lib))
    grow = Library(FEATURES, [lib.examples[i] for i in order[:20]])
    score = [lib.examples[i] for i in order[20:]]
    assert fit_a <= a.fitness(np.array([0.0, 0.0, 1.0]), grow, score) + 1e-12


def test_walk_pays_a_group_once():
    feats = [Feature("P", cost=5.0, group="g"), Feature("Q", cost=5.0, group="g")]
    lib = Library(feats, [Example({"P": True, "Q": True}, "a"), Example({"P": False}, "b")])
    leaf = Node(label="a")
    q = Node(label="a", feature="Q", branches={lib.code_of("Q", True): (True, leaf)})
    root = Node(label="a", feature="P", branches={lib.code_of("P", True): (True, q)})
    assert walk(root, lib, Example({"P": True, "Q": True}, "a")) == ("a", 5.0)


@pytest.mark.parametrize(
    "name, params",
    [
        ("eg2", {"omega": 1.5}),
        ("idx", {"depth": 1.5}),
        ("idx", {"beam": 0}),
        ("icet", {"population": 1}),
        ("icet", {"error_cost": None}),
        ("mincost", {"error_cost": -1.0}),
        ("cs-opt", {"max_work": 0}),
    ],
)
def test_bad_parameters_are_refused_by_name(name, params):
    with pytest.raises((InvalidValueError, ValueError), match=next(iter(params))):
        make_learner(name, FEATURES, **params)


@pytest.mark.parametrize("name", ["eg2", "idx", "icet", "mincost", "cs-opt"])
def test_classic_learners_learn_the_concept_and_are_deterministic(name):
    """On random objects whose class is X each learner ends with a tree that classifies
    all four kinds of object right, and two runs give the same records."""

    def run():
        rng = np.random.default_rng(11)
        learner = make_learner(name, FEATURES)
        probes = (
            TableProbe(FEATURES, {"X": bool(x), "Y": bool(y)}, "pos" if x else "neg", LABELS)
            for x, y in rng.integers(0, 2, (200, 2))
        )
        res = run_sequence(learner, probes, window=30, max_objects=200)
        return learner, res

    learner, res = run()
    assert name in LEARNERS
    for x in (False, True):
        for y in (False, True):
            probe = TableProbe(FEATURES, {"X": x, "Y": y}, "pos" if x else "neg", LABELS)
            label, _, tested = classify(learner.tree(), learner.library, probe)
            assert label == ("pos" if x else "neg") and "X" in tested
    assert not any(r.error for r in res.records[-30:])
    _, again = run()
    assert [r.cost for r in res.records] == [r.cost for r in again.records]


def test_cs_opt_values_do_not_depend_on_the_order_candidates_are_searched():
    """Rules lacking two tests are weighted by the branch frequencies met on the way, so
    the same tests in another order can leave the same rules weighted otherwise: each
    candidate searched alone from an empty memo has the Q that the whole decision (one
    memo, bounds from the candidates before it) gives it, where it can be chosen."""
    drawn = draw_concept(1000)
    feats = drawn.features()
    concept = drawn.concept()
    rng = np.random.default_rng(3)
    lib = Library(feats)
    for k in range(250):
        values = {f.name: bool(rng.integers(2)) for f in feats}
        label = "positive" if concept.evaluate(values) else "negative"
        known = {n: v for n, v in values.items() if rng.random() < 0.6}
        lib.add(Example(known, label, f"o{k}"))
    search = OptimalSearch(lib, None, 1e12, {})
    rules = np.arange(len(lib))
    cand = np.arange(len(feats))
    costs = PathCosts(feats, np.array([f.cost for f in feats]))
    g = gains(lib, rules, cand)
    pick = np.flatnonzero(Lookahead.significant(g, rules.size))
    assert pick.size >= 2
    for preferred in [None, *pick.tolist()]:
        search._memo = {}
        together = search._exact_q(rules, cand, pick, costs, g, preferred)
        best = together.min()
        for r in range(pick.size):
            search._memo = {}
            alone, _ = search.q_values(rules, np.ones(rules.size), cand, pick[r : r + 1], (), costs)
            if alone[0] <= best * 1.02:  # a candidate that can be chosen: its exact Q
                assert together[r] == alone[0]
            else:  # one that cannot: not searched to the end
                assert together[r] >= alone[0] * (1 - 1e-12) or together[r] == np.inf
