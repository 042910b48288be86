"""The ``robot`` kind of scenario: CS-HERO's approach-recognize task in MuJoCo.

A scenario expands into independent runs (:mod:`hero_sim.task.runner`); they go to a
sweep (:mod:`hero_sim.sweep`), are recorded to Rerun when asked, and make up the result
document with ``"kind": "robot"``.

Randomness: every draw comes from a stream keyed on the scenario seed (``o`` the order,
``s`` the start pose's index, ``i`` the object's index in the run, ``j`` a test object's
index, ``n`` the test pass, ``k`` a grasp attempt's index on its presentation):

* the object order of order ``o``: ``default_rng([seed, 1, o])``;
* sonar noise: ``default_rng([seed, 2, o, s, i])`` in training,
  ``default_rng([seed, 3, o, s, j])`` in the first test pass,
  ``default_rng([seed, 3, o, s, j, n])`` in later ones;
* a presentation's placement (offset x, y, then yaw):
  ``default_rng([seed, 8, phase, o, s, i])``, phase 0 in training and ``1 + n`` in
  test pass ``n`` (with ``j`` for ``i``);
* the execution error of the ``k``-th grasp attempt on a presentation (base x, y, yaw,
  then the five arm joints): ``default_rng([seed, 9, phase, o, s, i, k])``;
* the tree comparison's descriptions and candidate orders: ``[seed, 7, j]`` and
  ``[seed, 6, o, s]`` (:mod:`hero_sim.task.tree_costs`).

Every learner thus meets the same objects in the same order at the same placements with
the same noise draws.

Keys (besides the shared ones of :mod:`hero_sim.scenarios.base`: ``kind``,
``description``, ``seed``, ``learners``, ``window``, ``max_objects``, ``[params.LEARNER]``):

``training``
    The objects presented, repeatedly, until convergence: a list of names (catalog slugs
    or ``[[objects]]`` names) or one set name: ``train`` (Table 7's 14 training objects),
    ``train+table8`` (those plus the open box facing two more directions, section 3.2),
    ``test`` or ``all``.
``test``
    Optional test phase: objects presented once each after convergence (same forms).
``test_passes``
    How many times the test objects are presented, one after another (default 1). The
    learner goes on learning, so a later pass shows what the failures taught it (section
    3.1: "Indeed, it succeeded in the next run").
``[[objects]]``
    User-defined objects (see ``hero_sim.world.catalog.object_from_table``).
``orders``
    Number of random object orders (each a permutation of ``training`` drawn from the
    seed, repeated until convergence). Default 1.
``start_distances``, ``start_orientations``
    Where the robot starts for each object: inches from the object's centre and degrees
    in the object frame. Every combination is one run (per order, per learner).
``noise``
    Sonar noise on (true) or off (false). The command line's ``--no-noise`` turns it off.
``grasp_costs``
    ``table5``: a grasp attempt costs its Table 5 duration plus the move to its approach
    position; ``ignore``: grasping is free (Table 8's simulation).
``placement_yaw``
    The objects' yaw on the floor: a number of degrees (default 0), a list of them (one
    drawn per presentation) or ``"random"`` (uniform over 360 deg per presentation).
``placement_offset_in``
    Standard deviation (inches, per axis, 0 to 6) of each presentation's offset from the
    centre of the floor. Default 0.5 when ``execution_noise`` is on, else 0.
``execution_noise``
    Grasps carry execution noise (default false): the base arrives with localisation
    error (0.25 in per axis, 1 deg) and the arm tracks its set points with joint noise
    (:class:`hero_sim.grasping.noise.GraspNoise`). Every attempt is then simulated live on
    the state it starts from. Independent of ``noise`` (the sonar's) and of
    ``--no-noise``.
``failure_effects``
    ``"reset"`` (default): after a failed attempt the object is put back as it was
    presented (Table 6's assumption, the paper's Table 8 simulation). ``"physical"``: it
    stays where physics put it (rolled, pushed, knocked over); the robot re-locates it
    with overhead vision and goes on from where it stands (section 3.1), and every
    attempt is simulated live.
``no_grab``
    How the No-Grab verdict is reached. ``"attempts"`` (default): the robot pays for it --
    No-Grab holds once every grasp class has failed on the object, so a No-Grab
    prediction is verified by executing the grasps not yet tried (each charged as an
    attempt); a guess tries every grasp before No-Grab. The default because what the robot
    learns from should be what it perceived or paid for. ``"teacher"``: a teacher tells
    the robot whether No-Grab is right (the referee's verdict over all 20 grasps at the
    nominal placement, the paper's outside agent), and No-Grab is the first guess.
``compare_trees``
    After training, compare trees built with I^2/C against trees built with I on the same
    descriptions (the expanded experiment).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from cslearn.library import Library
from hero_sim import results as res
from hero_sim.errors import ScenarioError
from hero_sim.readers import read_integer, read_number
from hero_sim.recording.writer import RerunRecorder
from hero_sim.reports.robot import format_robot
from hero_sim.results import ScenarioResult, mean, metrics_block
from hero_sim.senses.procedures import position_features
from hero_sim.sweep import (
    SerialExecutor,
    file_digest,
    read_stream,
    report_objects,
    run_sweep,
    sweep_identity_of,
)
from hero_sim.task.classes import GRASP_PROCEDURES, grasp_label, grasp_labels
from hero_sim.task.knowledge import ObjectKnowledge
from hero_sim.task.runner import (
    PrepareSpec,
    RunSpec,
    environment,
    plan_runs,
    prepare_object,
    run_one,
)
from hero_sim.task.spec import RobotTask
from hero_sim.task.tree_costs import full_tour_cost
from hero_sim.task.variation import DEFAULT_OFFSET_IN, FAILURE_EFFECTS, NO_GRAB_MODES, Variation
from hero_sim.version import __version__
from hero_sim.world.catalog import (
    CATALOG,
    ObjectSpec,
    get_object,
    object_from_table,
)

from .base import MAX_LIST, Common, RunOptions, Table, read_common
from .robot_keys import (
    GRASP_COST_POLICIES,
    MAX_OFFSET_IN,
    MAX_ORDERS,
    MAX_TEST_PASSES,
    check_library_values,
    check_robot_work,
    finite,
    footprint_radius_in,
    numbers,
    object_list,
    placement_yaw,
)


@dataclass(frozen=True)
class RobotScenario(Common):
    """A validated robot scenario (see the module doc for the keys)."""

    training: tuple[str, ...] = ()
    test: tuple[str, ...] = ()
    user_objects: tuple[ObjectSpec, ...] = ()
    orders: int = 1
    start_distances: tuple[float, ...] = (35.0,)
    start_orientations: tuple[float, ...] = (0.0,)
    noise: bool = True
    grasp_costs: str = "table5"
    placement_yaw: float | str | tuple[float, ...] = 0.0
    placement_offset_in: float | None = None  # None: 0.5 with execution noise, else 0
    execution_noise: bool = False
    failure_effects: str = "reset"
    no_grab: str = "attempts"
    compare_trees: bool = False
    test_passes: int = 1

    def __post_init__(self) -> None:
        super().__post_init__()
        _check_fields(self)

    @property
    def start_poses(self) -> tuple[tuple[float, float], ...]:
        """Every (distance in, orientation deg) start, distances outermost."""
        return tuple((d, o) for d in self.start_distances for o in self.start_orientations)

    def objects(self) -> dict[str, ObjectSpec]:
        """Every object the scenario names, by name."""
        return {
            n: get_object(n, self.user_objects) for n in dict.fromkeys(self.training + self.test)
        }

    def variation(self) -> Variation:
        """How the world of the runs varies (the placement and noise keys)."""
        offset = self.placement_offset_in
        if offset is None:
            offset = DEFAULT_OFFSET_IN if self.execution_noise else 0.0
        return Variation(
            yaw=self.placement_yaw,
            offset_sigma_in=float(offset),
            execution_noise=self.execution_noise,
            failure_effects=self.failure_effects,
            no_grab=self.no_grab,
        )

    def task(self) -> RobotTask:
        """What the runs need of this scenario: the task layer's spec."""
        return RobotTask(
            name=self.name,
            objects=self.objects(),
            training=self.training,
            test=self.test,
            params=self.params,
            window=self.window,
            max_objects=self.max_objects,
            orders=self.orders,
            start_poses=self.start_poses,
            noise=self.noise,
            grasp_costs=self.grasp_costs,
            variation=self.variation(),
            compare_trees=self.compare_trees,
            test_passes=self.test_passes,
            description=self.description,
        )


