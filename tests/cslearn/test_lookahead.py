"""Lookahead selection and error_cost (cslearn.lookahead, CS-ID3/CS-IBL options)."""

import itertools

import numpy as np
import pytest

from cslearn.domains.synthetic import grid_domain, optimal_tree_cost, parse_concept
from cslearn.errors import CSLearnError
from cslearn.features import Feature, Kind
from cslearn.framework import run_object
from cslearn.learners import make_learner
from cslearn.library import Example, Library
from cslearn.lookahead import Lookahead, PathCosts, expand_wild
from cslearn.probe import TableProbe
from cslearn.runs import run_sequence

CONCEPT = parse_concept("(A and B) or (C and D)")


def complete_learner(costs, **params):
    feats = [Feature(n, Kind.BOOLEAN, cost=c) for n, c in costs.items()]
    learner = make_learner("cs-id3", feats, **params)
    for bits in itertools.product([False, True], repeat=len(feats)):
        vals = {f.name: b for f, b in zip(feats, bits)}
        label = "positive" if CONCEPT.evaluate(vals) else "negative"
        for _ in range(3):
            learner.library.add(Example(vals, label))
    return learner


def expected_cost(node, costs):
    if node.is_leaf:
        return 0.0
    kids = [child for _, child in node.branches.values()]
    return costs[node.feature] + sum(expected_cost(k, costs) for k in kids) / len(kids)


@pytest.mark.parametrize(
    "costs",
    [
        {"A": 37, "B": 1, "C": 1, "D": 1},  # the case: greedy 20.6 against 16.1
        {"A": 1, "B": 13, "C": 13, "D": 13},
        {"A": 13, "B": 13, "C": 1, "D": 13},
        {"A": 19, "B": 1, "C": 19, "D": 1},
    ],
)
def test_lookahead_finds_the_optimal_tree_on_complete_data(costs):
    optimal = optimal_tree_cost(CONCEPT, costs)
    greedy = expected_cost(complete_learner(costs).tree(), costs)
    look = expected_cost(complete_learner(costs, lookahead=2).tree(), costs)
    assert look == pytest.approx(optimal)
    assert greedy >= look - 1e-9
    if costs["A"] == 37:
        assert greedy == pytest.approx(20.625) and optimal == pytest.approx(16.125)


def test_expand_wild_shares_the_examples_lacking_the_split():
    rng = np.random.default_rng(3)
    feats = [Feature(f"f{i}", Kind.NOMINAL) for i in range(5)]
    lib = Library(feats)
    for _ in range(80):
        vals = {f.name: f"v{rng.integers(3)}" for f in feats if rng.random() < 0.7}
        lib.add(Example(vals, f"c{rng.integers(3)}"))
    idx = np.arange(len(lib))
    w = np.ones(idx.size)
    codes, p, rows, ws, h, g, minority = expand_wild(lib, idx, w, np.array([2]), np.arange(5))[0]
    col = lib.codes[:, 2]
    lacking = np.flatnonzero(col < 0)
    assert p.sum() == pytest.approx(1.0)
    for v, code in enumerate(codes):
        knowing = np.flatnonzero(col == code)
        assert p[v] == pytest.approx(knowing.size / (col >= 0).sum())
        # every example knowing the value, and every one lacking the feature (weight p_v)
        assert set(rows[v]) == set(knowing) | set(lacking)
        assert ws[v].sum() == pytest.approx(knowing.size + p[v] * lacking.size)
    # the weights of every branch add up to the node's
    assert sum(x.sum() for x in ws) == pytest.approx(idx.size)


def test_refuted_examples_are_the_ones_a_fuller_example_contradicts():
    feats = [Feature(n, Kind.BOOLEAN) for n in "ABC"]
    lib = Library(feats)
    search = Lookahead(lib, depth=2)
    lib.add(Example({}, "n"))  # the first object: nothing measured
    lib.add(Example({"C": True}, "p"))
    assert list(search.refuted()) == [True, False]  # {} is contradicted by C = true: p
    lib.add(Example({"C": True, "A": False}, "n"))  # contradicts C = true -> p
    lib.add(Example({"A": True, "B": True}, "p"))
    lib.add(Example({"A": True, "B": True}, "n"))  # a tie is no refutation
    assert list(search.refuted()) == [True, True, False, False, False]
    fresh = Lookahead(lib, depth=2)  # counted at once, the same
    assert list(fresh.refuted()) == list(search.refuted())


