"""``cshero export-dataset [SCENARIO] --out STEM``: the robot domain as a dataset.

For every object of a robot scenario (default ``table8``, where nothing varies) the
simulation records one complete description at the nominal placement, as Table 8's
"complete object data were first collected": the 72 features sensed in MuJoCo (sonar
noise off), every grasp class simulated in physics, and the robot's costs. It writes
``STEM.csv`` (values and the classes that worked) and ``STEM.json`` (the cost model:
each feature's cost from each of the 12 sensing positions and from each start, the
moving seconds between them); the schema is :mod:`cslearn.domains.recorded`'s, which
reads the files back into a table-driven probe -- learners and active feature
acquisition methods then run on the robot domain without MuJoCo.
"""

from __future__ import annotations

import argparse

import numpy as np

from cslearn.domains.recorded import RecordedDomain, RecordedObject
from cslearn.framework import ObjectRecord, ObjectState
from hero_sim.errors import CSHeroError
from hero_sim.scenarios.registry import load_scenario
from hero_sim.scenarios.robot import RobotScenario, prepare_knowledge
from hero_sim.sweep import make_executor
from hero_sim.task.classes import NO_GRAB, grasp_label
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.probe import RobotProbe
from hero_sim.task.runner import environment


def position_name(d: float, t: float) -> str:
    return f"{d:g}in,{t:g}deg"


def start_name(d: float, t: float) -> str:
    return f"start {d:g}in,{t:g}deg"


def describe(env: RobotEnvironment, slug: str, starts) -> RecordedObject:
    """One complete description of ``slug`` and its costs (see the module doc)."""
    names = [f.name for f in env.features]
    first = RobotProbe(env, slug, starts[0], np.random.default_rng(0))
    state = ObjectState(first, ObjectRecord(index=0, name=slug))
    while (f := state.next_of_all(env.features)) is not None:
        state.measure(f)
    values = {n: state.values.get(n) for n in names}
    positions = list(dict.fromkeys(env.positions[n] for n in names))
    feature_costs: dict[str, tuple[float, ...]] = {}
    moves: dict[str, tuple[float, ...]] = {}
    for d, t in starts:
        p = RobotProbe(env, slug, (d, t), np.random.default_rng(0))
        feature_costs[start_name(d, t)] = tuple(float(c) for c in p.costs(names))
        moves[start_name(d, t)] = tuple(p.position_move_seconds(None, b) for b in positions)
    p = RobotProbe(env, slug, starts[0], np.random.default_rng(0))
    for a in positions:
        row = tuple(
            float(f.cost) + p.position_move_seconds(a, env.positions[f.name]) for f in env.features
        )
        feature_costs[position_name(*a)] = row
        moves[position_name(*a)] = tuple(p.position_move_seconds(a, b) for b in positions)
    k = env.known(slug)
    worked = {grasp_label(proc, theta) for (proc, theta), g in k.grasps.items() if g.success}
    return RecordedObject(
        name=slug,
        values=values,
        worked=frozenset(worked),
        feature_costs=feature_costs,
        moves=moves,
    )


def export(scenario: RobotScenario, executor=None, progress: bool = False) -> RecordedDomain:
    """The dataset of every object of ``scenario`` (its physics on ``executor``)."""
    if scenario.noise or scenario.execution_noise:
        raise CSHeroError(
            f"{scenario.name}: export-dataset records noise-free descriptions; use a scenario "
            "with noise = false and no execution noise (table8)"
        )
    knowledge = prepare_knowledge(scenario, executor, progress=progress)
    task = scenario.task()
    return domain_of(environment(task, knowledge), list(task.objects), list(task.start_poses))


def domain_of(env: RobotEnvironment, slugs: list[str], starts: list) -> RecordedDomain:
    """The dataset of ``slugs`` from ``env`` (whose knowledge holds their physics)."""
    objects = [describe(env, slug, starts) for slug in slugs]
    names = [f.name for f in env.features]
    positions = list(dict.fromkeys(env.positions[n] for n in names))
    labels = [c for c in env.labels if c != NO_GRAB] + [NO_GRAB]
    return RecordedDomain(
        features=env.features,
        positions=[position_name(*a) for a in positions],
        feature_positions={n: position_name(*env.positions[n]) for n in names},
        starts=[start_name(*s) for s in starts],
        labels=labels,
        objects=objects,
    )


def main(args: argparse.Namespace) -> int:
    scenario = load_scenario(args.scenario)
    if not isinstance(scenario, RobotScenario):
        raise CSHeroError(f"{args.scenario}: export-dataset needs a robot scenario (table8)")
    executor = make_executor("process", args.workers, None)
    domain = export(scenario, executor, progress=not args.quiet)
    csv_path, json_path = domain.save(args.out)
    missing = sum(v is None for o in domain.objects.values() for v in o.values.values())
    print(
        f"{len(domain.objects)} objects x {len(domain.features)} features "
        f"({missing} values not measurable): {csv_path}, {json_path}"
    )
    return 0