def _check_fields(s: RobotScenario) -> None:
    """The parser's checks of the fields that need no geometry, so a scenario changed with
    ``dataclasses.replace`` is as valid as a parsed one."""
    src = s.source
    names = set(CATALOG) | {u.slug for u in s.user_objects}
    for key, items in (("training", s.training), ("test", s.test)):
        if not isinstance(items, tuple):
            raise ScenarioError(src, key, f"must be a tuple of object names, not {items!r}")
        for i, item in enumerate(items):
            if item not in names:
                raise ScenarioError(src, f"{key}[{i}]", f"unknown object {item!r}")
    if not s.training:
        raise ScenarioError(src, "training", "must name at least one object")
    read_integer(s.orders, src, "orders", 1, MAX_ORDERS)
    read_integer(s.test_passes, src, "test_passes", 1, MAX_TEST_PASSES)
    if s.test_passes > 1 and not s.test:
        raise ScenarioError(src, "test_passes", "needs test objects")
    for key, values, low, high in (
        ("start_distances", s.start_distances, 0.0, 240.0),
        ("start_orientations", s.start_orientations, -360.0, 360.0),
    ):
        if not values:
            raise ScenarioError(src, key, "must not be empty")
        for i, v in enumerate(values):
            read_number(v, src, f"{key}[{i}]", low, high)
    for key, value, choices in (
        ("grasp_costs", s.grasp_costs, GRASP_COST_POLICIES),
        ("failure_effects", s.failure_effects, FAILURE_EFFECTS),
        ("no_grab", s.no_grab, NO_GRAB_MODES),
    ):
        if value not in choices:
            raise ScenarioError(src, key, f"unknown value {value!r}; valid: {', '.join(choices)}")
    if s.placement_offset_in is not None:
        read_number(s.placement_offset_in, src, "placement_offset_in", 0.0, MAX_OFFSET_IN)
    yaw = s.placement_yaw
    if isinstance(yaw, str):
        if yaw != "random":
            raise ScenarioError(src, "placement_yaw", f'unknown value {yaw!r}; valid: "random"')
    else:
        for i, v in enumerate(yaw if isinstance(yaw, tuple) else (yaw,)):
            read_number(v, src, f"placement_yaw[{i}]", -360.0, 360.0)
        if isinstance(yaw, tuple) and not yaw:
            raise ScenarioError(src, "placement_yaw", "must not be empty")


