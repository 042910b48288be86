"""The referee: the outside agent of section 2 that verifies a predicted grasp class.

It verifies by executing the grasp in physics (:func:`hero_sim.grasping.controllers.run_grasp`)
on a fresh placement of the object. Physics is deterministic, so every outcome is
memoised by the full state the attempt started from -- (object, placement as really put,
procedure, approach, drawn execution error) -- a record of a simulation that really ran,
never a hand-written answer. With execution noise (:class:`~hero_sim.grasping.noise.GraspNoise`
and a generator) the placement and the errors are drawn first, and the memo keys on the
drawn values, so a perturbed attempt is only reused for exactly the same perturbation.

Grasp class names (``Front-Wrap@6in,90deg``) belong to
:mod:`hero_sim.task.classes`; the referee speaks procedures and approach
orientations.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable

from hero_sim.errors import InvalidArgumentError
from hero_sim.senses.vision import Sighting, observe
from hero_sim.world.catalog import get_object
from hero_sim.world.scene import World

from .controllers import GraspOutcome, get_procedure, run_grasp
from .noise import ExecutionError, GraspNoise, draw_error, perturbed_placement
from .table5 import APPROACHES, GRASPS, NO_GRAB


class Referee:
    """Executes grasps in physics and remembers what happened.

    Args:
        user_objects: scenario-defined ``ObjectSpec``s that may be named by slug.
        placement: default ``(x, y, yaw_deg)`` where objects are put for a trial.
        orientations: approach orientations (degrees, object frame) of a success set.

    Example:
        >>> from hero_sim.grasping.referee import Referee
        >>> referee = Referee()
        >>> referee.attempt("soda-can-upright", "Front-Wrap", 0).success   # doctest: +SKIP
        True
    """

    def __init__(
        self, user_objects: Iterable = (), placement=(0.0, 0.0, 0.0), orientations=APPROACHES
    ):
        self.user_objects = tuple(user_objects)
        self.placement = tuple(float(v) for v in placement)
        self.orientations = tuple(orientations)
        self._worlds: dict = {}
        self._sightings: dict = {}
        self._memo: dict = {}
        self.simulated = 0  # attempts that really ran (memo misses)

    # -------------------------------------------------------------- objects
    def resolve(self, obj):
        """An ``ObjectSpec`` from a spec or a slug (catalog or user objects)."""
        if isinstance(obj, str):
            return get_object(obj, self.user_objects)
        return obj

    def world(self, obj):
        """The (cached) :class:`~hero_sim.world.scene.World` holding ``obj``."""
        spec = self.resolve(obj)
        world = self._worlds.get(spec)
        if world is None:
            world = self._worlds[spec] = World(spec)
        return world

    def sighting(self, obj, placement=None):
        """Overhead vision of ``obj`` at rest at ``placement`` (cached per placement)."""
        spec = self.resolve(obj)
        placement = self.placement if placement is None else tuple(map(float, placement))
        key = (spec, placement)
        if key not in self._sightings:
            world = self.world(spec)
            world.place_object(*placement)
            if len(self._sightings) > 256:  # perturbed placements rarely come back
                self._sightings.pop(next(iter(self._sightings)))
            self._sightings[key] = observe(world, keep_images=False)
        return self._sightings[key]

    # ------------------------------------------------------------- attempts
    def draw(
        self, placement=None, noise: GraspNoise | None = None, rng=None
    ) -> tuple[tuple[float, float, float], ExecutionError]:
        """The perturbed starting state of one attempt: (placement as really put, error).

        Draws from ``rng`` in a fixed order (placement, then base and joints); without
        noise or generator it is the nominal placement and no error.
        """
        placement = self.placement if placement is None else tuple(float(v) for v in placement)
        real = perturbed_placement(placement, noise, rng)
        return real, draw_error(noise, rng)

    def attempt(
        self,
        obj,
        procedure: str,
        theta_deg: float,
        placement=None,
        noise: GraspNoise | None = None,
        rng=None,
        error: ExecutionError | None = None,
        world: World | None = None,
        sighting: Sighting | None = None,
    ) -> GraspOutcome:
        """Execute ``procedure`` from approach orientation ``theta_deg`` in physics.

        Args:
            obj: an ``ObjectSpec`` or a slug.
            procedure: a Table 5 procedure name.
            theta_deg: approach orientation (object frame, degrees).
            placement: ``(x, y, yaw_deg)`` where the object is meant to be put (default:
                the referee's). With ``noise`` and ``rng`` it really lies at a perturbed
                placement, and the base and arm carry drawn errors.
            noise, rng: execution noise and the generator of its draws.
            error: an already drawn error (then ``placement`` is taken as really put
                and nothing is drawn).
            world, sighting: the caller's compiled world holding ``obj`` and overhead
                vision's sighting of it at ``placement``, when it has them (default: the
                referee's own, compiled and observed once).

        The object is freshly placed at rest first and seen by overhead vision where it
        really lies. The outcome is memoised by the full starting state.
        """
        spec = self.resolve(obj)
        proc = get_procedure(procedure).name
        theta_deg = _angle(theta_deg)
        if error is None:
            placement, error = self.draw(placement, noise, rng)
        else:
            placement = self.placement if placement is None else tuple(map(float, placement))
        key = (spec, placement, proc, float(theta_deg) % 360.0, error)
        outcome = self._memo.get(key)
        if outcome is None:
            if sighting is None:
                sighting = self.sighting(spec, placement)
            world = self.world(spec) if world is None else world
            world.place_object(*placement)
            outcome = run_grasp(world, proc, float(theta_deg), sighting, error=error)
            self._memo[key] = outcome
            self.simulated += proc != NO_GRAB
        return outcome

    def replay(
        self,
        obj,
        procedure: str,
        theta_deg: float,
        on_frame,
        placement=None,
        error: ExecutionError | None = None,
        world: World | None = None,
        sighting: Sighting | None = None,
    ) -> GraspOutcome:
        """Simulate an attempt again, handing frames to ``on_frame(data)`` (a recording).

        ``placement`` (as really put) and ``error`` name the starting state of the
        attempt to replay (a perturbed one: the values :meth:`draw` gave); ``world`` and
        ``sighting`` as for :meth:`attempt`. Physics is
        deterministic, so the replay must end as the memoised attempt did; a mismatch is
        an error, not something to paper over.
        """
        spec = self.resolve(obj)
        proc = get_procedure(procedure).name
        theta_deg = _angle(theta_deg)
        placement = self.placement if placement is None else tuple(map(float, placement))
        error = ExecutionError() if error is None else error
        if sighting is None:
            sighting = self.sighting(spec, placement)
        world = self.world(spec) if world is None else world
        world.place_object(*placement)
        outcome = run_grasp(world, proc, float(theta_deg), sighting, on_frame=on_frame, error=error)
        key = (spec, placement, proc, float(theta_deg) % 360.0, error)
        memo = self._memo.setdefault(key, outcome)
        if (memo.success, memo.cause) != (outcome.success, outcome.cause):
            raise RuntimeError(
                f"replay of {proc} from {theta_deg} deg on {spec.slug} ended "
                f"{outcome.cause or 'in success'}, the recorded attempt "
                f"{memo.cause or 'in success'}: the simulation is not deterministic"
            )
        return outcome

    def outcomes(self, obj, placement=None) -> dict[float, dict[str, GraspOutcome]]:
        """Every grasp from every orientation: ``{theta: {procedure: outcome}}``."""
        return {
            theta: {p: self.attempt(obj, p, theta, placement) for p in GRASPS}
            for theta in self.orientations
        }

    def success_set(self, obj, placement=None) -> dict[float, list[str]]:
        """The procedures that succeed from each approach orientation."""
        return {
            theta: [p for p, o in by_proc.items() if o.success]
            for theta, by_proc in self.outcomes(obj, placement).items()
        }

    def verify_no_grab(self, obj, placement=None) -> bool:
        """No-Grab is correct exactly when no grasp succeeds from any orientation."""
        return not any(self.success_set(obj, placement).values())

    @staticmethod
    def duration(procedure: str) -> float:
        """Table 5's time (s) for executing ``procedure`` (No-Grab: 0)."""
        return get_procedure(procedure).seconds


def _angle(theta_deg: float) -> float:
    """An approach orientation (degrees) as a finite float; anything else is refused."""
    if isinstance(theta_deg, bool) or not isinstance(theta_deg, numbers.Real):
        raise InvalidArgumentError(
            "Referee", "theta_deg", f"must be a number of degrees, not {theta_deg!r}"
        )
    if not math.isfinite(theta_deg):
        raise InvalidArgumentError(
            "Referee", "theta_deg", f"must be a finite number of degrees, not {theta_deg!r}"
        )
    return theta_deg
