"""What the objects of one robot run share: worlds, sightings, the memo, the referee.

:class:`RobotEnvironment` owns the compiled world of every object (compiling is the slow
part) and what overhead vision saw of it, and hands each layer below what it needs: a
world and a sighting to the sonar procedures (:mod:`hero_sim.senses.procedures`), to the
referee (:class:`hero_sim.grasping.referee.Referee`) and to the controllers. No layer
below calls back into it.

Memoisation keeps only records of simulations that really ran, keyed on the full state
they started from. Where nothing varies (no execution noise, a fixed placement, failures
reset) an object's state is the same at every presentation, and its
:class:`~hero_sim.task.knowledge.ObjectKnowledge` is the memo. Otherwise every sighting
and every grasp is simulated live on its own state, and with sensing noise on every
measurement ray-casts afresh.
"""

from __future__ import annotations

import collections
import contextlib
import time
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from cslearn.features import Feature
from hero_sim import events as ev
from hero_sim.errors import SimulationError
from hero_sim.grasping.controllers import GraspOutcome, run_grasp
from hero_sim.grasping.noise import ExecutionError
from hero_sim.grasping.referee import Referee
from hero_sim.senses import procedures, vision
from hero_sim.senses.vision import Sighting
from hero_sim.task.classes import APPROACHES, GRASP_PROCEDURES, grasp_labels
from hero_sim.task.effects import place_at_rest, release_and_settle
from hero_sim.task.knowledge import Executed, GraspRecord, ObjectKnowledge, WorldState
from hero_sim.task.replay import Frame, Replays, emit_frames, frame_recorder
from hero_sim.task.variation import Variation
from hero_sim.world.catalog import ObjectSpec
from hero_sim.world.scene import World
from hero_sim.world.visual_meshes import FrameEmitter

