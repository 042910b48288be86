"""Table 6 on the robot: one run of a learner over the MuJoCo probe.

A robot scenario expands into independent runs, one per learner x object order x start
pose (:func:`plan_runs`). A run (:func:`run_one`) presents the training objects in its
order, repeated, until the learner converges (the rule of :mod:`cslearn.runs`), then the
test objects once each per pass (``test_passes``), and returns a JSON-ready dict.
:mod:`hero_sim.scenarios.robot` sends the runs to a sweep, records them and builds the
result document.

Before the runs, the physics every run will need is simulated once per object
(:func:`prepare_object`) where nothing varies (no execution noise, a fixed placement,
failures reset): what vision sees, every grasp from every approach, and -- with sensing
noise off -- every sensing procedure at every position (Table 8's "complete object data
were first collected"). Runs then read these records. Where the world varies, every
presentation is seen, sensed and grasped live on its own state (:mod:`.probe`); the
grasps are then simulated up front only for a teacher's No-Grab verdict.

Randomness (every stream keyed on the scenario seed; ``o`` the order, ``s`` the start
pose's index, ``i`` the object's index in the run, ``j`` a test object's index, ``n`` the
test pass, ``k`` the grasp attempt's index on its presentation):

* the object order: ``default_rng([seed, 1, o])``;
* sonar noise: ``default_rng([seed, 2, o, s, i])`` in training,
  ``default_rng([seed, 3, o, s, j])`` in the first test pass and
  ``default_rng([seed, 3, o, s, j, n])`` in later ones;
* a presentation's placement (offset x, y, then yaw):
  ``default_rng([seed, 8, phase, o, s, i])`` with phase 0 in training and
  ``1 + n`` in test pass ``n`` (``i`` then the test object's index ``j``);
* the execution error of its ``k``-th grasp attempt (base x, y, yaw, then the five arm
  joints): ``default_rng([seed, 9, phase, o, s, i, k])``.

Every learner thus meets the same objects in the same order at the same placements with
the same noise draws (the ``k``-th attempt on a presentation draws the same error
whichever class it executes).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cslearn.framework import Learner, ObjectRecord, run_object
from cslearn.learners import make_learner
from cslearn.library import Library
from cslearn.runs import RunResult, run_sequence
from cslearn.tree import build_tree
from hero_sim import events as ev
from hero_sim.results import jsonable, trace
from hero_sim.world.visual_meshes import body_names, object_mesh, visual_meshes

from .environment import RobotEnvironment
from .knowledge import ObjectKnowledge
from .probe import RobotProbe
from .spec import RobotTask
from .tree_costs import compare_trees
from .tree_view import snapshot

#: Learner parameters the robot task uses unless the scenario's [params] says otherwise:
#: CS-ID3 identifies by the framework's distance over every known value, the best matched
#: when none is consistent (Table 6, steps 3d and 3f); ``fallback`` matters only with
#: ``identification = "path"``, which then follows the nearest branch. A learner built by hand
#: for the robot should take these: ``CSID3(features, **ROBOT_LEARNER_PARAMS["cs-id3"])``.
ROBOT_LEARNER_PARAMS: dict[str, dict] = {
    "cs-id3": {"fallback": "nearest", "identification": "distance"}
}


@dataclass(frozen=True)
class RunSpec:
    """One run, picklable. ``key`` names it uniquely within its scenario and seed."""

    key: str
    task: RobotTask
    learner: str
    order_index: int
    start_index: int
    start: tuple[float, float]
    seed: int
    with_trace: bool = False
    run_number: int = 0
    record_path: str | None = None
    library_in: str | None = None  # start from the examples of this library file
    library_out: str | None = None  # save the final library here
    knowledge: Mapping[str, ObjectKnowledge] = field(default_factory=dict, compare=False)


def learner_params(task: RobotTask, name: str) -> dict[str, Any]:
    params = dict(ROBOT_LEARNER_PARAMS.get(name, {}))
    params.update(task.params.get(name, {}))
    return params


def object_order(task: RobotTask, seed: int, order_index: int) -> list[str]:
    rng = np.random.default_rng([seed, 1, order_index])
    return [task.training[i] for i in rng.permutation(len(task.training))]


def plan_runs(
    task: RobotTask,
    learners: Sequence[str],
    seed: int,
    knowledge: Mapping[str, ObjectKnowledge] | None = None,
) -> list[RunSpec]:
    """Every run of the scenario; the first run of each learner keeps its trace."""
    specs: list[RunSpec] = []
    for name in learners:
        first = True
        for o in range(task.orders):
            for s, start in enumerate(task.start_poses):
                specs.append(
                    RunSpec(
                        key=f"{name}/order{o}/start{s}",
                        task=task,
                        learner=name,
                        order_index=o,
                        start_index=s,
                        start=start,
                        seed=seed,
                        with_trace=first,
                        run_number=len(specs),
                        knowledge=dict(knowledge or {}),
                    )
                )
                first = False
    return specs


def environment(
    task: RobotTask,
    knowledge: Mapping[str, ObjectKnowledge] | None = None,
    observer: ev.Observer | None = None,
) -> RobotEnvironment:
    return RobotEnvironment(
        task.objects,
        noise=task.noise,
        grasp_costs=task.grasp_costs,
        knowledge=knowledge,
        observer=observer,
        variation=task.variation,
    )


# ------------------------------------------------------------------ physics up front
@dataclass(frozen=True)
class PrepareSpec:
    """One object's physics to simulate before the runs (a sweep spec)."""

    key: str
    task: RobotTask
    slug: str


