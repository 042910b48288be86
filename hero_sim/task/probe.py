"""The MuJoCo probe: one object in front of a cslearn learner, sensed and grasped in physics.

:class:`RobotProbe` implements :class:`cslearn.probe.Probe` for CS-HERO (Table 6):

* its features are the 72 position-dependent features of Table 4 at the 12 sensing
  positions; a feature's cost *now* is its procedure's duration plus the moving cost
  from where the robot stands to the procedure's sensing position (0 once its procedure
  ran on this object: one D-Scan reveals Height, Depth and Top-Hole? together);
* measuring drives the robot there (the move is charged and recorded) and runs the
  sonar procedure in the MuJoCo scene;
* attempting a class moves to its approach position and executes the grasp in physics
  on the state the attempt starts from; the saved class is what the robot can know
  (:func:`hero_sim.task.classes.saved_label`).

How the world varies (:class:`Variation`, from the scenario's keys): each presentation
puts the object at a placement drawn from the run's seeded stream (an offset and a yaw);
with execution noise every grasp attempt draws the base's localisation error and the
arm's tracking offsets (:class:`hero_sim.grasping.noise.GraspNoise`); with
``failure_effects = "physical"`` a failed attempt leaves the object where physics put it
(:mod:`hero_sim.task.effects`) and the robot re-locates it with overhead vision before
it goes on from where it stands.

Memoisation keeps only records of simulations that really ran, keyed on the full state
they started from. Where nothing varies (no execution noise, a fixed placement, failures
reset) an object's state is the same at every presentation, and :class:`ObjectKnowledge`
holds what vision saw of it, the noise-free values of every procedure run on it and every
grasp outcome; Table 8's simulation ("complete object data were first collected",
section 3.2) is exactly this memo filled up front. Otherwise every sighting and every
grasp is simulated live on its own state, and with sensing noise on every measurement
ray-casts afresh.

No-Grab (``no_grab``): by default the robot pays for the verdict in attempts -- to
conclude No-Grab it executes every grasp class it has not yet tried on this presentation
(nearest approach first), and the verdict holds when all of them failed; should one
succeed, the object is in its hand and that class is what it learns. With
``no_grab = "teacher"`` a teacher tells it whether No-Grab is right (the referee's
verdict over all 20 grasps at the nominal placement), as the paper's outside agent.
"""

from __future__ import annotations

import collections
import contextlib
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from cslearn.features import Feature
from cslearn.probe import Attempt, Measurement
from hero_sim import events as ev
from hero_sim.errors import SimulationError
from hero_sim.grasping.noise import ExecutionError, GraspNoise, draw_error
from hero_sim.grasping.referee import Referee
from hero_sim.robot import motion
from hero_sim.senses import procedures, vision
from hero_sim.task.classes import (
    APPROACHES,
    GRASP_DISTANCE_IN,
    GRASP_PROCEDURES,
    GRASP_SECONDS,
    NO_GRAB,
    grasp_label,
    grasp_labels,
    parse_grasp_label,
    round_footprint,
    saved_label,
)
from hero_sim.task.effects import place_at_rest, release_and_settle
from hero_sim.units import in_to_m, m_to_in
from hero_sim.world.visual_meshes import FrameEmitter

Pose = tuple[float, float, float]  # base x, y (m), yaw (rad), world frame

#: Localisation error of the base (per axis, inches) and its heading error (degrees)
#: when execution noise is on; the arm's tracking noise is GraspNoise's default.
BASE_SIGMA_IN, BASE_YAW_SIGMA_DEG = 0.25, 1.0
#: Default placement offset (inches, per axis) when execution noise is on.
DEFAULT_OFFSET_IN = 0.5
FAILURE_EFFECTS = ("reset", "physical")
NO_GRAB_MODES = ("attempts", "teacher")
_SIGHTINGS_KEPT = 24  # sightings of varied states kept (states rarely come back)


