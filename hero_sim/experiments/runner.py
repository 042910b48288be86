"""Running robot scenarios: CS-HERO (Table 6) and the other learners over the MuJoCo probe.

A scenario expands into independent runs, one per learner x object order x start pose
(:func:`plan_runs`). A run (:func:`execute_run`, a top-level function so process pools
and Ray can ship it) presents the training objects in its order, repeated, until the
learner converges (the rule of :mod:`cslearn.runs`), then the test objects once each per
pass (``test_passes``), and returns a JSON-ready dict. :func:`run_robot` runs them all
and builds the result document of :mod:`hero_sim.experiments.results` with
``"kind": "robot"``.

Before the runs, the physics every run will need is simulated once per object
(:func:`prepare_knowledge`): what vision sees, every grasp from every approach (the
referee's record), and -- with sensing noise off -- every sensing procedure at every
position (Table 8's "complete object data were first collected"). Runs then read these
records; with noise on they ray-cast every measurement afresh.

Randomness: the object order of order ``o`` comes from ``default_rng([seed, 1, o])``;
the sonar noise of the ``i``-th object of a run from
``default_rng([seed, 2, o, s, i])`` (``s`` the start pose's index). Every learner thus
meets the same objects in the same order with the same noise draws.
"""

from __future__ import annotations

import dataclasses
import json
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from cslearn.framework import run_object
from cslearn.learners import make_learner
from cslearn.runs import run_sequence

from . import events as ev
from .probe import ObjectKnowledge, RobotEnvironment, RobotProbe
from .robot_scenario import RobotScenario

#: Learner parameters the robot task uses unless the scenario's [params] says otherwise:
#: CS-ID3 identifies by the framework's distance over every known value, the best matched
#: when none is consistent (Table 6, steps 3d and 3f); ``fallback`` matters only with
#: ``identify = "path"``, which then follows the nearest branch.
ROBOT_DEFAULT_PARAMS: dict[str, dict] = {"cs-id3": {"fallback": "nearest", "identify": "distance"}}


@dataclass(frozen=True)
class RunSpec:
    """One run, picklable. ``key`` names it uniquely within its scenario and seed."""

    key: str
    scenario: RobotScenario
    learner: str
    order_index: int
    start_index: int
    start: tuple[float, float]
    seed: int
    with_trace: bool = False
    run_number: int = 0
    record_path: str | None = None
    library_in: str | None = None   # start from the examples of this library file
    library_out: str | None = None  # save the final library here
    knowledge: Mapping[str, ObjectKnowledge] = field(default_factory=dict, compare=False)


def learner_params(scenario: RobotScenario, name: str) -> dict:
    params = dict(ROBOT_DEFAULT_PARAMS.get(name, {}))
    params.update(scenario.params.get(name, {}))
    return params


def object_order(scenario: RobotScenario, seed: int, order_index: int) -> list[str]:
    rng = np.random.default_rng([seed, 1, order_index])
    return [scenario.training[i] for i in rng.permutation(len(scenario.training))]


def plan_runs(scenario: RobotScenario, learners: Sequence[str], seed: int,
              knowledge: Mapping[str, ObjectKnowledge] | None = None) -> list[RunSpec]:
    """Every run of the scenario; the first run of each learner keeps its trace."""
    specs = []
    for name in learners:
        first = True
        for o in range(scenario.orders):
            for s, start in enumerate(scenario.start_poses):
                specs.append(RunSpec(
                    key=f"{name}/order{o}/start{s}", scenario=scenario, learner=name,
                    order_index=o, start_index=s, start=start, seed=seed, with_trace=first,
                    run_number=len(specs), knowledge=dict(knowledge or {}),
                ))
                first = False
    return specs


def environment(scenario: RobotScenario, knowledge=None, observer=None) -> RobotEnvironment:
    return RobotEnvironment(scenario.objects(), noise=scenario.noise,
                            grasp_costs=scenario.grasp_costs,
                            placement_yaw=scenario.placement_yaw, knowledge=knowledge,
                            observer=observer)


# ------------------------------------------------------------------ physics up front
@dataclass(frozen=True)
class PrepareSpec:
    key: str
    scenario: RobotScenario
    slug: str


