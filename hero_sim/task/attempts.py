"""Grasp attempts on one presentation, and the No-Grab verdict.

An attempt moves the base to its approach position and executes the grasp in physics on
the state the attempt starts from (:meth:`RobotEnvironment.execute
<hero_sim.task.environment.RobotEnvironment.execute>`); the class saved after a success
is what the robot can know (:func:`hero_sim.task.classes.saved_label`).

No-Grab (``no_grab``): by default the robot pays for the verdict in attempts -- to
conclude No-Grab it executes every grasp class it has not yet tried on this presentation
(nearest approach first), and the verdict holds when all of them failed; should one
succeed, the object is in its hand and that class is what it learns. With
``no_grab = "teacher"`` a teacher tells it whether No-Grab is right (the referee's
verdict over all 20 grasps at the nominal placement), as the paper's outside agent.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol

import numpy as np

from cslearn.features import Feature
from cslearn.probe import Attempt
from hero_sim import events as ev
from hero_sim.grasping.noise import ExecutionError, draw_error
from hero_sim.task.classes import (
    APPROACHES,
    GRASP_DISTANCE_IN,
    GRASP_PROCEDURES,
    GRASP_SECONDS,
    NO_GRAB,
    grasp_label,
    parse_grasp_label,
    save_rule,
    saved_label,
)
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.knowledge import WorldState, state_json
from hero_sim.task.moving import Navigator
from hero_sim.units import in_to_m


def centre_mm(value: float | None) -> float | None:
    """A centring error (mm) as the grasp log writes it: to 0.01 mm, None kept."""
    return None if value is None else round(float(value), 2)


def _matching(features: Sequence[Feature], a: dict, b: dict) -> bool:
    """Two descriptions match: at least one feature both measured, and every such
    feature agrees within its expected error."""
    shared = a.keys() & b.keys()
    if not shared:
        return False
    by_name = {f.name: f for f in features}
    names = [n for n in shared if n in by_name and a[n] is not None and b[n] is not None]
    return bool(names) and all(by_name[n].same(a[n], b[n]) for n in names)


def matching_evidence(
    features: Sequence[Feature],
    values: dict,
    procedure: str,
    successes: Sequence[tuple[dict, str, int, str]],
) -> tuple[set[int], list[str]]:
    """What the robot's earlier successes on descriptions matching ``values`` tell of
    ``procedure``: the approaches it ran from in them, and the classes every one of them
    was saved as (one per success).

    A success counts for the approach it ran from, also when it was saved as ``*``: a
    ``*`` from a round footprint counting for all four approaches would hand ``*`` to
    every later match, a lying can that shares one value with an upright can included,
    where other approaches fail.
    """
    approaches: set[int] = set()
    carried = []
    for seen, p, t, kept in successes:
        if _matching(features, values, seen):
            carried.append(kept)
            if p == procedure:
                approaches.add(t)
    return approaches, carried


class Presentation(Protocol):
    """What the attempts read of the presentation they belong to (a
    :class:`~hero_sim.task.probe.RobotProbe`)."""

    env: RobotEnvironment
    nav: Navigator
    name: str
    state: WorldState
    values: dict
    lost: bool
    round_seen: bool
    stream: tuple[int, ...] | None

    def relocate(self, state: WorldState) -> None: ...


class Attempts:
    """The grasp attempts on one presentation of an object (see the module doc).

    Args:
        probe: the presentation whose attempts these are.
    """

    def __init__(self, probe: Presentation):
        self.probe = probe
        self.env = probe.env
        self.log: list[dict] = []
        self.attempts_made = 0
        self.grasps_executed = 0
        self.tried: set[tuple[str, int]] = set()
        self.holding: tuple[str, int, str] | None = None  # picked up while verifying No-Grab
        self.works: frozenset[str] = frozenset()  # other classes seen to work (save_rule)

    def attempt(self, label: str) -> Attempt:
        """Execute class ``label`` (the Probe protocol's ``attempt``)."""
        procedure, theta = parse_grasp_label(label)
        self.attempts_made += 1
        if self.env.observer is not None:
            self.env.observer(
                ev.Predicted(
                    sim_time=self.env.clock, label=label, attempt_number=self.attempts_made
                )
            )
        if self.probe.lost:
            cause = "not executed: overhead vision no longer sees the object"
            self._verdict(label, False, cause)
            return Attempt(label=label, success=False, cost=0.0, cause=cause)
        if procedure == NO_GRAB:
            return self._no_grab(label)
        if self.holding is not None:
            return self._while_holding(label, procedure, theta)
        if theta is None:  # "don't care": approach from the orientation nearest to reach
            theta = self.probe.nav.nearest(APPROACHES, GRASP_DISTANCE_IN)
        ok, cause, seconds, saved = self._grasp(procedure, theta, label)
        works = self.works if ok else frozenset()
        return Attempt(label=saved, success=ok, cost=seconds, cause=cause, works=works)

    def _grasp(
        self, procedure: str, theta: int, label: str, verifying: bool = False
    ) -> tuple[bool, str, float, str]:
        """Move to the approach position, execute the grasp on the current state, log it.

        Returns ``(success, cause, seconds charged, class to save)``.
        """
        env, probe = self.env, self.probe
        charge = env.grasp_costs != "ignore"
        target = probe.nav.stand(in_to_m(GRASP_DISTANCE_IN), theta)
        move = 0.0
        if charge:
            move = probe.nav.move(target, f"{GRASP_DISTANCE_IN}in,{theta}deg (grasp)", probe.state)
        before = probe.state
        done = env.execute(before, procedure, theta, self._next_error())
        rec = done.record
        self.tried.add((procedure, theta))
        env.emit_frames(done.frames)
        seconds = (GRASP_SECONDS[procedure] + move) if charge else 0.0
        if charge:
            env.clock += GRASP_SECONDS[procedure]
        saved = self.saved_class(procedure, theta) if rec.success else label
        entry: dict[str, Any] = {
            "label": label,
            "approach": theta,
            "success": rec.success,
            "cause": rec.cause,
            "seconds": seconds,
            "saved_as": saved,
            # Where the fingers closed: the gripper's centre line off the object's (mm).
            "centre_error_mm": centre_mm(rec.centre_error_mm),
        }
        if verifying:
            entry["verifying"] = NO_GRAB
        v = env.variation
        if not v.fixed_placement or v.execution_noise or v.failure_effects != "reset":
            entry["start"] = state_json(before)
        if done.after is not None:
            entry["left_at"] = state_json(done.after)
            if not done.settled:
                entry["left_at"]["still_moving"] = True
            probe.relocate(done.after)
            if probe.lost:
                entry["left_at"]["lost"] = True
        self.log.append(entry)
        if env.observer is not None:
            env.observer(
                ev.GraspAttempted(
                    env.clock,
                    label,
                    rec.success,
                    rec.cause,
                    seconds,
                    centre_error_mm=centre_mm(rec.centre_error_mm),
                )
            )
        return rec.success, rec.cause, seconds, saved

    def _next_error(self) -> ExecutionError:
        """The next attempt's execution error, drawn from its own stream."""
        noise = self.env.variation.grasp_noise
        k = self.grasps_executed
        self.grasps_executed += 1
        stream = self.probe.stream
        if noise is None or stream is None:
            return ExecutionError()
        rng = np.random.default_rng([stream[0], 9, *stream[1:], k])
        return draw_error(noise, rng)

    def saved_class(self, procedure: str, theta: int) -> str:
        """The class the robot saves after ``procedure`` from ``theta`` succeeded, by
        :func:`~hero_sim.task.classes.save_rule` from what it knows (its own successes on
        matching descriptions), with the other classes seen to work in :attr:`works`;
        the success is remembered as evidence."""
        env, values = self.env, self.probe.values
        approaches, carried = matching_evidence(env.features, values, procedure, env.successes)
        default = saved_label(procedure, theta, approaches, self.probe.round_seen)
        failed = self.tried - {(procedure, theta)}
        round_seen = self.probe.round_seen
        saved, self.works = save_rule(procedure, theta, default, carried, failed, round_seen)
        env.successes.append((dict(values), procedure, theta, saved))  # the approach it ran from
        return saved

    def _no_grab(self, label: str) -> Attempt:
        """Verify No-Grab: a teacher's verdict, or the robot's own attempts."""
        if self.env.variation.no_grab == "teacher" or self.holding is not None:
            if self.holding is not None:
                ok, cause = False, f"{self.holding[2]} picked it up"
            else:
                ok = self.env.teacher_no_grab(self.probe.name)
                cause = "" if ok else "the teacher says a grasp can pick this object up"
            self._verdict(label, ok, cause)
            return Attempt(label=NO_GRAB, success=ok, cost=0.0, cause=cause)
        # Paid for in attempts: every grasp class not yet tried here, nearest approach first.
        total = 0.0
        while True:
            left = [
                (p, t) for t in APPROACHES for p in GRASP_PROCEDURES if (p, t) not in self.tried
            ]
            if not left:
                break
            theta = self.probe.nav.nearest(sorted({t for _, t in left}), GRASP_DISTANCE_IN)
            for p in GRASP_PROCEDURES:
                if (p, theta) in self.tried:
                    continue
                ok, _, seconds, saved = self._grasp(p, theta, grasp_label(p, theta), True)
                total += seconds
                if self.probe.lost:
                    cause = "overhead vision lost the object while verifying No-Grab"
                    self._verdict(label, False, cause)
                    return Attempt(label=NO_GRAB, success=False, cost=total, cause=cause)
                if ok:
                    self.holding = (p, theta, saved)
                    cause = f"{saved} picked it up"
                    self._verdict(label, False, cause)
                    return Attempt(label=NO_GRAB, success=False, cost=total, cause=cause)
        self._verdict(label, True, "", verified="attempts")
        return Attempt(label=NO_GRAB, success=True, cost=total, cause="")

    def _verdict(self, label: str, ok: bool, cause: str, **extra: Any) -> None:
        """A verdict that executed nothing: logged and announced at no cost."""
        self.log.append({"label": label, "success": ok, "cause": cause, "seconds": 0.0, **extra})
        if self.env.observer is not None:
            self.env.observer(ev.GraspAttempted(self.env.clock, label, ok, cause, 0.0))

    def _while_holding(self, label: str, procedure: str, theta: int | None) -> Attempt:
        """The object is already in the hand (a grasp picked it up while verifying a
        No-Grab prediction): the class that did it succeeds at no further cost; no other
        is executed."""
        assert self.holding is not None
        p, t, saved = self.holding
        ok = label == saved or (procedure == p and theta in (None, t))
        cause = "" if ok else f"not executed: {saved} already picked the object up"
        self.log.append(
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