@dataclass(frozen=True)
class Variation:
    """How the world varies between presentations and attempts (the scenario's keys).

    Attributes:
        yaw: the objects' yaw on the floor: a number (deg), a tuple of numbers (one drawn
            per presentation) or ``"random"`` (uniform over 360 deg per presentation).
        offset_sigma_in: standard deviation (in, per axis) of each presentation's offset.
        execution_noise: grasps carry base localisation error and arm tracking noise.
        failure_effects: ``"reset"`` (the object is put back after a failed attempt,
            Table 6's assumption) or ``"physical"`` (it stays where physics put it).
        no_grab: ``"attempts"`` or ``"teacher"`` (see the module doc).
    """

    yaw: float | str | tuple[float, ...] = 0.0
    offset_sigma_in: float = 0.0
    execution_noise: bool = False
    failure_effects: str = "reset"
    no_grab: str = "attempts"

    @property
    def fixed_placement(self) -> bool:
        """Every presentation puts the object at the same placement."""
        yaw_fixed = not isinstance(self.yaw, str) and (
            not isinstance(self.yaw, tuple) or len(set(self.yaw)) == 1
        )
        return yaw_fixed and self.offset_sigma_in == 0.0

    @property
    def nominal(self) -> tuple[float, float, float]:
        """The placement without variation: the centre, at the first (or only) yaw."""
        if isinstance(self.yaw, str):
            return (0.0, 0.0, 0.0)
        yaw = self.yaw[0] if isinstance(self.yaw, tuple) else self.yaw
        return (0.0, 0.0, float(yaw))

    @property
    def memo_ok(self) -> bool:
        """Nothing varies: an object's every presentation starts from the same state."""
        return self.fixed_placement and not self.execution_noise and self.failure_effects == "reset"

    @property
    def grasp_noise(self) -> GraspNoise | None:
        """The spreads of one attempt's execution error (placement is drawn per
        presentation, not per attempt)."""
        if not self.execution_noise:
            return None
        return GraspNoise(
            base_xy_sigma_m=in_to_m(BASE_SIGMA_IN),
            base_yaw_sigma_deg=BASE_YAW_SIGMA_DEG,
            placement_xy_sigma_m=0.0,
            placement_yaw=0.0,
        )

    def draw_placement(self, rng: np.random.Generator | None) -> tuple[float, float, float]:
        """One presentation's placement ``(x m, y m, yaw deg)``: offset x, y, then the yaw
        (a fixed placement draws nothing)."""
        if rng is None or self.fixed_placement:
            return self.nominal
        x = y = 0.0
        if self.offset_sigma_in > 0.0:
            dx, dy = rng.normal(0.0, in_to_m(self.offset_sigma_in), 2)
            x, y = float(dx), float(dy)
        if self.yaw == "random":
            yaw = float(rng.uniform(0.0, 360.0))
        elif isinstance(self.yaw, tuple):
            yaw = float(self.yaw[int(rng.integers(len(self.yaw)))])
        else:
            yaw = float(self.yaw)
        return (x, y, yaw)


@dataclass(frozen=True)
class WorldState:
    """The state an object is in: placed at rest, or where physics last left it.

    Attributes:
        slug: the object.
        placement: ``(x m, y m, yaw deg)`` where it was put at the presentation.
        qpos: its free-joint pose after physics moved it (a failed attempt with
            ``failure_effects = "physical"``); None while it lies as placed.
    """

    slug: str
    placement: tuple[float, float, float]
    qpos: tuple[float, ...] | None = None


@dataclass
class GraspRecord:
    """One grasp simulation's outcome, as memoised."""

    success: bool
    cause: str


@dataclass
class ObjectKnowledge:
    """Records of real simulations of one object at its nominal placement (picklable).

    Attributes:
        slug: the object.
        center, axis_deg, support_deg, support_m: what overhead vision saw.
        sensed: noise-free values of every procedure instance run so far, by group.
        grasps: every grasp outcome, by (procedure, approach orientation) -- noise-free
            attempts from the placed state (the memo where nothing varies).
    """

    slug: str
    center: tuple[float, float]
    axis_deg: float
    support_deg: np.ndarray
    support_m: np.ndarray
    sensed: dict[str, dict] = field(default_factory=dict)
    grasps: dict[tuple[str, int], GraspRecord] = field(default_factory=dict)
    round: bool = False  # vision found the silhouette round

    @classmethod
    def from_sighting(cls, slug: str, s) -> ObjectKnowledge:
        return cls(
            slug=slug,
            center=tuple(s.center),
            axis_deg=float(s.axis_deg),
            support_deg=np.asarray(s.support_deg),
            support_m=np.asarray(s.support_m),
            round=bool(getattr(s, "round", False)),
        )

    def direction(self, theta_deg: float) -> np.ndarray:
        a = math.radians(self.axis_deg + theta_deg)
        return np.array([math.cos(a), math.sin(a)])

    def near_face(self, theta_deg: float) -> float:
        return float(
            np.interp(float(theta_deg) % 360.0, self.support_deg, self.support_m, period=360.0)
        )

    def to_json(self) -> dict:
        """A JSON-ready copy (process pools and Ray ship it as such)."""
        return {
            "slug": self.slug,
            "center": list(self.center),
            "axis_deg": self.axis_deg,
            "support_deg": self.support_deg.tolist(),
            "support_m": self.support_m.tolist(),
            "sensed": self.sensed,
            "grasps": [[p, t, g.success, g.cause] for (p, t), g in self.grasps.items()],
            "round": self.round,
        }

    @classmethod
    def from_json(cls, d: dict) -> ObjectKnowledge:
        return cls(
            slug=d["slug"],
            center=tuple(d["center"]),
            axis_deg=float(d["axis_deg"]),
            support_deg=np.asarray(d["support_deg"], float),
            support_m=np.asarray(d["support_m"], float),
            sensed={k: dict(v) for k, v in d["sensed"].items()},
            grasps={(p, int(t)): GraspRecord(bool(ok), str(c)) for p, t, ok, c in d["grasps"]},
            round=bool(d.get("round", False)),
        )

    def no_grab_correct(self) -> bool | None:
        """True when no grasp works; None until every grasp has been simulated."""
        if any(g.success for g in self.grasps.values()):
            return False
        if len(self.grasps) < len(GRASP_PROCEDURES) * len(APPROACHES):
            return None
        return True