def prepare_object(spec: PrepareSpec) -> dict:
    """Simulate what every run will need of one object (see the module doc); JSON-ready."""
    env = environment(spec.scenario)
    return env.fill(spec.slug, sensing=not spec.scenario.noise, grasping=True).to_json()


def prepare_knowledge(scenario: RobotScenario, executor=None, progress: bool = False
                      ) -> dict[str, ObjectKnowledge]:
    """:func:`prepare_object` for every object of the scenario, on ``executor``."""
    from .sweep import SerialExecutor, run_sweep

    specs = [PrepareSpec(key=f"prepare/{slug}", scenario=scenario, slug=slug)
             for slug in scenario.objects()]
    done = run_sweep(specs, prepare_object, executor or SerialExecutor(), None,
                     progress=progress, sweep={"scenario": scenario.name, "phase": "prepare"})
    return {s.slug: ObjectKnowledge.from_json(d) for s, d in zip(specs, done)}


# ------------------------------------------------------------------ one run
def _robot_trace(records, probes: dict[int, RobotProbe]) -> list[dict]:
    from .results import trace

    out = trace(records)
    for item in out:
        p = probes.get(item["index"])
        if p is not None:
            item["moves"] = p.moves
            item["procedures"] = p.procedures
            item["grasps"] = p.grasp_log
    return out


def execute_run(spec: RunSpec, observer: ev.Observer | None = None) -> dict:
    """Run one learner over one object order from one start pose (see the module doc).

    With ``spec.record_path`` the run is recorded to Rerun (an observer of its events);
    ``observer`` receives the events too.
    """
    sc = spec.scenario
    t0 = time.perf_counter()
    recorder = None
    if spec.record_path:
        from .recording import RerunRecorder

        recorder = RerunRecorder(spec.record_path, sc.name, spec.seed, run_index=spec.run_number)
    obs = _tee(observer, recorder)
    env = environment(sc, knowledge={k: v for k, v in spec.knowledge.items()}, observer=obs)
    learner = make_learner(spec.learner, env.features, **learner_params(sc, spec.learner))
    if spec.library_in:
        from cslearn.library import Library

        for example in Library.load(spec.library_in, env.features).examples:
            learner.library.add(example)
    order = object_order(sc, spec.seed, spec.order_index)
    probes: dict[int, RobotProbe] = {}
    if obs is not None:
        _announce_run(obs, env, spec, order)

    def probe(i: int) -> RobotProbe:
        slug = order[i % len(order)]
        rng = np.random.default_rng([spec.seed, 2, spec.order_index, spec.start_index, i])
        p = RobotProbe(env, slug, spec.start, rng)
        if spec.with_trace:
            probes[i + 1] = p
        if obs is not None:
            _announce_object(obs, env, learner, p, i)
        return p

    errors = 0

    from .sweep import report_objects

    def finished(rec) -> None:
        nonlocal errors
        errors += rec.error
        report_objects(1)  # the sweep's progress bar counts objects as they finish
        if obs is not None:
            obs(ev.ObjectFinished(index=rec.index - 1, slug=rec.name, sim_time=env.clock,
                                  correct=not rec.error, cost=rec.cost,
                                  cumulative_errors=errors, library_size=rec.library_size))

    try:
        result = run_sequence(learner, probe, window=sc.window, max_objects=sc.max_objects,
                              on_object=finished)
        out: dict = {"key": spec.key, "learner": spec.learner, "order": spec.order_index,
                     "start": list(spec.start), "metrics": result.metrics(),
                     "objects": len(result.records), "prefix": result.prefix}
        if spec.with_trace:
            out["trace"] = _robot_trace(result.records, probes)
            out["learned"] = _learned(env, learner, order[0], spec.start)
        if sc.test:
            out["test"] = _test_phase(spec, env, learner, obs, first_index=len(result.records),
                                      errors=errors)
        if sc.compare_trees and spec.learner in ("cs-id3", "id3"):
            from .tree_costs import compare_trees

            with env.unobserved():
                out["trees"] = compare_trees(spec, env, learner)
        if spec.library_out:
            learner.library.save(spec.library_out)
            out["library"] = spec.library_out
        if obs is not None:
            obs(ev.RunFinished(learner=spec.learner, run_index=spec.run_number,
                               converged=result.converged, summary=result.metrics()))
    finally:
        if recorder is not None:
            recorder.close()
    out["wall_seconds"] = time.perf_counter() - t0
    out["timing"] = dict(env.timing)
    if spec.record_path:
        out["recording"] = spec.record_path
    return out