def prepare_object(spec: PrepareSpec) -> dict:
    """Simulate what every run will need of one object (see the module doc); JSON-ready."""
    env = environment(spec.task)
    v = env.variation
    return env.fill(
        spec.slug,
        sensing=not spec.task.noise and v.fixed_placement,
        grasping=v.memo_ok or v.no_grab == "teacher",
    ).to_json()


# ------------------------------------------------------------------ one run
def _robot_trace(records, probes: dict[int, RobotProbe]) -> list[dict]:
    out = trace(records)
    for item in out:
        p = probes.get(item["index"])
        if p is not None:
            item["moves"] = p.moves
            item["procedures"] = p.procedures
            item["grasps"] = p.grasp_log
            if _varied(p):
                item["placement"] = _placement_json(p)
    return out


def _varied(p: RobotProbe) -> bool:
    v = p.env.variation
    return not v.fixed_placement or v.execution_noise or v.failure_effects != "reset"


def _placement_json(p: RobotProbe) -> dict:
    x, y, yaw = p.placement
    out = {"x_in": round(x, 3), "y_in": round(y, 3), "yaw_deg": round(yaw, 2)}
    if p.relocations:
        out["relocations"] = p.relocations
    return out


def run_one(
    spec: RunSpec, observer: ev.Observer | None = None, on_object: Callable[[], None] | None = None
) -> dict:
    """Run one learner over one object order from one start pose (see the module doc).

    Args:
        spec: the run.
        observer: receives the run's events (a recorder, a test); None emits none, which
            also skips the work of building them.
        on_object: called as each object finishes (a sweep's progress count).

    Returns:
        The run's JSON-ready result.
    """
    sc = spec.task
    t0 = time.perf_counter()
    obs = observer
    env = environment(sc, knowledge={k: v for k, v in spec.knowledge.items()}, observer=obs)
    learner = _learner(spec, env)
    order = object_order(sc, spec.seed, spec.order_index)
    probes: dict[int, RobotProbe] = {}
    if obs is not None:
        _announce_run(obs, env, spec, order)

    def probe(i: int) -> RobotProbe:
        slug = order[i % len(order)]
        rng = np.random.default_rng([spec.seed, 2, spec.order_index, spec.start_index, i])
        stream = (spec.seed, 0, spec.order_index, spec.start_index, i)
        p = RobotProbe(env, slug, spec.start, rng, stream=stream)
        if spec.with_trace:
            probes[i + 1] = p
        if obs is not None:
            _announce_object(obs, env, learner, p, i)
        return p

    errors = 0

    def finished(rec) -> None:
        nonlocal errors
        errors += rec.error
        if on_object is not None:
            on_object()
        if obs is not None:
            obs(_object_finished(env, rec, rec.index - 1, errors))

    result = run_sequence(
        learner, probe, window=sc.window, max_objects=sc.max_objects, on_object=finished
    )
    out = _run_json(spec, result)
    if spec.with_trace:
        out["trace"] = _robot_trace(result.records, probes)
        out["learned"] = _learned(env, learner, order[0], spec.start)
    if sc.test:
        out["test"] = _test_phase(
            spec, env, learner, obs, first_index=len(result.records), errors=errors
        )
    if sc.compare_trees and spec.learner in ("cs-id3", "id3"):
        with env.unobserved():
            out["trees"] = compare_trees(spec, env, learner)
    if spec.library_out:
        learner.library.save(spec.library_out)
        out["library"] = spec.library_out
    if obs is not None:
        obs(
            ev.RunFinished(
                learner=spec.learner,
                run_index=spec.run_number,
                converged=result.converged,
                summary=result.metrics(),
            )
        )
    out["wall_seconds"] = time.perf_counter() - t0
    out["timing"] = dict(env.timing)
    return out