@dataclass(frozen=True)
class Executed:
    """One executed grasp: its outcome, the body frames of its motion (a recording), and
    the state the object was left in when physics moved it (physical failure effects)."""

    record: GraspRecord
    frames: list = field(default_factory=list)
    after: WorldState | None = None
    settled: bool = True


def parse_position(name: str) -> tuple[float, float]:
    """(distance in, orientation deg) of a position-dependent name ``X@<d>in,<t>deg``."""
    where = name.rsplit("@", 1)[1]
    d, t = where.split(",")
    return float(d.removesuffix("in")), float(t.removesuffix("deg"))


class RobotEnvironment:
    """What the objects of one run share: worlds, the feature set, motion, the referee.

    Args:
        objects: name -> ObjectSpec of every object the run may meet.
        noise: sonar noise on.
        grasp_costs: ``"table5"`` or ``"ignore"``.
        placement_yaw: the objects' yaw on the floor (deg) when ``variation`` is not given.
        knowledge: memo to start from (e.g. filled up front, or shipped to a worker).
        observer: receives :mod:`events` (None: nobody listens).
        variation: how the world varies (default: nothing varies, at ``placement_yaw``).
    """

    def __init__(
        self,
        objects,
        noise: bool,
        grasp_costs: str,
        placement_yaw: float = 0.0,
        knowledge: dict[str, ObjectKnowledge] | None = None,
        observer: ev.Observer | None = None,
        variation: Variation | None = None,
    ):
        self.objects = dict(objects)
        self.noise = noise
        self.grasp_costs = grasp_costs
        self.variation = variation if variation is not None else Variation(yaw=placement_yaw)
        self.placement = self.variation.nominal
        self.knowledge: dict[str, ObjectKnowledge] = dict(knowledge or {})
        self.observer = observer
        self.features: list[Feature] = list(procedures.position_features())
        self.labels = grasp_labels(no_grab_first=self.variation.no_grab == "teacher")
        self.positions = {f.name: parse_position(f.group_key) for f in self.features}
        self.stands: dict[str, dict] = {}  # object -> sensing position -> base pose (nominal)
        self.moves: dict = {}  # (obstacle, from pose, to pose) -> seconds of moving
        self._sightings: dict[str, object] = {}
        self._varied_sightings: collections.OrderedDict = collections.OrderedDict()
        self._referee = None
        self.frames = None
        self._trajectories: dict[tuple, list] = {}  # grasp -> body frames
        # The robot's memory of its own successes this run: (values, procedure, approach
        # or None for a class saved as "*"); the evidence for "*" (classes.saved_label).
        self.successes: list[tuple[dict, str, int | None]] = []
        if observer is not None:
            self.frames = FrameEmitter(observer)
        self.clock = 0.0  # the run's simulated time (s): every charged second advances it
        # Wall seconds spent in grasp physics and in ray casting (sonar, vision).
        # ("probe": all time inside the probe's methods, physics and ray casts included.)
        self.timing = {"physics": 0.0, "raycast": 0.0, "probe": 0.0}
        self.grasps_simulated = 0  # grasp simulations that really ran in this process

    @contextlib.contextmanager
    def timed(self, bucket: str):
        """Add the wall time of the ``with`` block to ``timing[bucket]``."""
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.timing[bucket] += time.perf_counter() - t0

    @contextlib.contextmanager
    def unobserved(self):
        """Work nobody records (what-if costs, tree comparisons): observers paused."""
        saved = self.observer, self.frames, self.clock
        self.observer, self.frames = None, None
        try:
            yield
        finally:
            self.observer, self.frames, self.clock = saved

    # ------------------------------------------------------------------ states
    def nominal(self, slug: str) -> WorldState:
        """The object as placed where nothing varies."""
        return WorldState(slug, self.placement)

    def present(self, slug: str, rng: np.random.Generator | None) -> WorldState:
        """A new presentation of ``slug``: placed at a placement drawn from ``rng``."""
        return WorldState(slug, self.variation.draw_placement(rng))

    def is_nominal(self, state: WorldState) -> bool:
        return state.qpos is None and state.placement == self.placement

    # ------------------------------------------------------------------ worlds and memos
    def world(self, slug: str):
        """The compiled world with ``slug`` placed at its nominal placement."""
        return self.world_at(self.nominal(slug))

    def world_at(self, state: WorldState):
        """The compiled world (cached per object, shared with the referee: compiling is
        the slow part) with the object in ``state``."""
        w = self.referee().world(self.objects[state.slug])
        place_at_rest(w, state.placement, state.qpos)
        return w

    def sighting(self, slug_or_state):
        """What overhead vision sees of the object (a slug: at its nominal placement)."""
        state = slug_or_state
        if isinstance(state, str):
            state = self.nominal(state)
        if self.is_nominal(state):
            slug = state.slug
            s = self._sightings.get(slug)
            if s is None:
                with self.timed("raycast"):
                    s = vision.observe(self.world(slug))
                self._sightings[slug] = s
                self.referee().share_sighting(self.objects[slug], s, self.placement)
            return s
        s = self._varied_sightings.get(state)
        if s is None:
            world = self.world_at(state)
            with self.timed("raycast"):
                s = vision.observe(world, keep_images=self.observer is not None)
            self._varied_sightings[state] = s
            if len(self._varied_sightings) > _SIGHTINGS_KEPT:
                self._varied_sightings.popitem(last=False)
            if state.qpos is None:
                self.referee().share_sighting(self.objects[state.slug], s, state.placement)
        return s

    def known(self, slug: str) -> ObjectKnowledge:
        """The records of ``slug`` at its nominal placement."""
        k = self.knowledge.get(slug)
        if k is None:
            k = ObjectKnowledge.from_sighting(slug, self.sighting(slug))
            self.knowledge[slug] = k
        return k

    def view(self, state: WorldState) -> ObjectKnowledge:
        """What vision saw of the object in ``state`` (the nominal records when nominal)."""
        if self.is_nominal(state):
            return self.known(state.slug)
        return ObjectKnowledge.from_sighting(state.slug, self.sighting(state))

    def referee(self):
        if self._referee is None:
            self._referee = Referee(placement=self.placement)
        return self._referee

    # ------------------------------------------------------------------ physics
    def sense(
        self,
        slug_or_state,
        group: str,
        rng: np.random.Generator,
        want_pings: bool = False,
    ) -> tuple[dict, list]:
        """Run procedure instance ``group`` on the object (a slug: nominal): (values, pings).

        Noise-free values at the nominal placement are memoised; asking for the pings (a
        recording) runs the procedure again, which gives the same values (the sonar is
        deterministic then).
        """
        state = slug_or_state
        if isinstance(state, str):
            state = self.nominal(state)
        nominal = self.is_nominal(state) and self.variation.fixed_placement
        k = self.known(state.slug) if nominal else None
        if k is not None and not self.noise and group in k.sensed and not want_pings:
            return k.sensed[group], []
        sighting = self.sighting(state)  # (timed on its own: keep it out of this interval)
        world = self.world_at(state)
        with self.timed("raycast"):
            result = procedures.run_procedure(world, group, sighting, rng=rng, noise=self.noise)
        values = dict(result.values)
        if k is not None and not self.noise:
            k.sensed.setdefault(group, values)
        return values, list(result.pings)

    def _check(self, out, procedure: str, theta: int, slug: str) -> None:
        if out.warnings:
            # An unstable simulation's verdict is no verdict: stop rather than learn it.
            raise SimulationError(
                f"the simulation of {procedure} from {theta} deg on object {slug!r} went "
                f"unstable (MuJoCo warnings: {', '.join(sorted(out.warnings))}); check the "
                f"object's dimensions and mass (for a scenario's [[objects]]), and run "
                f"'cshero grasp-matrix --objects {slug}' to see it alone. Finished runs "
                f"are kept (--resume continues the sweep)"
            )

    def grasp(self, slug: str, procedure: str, theta: int) -> GraspRecord:
        """The noise-free outcome of ``procedure`` from ``theta`` on ``slug`` at its
        nominal placement (simulated once: the memo where nothing varies)."""
        k = self.known(slug)
        rec = k.grasps.get((procedure, theta))
        if rec is None:
            with self.timed("physics"):
                out = self.referee().attempt(
                    self.objects[slug], procedure, theta, placement=self.placement
                )
            self.grasps_simulated += 1
            self._check(out, procedure, theta, slug)
            rec = GraspRecord(success=bool(out.success), cause=out.cause or "")
            k.grasps[(procedure, theta)] = rec
        return rec

    def execute(
        self, state: WorldState, procedure: str, theta: int, error: ExecutionError
    ) -> Executed:
        """Execute ``procedure`` from ``theta`` on the object in ``state`` with the drawn
        execution ``error``: the nominal memo where nothing varies, else live."""
        record = self.observer is not None
        if self.variation.memo_ok and self.is_nominal(state) and error.is_zero:
            rec = self.grasp(state.slug, procedure, theta)
            frames = self._replay(state, procedure, theta, error, rec) if record else []
            return Executed(rec, frames)
        frames: list = []
        on_frame = self._frame_hook(state.slug, frames) if record else None
        obj = self.objects[state.slug]
        with self.timed("physics"):
            if self.variation.failure_effects == "physical":
                from hero_sim.grasping.controllers import run_grasp

                world = self.world_at(state)
                sighting = self.sighting(state)
                world = self.world_at(state)  # (vision may have re-placed it)
                out = run_grasp(world, procedure, float(theta), sighting, on_frame, error=error)
            elif record:
                out = self.referee().replay(
                    obj, procedure, theta, on_frame, placement=state.placement, error=error
                )
            else:
                out = self.referee().attempt(
                    obj, procedure, theta, placement=state.placement, error=error
                )
            self.grasps_simulated += 1
            self._check(out, procedure, theta, state.slug)
            rec = GraspRecord(success=bool(out.success), cause=out.cause or "")
            after, settled = None, True
            if not rec.success and self.variation.failure_effects == "physical":
                qpos, settled = release_and_settle(world)
                after = WorldState(state.slug, state.placement, qpos)
        return Executed(rec, frames, after, settled)

    def _frame_hook(self, slug: str, frames: list):
        world = self.referee().world(self.objects[slug])
        ids = self.frames.ids(world)

        def on_frame(data) -> None:
            frames.append((float(data.time), data.xpos[ids].copy(), data.xquat[ids].copy()))

        return on_frame

    def _replay(self, state, procedure, theta, error, rec) -> list:
        """A memoised grasp's motion for a recording (simulated again once, checked
        against the record; physics is deterministic, so later attempts reuse it)."""
        key = (state, procedure, theta, error)
        trajectory = self._trajectories.get(key)
        if trajectory is None:
            trajectory = []
            on_frame = self._frame_hook(state.slug, trajectory)
            with self.timed("physics"):
                out = self.referee().replay(
                    self.objects[state.slug],
                    procedure,
                    theta,
                    on_frame,
                    placement=state.placement,
                    error=error,
                )
            if (rec.success, rec.cause) != (bool(out.success), out.cause or ""):
                raise RuntimeError(
                    f"replay of {procedure} from {theta} deg on {state.slug} "
                    f"disagrees with the recorded outcome"
                )
            self._trajectories[key] = trajectory
        return trajectory

    def emit_frames(self, frames: list) -> None:
        for t, xpos, xquat in frames:
            self.observer(ev.BodyFrame(sim_time=self.clock + t, xpos=xpos, xquat=xquat))

    def teacher_no_grab(self, slug: str) -> bool:
        """The teacher's verdict: no grasp picks ``slug`` up from any approach (the
        referee's noise-free view at the nominal placement)."""
        return all(not self.grasp(slug, p, t).success for p in GRASP_PROCEDURES for t in APPROACHES)

    def fill(self, slug: str, sensing: bool = True, grasping: bool = True) -> ObjectKnowledge:
        """Run every procedure (noise off) and every grasp on ``slug`` now, at its
        nominal placement."""
        rng = np.random.default_rng(0)  # unused with noise off, but the API wants one
        if sensing and not self.noise:
            for group in dict.fromkeys(f.group_key for f in self.features):
                self.sense(slug, group, rng)
        if grasping:
            for p in GRASP_PROCEDURES:
                for t in APPROACHES:
                    self.grasp(slug, p, t)
        return self.known(slug)

    def matching(self, a: dict, b: dict) -> bool:
        """Two descriptions match: at least one feature both measured, and every such
        feature agrees within its expected error."""
        shared = a.keys() & b.keys()
        if not shared:
            return False
        by_name = {f.name: f for f in self.features}
        shared = [n for n in shared if n in by_name and a[n] is not None and b[n] is not None]
        return bool(shared) and all(by_name[n].same(a[n], b[n]) for n in shared)


