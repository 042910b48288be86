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

How the world varies (:class:`~hero_sim.task.variation.Variation`, from the scenario's
keys): each presentation puts the object at a placement drawn from the run's seeded
stream (an offset and a yaw); with execution noise every grasp attempt draws the base's
localisation error and the arm's tracking offsets
(:class:`hero_sim.grasping.noise.GraspNoise`); with ``failure_effects = "physical"`` a
failed attempt leaves the object where physics put it (:mod:`hero_sim.task.effects`) and
the robot re-locates it with overhead vision before it goes on from where it stands.
What the run shares (worlds, sightings, the memo of simulations that ran) is its
:class:`~hero_sim.task.environment.RobotEnvironment`; the grasp attempts and the No-Grab
verdict are :class:`~hero_sim.task.attempts.Attempts`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from cslearn.features import Feature
from cslearn.probe import Attempt, Measurement
from hero_sim import events as ev
from hero_sim.errors import InvalidArgumentError, SimulationError, UnknownNameError
from hero_sim.task.attempts import Attempts
from hero_sim.task.classes import round_footprint
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.knowledge import ObjectKnowledge, WorldState
from hero_sim.task.moving import Navigator, Pose
from hero_sim.units import in_to_m, m_to_in

__all__ = ["RobotProbe"]