_SIGHTINGS_KEPT = 24  # sightings of varied states kept (states rarely come back)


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
        objects: Mapping[str, ObjectSpec],
        noise: bool,
        grasp_costs: str,
        placement_yaw: float = 0.0,
        knowledge: Mapping[str, ObjectKnowledge] | None = None,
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
        self._worlds: dict[str, World] = {}
        self._sightings: dict[str, Sighting] = {}
        self._varied_sightings: collections.OrderedDict[WorldState, Sighting] = (
            collections.OrderedDict()
        )
        self._referee: Referee | None = None
        self.frames: FrameEmitter | None = None
        self._replays = Replays()
        # The robot's memory of its own successes this run: (values, procedure, the
        # approach it ran from, class saved); the evidence for "*" (classes.saved_label)
        # and for what works (classes.save_rule).
        self.successes: list[tuple[dict, str, int, str]] = []
        if observer is not None:
            self.frames = FrameEmitter(observer)
        self.clock = 0.0  # the run's simulated time (s): every charged second advances it
        # Wall seconds spent in grasp physics and in ray casting (sonar, vision).
        # ("probe": all time inside the probe's methods, physics and ray casts included.)
        self.timing = {"physics": 0.0, "raycast": 0.0, "probe": 0.0}
        self.grasps_simulated = 0  # grasp simulations that really ran in this process

    @contextlib.contextmanager
    def timed(self, bucket: str) -> Iterator[None]:
        """Add the wall time of the ``with`` block to ``timing[bucket]``."""
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.timing[bucket] += time.perf_counter() - t0

    @contextlib.contextmanager
    def unobserved(self) -> Iterator[None]:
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

    def _state(self, slug_or_state: str | WorldState) -> WorldState:
        if isinstance(slug_or_state, str):
            return self.nominal(slug_or_state)
        return slug_or_state

    # ------------------------------------------------------------------ worlds and sightings
    def world(self, slug: str) -> World:
        """The compiled world with ``slug`` placed at its nominal placement."""
        return self.world_at(self.nominal(slug))

    def world_at(self, state: WorldState) -> World:
        """The compiled world (one per object: compiling is the slow part) with the object
        in ``state``."""
        w = self._compiled(state.slug)
        place_at_rest(w, state.placement, state.qpos)
        return w

    def _compiled(self, slug: str) -> World:
        """The world holding ``slug``, compiled once, in whatever state it was left."""
        w = self._worlds.get(slug)
        if w is None:
            w = self._worlds[slug] = World(self.objects[slug])
        return w

    def sighting(self, slug_or_state: str | WorldState) -> Sighting:
        """What overhead vision sees of the object (a slug: at its nominal placement)."""
        state = self._state(slug_or_state)
        if self.is_nominal(state):
            s = self._sightings.get(state.slug)
            if s is None:
                world = self.world(state.slug)
                with self.timed("raycast"):
                    s = self._sightings[state.slug] = vision.observe(world)
            return s
        s = self._varied_sightings.get(state)
        if s is None:
            world = self.world_at(state)
            with self.timed("raycast"):
                s = vision.observe(world, keep_images=self.observer is not None)
            self._varied_sightings[state] = s
            if len(self._varied_sightings) > _SIGHTINGS_KEPT:
                self._varied_sightings.popitem(last=False)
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

    def referee(self) -> Referee:
        if self._referee is None:
            self._referee = Referee(placement=self.placement)
        return self._referee

    # ------------------------------------------------------------------ physics
    def sense(
        self,
        slug_or_state: str | WorldState,
        group: str,
        rng: np.random.Generator,
        want_pings: bool = False,
    ) -> tuple[dict, list]:
        """Run procedure instance ``group`` on the object (a slug: nominal): (values, pings).

        Noise-free values at the nominal placement are memoised; asking for the pings (a
        recording) runs the procedure again, which gives the same values (the sonar is
        deterministic then).
        """
        state = self._state(slug_or_state)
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

    def _simulated(self, out: GraspOutcome, procedure: str, theta: int, slug: str) -> GraspRecord:
        """The record of a grasp simulation that ran; an unstable one is refused."""
        self.grasps_simulated += 1
        if out.warnings:
            # An unstable simulation's verdict is no verdict: stop rather than learn it.
            raise SimulationError(
                f"the simulation of {procedure} from {theta} deg on object {slug!r} went "
                f"unstable (MuJoCo warnings: {', '.join(sorted(out.warnings))}); check the "
                f"object's dimensions and mass (for a scenario's [[objects]]), and run "
                f"'cshero grasp-matrix --objects {slug}' to see it alone. Finished runs "
                f"are kept (--resume continues the sweep)"
            )
        return GraspRecord(
            success=bool(out.success), cause=out.cause or "", centre_error_mm=out.centre_error_mm
        )

    def _referee_grasp(
        self,
        state: WorldState,
        procedure: str,
        theta: int,
        error: ExecutionError | None = None,
        on_frame: Any = None,
    ) -> GraspOutcome:
        """The referee's execution of a grasp on the object placed as in ``state``, in this
        environment's world with its sighting (a replay when ``on_frame`` is given)."""
        obj, sighting = self.objects[state.slug], self.sighting(state)
        world = self._compiled(state.slug)
        with self.timed("physics"):
            if on_frame is not None:
                return self.referee().replay(
                    obj,
                    procedure,
                    theta,
                    on_frame,
                    placement=state.placement,
                    error=error,
                    world=world,
                    sighting=sighting,
                )
            return self.referee().attempt(
                obj, procedure, theta, state.placement, error=error, world=world, sighting=sighting
            )

    def grasp(self, slug: str, procedure: str, theta: int) -> GraspRecord:
        """The noise-free outcome of ``procedure`` from ``theta`` on ``slug`` at its
        nominal placement (simulated once: the memo where nothing varies)."""
        k = self.known(slug)
        rec = k.grasps.get((procedure, theta))
        if rec is None:
            out = self._referee_grasp(self.nominal(slug), procedure, theta)
            rec = k.grasps[(procedure, theta)] = self._simulated(out, procedure, theta, slug)
        return rec

    def execute(
        self, state: WorldState, procedure: str, theta: int, error: ExecutionError
    ) -> Executed:
        """Execute ``procedure`` from ``theta`` on the object in ``state`` with the drawn
        execution ``error``: the nominal memo where nothing varies, else live."""
        record = self.frames is not None
        if self.variation.memo_ok and self.is_nominal(state) and error.is_zero:
            rec = self.grasp(state.slug, procedure, theta)
            replayed = self._replay(state, procedure, theta, error, rec) if record else []
            return Executed(rec, replayed)
        frames: list[Frame] = []
        on_frame = self._frame_hook(state.slug, frames) if record else None
        if self.variation.failure_effects != "physical":
            out = self._referee_grasp(state, procedure, theta, error, on_frame)
            return Executed(self._simulated(out, procedure, theta, state.slug), frames)
        with self.timed("physics"):
            world = self.world_at(state)
            sighting = self.sighting(state)
            world = self.world_at(state)  # (vision may have re-placed it)
            out = run_grasp(world, procedure, float(theta), sighting, on_frame, error=error)
            rec = self._simulated(out, procedure, theta, state.slug)
            after, settled = None, True
            if not rec.success:
                qpos, settled = release_and_settle(world)
                after = WorldState(state.slug, state.placement, qpos)
        return Executed(rec, frames, after, settled)

    def _frame_hook(self, slug: str, frames: list[Frame]) -> Any:
        assert self.frames is not None
        return frame_recorder(self.frames.ids(self._compiled(slug)), frames)

    def _replay(
        self, state: WorldState, procedure: str, theta: int, error: ExecutionError, rec: GraspRecord
    ) -> list[Frame]:
        """A memoised grasp's motion for a recording (:class:`~.replay.Replays`)."""
        assert self.frames is not None
        ids = self.frames.ids(self._compiled(state.slug))
        return self._replays.frames(
            (state, procedure, theta, error),
            rec,
            lambda on_frame: self._referee_grasp(state, procedure, theta, error, on_frame),
            ids,
            f"{procedure} from {theta} deg on {state.slug}",
        )

    def emit_frames(self, frames: list[Frame]) -> None:
        if self.observer is not None:
            emit_frames(self.observer, self.clock, frames)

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
