"""The wrist sonar as the procedures use it: pings from poses the arm really reaches.

:class:`ArmSonar` poses the robot for every ping (:meth:`Robot.sonar_poses`), draws the
arm's positioning error, casts the pings (:mod:`hero_sim.senses.sonar`) and remembers what
was commanded; :class:`PoseStats` counts the poses and any contact found in them.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hero_sim.senses import sonar
from hero_sim.senses.sonar import BeamModel, Ping
from hero_sim.units import INCH


@dataclass
class PoseStats:
    """The sonar poses of some procedures, and how close the robot came to contact.

    Attributes:
        checked: poses planned (each solved by the arm's IK and checked for clearance).
        refused: poses found impossible, so not taken (the scan was shortened there, or
            the feature reported unavailable).
        colliding: poses taken in which MuJoCo's own collision pass (``mj_collision``,
            independent of the planner's distance check) finds the robot in contact
            with the object or the world.
        max_penetration_m: the deepest such contact (m; 0 when none).
    """

    checked: int = 0
    refused: int = 0
    colliding: int = 0
    max_penetration_m: float = 0.0

    def verify(self, robot) -> None:
        depth = robot.contact_depth()
        if depth > 0.0:
            self.colliding += 1
            self.max_penetration_m = max(self.max_penetration_m, depth)

    def tally(self, ok: np.ndarray, depth: np.ndarray) -> None:
        """Count poses planned (``ok``: taken) and the collision depths of those taken."""
        self.checked += len(ok)
        self.refused += int(np.count_nonzero(~ok))
        self.colliding += int(np.count_nonzero(depth > 0.0))
        self.max_penetration_m = max(self.max_penetration_m, float(depth.max(initial=0.0)))

    def add(self, other: PoseStats) -> None:
        self.checked += other.checked
        self.refused += other.refused
        self.colliding += other.colliding
        self.max_penetration_m = max(self.max_penetration_m, other.max_penetration_m)

    def to_json(self) -> dict:
        """``{checked, refused, colliding, max_penetration_mm}``."""
        return {
            "checked": self.checked,
            "refused": self.refused,
            "colliding": self.colliding,
            "max_penetration_mm": round(1000.0 * self.max_penetration_m, 3),
        }


class ArmSonar:
    """Pings from poses the arm really reaches; remembers what was commanded."""

    def __init__(self, world, rng, noise: bool, beam: BeamModel):
        if noise and rng is None:
            raise ValueError("sensing with noise needs rng, a numpy.random.Generator")
        self.model, self.data = world.model, world.data
        self.robot = getattr(world, "robot", None)
        self.rng, self.noise, self.beam = rng, noise, beam
        self.pings: list[Ping] = []
        self.commanded: list[np.ndarray] = []
        self.hold: np.ndarray | None = None  # the arm's error while it holds one place
        self.poses = PoseStats()
        # The object stands still while a procedure runs: the scene's bounding boxes
        # for the pose checks (after kinematics, as every pose runs them) hold for all of it.
        self.scene = None
        if self.robot is not None:
            import mujoco

            mujoco.mj_kinematics(self.model, self.data)
            self.scene = self.robot.clearance.scene_boxes(self.data)

    def _jitter(self) -> np.ndarray:
        return self.beam.position_jitter_in * INCH * self.rng.standard_normal(3)

    def hold_position(self) -> None:
        """From now on the arm stays put (sweeps turn the wrist): one positioning error."""
        self.hold = self._jitter() if self.noise else np.zeros(3)

    def _pose(self, origin, target, direction, heading):
        """Pose the robot for a ping commanded at ``origin`` and taken at ``target``:
        the sonar's real (origin, direction), or None when the pose is impossible."""
        if self.robot is None:  # a bare scene (tests): the sonar is wherever it is put
            return target, np.asarray(direction, dtype=float)
        # The pose is planned as commanded (the margin absorbs the arm's tracking
        # error), then taken with the error, from the same base placement.
        pose = self.robot.pose_sonar(origin, direction, heading)
        self.poses.checked += 1
        if not pose.ok:
            self.poses.refused += 1
            return None
        if target is not origin:
            pose = self.robot.pose_sonar(target, direction, heading, check=False, reach=pose.reach)
        self.poses.verify(self.robot)
        return pose.origin, pose.direction

    def ping(self, origin, direction, heading: float | None = None, side=None) -> Ping | None:
        """One ping from the pose ``origin, direction``; None when the robot cannot take
        that pose (out of the arm's reach, or no base placement clear of the object and
        the world by ``POSE_MARGIN_M``): no ping, and the procedure works without it."""
        origin = np.asarray(origin, dtype=float)
        target = origin
        if self.hold is not None:
            target = origin + self.hold
        elif self.noise and self.beam.position_jitter_in > 0:
            target = origin + self._jitter()  # every scan step is a new arm position
        posed = self._pose(origin, target, direction, heading)
        if posed is None:
            return None
        p = sonar.ping(
            self.model,
            self.data,
            posed[0],
            posed[1],
            self.rng,
            self.noise,
            beam=self.beam,
            side=side,
        )
        self.pings.append(p)
        self.commanded.append(origin)
        return p

    def ping_line(self, origins, direction, heading: float | None = None, side=None) -> list:
        """:meth:`ping` for each of ``origins`` (a scan line, or a sweep's next angles:
        ``direction`` may be one axis per ping), the pings cast together
        (:func:`sonar.ping_many`); the line's positioning errors are drawn first.
        None where a pose is impossible. :meth:`discard` takes back pings never needed."""
        origins = np.asarray(origins, dtype=float).reshape(-1, 3)
        targets = origins
        if self.hold is not None:
            targets = origins + self.hold
        elif self.noise and self.beam.position_jitter_in > 0:
            scale = self.beam.position_jitter_in * INCH
            targets = origins + scale * self.rng.standard_normal(origins.shape)
        axes = rows(direction, len(origins))
        moved = targets is not origins  # the arm's error moves each pose from its command
        start = dataclasses.replace(self.poses)
        if self.robot is None:  # a bare scene (tests): the sonar is wherever it is put
            ok = np.ones(len(origins), dtype=bool)
            where, axis, depth = targets, axes, np.zeros(len(origins))
        else:
            # Planned as commanded (the margin absorbs the arm's tracking error), then
            # taken with the error, from the same base placement; each pose taken is
            # checked by MuJoCo's collision pass (Robot.sonar_poses, as _pose does).
            ok, where, axis, depth = self.robot.sonar_poses(
                origins, axes, heading, targets if moved else None, self.scene
            )
            self.poses.tally(ok, depth)
        taken = np.flatnonzero(ok)
        out: list[Ping | None] = [None] * len(origins)
        if len(taken):
            cast = sonar.ping_many(
                self.model,
                self.data,
                where[taken],
                axis[taken],
                self.rng,
                self.noise,
                beam=self.beam,
                sides=side,
            )
            for i, p in zip(taken, cast):
                out[i] = p
                self.pings.append(p)
                self.commanded.append(origins[i])
        self._line = (out, start, ok, depth)
        return out

    def discard(self, unused: Sequence[Ping | None]) -> None:
        """Take back the pings (and pose checks) of the last :meth:`ping_line` from the
        first of ``unused`` on: cast ahead of a sweep's end, never taken."""
        if not len(unused):
            return
        out, start, ok, depth = self._line
        first = len(out) - len(unused)
        if self.robot is not None:  # the pose checks of the pings kept
            start.tally(ok[:first], depth[:first])
        self.poses = start
        k = sum(p is not None for p in unused)
        if k:
            del self.pings[-k:], self.commanded[-k:]


def rows(v, k: int) -> np.ndarray:
    """``v`` as (k, 3) rows: one (3,) vector repeated, or (k, 3) as it is."""
    v = np.asarray(v, dtype=float)
    return v.reshape(k, 3) if v.size == 3 * k and v.ndim == 2 else np.repeat(v.reshape(1, 3), k, 0)