#: The farthest start from the object's centre (inches): the scenarios' bound.
MAX_START_IN = 240.0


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

    def _setup(
        self,
        env: RobotEnvironment,
        slug: str,
        start: tuple[float, float],
        rng: np.random.Generator,
        stream: Sequence[int] | None,
    ) -> None:
        d, t = _checked_arguments(env, slug, start, rng, stream)
        self.env, self.name, self.rng = env, slug, rng
        self.stream = None if stream is None else tuple(int(v) for v in stream)
        self.by_name = {f.name: f for f in env.features}  # feature name -> feature
        self._paid: set[str] = set()
        self.lost = False  # physics took the object out of overhead vision's sight
        placement_rng = None
        if self.stream is not None:
            placement_rng = np.random.default_rng([self.stream[0], 8, *self.stream[1:]])
        self.state: WorldState = env.present(slug, placement_rng)
        k, stands = self._located()
        if in_to_m(d) <= k.near_face(t):
            raise InvalidArgumentError(
                "RobotProbe",
                "start",
                f"{d:g} in from the centre at {t:g} deg is inside object {slug!r} (its near "
                f"face is {m_to_in(k.near_face(t)):.1f} in from the centre there)",
            )
        self.nav = Navigator(env, k, stands)
        self.nav.start(d, t)
        self.procedures: list[str] = []
        self.values: dict = {}  # what this robot measured on this presentation
        self.relocations = 0
        self.grasping = Attempts(self)

    def _located(self) -> tuple[ObjectKnowledge, dict]:
        """Overhead vision's view of the object in its current state, and the memo of
        base poses in front of it (shared by every presentation of a nominal state)."""
        k = self.env.view(self.state)
        self.round_seen = k.round or round_footprint(k.support_m)
        stands = (
            self.env.stands.setdefault(self.state.slug, {})
            if self.env.is_nominal(self.state)
            else {}
        )
        return k, stands

    def relocate(self, state: WorldState) -> None:
        """Physics moved the object: find it again with overhead vision; the robot goes on
        from where it stands, and procedures run from now on see the object as it lies."""
        self.state = state
        try:
            self.nav.see(*self._located())
        except SimulationError:  # out of the camera's view (it rolled out of the room)
            self.lost = True
        self._paid.clear()
        self.relocations += 1

    # ------------------------------------------------------------------ what others read
    @property
    def k(self) -> ObjectKnowledge:
        """What overhead vision saw of the object (where the robot last located it)."""
        return self.nav.k

    @property
    def pose(self) -> Pose:
        """Where the base stands: x, y (m), yaw (rad)."""
        return self.nav.pose

    @property
    def position(self) -> str:
        """The name of the position the base stands at."""
        return self.nav.position

    @property
    def moves(self) -> list[dict]:
        """Every move the base made on this presentation."""
        return self.nav.moves

    @property
    def grasp_log(self) -> list[dict]:
        """Every grasp attempt and verdict on this presentation."""
        return self.grasping.log

    @property
    def holding(self) -> tuple[str, int, str] | None:
        """(procedure, approach, saved class) of a grasp that picked the object up while
        verifying No-Grab; None otherwise."""
        return self.grasping.holding

    @property
    def attempts_made(self) -> int:
        return self.grasping.attempts_made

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
    def sensing_target(self, feature: Feature) -> tuple[Pose, str]:
        """The base pose of ``feature``'s sensing position, and the position's name."""
        d, t = self.env.positions[feature.name]
        return self.nav.at_position(d, t), f"{d:g}in,{t:g}deg"

    def position_move_seconds(self, a: tuple[float, float] | None, b: tuple[float, float]) -> float:
        """Seconds from sensing position ``a`` (d in, theta deg; None: where the robot
        stands) to sensing position ``b`` -- the branch costs of figure 12."""
        here = self.pose if a is None else self.nav.at_position(*a)
        return self.nav.between(here, self.nav.at_position(*b))

    def cost_after(self, feature: str, tested: Sequence[str]) -> float:
        """What ``feature`` would cost after measuring ``tested`` (in order) from here.

        The robot then stands at the last tested feature's sensing position, and the
        procedures of ``tested`` are paid for. Used to build whole trees whose every node
        is priced from where the robot would stand there (Table 6, step 3b).
        """
        f = self.by_name[feature]
        if f.group_key in self._paid or any(
            self.by_name[t].group_key == f.group_key for t in tested
        ):
            return 0.0
        here = self.sensing_target(self.by_name[tested[-1]])[0] if tested else self.pose
        return float(f.cost) + self.nav.between(here, self.sensing_target(f)[0])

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
                f = self.by_name[name]
                if f.group_key in self._paid:
                    out.append(0.0)
                    continue
                at = self.env.positions[name]
                move = moves.get(at)
                if move is None:
                    move = moves[at] = self.nav.seconds_to(self.sensing_target(f)[0])
                out.append(float(f.cost) + move)
            return out

    def measure(self, feature: str) -> Measurement:
        with self.env.timed("probe"):
            return self._measure(feature)

    def _measure(self, feature: str) -> Measurement:
        f = self.by_name[feature]
        group = f.group_key
        if group in self._paid:
            return Measurement(values={}, cost=0.0)
        target, label = self.sensing_target(f)
        move = self.nav.move(target, label, self.state)
        observer = self.env.observer
        values, pings = self.read(group, want_pings=observer is not None)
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

    def read(self, group: str, want_pings: bool) -> tuple[dict, list]:
        """Run procedure instance ``group`` here: (its values, its pings)."""
        return self.env.sense(self.state, group, self.rng, want_pings=want_pings)

    def _emit_sensing(
        self, group: str, pings: list, values: dict, feature: str, cost: float
    ) -> None:
        """Pings, the sonar's motion and the measurement, for a recording."""
        env = self.env
        assert env.observer is not None and env.frames is not None
        t0, seconds = env.clock, float(self.by_name[feature].cost)
        n = max(1, len(pings))
        for k, p in enumerate(pings):
            env.observer(
                ev.PingRecord(
                    sim_time=t0 + seconds * (k + 1) / n,
                    procedure=group,
                    origin=np.asarray(p.origin),
                    directions=np.asarray(p.directions),
                    distances=np.asarray(p.distances),
                    echo_range=p.range,
                )
            )
        env.frames.pings(env.world_at(self.state), pings, t0, seconds)
        env.observer(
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
            return self.grasping.attempt(label)


def _checked_arguments(
    env: RobotEnvironment,
    slug: str,
    start: tuple[float, float],
    rng: np.random.Generator,
    stream: Sequence[int] | None,
) -> tuple[float, float]:
    """RobotProbe's arguments checked: the start as finite (distance in, orientation deg)."""
    if not isinstance(slug, str) or slug not in env.objects:
        raise UnknownNameError("object", str(slug), sorted(env.objects), where="RobotProbe")
    try:
        d, t = (float(v) for v in start)
    except (TypeError, ValueError):
        raise InvalidArgumentError(
            "RobotProbe", "start", f"must be (distance in, orientation deg), not {start!r}"
        ) from None
    if not (math.isfinite(d) and math.isfinite(t)) or isinstance(start, (str, bytes)):
        raise InvalidArgumentError(
            "RobotProbe", "start", f"must be two finite numbers, not {start!r}"
        )
    if not (0.0 <= d <= MAX_START_IN and abs(t) <= 360.0):
        raise InvalidArgumentError(
            "RobotProbe",
            "start",
            f"must lie 0 .. {MAX_START_IN:g} in from the centre at -360 .. 360 deg, not {start!r}",
        )
    if not isinstance(rng, np.random.Generator):
        raise InvalidArgumentError(
            "RobotProbe", "rng", f"must be a numpy.random.Generator, not {type(rng).__name__}"
        )
    if stream is not None and (
        isinstance(stream, (str, bytes))
        or not all(isinstance(v, (int, np.integer)) and not isinstance(v, bool) for v in stream)
        or len(stream) < 1
        or any(int(v) < 0 for v in stream)
    ):
        raise InvalidArgumentError(
            "RobotProbe", "stream", f"must be a sequence of integers >= 0, not {stream!r}"
        )
    return d, t