class RobotProbe:
    """One object in front of the learner: the robot senses and grasps it in MuJoCo.

    Args:
        env: the run's shared environment.
        slug: the object.
        start: (distance in from the object's centre, orientation deg in its frame).
        rng: this object's random stream (sonar noise).
        stream: the presentation's key ``(seed, phase, order, start, index)``: its
            placement comes from ``default_rng([seed, 8, phase, order, start, index])``
            and the execution error of its ``k``-th grasp attempt from
            ``default_rng([seed, 9, phase, order, start, index, k])``. None: the nominal
            placement and no execution error (what-if probes: tree costs).
    """

    def __init__(
        self,
        env: RobotEnvironment,
        slug: str,
        start: tuple[float, float],
        rng: np.random.Generator,
        stream: Sequence[int] | None = None,
    ):
        with env.timed("probe"):
            self._setup(env, slug, start, rng, stream)

    def _setup(self, env, slug, start, rng, stream) -> None:
        self.env, self.name, self.rng = env, slug, rng
        self.stream = None if stream is None else tuple(int(v) for v in stream)
        self._motion = motion
        self._by_name = {f.name: f for f in env.features}
        self._paid: set[str] = set()
        self.lost = False  # physics took the object out of overhead vision's sight
        placement_rng = None
        if self.stream is not None:
            placement_rng = np.random.default_rng([self.stream[0], 8, *self.stream[1:]])
        self.state = env.present(slug, placement_rng)
        self._look()
        d, t = start
        self.pose: Pose = self._stand(in_to_m(d) - self.k.near_face(t), t)
        self.position = f"{d:g}in,{t:g}deg (start)"
        self.moves: list[dict] = []
        self.procedures: list[str] = []
        self.grasp_log: list[dict] = []
        self.values: dict = {}  # what this robot measured on this presentation
        self.attempts_made = 0
        self.grasps_executed = 0
        self._tried: set[tuple[str, int]] = set()
        self.holding: tuple[str, int, str] | None = None  # picked up while verifying No-Grab
        self.relocations = 0

    def _look(self) -> None:
        """Locate the object (overhead vision) in its current state."""
        env, state = self.env, self.state
        try:
            self.k = env.view(state)
        except SimulationError:  # out of the camera's view (it rolled out of the room)
            if not hasattr(self, "k"):
                raise
            self.lost = True
            return
        self.round_seen = self.k.round or round_footprint(self.k.support_m)
        self._obstacle = motion.obstacle_of(self.k)
        if env.is_nominal(state):
            self._stands = env.stands.setdefault(state.slug, {})  # shared by presentations
        else:
            self._stands = {}

    @property
    def placement(self) -> tuple[float, float, float]:
        """Where this presentation put the object: (x in, y in, yaw deg)."""
        x, y, yaw = self.state.placement
        return (m_to_in(x), m_to_in(y), yaw)

    @property
    def features(self) -> Sequence[Feature]:
        return self.env.features

    @property
    def labels(self) -> Sequence[str]:
        if self.holding is not None:
            held = self.holding[2]
            return [held] + [c for c in self.env.labels if c != held]
        return self.env.labels

    # ------------------------------------------------------------------ moving
    def _stand(self, beyond_face_m: float, theta: float) -> Pose:
        """The base pose with the sonar ``beyond_face_m`` beyond the near face along theta."""
        key = (beyond_face_m, theta)
        pose = self._stands.get(key)
        if pose is None:
            pose = self._stands[key] = tuple(self._motion.stand_pose(self.k, beyond_face_m, theta))
        return pose

    def _move_between(self, here: Pose, target: Pose) -> float:
        """Seconds the base needs from ``here`` to ``target`` (memoised)."""
        if here == target:
            return 0.0  # already standing there
        key = (self._obstacle, here, target)
        seconds = self.env.moves.get(key)
        if seconds is None:
            seconds = float(self._motion.move_cost(here, target, self._obstacle).seconds)
            if len(self.env.moves) > 200_000:
                self.env.moves.clear()
            self.env.moves[key] = seconds
        return seconds

    def _move_seconds(self, target: Pose) -> float:
        return self._move_between(self.pose, target)

    def position_move_seconds(self, a: tuple[float, float] | None, b: tuple[float, float]) -> float:
        """Seconds from sensing position ``a`` (d in, theta deg; None: where the robot
        stands) to sensing position ``b`` -- the branch costs of figure 12."""
        here = self.pose if a is None else self._stand(in_to_m(a[0]), a[1])
        return self._move_between(here, self._stand(in_to_m(b[0]), b[1]))

    def _move(self, target: Pose, label: str) -> float:
        seconds = self._move_seconds(target)
        if seconds > 0:
            self.moves.append({"from": self.position, "to": label, "seconds": seconds})
            if self.env.observer is not None:
                self.env.observer(
                    ev.Moved(
                        sim_time=self.env.clock,
                        from_pose=self.pose,
                        to_pose=target,
                        seconds=seconds,
                        label=label,
                    )
                )
                self.env.frames.move(
                    self.env.world_at(self.state), self.pose, target, self.env.clock, seconds
                )
            self.env.clock += seconds
        self.pose, self.position = target, label
        return seconds

    def _sensing_target(self, feature: Feature) -> tuple[Pose, str]:
        d, t = self.env.positions[feature.name]
        return self._stand(in_to_m(d), t), f"{d:g}in,{t:g}deg"

    def cost_after(self, feature: str, tested: Sequence[str]) -> float:
        """What ``feature`` would cost after measuring ``tested`` (in order) from here.

        The robot then stands at the last tested feature's sensing position, and the
        procedures of ``tested`` are paid for. Used to build whole trees whose every node
        is priced from where the robot would stand there (Table 6, step 3b).
        """
        f = self._by_name[feature]
        if f.group_key in self._paid or any(
            self._by_name[t].group_key == f.group_key for t in tested
        ):
            return 0.0
        here = self._sensing_target(self._by_name[tested[-1]])[0] if tested else self.pose
        return float(f.cost) + self._move_between(here, self._sensing_target(f)[0])

    # ------------------------------------------------------------------ Probe
    def cost(self, feature: str) -> float:
        return self.costs([feature])[0]

    def costs(self, features: Sequence[str]) -> list[float]:
        """What measuring each of ``features`` would cost from where the robot stands: its
        procedure's seconds plus the move to its sensing position, 0 once its procedure
        ran here. Each position's move is worked out once (three features share one, and
        an env step prices all 72)."""
        with self.env.timed("probe"):
            moves: dict = {}
            out = []
            for name in features:
                f = self._by_name[name]
                if f.group_key in self._paid:
                    out.append(0.0)
                    continue
                at = self.env.positions[name]
                move = moves.get(at)
                if move is None:
                    move = moves[at] = self._move_seconds(self._sensing_target(f)[0])
                out.append(float(f.cost) + move)
            return out

    def measure(self, feature: str) -> Measurement:
        with self.env.timed("probe"):
            return self._measure(feature)

    def _measure(self, feature: str) -> Measurement:
        f = self._by_name[feature]
        group = f.group_key
        if group in self._paid:
            return Measurement(values={}, cost=0.0)
        target, label = self._sensing_target(f)
        move = self._move(target, label)
        observer = self.env.observer
        values, pings = self._read(group, want_pings=observer is not None)
        self._paid.add(group)
        self.procedures.append(group)
        self.values.update(values)
        if observer is not None:
            self._emit_sensing(group, pings, values, feature, float(f.cost) + move)
        self.env.clock += float(f.cost)
        return Measurement(
            values=values,
            cost=float(f.cost) + move,
            details={"procedure": group, "move_seconds": move},
        )

    def _read(self, group: str, want_pings: bool) -> tuple[dict, list]:
        """Run procedure instance ``group`` here: (its values, its pings)."""
        return self.env.sense(self.state, group, self.rng, want_pings=want_pings)

    def _emit_sensing(self, group, pings, values, feature, cost) -> None:
        """Pings, the sonar's motion and the measurement, for a recording."""
        t0, seconds = self.env.clock, float(self._by_name[feature].cost)
        n = max(1, len(pings))
        for k, p in enumerate(pings):
            self.env.observer(
                ev.PingRecord(
                    sim_time=t0 + seconds * (k + 1) / n,
                    procedure=group,
                    origin=np.asarray(p.origin),
                    directions=np.asarray(p.directions),
                    distances=np.asarray(p.distances),
                    echo_range=p.range,
                )
            )
        self.env.frames.pings(self.env.world_at(self.state), pings, t0, seconds)
        self.env.observer(
            ev.Measured(
                sim_time=t0 + seconds,
                feature=feature,
                value=values.get(feature),
                cost=cost,
                revealed={k: v for k, v in values.items() if k != feature},
            )
        )

    def attempt(self, label: str) -> Attempt:
        with self.env.timed("probe"):
            return self._attempt(label)

    def _attempt(self, label: str) -> Attempt:
        procedure, theta = parse_grasp_label(label)
        self.attempts_made += 1
        if self.env.observer is not None:
            self.env.observer(
                ev.Predicted(
                    sim_time=self.env.clock, label=label, attempt_number=self.attempts_made
                )
            )
        if self.lost:
            cause = "not executed: overhead vision no longer sees the object"
            self._log_verdict(label, False, cause)
            return Attempt(label=label, success=False, cost=0.0, cause=cause)
        if procedure == NO_GRAB:
            return self._no_grab(label)
        if self.holding is not None:
            return self._while_holding(label, procedure, theta)
        if theta is None:  # "don't care": approach from the orientation nearest to reach
            theta = self._nearest_approach(APPROACHES)
        ok, cause, seconds, saved = self._grasp(procedure, theta, label)
        return Attempt(label=saved, success=ok, cost=seconds, cause=cause)

    # ------------------------------------------------------------------ grasping
    def _nearest_approach(self, thetas) -> int:
        return min(
            thetas, key=lambda t: self._move_seconds(self._stand(in_to_m(GRASP_DISTANCE_IN), t))
        )

    def _grasp(self, procedure: str, theta: int, label: str, verifying: bool = False):
        """Move to the approach position, execute the grasp on the current state, log it.

        Returns ``(success, cause, seconds charged, class to save)``.
        """
        env = self.env
        charge = env.grasp_costs != "ignore"
        target = self._stand(in_to_m(GRASP_DISTANCE_IN), theta)
        move = self._move(target, f"{GRASP_DISTANCE_IN}in,{theta}deg (grasp)") if charge else 0.0
        error = self._next_error()
        before = self.state
        done = env.execute(self.state, procedure, theta, error)
        rec = done.record
        self._tried.add((procedure, theta))
        if env.observer is not None:
            env.emit_frames(done.frames)
        seconds = (GRASP_SECONDS[procedure] + move) if charge else 0.0
        if charge:
            env.clock += GRASP_SECONDS[procedure]
        saved = label
        if rec.success:
            saved = self._saved_class(procedure, theta, label)
        entry = {
            "label": label,
            "approach": theta,
            "success": rec.success,
            "cause": rec.cause,
            "seconds": seconds,
            "saved_as": saved,
        }
        if verifying:
            entry["verifying"] = NO_GRAB
        v = env.variation
        if not v.fixed_placement or v.execution_noise or v.failure_effects != "reset":
            entry["start"] = _state_json(before)
        if done.after is not None:
            entry["left_at"] = _state_json(done.after)
            if not done.settled:
                entry["left_at"]["still_moving"] = True
            self._relocate(done.after)
            if self.lost:
                entry["left_at"]["lost"] = True
        self.grasp_log.append(entry)
        if env.observer is not None:
            env.observer(ev.GraspAttempted(env.clock, label, rec.success, rec.cause, seconds))
        return rec.success, rec.cause, seconds, saved

    def _next_error(self) -> ExecutionError:
        """The next attempt's execution error, drawn from its own stream."""
        noise = self.env.variation.grasp_noise
        k = self.grasps_executed
        self.grasps_executed += 1
        if noise is None or self.stream is None:
            return ExecutionError()
        rng = np.random.default_rng([self.stream[0], 9, *self.stream[1:], k])
        return draw_error(noise, rng)

    def _relocate(self, state: WorldState) -> None:
        """Physics moved the object: find it again with overhead vision; the robot goes on
        from where it stands, and procedures run from now on see the object as it lies."""
        self.state = state
        self._look()
        self._paid.clear()
        self.relocations += 1

    def _saved_class(self, procedure: str, theta: int, label: str) -> str:
        """The class the robot saves after ``procedure`` from ``theta`` succeeded, from
        what it knows (classes.saved_label), and the success remembered as evidence."""
        approaches: set[int] = set()
        for values, p, t in self.env.successes:
            if p == procedure and self.env.matching(self.values, values):
                approaches |= set(APPROACHES) if t is None else {t}
        saved = saved_label(procedure, theta, approaches, self.round_seen)
        star = parse_grasp_label(saved)[1] is None
        self.env.successes.append((dict(self.values), procedure, None if star else theta))
        return saved

    def _no_grab(self, label: str) -> Attempt:
        """Verify No-Grab: a teacher's verdict, or the robot's own attempts."""
        env = self.env
        if env.variation.no_grab == "teacher" or self.holding is not None:
            if self.holding is not None:
                ok, cause = False, f"{self.holding[2]} picked it up"
            else:
                ok = env.teacher_no_grab(self.name)
                cause = "" if ok else "the teacher says a grasp can pick this object up"
            self.grasp_log.append({"label": label, "success": ok, "cause": cause, "seconds": 0.0})
            if env.observer is not None:
                env.observer(ev.GraspAttempted(env.clock, label, ok, cause, 0.0))
            return Attempt(label=NO_GRAB, success=ok, cost=0.0, cause=cause)
        # Paid for in attempts: every grasp class not yet tried here, nearest approach first.
        total = 0.0
        while True:
            left = [
                (p, t) for t in APPROACHES for p in GRASP_PROCEDURES if (p, t) not in self._tried
            ]
            if not left:
                break
            theta = self._nearest_approach(sorted({t for _, t in left}))
            for p in GRASP_PROCEDURES:
                if (p, theta) in self._tried:
                    continue
                ok, _, seconds, saved = self._grasp(p, theta, grasp_label(p, theta), True)
                total += seconds
                if self.lost:
                    cause = "overhead vision lost the object while verifying No-Grab"
                    self._log_verdict(label, False, cause)
                    return Attempt(label=NO_GRAB, success=False, cost=total, cause=cause)
                if ok:
                    self.holding = (p, theta, saved)
                    cause = f"{saved} picked it up"
                    self.grasp_log.append(
                        {"label": label, "success": False, "cause": cause, "seconds": 0.0}
                    )
                    if env.observer is not None:
                        env.observer(ev.GraspAttempted(env.clock, label, False, cause, 0.0))
                    return Attempt(label=NO_GRAB, success=False, cost=total, cause=cause)
        if env.observer is not None:
            env.observer(ev.GraspAttempted(env.clock, label, True, "", 0.0))
        self.grasp_log.append(
            {"label": label, "success": True, "cause": "", "seconds": 0.0, "verified": "attempts"}
        )
        return Attempt(label=NO_GRAB, success=True, cost=total, cause="")

    def _log_verdict(self, label: str, ok: bool, cause: str) -> None:
        """A verdict that executed nothing: logged and announced at no cost."""
        self.grasp_log.append({"label": label, "success": ok, "cause": cause, "seconds": 0.0})
        if self.env.observer is not None:
            self.env.observer(ev.GraspAttempted(self.env.clock, label, ok, cause, 0.0))

    def _while_holding(self, label: str, procedure: str, theta: int | None) -> Attempt:
        """The object is already in the hand (a grasp picked it up while verifying a
        No-Grab prediction): the class that did it succeeds at no further cost; no other
        is executed."""
        p, t, saved = self.holding
        ok = label == saved or (procedure == p and theta in (None, t))
        cause = "" if ok else f"not executed: {saved} already picked the object up"
        self.grasp_log.append(
            {
                "label": label,
                "approach": t,
                "success": ok,
                "cause": cause,
                "seconds": 0.0,
                "saved_as": saved,
                "held": True,
            }
        )
        if self.env.observer is not None:
            self.env.observer(ev.GraspAttempted(self.env.clock, label, ok, cause, 0.0))
        return Attempt(label=saved if ok else label, success=ok, cost=0.0, cause=cause)


def _state_json(state: WorldState) -> dict:
    """A state for a trace: placement in inches and degrees, the pose if physics moved it."""
    x, y, yaw = state.placement
    out = {"x_in": round(m_to_in(x), 3), "y_in": round(m_to_in(y), 3), "yaw_deg": round(yaw, 2)}
    if state.qpos is not None:
        out["moved_to"] = [round(v, 5) for v in state.qpos]
    return out
