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
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.probe import RobotProbe
from hero_sim.task.tree_costs import TREE_ORDERS, RecordedProbe, compare_trees, mean_tree_cost
from hero_sim.world.catalog import TRAINING, get_object

pytestmark = pytest.mark.physics  # MuJoCo ray casting

START = (35.0, 250.0)
#: Eight training objects under four labels: the trees need paths of one to three tests,
#: with moves between sensing positions and features their procedure already revealed.
OBJECTS = list(TRAINING[:8])
LABELS = ["Front-Wrap@6in,*", "Top-Pinch@6in,*", "Front-Pinch@6in,90deg", "Top-Hor-Grip@6in,0deg"]


@pytest.fixture(scope="module")
def described():
    """A noise-free environment, one complete description of every object, and a
    library of them."""
    env = RobotEnvironment({s: get_object(s) for s in OBJECTS}, noise=False, grasp_costs="table5")
    values = {}
    for slug in OBJECTS:
        state = ObjectState(
            RobotProbe(env, slug, START, np.random.default_rng(0)), ObjectRecord(0, slug)
        )
        while (f := state.next_of_all(env.features)) is not None:
            state.measure(f)
        values[slug] = dict(state.values)
    lib = Library(env.features)
    for i, slug in enumerate(OBJECTS):
        lib.add(Example(values=values[slug], label=LABELS[i % len(LABELS)], name=slug))
    return env, values, lib


def spec_for(objects):
    return SimpleNamespace(
        task=SimpleNamespace(training=list(objects)),
        start=START,
        seed=0,
        order_index=0,
        start_index=0,
    )


def test_a_recorded_probe_pays_and_reads_what_the_live_robot_does(described):
    env, values, lib = described
    names = [f.name for f in env.features]
    longest = 0
    for seed in range(4):  # candidate orders: different trees, different paths
        order = list(np.random.default_rng(seed).permutation(names))
        start = RobotProbe(env, OBJECTS[0], START, np.random.default_rng(0))
        tree = build_tree(lib, get_measure("i2/c"), path_cost_fn=start.cost_after, candidates=order)
        for slug in OBJECTS:
            live = classify(tree, lib, RobotProbe(env, slug, START, np.random.default_rng(1)))
            recorded = classify(tree, lib, RecordedProbe(env, slug, START, values[slug]))
            assert recorded == live
            longest = max(longest, len(recorded[2]))
    assert longest >= 2  # the comparison covered paths of several tests


def test_a_recorded_probe_reveals_one_procedure_and_senses_nothing(described, monkeypatch):
    env, values, _ = described
    group = next(
        g
        for g in {f.group_key for f in env.features}
        if sum(f.group_key == g for f in env.features) == 3  # a D-Scan: three features
    )
    feature, *siblings = [f.name for f in env.features if f.group_key == group]
    slug = OBJECTS[0]
    partial = {k: v for k, v in values[slug].items() if k != siblings[0]}

    def no_sensing(*_a, **_k):
        raise AssertionError("a recorded probe must not run a sonar procedure")

    monkeypatch.setattr(env, "sense", no_sensing)
    p = RecordedProbe(env, slug, START, partial)
    cost = p.cost(feature)
    m = p.measure(feature)
    # Exactly its procedure's features, less the one the description lacks (unknown).
    assert set(m.values) == {feature, *siblings} - {siblings[0]}
    assert m.values[feature] == values[slug][feature]
    assert m.cost == pytest.approx(cost) and cost > 0.0
    assert p.cost(feature) == 0.0 and p.cost(siblings[1]) == 0.0  # its procedure ran here


def test_compare_trees_gives_what_live_probes_give_and_senses_only_the_tours(
    described, monkeypatch
):
    """Noise off, reading the recorded descriptions is exactly sensing them again: the
    comparison's figures are those of trees classifying live probes of every object."""
    env, _, lib = described
    calls = []
    real = env.sense
    monkeypatch.setattr(env, "sense", lambda *a, **k: calls.append(a[1]) or real(*a, **k))
    out = compare_trees(spec_for(OBJECTS), env, SimpleNamespace(library=lib))
    groups = {f.group_key for f in env.features}
    assert len(calls) == len(OBJECTS) * len(groups)  # one tour each, then no sensing
    monkeypatch.setattr(env, "sense", real)

    names = [f.name for f in env.features]
    rng = np.random.default_rng([0, 6, 0, 0])
    orders = [list(rng.permutation(names)) for _ in range(TREE_ORDERS)]

    def live(slug):
        return RobotProbe(env, slug, START, np.random.default_rng(1))

    for measure in ("i2/c", "i"):
        expected = mean_tree_cost(env, lib, measure, orders, OBJECTS, START, live)
        assert out["complete"][measure] == pytest.approx(expected, rel=1e-12)
        assert out["library"][measure] == pytest.approx(out["complete"][measure], rel=1e-12)
    res = out["complete"]
    assert res["reduction"] == pytest.approx(1.0 - res["i2/c"] / res["i"])
