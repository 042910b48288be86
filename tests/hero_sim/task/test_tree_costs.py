"""The expanded experiment's tree comparison: trees judged on recorded complete
descriptions pay what the robot would pay live, and sense nothing twice."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from cslearn.framework import ObjectRecord, ObjectState
from cslearn.library import Example, Library
from cslearn.measures import get_measure
from cslearn.tree import build_tree, classify
from hero_sim.task.probe import RobotEnvironment, RobotProbe
from hero_sim.task.tree_costs import RecordedProbe, compare_trees
from hero_sim.world.catalog import get_object

pytestmark = pytest.mark.physics  # MuJoCo ray casting

START = (35.0, 250.0)
OBJECTS = {
    "soda-can-upright": "Front-Wrap@6in,*",
    "open-box-lying-side": "Front-Pinch@6in,90deg",
    "tumbler-16oz-upright": "Top-Pinch@6in,*",
}


@pytest.fixture(scope="module")
def described():
    """A noise-free environment and one complete description of every object."""
    env = RobotEnvironment({s: get_object(s) for s in OBJECTS}, noise=False, grasp_costs="table5")
    out = {}
    for slug in OBJECTS:
        state = ObjectState(
            RobotProbe(env, slug, START, np.random.default_rng(0)), ObjectRecord(0, slug)
        )
        while (f := state.next_of_all(env.features)) is not None:
            state.measure(f)
        out[slug] = dict(state.values)
    return env, out


def test_a_recorded_probe_pays_and_reads_what_the_live_robot_does(described):
    env, values = described
    lib = Library(env.features)
    for slug, label in OBJECTS.items():
        lib.add(Example(values=values[slug], label=label, name=slug))
    names = [f.name for f in env.features]
    for seed in range(3):  # a few candidate orders: different trees, different paths
        order = list(np.random.default_rng(seed).permutation(names))
        start = RobotProbe(env, "soda-can-upright", START, np.random.default_rng(0))
        tree = build_tree(lib, get_measure("i2/c"), path_cost_fn=start.cost_after, candidates=order)
        for slug, label in OBJECTS.items():
            live = classify(tree, lib, RobotProbe(env, slug, START, np.random.default_rng(1)))
            recorded = classify(tree, lib, RecordedProbe(env, slug, START, values[slug]))
            assert recorded == live
            assert recorded[0] == label and recorded[1] > 0.0 and recorded[2]


def test_a_recorded_probe_senses_nothing_and_leaves_unmeasured_features_unknown(
    described, monkeypatch
):
    env, values = described
    shared = [f for f in env.features if sum(g.group_key == f.group_key for g in env.features) > 1]
    feature = shared[0]  # a feature one procedure reveals with others (a D-Scan's Height)
    assert feature.name in values["soda-can-upright"]
    partial = {k: v for k, v in values["soda-can-upright"].items() if k != feature.name}

    def no_sensing(*_a, **_k):
        raise AssertionError("a recorded probe must not run a sonar procedure")

    monkeypatch.setattr(env, "sense", no_sensing)
    p = RecordedProbe(env, "soda-can-upright", START, partial)
    cost = p.cost(feature.name)
    m = p.measure(feature.name)
    assert feature.name not in m.values
    assert m.values and all(env.positions[k] == env.positions[feature.name] for k in m.values)
    assert m.cost == pytest.approx(cost) and cost > 0.0
    assert p.cost(feature.name) == 0.0  # its procedure ran here: the rest of it is free


def test_compare_trees_senses_only_the_complete_tours(described, monkeypatch):
    env, values = described
    lib = Library(env.features)
    for slug, label in OBJECTS.items():
        lib.add(Example(values=values[slug], label=label, name=slug))
    spec = SimpleNamespace(
        scenario=SimpleNamespace(training=list(OBJECTS)),
        start=START,
        seed=0,
        order_index=0,
        start_index=0,
    )
    calls = []
    real = env.sense
    monkeypatch.setattr(env, "sense", lambda *a, **k: calls.append(a[1]) or real(*a, **k))
    out = compare_trees(spec, env, SimpleNamespace(library=lib))
    groups = {f.group_key for f in env.features}
    assert len(calls) == len(OBJECTS) * len(groups)  # one tour each, then no sensing
    for which in ("library", "complete"):
        res = out[which]
        assert res["i2/c"] > 0.0 and res["i"] > 0.0
        assert res["reduction"] == pytest.approx(1.0 - res["i2/c"] / res["i"])