@pytest.mark.slow
def test_lookahead_converges_to_the_optimum_on_its_own_partial_examples():
    """Cell 0/4 of the synthetic grid, run 0 (A, B, C cost 1, D costs 37): greedy CS-ID3
    converges to a tree of expected cost 20.625; with lookahead the tree CS-ID3 converges
    to, over the partial examples it saved itself, has the optimal expected cost 16.125.
    (The first version of the search, counting only the examples that know a feature,
    reached the optimum in this run too, and 21.125 in run 2.)"""
    domain = grid_domain(CONCEPT, 0, 4, np.random.default_rng([0, 0, 4, 0, 0]))
    costs = {f.name: f.cost for f in domain.features}

    def converged_tree(**params):
        objects = np.random.default_rng([0, 0, 4, 0, 1])
        learner = make_learner("cs-id3", domain.features, **params)
        res = run_sequence(learner, lambda i: domain.probe(objects), window=100, max_objects=3000)
        assert res.converged
        return learner.tree()

    optimal = domain.optimal_cost()
    assert optimal == pytest.approx(16.125)
    assert uniform_cost(converged_tree(), costs) == pytest.approx(20.625)
    look = converged_tree(lookahead=2)
    assert uniform_cost(look, costs) == pytest.approx(optimal)
    assert uniform_error(look, {}) == 0.0


@pytest.mark.slow
def test_lookahead_is_not_confirmed_by_the_examples_its_own_tree_measured():
    """Cell 0/4, run 2 (A, B, C cost 1, D 37): the first version of the search tested D
    before C under B = A = false (16 examples there knew D and not C) and converged at
    21.125; greedy converges at 20.625. Read as rules, the library lets lookahead find
    16.375 (the optimum is 16.125)."""
    domain = grid_domain(CONCEPT, 0, 4, np.random.default_rng([0, 0, 4, 2, 0]))
    costs = {f.name: f.cost for f in domain.features}
    objects = np.random.default_rng([0, 0, 4, 2, 1])
    learner = make_learner("cs-id3", domain.features, lookahead=2)
    res = run_sequence(learner, lambda i: domain.probe(objects), window=100, max_objects=3000)
    assert res.converged
    tree = learner.tree()
    assert uniform_error(tree, {}) == 0.0
    assert uniform_cost(tree, costs) <= 1.02 * domain.optimal_cost()


def uniform_cost(node, costs):
    """Expected cost of a tree over Boolean features with uniform values."""
    if node.is_leaf:
        return 0.0
    total = costs[node.feature]
    for v in (False, True):
        total += 0.5 * uniform_cost(branch(node, v), costs)
    return total


def uniform_error(node, known):
    """Fraction of the objects (uniform values of the concept's features) misclassified."""
    if node.is_leaf:
        free = [n for n in CONCEPT.names if n not in known]
        wrong = 0
        for bits in itertools.product([False, True], repeat=len(free)):
            vals = {**known, **dict(zip(free, bits))}
            wrong += ("positive" if CONCEPT.evaluate(vals) else "negative") != node.label
        return wrong / 2 ** len(free)
    return sum(0.5 * uniform_error(branch(node, v), {**known, node.feature: v}) for v in (0, 1))


def branch(node, value):
    for rep, child in node.branches.values():
        if rep == bool(value):
            return child
    return node.unknown if node.unknown is not None else type(node)(label=node.label)


def test_a_procedure_pays_once_and_moves_follow_the_path():
    feats = [
        Feature("h", cost=10, group="scan"),
        Feature("d", cost=10, group="scan"),
        Feature("w", cost=5),
    ]
    asked = []

    def after(name, tested):
        asked.append((name, tested))
        return 100.0 if tested == ("w",) else 1.0

    costs = PathCosts(feats, np.array([10.0, 10.0, 5.0]), after)
    assert list(costs.at(())) == [10, 10, 5]
    assert list(costs.at((0,))) == [0, 0, 1]  # d comes with h: the scan is paid
    assert list(costs.at((2,))) == [100, 100, 0]  # priced from where w was measured
    assert ("h", ("w",)) in asked
    still = PathCosts(feats, np.array([10.0, 10.0, 5.0]))  # no cost_after: costs now
    assert list(still.at((2,))) == [10, 10, 0]


