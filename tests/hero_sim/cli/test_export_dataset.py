"""``cshero export-dataset``: the robot domain as files, read back into a table-driven
probe that makes a learner decide exactly as the recorded descriptions do."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from cslearn.domains.recorded import RecordedDomain
from cslearn.framework import run_object
from cslearn.learners import make_learner
from cslearn.library import Example
from cslearn.tree import classify
from hero_sim.assets import SCENARIOS_DIR
from hero_sim.cli.export_dataset import domain_of, start_name
from hero_sim.scenarios.registry import load_scenario
from hero_sim.scenarios.robot import prepare_knowledge
from hero_sim.task.runner import environment
from hero_sim.task.tree_costs import RecordedProbe

SCENARIO = """
kind = "robot"
seed = 0
learners = ["cs-id3"]
training = ["soda-can-upright", "soda-can-lying", "open-box-lying-up"]
start_distances = [35]
start_orientations = [0, 90]
noise = false
grasp_costs = "ignore"
"""


@pytest.mark.physics
def test_a_learner_decides_the_same_on_the_exported_domain(tmp_path):
    path = tmp_path / "three.toml"
    path.write_text(SCENARIO)
    scenario = load_scenario(str(path))
    task = scenario.task()
    # the simulator's physics of the objects, shared by the export and the what-if probe
    env = environment(task, prepare_knowledge(scenario))
    slugs = list(task.objects)
    domain_of(env, slugs, list(task.start_poses)).save(tmp_path / "three")
    back = RecordedDomain.load(tmp_path / "three")
    # a library of the complete descriptions, each under a class that worked (if any)
    examples = []
    for slug in slugs:
        o = back.objects[slug]
        label = min(o.worked) if o.worked else "No-Grab"
        examples.append(Example({k: v for k, v in o.values.items() if v is not None}, label))
    checked = 0
    for name in ("cs-id3", "eg2", "cs-opt"):
        learner = make_learner(name, back.features, identification="distance", fallback="nearest")
        for e in examples:
            learner.library.add(e)
        tree = learner.tree()
        for slug in slugs:
            values = {k: v for k, v in back.objects[slug].values.items() if v is not None}
            for start in task.start_poses:
                live_probe = RecordedProbe(env, slug, start, values)
                table_probe = back.probe(slug, start_name(*start))
                # the whole tree: same tests, same costs paid, same class
                assert classify(tree, learner.library, live_probe, "nearest") == classify(
                    tree, learner.library, table_probe, "nearest"
                )
                # the Table 1 loop: the same measurements up to the prediction, the same
                # prediction and outcome. (After a success the robot saves its class under
                # its canonical name, "Front-Wrap@6in,*" for a round object, and may go on
                # discriminating; the dataset keeps the classes as physics tried them.)
                a, b = copy.deepcopy(learner), copy.deepcopy(learner)
                live = run_object(a, RecordedProbe(env, slug, start, values))
                table = run_object(b, back.probe(slug, start_name(*start)))
                got = [(m.feature, m.cost) for m in table.measurements]
                assert [(m.feature, m.cost) for m in live.measurements][: len(got)] == got
                assert live.predicted == table.predicted
                assert live.attempts[0].success == table.attempts[0].success
                checked += len(got)
    assert checked > 0  # decisions were compared, not only empty paths
    # the classes that worked are physics' outcomes: the upright can is wrapped from 0 deg
    assert any(c.startswith("Front-Wrap") for c in back.objects["soda-can-upright"].worked)
    assert np.isfinite(
        [c for o in back.objects.values() for c in o.feature_costs["6in,0deg"]]
    ).all()


def test_bundled_robot_dataset_has_the_documented_schema():
    d = RecordedDomain.load(SCENARIOS_DIR / "data" / "robot_table8")
    assert len(d.features) == 72 and len(d.positions) == 12 and len(d.objects) == 16
    for o in d.objects.values():
        assert set(o.feature_costs) == set(d.positions) | set(d.starts)
        assert all(len(row) == 72 for row in o.feature_costs.values())
        assert all(len(row) == 12 for row in o.moves.values())
    # a feature's cost from its own position is its procedure's seconds (no move)
    o = next(iter(d.objects.values()))
    for j, f in enumerate(d.features):
        assert o.feature_costs[d.feature_positions[f.name]][j] == pytest.approx(f.cost)