def parse(t: Table, name: str) -> RobotScenario:
    """Validate a robot scenario table (see the module doc)."""
    common = read_common(t, name, "robot", window=32, max_objects=1000)
    user: list[ObjectSpec] = []
    raw_objects = t.get("objects", list, [], "an array of [[objects]] tables")
    if len(raw_objects) > MAX_LIST:
        raise t.error("objects", f"has {len(raw_objects)} tables; at most {MAX_LIST} are allowed")
    for i, table in enumerate(raw_objects):
        obj = object_from_table(table, t.source, f"objects[{i}]")
        if obj.slug in {u.slug for u in user}:
            raise t.error(f"objects[{i}].name", f"{obj.slug!r} is defined twice")
        user.append(obj)
    names = set(CATALOG) | {u.slug for u in user}
    training = object_list(t, "training", names, required=True)
    test = object_list(t, "test", names, required=False)
    orders = t.integer("orders", 1, minimum=1, maximum=MAX_ORDERS)
    distances = numbers(t, "start_distances", [35.0], 0.0, 240.0)
    orientations = numbers(t, "start_orientations", [0.0], -360.0, 360.0)
    noise = t.get("noise", bool, True)
    grasp_costs = t.choice("grasp_costs", GRASP_COST_POLICIES, "table5")
    yaw = placement_yaw(t)
    offset = None
    if t.has("placement_offset_in"):
        offset = finite(
            t, "placement_offset_in", t.get("placement_offset_in", (int, float)), 0.0, MAX_OFFSET_IN
        )
    execution_noise = t.get("execution_noise", bool, False)
    failure_effects = t.choice("failure_effects", FAILURE_EFFECTS, "reset")
    no_grab = t.choice("no_grab", NO_GRAB_MODES, "attempts")
    compare = t.get("compare_trees", bool, False)
    passes = t.integer("test_passes", 1, minimum=1, maximum=MAX_TEST_PASSES)
    if passes > 1 and not test:
        raise t.error("test_passes", "needs test objects: add a 'test' list (or set name)")
    t.finish()
    check_robot_work(t, common, orders, distances, orientations, noise)

    scenario = RobotScenario(
        **common,
        training=training,
        test=test,
        user_objects=tuple(user),
        orders=orders,
        start_distances=distances,
        start_orientations=orientations,
        noise=noise,
        grasp_costs=grasp_costs,
        placement_yaw=yaw,
        placement_offset_in=offset,
        execution_noise=execution_noise,
        failure_effects=failure_effects,
        no_grab=no_grab,
        compare_trees=compare,
        test_passes=passes,
    )
    # A start must lie outside every object (the robot's sonar starts there).
    reaches = {slug: footprint_radius_in(obj) for slug, obj in scenario.objects().items()}
    for slug, reach in sorted(reaches.items(), key=lambda kv: -kv[1]):  # the largest first
        for i, d in enumerate(distances):
            if d <= reach + 1.0:
                raise t.error(
                    f"start_distances[{i}]",
                    f"{d:g} in from the centre is inside or touching object {slug!r} (its "
                    f"footprint reaches {reach:.1f} in); use distances above {reach + 1.0:.1f} in",
                )
    return scenario