def _tree_snapshot(env: RobotEnvironment, learner, p: RobotProbe, index: int,
                   title: str, no_tree: str) -> ev.TreeSnapshot:
    """The full tree ``learner`` would use for ``p``'s object from where the robot stands
    (figure 12); ``no_tree`` titles the snapshot when it keeps none."""
    from .tree_view import snapshot

    tree = None
    if hasattr(learner, "tree") and len(learner.library):
        from cslearn.tree import build_tree

        tree = build_tree(learner.library, learner.measure, cost_fn=p.cost)
    return snapshot(tree, {f.name: f for f in env.features}, index, p.position_move_seconds,
                    title if tree is not None else no_tree)


def _learned(env: RobotEnvironment, learner, slug: str, start) -> str:
    """What the learner knows at the end: its tree as seen from ``start`` (figure 12)."""
    p = RobotProbe(env, slug, start, np.random.default_rng(0))
    n = len(learner.library)
    return _tree_snapshot(
        env, learner, p, 0,
        f"{learner.name}'s tree from {n} saved descriptions, for a robot starting at "
        f"{start[0]:g} in, {start[1]:g} deg:",
        f"{learner.name}: {n} saved examples").text


def _tee(*observers):
    live = [o for o in observers if o is not None]
    if not live:
        return None
    if len(live) == 1:
        return live[0]
    return lambda event: [o(event) for o in live]


def _announce_run(obs, env: RobotEnvironment, spec: RunSpec, order: list[str]) -> None:
    from .scene_meshes import body_names, visual_meshes

    world = env.world(order[0])
    ids = env.frames.ids(world)
    obs(ev.RunStarted(scenario=spec.scenario.name, learner=spec.learner,
                      run_index=spec.run_number, seed=spec.seed, objects=list(order),
                      body_names=body_names(world.model, ids),
                      meshes=visual_meshes(world.model)))


def _announce_object(obs, env: RobotEnvironment, learner, p: RobotProbe, i: int) -> None:
    """The object's mesh, what vision saw, the robot at its start, the tree in use."""
    from .scene_meshes import object_mesh

    world = env.world(p.name)
    obs(ev.ObjectStarted(index=i, slug=p.name, sim_time=env.clock, cost_so_far=env.clock,
                         meshes=object_mesh(world.model)))
    s = env.sighting(p.name)
    room = s.room
    if room is not None:
        ny, nx = room.heights.shape
        half = room.pitch / 2
        obs(ev.VisionImage(sim_time=env.clock, image=room.heights[::-1].copy(),
                           extent=(room.x0 - half, room.x0 + (nx - 1) * room.pitch + half,
                                   room.y0 - half, room.y0 + (ny - 1) * room.pitch + half),
                           center=tuple(s.center), axis_deg=float(s.axis_deg)))
    world.robot.set_base_pose(*p.pose)
    env.frames.frame(world, env.clock)
    n = len(learner.library)
    obs(_tree_snapshot(env, learner, p, i,
                       f"{learner.name}: tree from {n} saved descriptions, robot at {p.position}",
                       f"{learner.name}: {n} saved examples (no tree)"))


