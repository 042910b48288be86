"""Information gain over partial examples, selection measures, full trees and their costs."""

import numpy as np
import pytest

from cslearn.errors import UnknownNameError
from cslearn.features import Feature, Kind
from cslearn.library import Example, Library
from cslearn.measures import choose, get_measure, information, nunez, tan
from cslearn.probe import TableProbe
from cslearn.tree import build_tree, classify, gains, signature, tree_cost

F = [
    Feature("Depth", Kind.NUMERIC, 100, error=0.5, high=10),
    Feature("Width", Kind.NUMERIC, 200, error=0.5, high=10),
    Feature("Height", Kind.NUMERIC, 300, error=0.5, high=10),
]


def test_unknown_values_carry_no_information():
    lib = Library(F, [Example({}, "BC"), Example({"Depth": 2}, "SC")])
    g = gains(lib, np.arange(2), np.arange(3))
    # I = H(S) - p_2 H(S_2) - p_unknown H(S) = 1 - 0 - 0.5
    assert g[0] == pytest.approx(0.5)
    assert g[1] == 0 and g[2] == 0


def test_a_feature_that_does_not_separate_its_known_examples_scores_below_zero():
    lib = Library(
        F,
        [
            Example({"Depth": 2}, "SC"),
            Example({"Depth": 2, "Width": 2}, "BC"),
            Example({"Depth": 2, "Width": 2, "Height": 4}, "SC"),
        ],
    )
    g = gains(lib, np.arange(3), np.arange(3))
    assert g[1] < 0 < g[2]  # Width "non-discriminatory", Height informative


def test_measures_and_tie_breaks():
    gain = np.array([0.5, 0.5, 0.1])
    cost = np.array([10.0, 10.0, 1.0])
    assert choose(gain, cost, tan) == 0  # equal score: earlier feature
    assert choose(gain, cost, information) == 0
    assert choose(np.array([0.1, 0.5]), np.array([0.0, 1.0]), tan) == 0  # known (cost 0) first
    assert choose(np.array([0.0, -0.1]), np.array([1.0, 1.0]), tan) is None
    assert nunez(np.array([1.0]), np.array([1.0]))[0] == pytest.approx(0.5)
    with pytest.raises(UnknownNameError, match="i2/c"):
        get_measure("gini")


def boolean_domain():
    """Class = c1 and c2; the dear feature repeats the class (ID3's favourite)."""
    feats = [
        Feature("c1", Kind.BOOLEAN, 1.0),
        Feature("c2", Kind.BOOLEAN, 1.0),
        Feature("dear", Kind.BOOLEAN, 50.0),
    ]
    rows = []
    for c1 in (False, True):
        for c2 in (False, True):
            rows.append(({"c1": c1, "c2": c2, "dear": c1 and c2}, "p" if (c1 and c2) else "n"))
    return feats, rows


def test_cost_sensitive_tree_is_cheaper_than_information_only_tree():
    feats, rows = boolean_domain()
    lib = Library(feats, [Example(v, c) for v, c in rows])
    cs_tree = build_tree(lib, get_measure("i2/c"))
    id3_tree = build_tree(lib, get_measure("i"))
    assert cs_tree.feature == "c1" and id3_tree.feature == "dear"

    def probes():
        return [TableProbe(feats, v, c, ["n", "p"]) for v, c in rows]

    for tree in (cs_tree, id3_tree):
        assert [classify(tree, lib, p)[0] for p in probes()] == [c for _, c in rows]
    assert tree_cost(cs_tree, lib, probes()) == pytest.approx(1.5)
    assert tree_cost(id3_tree, lib, probes()) == pytest.approx(50)


def test_signature_is_canonical_and_sees_changes():
    feats, rows = boolean_domain()
    a = Library(feats, [Example(v, c) for v, c in rows])
    b = Library(feats, [Example(v, c) for v, c in reversed(rows)])
    assert signature(build_tree(a, tan)) == signature(build_tree(b, tan))
    a.add(Example({"c1": True, "c2": False, "dear": True}, "p"))
    assert signature(build_tree(a, tan)) != signature(build_tree(b, tan))


def test_no_matching_branch_follows_unknown_examples_or_nearest_value():
    feats = [Feature("h", Kind.NUMERIC, 1.0, error=0.5, high=20)]
    lib = Library(
        feats,
        [
            Example({"h": 4.0}, "small"),
            Example({"h": 8.0}, "tall"),
            Example({"h": 8.3}, "tall"),
            Example({}, "any"),
        ],
    )
    tree = build_tree(lib, tan)
    assert tree.feature == "h" and len(tree.branches) == 2  # 8.0 and 8.3 merged
    probe = lambda v: TableProbe(feats, {"h": v}, "tall", ["any", "small", "tall"])  # noqa: E731
    assert classify(tree, lib, probe(8.6))[0] == "tall"  # within error of the merged branch
    assert classify(tree, lib, probe(12.0))[0] == "any"  # no branch: the unknown examples
    assert classify(tree, lib, probe(12.0), fallback="nearest")[0] == "tall"
    assert classify(tree, lib, probe(5.0), fallback="nearest")[0] == "small"


def test_cs_id3_lazy_path_uses_the_same_fallbacks():
    from cslearn.framework import run_object
    from cslearn.learners import make_learner

    feats = [Feature("h", Kind.NUMERIC, 1.0, error=0.5, high=20)]
    rows = [({"h": 4.0}, "small"), ({"h": 8.0}, "tall"), ({"h": 8.3}, "tall"), ({}, "any")]
    for fallback, want in (("unknown", "any"), ("nearest", "tall")):
        learner = make_learner("cs-id3", feats, fallback=fallback)
        for v, c in rows:
            learner.library.add(Example(v, c))
        rec = run_object(learner, TableProbe(feats, {"h": 12.0}, "tall", ["any", "small", "tall"]))
        assert rec.predicted == want