KIND = "robot"


# ------------------------------------------------------------------ physics up front
def prepare_knowledge(
    scenario: RobotScenario, executor=None, progress: bool = False
) -> dict[str, ObjectKnowledge]:
    """:func:`prepare_object` for every object of the scenario, on ``executor``."""
    task = scenario.task()
    specs = [PrepareSpec(key=f"prepare/{slug}", task=task, slug=slug) for slug in task.objects]
    done = run_sweep(
        specs,
        prepare_object,
        executor or SerialExecutor(),
        None,
        progress=progress,
        sweep={"scenario": scenario.name, "phase": "prepare"},
    )
    return {s.slug: ObjectKnowledge.from_json(d) for s, d in zip(specs, done)}


# ------------------------------------------------------------------ one run, as a sweep runs it
def execute_run(spec: RunSpec) -> dict:
    """:func:`hero_sim.task.runner.run_one` in a sweep: recorded to Rerun when
    ``spec.record_path`` is set (the recorder observes the run's events), each finished
    object counted on the sweep's progress bar. A top-level function, so process pools and
    Ray can ship it."""
    recorder = None
    if spec.record_path:
        recorder = RerunRecorder(
            spec.record_path, spec.task.name, spec.seed, run_index=spec.run_number
        )
    try:
        out = run_one(spec, observer=recorder, on_object=report_objects)
    finally:
        if recorder is not None:
            recorder.close()
    if spec.record_path:
        out["recording"] = spec.record_path
    return out


# ------------------------------------------------------------------ the whole scenario
def _block(results: Sequence[dict]) -> dict:
    """One learner's block over its runs' results (dicts from :func:`execute_run`)."""
    block = metrics_block([r["metrics"] for r in results])
    traced = [r for r in results if "trace" in r]
    block["trace"] = traced[0]["trace"] if traced else []
    if traced and traced[0].get("learned"):
        block["learned"] = traced[0]["learned"]
    tests = [r["test"] for r in results if "test" in r]
    if tests:

        def over_runs(passes: Sequence[dict]) -> dict:
            """One test pass over the runs: means, each run's first-attempt count, objects."""
            return {
                "objects": [o for t in passes for o in t["objects"]],
                "first_attempt_success": mean([t["first_attempt_success"] for t in passes]),
                "per_run": [t["first_attempt_success"] for t in passes],
                "overall_success": mean([t["overall_success"] for t in passes]),
                "count": passes[0]["count"],
                "avg_cost": mean([t["avg_cost"] for t in passes]),
            }

        block["test"] = over_runs(tests)
        if tests[0].get("repeats"):
            block["test"]["repeats"] = [
                {"pass": k + 2, **over_runs([t["repeats"][k] for t in tests])}
                for k in range(len(tests[0]["repeats"]))
            ]
    trees = [r["trees"] for r in results if "trees" in r]
    if trees:
        block["trees"] = {
            which: {k: mean([t[which][k] for t in trees]) for k in ("i2/c", "i", "reduction")}
            for which in trees[0]
        }
    return block