def _test_phase(spec: RunSpec, env: RobotEnvironment, learner, obs=None,
                first_index: int = 0, errors: int = 0) -> dict:
    """Each test object once per pass, after training; failures are recovered (Table 6,
    step 4) and the learner goes on learning.

    The first pass's figures are the block's; later passes (``test_passes``) go under
    ``repeats``. A recording shows the test objects after the training ones on the
    ``object`` timeline.
    """
    from .results import _jsonable

    slugs = spec.scenario.test
    passes = []
    for n_pass in range(spec.scenario.test_passes):
        objects, first, overall, costs = [], 0, 0, []
        for j, slug in enumerate(slugs):
            # The first pass keeps the seeds it always had; later ones add the pass.
            rng = np.random.default_rng([spec.seed, 3, spec.order_index, spec.start_index, j]
                                        + ([n_pass] if n_pass else []))
            p = RobotProbe(env, slug, spec.start, rng)
            index = first_index + n_pass * len(slugs) + j
            if obs is not None:
                _announce_object(obs, env, learner, p, index)
            rec = run_object(learner, p, index=j + 1)
            if obs is not None:
                errors += rec.error
                obs(ev.ObjectFinished(index=index, slug=slug, sim_time=env.clock,
                                      correct=not rec.error, cost=rec.cost,
                                      cumulative_errors=errors, library_size=rec.library_size))
            ok_first = not rec.error
            ok_any = rec.correct is not None
            first += ok_first
            overall += ok_any
            costs.append(rec.cost)
            objects.append({"object": slug, "predicted": rec.predicted, "correct": rec.correct,
                            "first_attempt_success": ok_first, "success": ok_any,
                            "attempts": [a.label for a in rec.attempts], "cost": rec.cost,
                            "procedures": p.procedures,
                            "values": {k: _jsonable(v) for k, v in rec.values.items()}})
        passes.append({"objects": objects, "first_attempt_success": first,
                       "overall_success": overall, "count": len(slugs),
                       "avg_cost": float(np.mean(costs)) if costs else None})
    out = passes[0]
    if len(passes) > 1:
        out["repeats"] = [{"pass": n + 2, **later} for n, later in enumerate(passes[1:])]
    return out


# ------------------------------------------------------------------ the whole scenario
def _block(results: Sequence[dict]) -> dict:
    """One learner's block over its runs' results (dicts from :func:`execute_run`)."""
    from .results import _mean, metrics_block

    block = metrics_block([r["metrics"] for r in results])
    traced = [r for r in results if "trace" in r]
    block["trace"] = traced[0]["trace"] if traced else []
    if traced and traced[0].get("learned"):
        block["learned"] = traced[0]["learned"]
    tests = [r["test"] for r in results if "test" in r]
    if tests:
        def over_runs(passes: Sequence[dict]) -> dict:
            """One test pass over the runs: means, each run's first-attempt count, objects."""
            return {"objects": [o for t in passes for o in t["objects"]],
                    "first_attempt_success": _mean([t["first_attempt_success"] for t in passes]),
                    "per_run": [t["first_attempt_success"] for t in passes],
                    "overall_success": _mean([t["overall_success"] for t in passes]),
                    "count": passes[0]["count"],
                    "avg_cost": _mean([t["avg_cost"] for t in passes])}

        block["test"] = over_runs(tests)
        if tests[0].get("repeats"):
            block["test"]["repeats"] = [
                {"pass": k + 2, **over_runs([t["repeats"][k] for t in tests])}
                for k in range(len(tests[0]["repeats"]))]
    trees = [r["trees"] for r in results if "trees" in r]
    if trees:
        block["trees"] = {which: {k: _mean([t[which][k] for t in trees])
                                  for k in ("i2/c", "i", "reduction")}
                          for which in trees[0]}
    return block