def _run_json(spec: RunSpec, result: RunResult) -> dict[str, Any]:
    """The run's identity and its training figures."""
    return {
        "key": spec.key,
        "learner": spec.learner,
        "order": spec.order_index,
        "start": list(spec.start),
        "metrics": result.metrics(),
        "objects": len(result.records),
        "prefix": result.prefix,
    }


def _learner(spec: RunSpec, env: RobotEnvironment) -> Learner:
    """The run's learner, with the robot's parameters, from the library it starts with."""
    learner = make_learner(spec.learner, env.features, **learner_params(spec.task, spec.learner))
    if spec.library_in:
        for example in Library.load(spec.library_in, env.features).examples:
            learner.library.add(example)
    return learner


def _object_finished(
    env: RobotEnvironment, rec: ObjectRecord, index: int, errors: int
) -> ev.ObjectFinished:
    """The event of an object done (``index`` on the run's object timeline)."""
    return ev.ObjectFinished(
        index=index,
        slug=rec.name,
        sim_time=env.clock,
        correct=not rec.error,
        cost=rec.cost,
        cumulative_errors=errors,
        library_size=rec.library_size,
    )


def _tree_snapshot(
    env: RobotEnvironment, learner, p: RobotProbe, index: int, title: str, no_tree: str
) -> ev.TreeSnapshot:
    """The full tree ``learner`` would use for ``p``'s object from where the robot stands
    (figure 12); ``no_tree`` titles the snapshot when it keeps none."""
    tree = None
    if hasattr(learner, "tree") and len(learner.library):
        tree = build_tree(learner.library, learner.measure_fn, cost_fn=p.cost)
    return snapshot(
        tree,
        {f.name: f for f in env.features},
        index,
        p.position_move_seconds,
        title if tree is not None else no_tree,
    )


def _learned(env: RobotEnvironment, learner, slug: str, start) -> str:
    """What the learner knows at the end: its tree as seen from ``start`` (figure 12)."""
    p = RobotProbe(env, slug, start, np.random.default_rng(0))
    n = len(learner.library)
    return _tree_snapshot(
        env,
        learner,
        p,
        0,
        f"{learner.name}'s tree from {n} saved descriptions, for a robot starting at "
        f"{start[0]:g} in, {start[1]:g} deg:",
        f"{learner.name}: {n} saved examples",
    ).text


def _announce_run(obs, env: RobotEnvironment, spec: RunSpec, order: list[str]) -> None:
    assert env.frames is not None  # an observed run draws frames
    world = env.world(order[0])
    ids = env.frames.ids(world)
    obs(
        ev.RunStarted(
            scenario=spec.task.name,
            learner=spec.learner,
            run_index=spec.run_number,
            seed=spec.seed,
            objects=list(order),
            body_names=body_names(world.model, ids),
            meshes=visual_meshes(world.model),
        )
    )