def test_cs_id3_reselects_from_the_root_when_nothing_matches():
    """Table 6, step 3f: when no saved description matches a value within its expected
    error, go back to step 2 with nearest matching; the known features (now free) are
    re-selected first, so the path starts at the most informative of them."""
    from cslearn.framework import run_object
    from cslearn.learners import make_learner

    feats = [
        Feature("a", Kind.NUMERIC, 1.0, error=0.5, high=10),
        Feature("b", Kind.NUMERIC, 10.0, error=0.5, high=10),
    ]
    rows = [
        ({"a": 1, "b": 1}, "X"),
        ({"a": 1, "b": 5}, "Y"),
        ({"a": 5, "b": 9}, "Z"),
        ({"a": 5, "b": 5}, "W"),
    ]
    learner = make_learner("cs-id3", feats, fallback="nearest")
    for v, c in rows:
        learner.library.add(Example(v, c))
    rec = run_object(learner, TableProbe(feats, {"a": 1, "b": 9}, "Z", ["W", "X", "Y", "Z"]))
    # a (cheap) then b under a = 1, where b = 9 matches nothing: continuing there would
    # take the nearest branch b = 5 (Y). Re-selected from the root, b (gain 1.5 against
    # a's 1) comes first and 9 matches Z's branch.
    assert [m.feature for m in rec.measurements] == ["a", "b"]
    assert rec.predicted == "Z" and rec.cost == pytest.approx(11.0)


def test_cs_id3_identifying_by_distance_uses_every_known_value():
    """identification="distance" (the robot's): the examples nearest to everything known of
    the object (Table 1, 2a; Table 2, d = 0), group-mates of the measured feature
    included; none consistent -> the best matched (Table 6, 3f)."""
    from cslearn.framework import run_object
    from cslearn.learners import make_learner

    feats = [
        Feature("h", Kind.NUMERIC, 1.0, group="scan", error=0.5, high=10),
        Feature("d", Kind.NUMERIC, 1.0, group="scan", error=0.5, high=10),
        Feature("w", Kind.NUMERIC, 5.0, error=0.5, high=10),
    ]
    rows = [
        ({"h": 7, "d": 4}, "wrap"),
        ({"h": 4, "d": 9}, "pinch"),
        ({"h": 7.2, "d": 4.1}, "wrap"),
        ({"h": 4.1, "d": 9.2}, "pinch"),
    ]
    predicted = {}
    for mode in ("path", "distance"):
        learner = make_learner("cs-id3", feats, fallback="nearest", identification=mode)
        for v, c in rows:
            learner.library.add(Example(v, c))
        # Tall like the wraps, deep like the pinches: one scan reveals both.
        probe = TableProbe(feats, {"h": 7, "d": 9, "w": 1}, "pinch", ["pinch", "wrap"])
        rec = run_object(learner, probe)
        assert rec.measure_cost == pytest.approx(1.0)  # one scan, nothing else
        predicted[mode] = rec.predicted
    # The path tests h alone (d is as good and declared later) and lands on the wraps;
    # by distance no example is consistent with h = 7 and d = 9, and the pinches are
    # nearer (h off by 3 of 10) than the wraps (d off by 5 of 10).
    assert predicted == {"path": "wrap", "distance": "pinch"}

    learner = make_learner("cs-id3", feats, identification="distance")
    for v, c in rows:
        learner.library.add(Example(v, c))
    rec = run_object(
        learner, TableProbe(feats, {"h": 4, "d": 9.1, "w": 1}, "pinch", ["pinch", "wrap"])
    )
    assert rec.predicted == "pinch"  # consistent examples exist: exactly those
    with pytest.raises(ValueError, match="'path' or 'distance'"):
        make_learner("cs-id3", feats, identification="tree")


def test_cs_id3_by_distance_does_not_ask_again_for_a_value_the_probe_lacks():
    from cslearn.framework import run_object
    from cslearn.learners import make_learner

    feats = [
        Feature("a", Kind.NUMERIC, 1.0, error=0.5, high=10),
        Feature("b", Kind.NUMERIC, 5.0, error=0.5, high=10),
    ]
    for mode in ("path", "distance"):
        learner = make_learner("cs-id3", feats, identification=mode, fallback="nearest")
        for v, c in [({"a": 1, "b": 1}, "X"), ({"a": 5, "b": 5}, "Y")]:
            learner.library.add(Example(v, c))
        rec = run_object(learner, TableProbe(feats, {"b": 1}, "X", ["X", "Y"]))  # no 'a'
        assert rec.predicted == "X" and [m.feature for m in rec.measurements] == ["a", "b"], mode


def test_cs_id3_counts_follow_examples_added_behind_its_back():
    from cslearn.framework import run_object
    from cslearn.learners import make_learner

    feats = [Feature("x", Kind.BOOLEAN, 1.0), Feature("y", Kind.BOOLEAN, 1.0)]
    learner = make_learner("cs-id3", feats)
    for i in range(100):  # above the cache threshold: y decides
        learner.library.add(
            Example({"x": bool(i % 2), "y": bool(i % 3 == 0)}, "p" if i % 3 == 0 else "n")
        )
    probe = lambda: TableProbe(feats, {"x": True, "y": True}, "p", ["n", "p"])  # noqa: E731
    assert run_object(learner, probe()).measurements[0].feature == "y"
    for i in range(400):  # now x decides, added directly to the library
        learner.library.add(
            Example({"x": bool(i % 2), "y": bool(i % 5 == 0)}, "p" if i % 2 else "n")
        )
    assert run_object(learner, probe()).measurements[0].feature == "x"