def run_robot(scenario: RobotScenario, learners: Sequence[str], seed: int, *,
              executor=None, jsonl_path=None, resume: bool = False, progress: bool = True,
              record_paths: Callable[[Sequence[str]], Sequence] | None = None,
              library_in: str | None = None, library_out: str | None = None) -> dict:
    """Run every run of a robot scenario and return the result document.

    Args:
        executor: a :mod:`hero_sim.experiments.sweep` executor (default: serial).
        jsonl_path: stream of finished runs (resume reads it).
        record_paths: run keys -> recording path (or None) per run.
        library_in: every run's learner starts from this library file's examples (checked
            against the robot's features before anything runs).
        library_out: the first run of each learner saves its final library here
            (``NAME-<learner>.json`` when there are several learners).
    """
    from . import results as res
    from .sweep import SerialExecutor, run_sweep

    t0 = time.perf_counter()
    if library_in:  # a bad file is the user's to fix before any physics runs
        from cslearn.library import Library
        from hero_sim.senses.procedures import position_features

        Library.load(library_in, position_features())
    executor = executor or SerialExecutor()
    knowledge = prepare_knowledge(scenario, executor, progress)
    t_prepare = time.perf_counter() - t0

    specs = plan_runs(scenario, learners, seed, knowledge)
    if library_in or library_out:
        specs = [dataclasses.replace(s, library_in=library_in,
                                     library_out=_library_path(library_out, s.learner, learners)
                                     if s.with_trace else None) for s in specs]
    if record_paths is not None:
        paths = record_paths([s.key for s in specs])
        specs = [dataclasses.replace(s, record_path=None if p is None else str(p))
                 for s, p in zip(specs, paths)]
    identity = {"scenario": scenario.name, "seed": seed, "learners": list(learners),
                "noise": scenario.noise, "settings": settings_digest(scenario)}
    outs = run_sweep(specs, execute_run, executor, jsonl_path, resume=resume,
                     progress=progress, sweep=identity)
    blocks = {name: _block([o for o in outs if o["learner"] == name]) for name in learners}
    extra: dict = {}
    first_test = next((blocks[n]["test"] for n in learners if "test" in blocks[n]), None)
    if first_test is not None:
        extra["test"] = first_test
    # The cost of measuring everything, for comparison (same start poses, same objects).
    env = environment(scenario, knowledge=knowledge)
    from .tree_costs import full_tour_cost

    extra["all_features_cost"] = float(np.mean([
        full_tour_cost(env, slug, start) for slug in scenario.training
        for start in scenario.start_poses]))
    libraries = [o["library"] for o in outs if o.get("library")]
    if libraries:
        extra["libraries"] = libraries
    recordings = [o["recording"] for o in outs if o.get("recording")]
    if recordings:
        extra["recordings"] = recordings
    extra["wall_seconds"] = {"prepare": t_prepare, "total": time.perf_counter() - t0}
    return res.document(scenario.name, "robot", seed, blocks, **extra)


def settings_digest(scenario: RobotScenario) -> str:
    """A short digest of every scenario setting that shapes the runs (not its name, file or
    description): a sweep file resumes only under the settings that wrote it."""
    import hashlib

    fields = {f.name: getattr(scenario, f.name) for f in dataclasses.fields(scenario)
              if f.name not in ("name", "source", "description")}
    text = json.dumps(fields, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _library_path(path: str | None, learner: str, learners: Sequence[str]) -> str | None:
    if path is None or len(learners) == 1:
        return path
    from pathlib import Path

    p = Path(path)
    return str(p.with_name(f"{p.stem}-{learner}{p.suffix or '.json'}"))


# ------------------------------------------------------------------ the command line
def run_for_cli(scenario: RobotScenario, learners: Sequence[str], seed: int, args=None):
    """``cshero run`` for the robot kind: (document, report text)."""
    executor, jsonl, resume, progress, paths = None, None, False, False, None
    if args is not None:
        from .sweep import jsonl_path_for, sweep_options

        opts = sweep_options(args)
        if getattr(args, "no_noise", False):
            scenario = dataclasses.replace(scenario, noise=False)
        executor = opts.make_executor() if (opts.workers or 0) != 1 else None
        progress = not opts.quiet
        resume = opts.resume
        target = args.json if args.json and args.json != "-" else f"runs/{scenario.name}-{seed}.json"
        jsonl = jsonl_path_for(target)
        jsonl.parent.mkdir(parents=True, exist_ok=True)
        paths = lambda keys: opts.recording_paths(keys, scenario.name, seed)  # noqa: E731
    doc = run_robot(scenario, learners, seed, executor=executor, jsonl_path=jsonl,
                    resume=resume, progress=progress, record_paths=paths,
                    library_in=getattr(args, "library", None),
                    library_out=getattr(args, "save_library", None))
    from .robot_report import format_robot

    text = format_robot(doc, scenario)
    if args is not None and not args.json:
        # Without --json the document still lands next to its .jsonl stream.
        from .results import write_json

        write_json(doc, target)
        text += f"\nresult document written to {target} (finished runs: {jsonl})"
    return doc, text