def run_robot(
    scenario: RobotScenario,
    learners: Sequence[str],
    seed: int,
    *,
    executor=None,
    jsonl_path=None,
    resume: bool = False,
    progress: bool = True,
    record_paths: Callable[[Sequence[str]], Sequence] | None = None,
    library_in: str | None = None,
    library_out: str | None = None,
) -> dict:
    """Run every run of a robot scenario and return the result document.

    Args:
        executor: a :mod:`hero_sim.sweep.executors` executor (default: serial).
        jsonl_path: stream of finished runs (resume reads it).
        record_paths: run keys -> recording path (or None) per run.
        library_in: every run's learner starts from this library file's examples (checked
            against the robot's features before anything runs).
        library_out: the first run of each learner saves its final library here
            (``NAME-<learner>.json`` when there are several learners).
    """
    t0 = time.perf_counter()
    if library_in:  # a bad file is the user's to fix before any physics runs
        _check_library_file(library_in)
    identity = robot_identity(scenario, learners, seed, library_in)
    if resume and jsonl_path is not None and Path(jsonl_path).exists():
        read_stream(jsonl_path, identity)  # refuse another sweep's file before the physics
    executor = executor or SerialExecutor()
    knowledge = prepare_knowledge(scenario, executor, progress)
    t_prepare = time.perf_counter() - t0

    task = scenario.task()
    specs = plan_runs(task, learners, seed, knowledge)
    if library_in or library_out:
        specs = [
            dataclasses.replace(
                s,
                library_in=library_in,
                library_out=_library_path(library_out, s.learner, learners)
                if s.with_trace
                else None,
            )
            for s in specs
        ]
    if record_paths is not None:
        paths = record_paths([s.key for s in specs])
        specs = [
            dataclasses.replace(s, record_path=None if p is None else str(p))
            for s, p in zip(specs, paths)
        ]
    outs = run_sweep(
        specs, execute_run, executor, jsonl_path, resume=resume, progress=progress, sweep=identity
    )
    blocks = {name: _block([o for o in outs if o["learner"] == name]) for name in learners}
    extra: dict = {}
    first_test = next((blocks[n]["test"] for n in learners if "test" in blocks[n]), None)
    if first_test is not None:
        extra["test"] = first_test
    # The cost of measuring everything, for comparison (same start poses, same objects).
    env = environment(task, knowledge=knowledge)
    extra["all_features_cost"] = float(
        np.mean(
            [
                full_tour_cost(env, slug, start)
                for slug in scenario.training
                for start in scenario.start_poses
            ]
        )
    )
    libraries = [o["library"] for o in outs if o.get("library")]
    if libraries:
        extra["libraries"] = libraries
    recordings = [o["recording"] for o in outs if o.get("recording")]
    if recordings:
        extra["recordings"] = recordings
    extra["wall_seconds"] = {"prepare": t_prepare, "total": time.perf_counter() - t0}
    return res.document(scenario.name, KIND, seed, blocks, **extra)


def _check_library_file(path: str) -> None:
    """Load the ``--library`` file as the runs will, and check its values' ranges."""
    lib = Library.load(path, position_features(), classes=class_vocabulary())
    check_library_values(lib, path)


def class_vocabulary() -> list[str]:
    """Every class a robot library may hold: each grasp from each approach, each grasp from
    any approach (``*``), and No-Grab."""
    return grasp_labels() + [grasp_label(p, None) for p in GRASP_PROCEDURES]


def robot_identity(
    scenario: RobotScenario, learners: Sequence[str], seed: int, library_in: str | None
) -> dict:
    """The identity of a robot sweep: a digest of everything that shapes its results --
    the scenario's parsed content (not its name, file or description), the seed, the
    learners, the content of the ``--library`` file and the package version."""
    content = {
        f.name: getattr(scenario, f.name)
        for f in dataclasses.fields(scenario)
        if f.name not in ("name", "source", "description", "seed", "learners")
    }
    return sweep_identity_of(
        {
            "scenario": content,
            "seed": seed,
            "learners": list(learners),
            "library": file_digest(library_in) if library_in else None,
            "version": __version__,
        }
    )


def settings_digest(scenario: RobotScenario) -> str:
    """A short digest of every scenario setting that shapes the runs (not its name, file or
    description): a sweep file resumes only under the settings that wrote it."""
    fields = {
        f.name: getattr(scenario, f.name)
        for f in dataclasses.fields(scenario)
        if f.name not in ("name", "source", "description")
    }
    text = json.dumps(fields, sort_keys=True, default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:12]


def _library_path(path: str | None, learner: str, learners: Sequence[str]) -> str | None:
    if path is None or len(learners) == 1:
        return path
    p = Path(path)
    return str(p.with_name(f"{p.stem}-{learner}{p.suffix or '.json'}"))


# ------------------------------------------------------------------ the kind's entry point
def run(scenario: RobotScenario, learners: Sequence[str], options: RunOptions) -> ScenarioResult:
    """Run the scenario: its document and report (see :func:`hero_sim.run_scenario`)."""
    seed = scenario.seed
    if options.noise is False:
        scenario = dataclasses.replace(scenario, noise=False)
    opts = options.sweep
    executor = opts.make_executor() if (opts.workers or 0) != 1 else None
    stream = options.stream
    if stream is not None:
        Path(stream).parent.mkdir(parents=True, exist_ok=True)
    paths = None
    if opts.record:
        paths = lambda keys: opts.recording_paths(keys, scenario.name, seed)  # noqa: E731
    doc = run_robot(
        scenario,
        learners,
        seed,
        executor=executor,
        jsonl_path=stream,
        resume=opts.resume,
        progress=not opts.quiet,
        record_paths=paths,
        library_in=options.library_in,
        library_out=options.library_out,
    )
    return ScenarioResult(scenario.name, KIND, seed, doc, format_robot(doc, scenario.task()))