@pytest.mark.slow
def test_default_options_are_the_greedy_learner():
    rng = np.random.default_rng(1)
    feats = [Feature(n, cost=c) for n, c in zip("ABCDEF", (37, 1, 1, 1, 1, 1))]

    def run(**params):
        objs = np.random.default_rng(5)
        learner = make_learner("cs-id3", feats, **params)

        def probe(i):
            vals = {f.name: bool(objs.integers(2)) for f in feats}
            label = "positive" if CONCEPT.evaluate(vals) else "negative"
            return TableProbe(feats, vals, label, ["negative", "positive"])

        res = run_sequence(learner, probe, window=30, max_objects=400)
        return [(r.predicted, r.cost) for r in res.records], res

    plain, res_plain = run()
    explicit, _ = run(lookahead=0, error_cost=None)
    assert plain == explicit
    assert "total_cost_with_errors" not in res_plain.metrics()
    assert rng is not None


def test_error_cost_saves_fuller_examples_and_reports_total_cost_with_errors():
    feats = [Feature(n, cost=c) for n, c in zip("ABCD", (1, 2, 4, 50))]
    values = {"x": {"A": True, "B": False, "C": True, "D": False}}
    values["y"] = {**values["x"], "A": False}  # A tells them apart

    def probe(label):
        return TableProbe(feats, values[label], label, ["x", "y"])

    learner = make_learner("cs-id3", feats, error_cost=10)
    run_object(learner, probe("x"))
    rec = run_object(learner, probe("y"))  # predicts x from the first example: an error
    assert rec.error
    known = set(learner.library.examples[-1].values)
    # A discriminates (Table 2); then B and C (2 + 4 within 10), not D (50)
    assert known == {"A", "B", "C"}
    plain = make_learner("cs-id3", feats)
    run_object(plain, probe("x"))
    run_object(plain, probe("y"))
    assert set(plain.library.examples[-1].values) == {"A"}
    res = run_sequence(make_learner("cs-id3", feats, error_cost=10), [probe("x"), probe("y")])
    m = res.metrics()
    assert m["total_cost_with_errors"] == pytest.approx(m["total_cost"] + 10 * m["total_errors"])
    ibl = make_learner("cs-ibl", feats, error_cost=10)
    run_object(ibl, probe("x"))
    run_object(ibl, probe("y"))
    assert {"A", "B", "C"} <= set(ibl.library.examples[-1].values)


@pytest.mark.parametrize(
    "name,params,word",
    [
        ("cs-id3", {"lookahead": -1}, "lookahead"),
        ("cs-id3", {"lookahead": 1.5}, "lookahead"),
        ("cs-id3", {"lookahead": 9}, "lookahead"),
        ("cs-id3", {"lookahead_beam": 0}, "lookahead_beam"),
        ("cs-id3", {"error_cost": -3}, "error_cost"),
        ("cs-id3", {"error_cost": float("inf")}, "error_cost"),
        ("cs-id3", {"error_cost": "x"}, "error_cost"),
        ("cs-ibl", {"error_cost": float("nan")}, "error_cost"),
    ],
)
def test_new_parameters_are_validated(name, params, word):
    with pytest.raises((ValueError, CSLearnError), match=word):
        make_learner(name, [], **params)


def test_search_time_is_bounded_by_the_beam():
    rng = np.random.default_rng(0)
    feats = [Feature(f"f{i}", Kind.NOMINAL, cost=float(1 + i % 7)) for i in range(30)]
    lib = Library(feats)
    for _ in range(300):
        vals = {f.name: f"v{rng.integers(3)}" for f in feats if rng.random() < 0.6}
        lab = "p" if vals.get("f0") == vals.get("f1") else "n"
        lib.add(Example(vals, lab))
    search = Lookahead(lib, depth=2, beam=4)
    cand = np.arange(30)
    costs = PathCosts(feats, np.array([f.cost for f in feats]))
    pos = search.choose(np.arange(len(lib)), cand, costs)
    assert pos is not None
    # root: at most beam (+ memorised) expansions; below each of its branches again
    assert search.evaluations <= 4 + 4 * 3 * 4