def _announce_object(obs, env: RobotEnvironment, learner, p: RobotProbe, i: int) -> None:
    """The object's mesh, what vision saw, the robot at its start, the tree in use."""
    world = env.world_at(p.state)
    obs(
        ev.ObjectStarted(
            index=i,
            slug=p.name,
            sim_time=env.clock,
            cost_so_far=env.clock,
            meshes=object_mesh(world.model),
        )
    )
    s = env.sighting(p.state)
    room = s.room
    if room is not None:
        ny, nx = room.heights.shape
        half = room.pitch / 2
        obs(
            ev.VisionImage(
                sim_time=env.clock,
                image=room.heights[::-1].copy(),
                extent=(
                    room.x0 - half,
                    room.x0 + (nx - 1) * room.pitch + half,
                    room.y0 - half,
                    room.y0 + (ny - 1) * room.pitch + half,
                ),
                center=(float(s.center[0]), float(s.center[1])),
                axis_deg=float(s.axis_deg),
            )
        )
    world.robot.set_base_pose(*p.pose)
    assert env.frames is not None  # an observed run draws frames
    env.frames.frame(world, env.clock)
    n = len(learner.library)
    obs(
        _tree_snapshot(
            env,
            learner,
            p,
            i,
            f"{learner.name}: tree from {n} saved descriptions, robot at {p.position}",
            f"{learner.name}: {n} saved examples (no tree)",
        )
    )


def _test_phase(
    spec: RunSpec, env: RobotEnvironment, learner, obs=None, first_index: int = 0, errors: int = 0
) -> dict:
    """Each test object once per pass, after training; failures are recovered (Table 6,
    step 4) and the learner goes on learning.

    The first pass's figures are the block's; later passes (``test_passes``) go under
    ``repeats``. A recording shows the test objects after the training ones on the
    ``object`` timeline.
    """
    slugs = spec.task.test
    passes = []
    for n_pass in range(spec.task.test_passes):
        objects: list[dict[str, Any]] = []
        first, overall, costs = 0, 0, []
        for j, slug in enumerate(slugs):
            # The first pass keeps the seeds it always had; later ones add the pass.
            rng = np.random.default_rng(
                [spec.seed, 3, spec.order_index, spec.start_index, j] + ([n_pass] if n_pass else [])
            )
            stream = (spec.seed, 1 + n_pass, spec.order_index, spec.start_index, j)
            p = RobotProbe(env, slug, spec.start, rng, stream=stream)
            index = first_index + n_pass * len(slugs) + j
            if obs is not None:
                _announce_object(obs, env, learner, p, index)
            rec = run_object(learner, p, index=j + 1)
            if obs is not None:
                errors += rec.error
                obs(_object_finished(env, rec, index, errors))
            ok_first = not rec.error
            ok_any = rec.correct is not None
            first += ok_first
            overall += ok_any
            costs.append(rec.cost)
            objects.append(
                {
                    "object": slug,
                    "predicted": rec.predicted,
                    "correct": rec.correct,
                    "first_attempt_success": ok_first,
                    "success": ok_any,
                    "attempts": [a.label for a in rec.attempts],
                    "cost": rec.cost,
                    "procedures": p.procedures,
                    "values": {k: jsonable(v) for k, v in rec.values.items()},
                }
            )
            if _varied(p):
                objects[-1]["placement"] = _placement_json(p)
                objects[-1]["grasps"] = p.grasp_log
        passes.append(
            {
                "objects": objects,
                "first_attempt_success": first,
                "overall_success": overall,
                "count": len(slugs),
                "avg_cost": float(np.mean(costs)) if costs else None,
            }
        )
    out = passes[0]
    if len(passes) > 1:
        out["repeats"] = [{"pass": n + 2, **later} for n, later in enumerate(passes[1:])]
    return out
