"""The wrist sonar as the procedures use it: pings from poses the arm really reaches.

:class:`ArmSonar` poses the robot for every ping (:meth:`Robot.sonar_poses`), draws the
arm's positioning error, casts the pings (:mod:`hero_sim.senses.sonar`) and remembers what
was commanded; :class:`PoseStats` counts the poses and any contact found in them.
"""

from __future__ import annotations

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


@dataclass
class Line:
    """The pings of one batch (:meth:`ArmSonar.cast`), by commanded pose.

    Attributes:
        commanded: (k, 3) the commanded sonar origins (m).
        taken: (k,) whether the robot could take each pose (else no ping).
        ranges: (k,) echo range (m); NaN where nothing was heard or no ping was taken.
        ok, depth: the pose answers (:meth:`Robot.sonar_poses`) for the pose counts.
        echoes: what the taken pings heard, in order (None when none was taken).
        index: (k,) each pose's row in ``echoes`` (-1 where not taken).
    """

    commanded: np.ndarray
    taken: np.ndarray
    ranges: np.ndarray
    ok: np.ndarray
    depth: np.ndarray
    echoes: sonar.Echoes | None
    index: np.ndarray

    def __len__(self) -> int:
        return len(self.taken)


class ArmSonar:
    """Pings from poses the arm really reaches; remembers what was commanded.

    A procedure casts its pings in batches (:meth:`cast`: every pose planned and taken,
    every ping cast together) and keeps those it used (:meth:`keep`): pings cast ahead of
    a sweep's end are not taken, nor counted.
    """

    def __init__(self, world, rng, noise: bool, beam: BeamModel):
        if noise and rng is None:
            raise ValueError("sensing with noise needs rng, a numpy.random.Generator")
        self.model, self.data = world.model, world.data
        self.robot = getattr(world, "robot", None)
        self.rng, self.noise, self.beam = rng, noise, beam
        self.kept: list[tuple[sonar.Echoes, np.ndarray, np.ndarray]] = []
        self.hold: np.ndarray | None = None  # the arm's error while it holds one place
        self.poses = PoseStats()
        # The object stands still while a procedure runs: the scene's bounding boxes
        # for the pose checks (after kinematics, as every pose runs them) hold for all of it.
        self.scene = None
        if self.robot is not None:
            import mujoco

            mujoco.mj_kinematics(self.model, self.data)
            self.scene = self.robot.clearance.scene_boxes(self.data)

    def hold_position(self) -> None:
        """From now on the arm stays put (sweeps turn the wrist): one positioning error."""
        if self.noise and self.rng is not None:
            self.hold = self.beam.position_jitter_in * INCH * self.rng.standard_normal(3)
        else:
            self.hold = np.zeros(3)

    def cast(self, origins, direction, heading: float | None = None, side=None) -> Line:
        """Pose the robot for a ping at each of ``origins`` beaming along ``direction``
        (one axis, or one per ping) and cast every ping it can take at once
        (:func:`sonar.cast_pings`). The arm's positioning errors are drawn first, one
        per pose (every scan step is a new arm position) unless the arm holds still
        (:meth:`hold_position`). A pose is impossible when it is out of the arm's reach
        or no base placement keeps the robot ``POSE_MARGIN_M`` clear of the object and
        the world: no ping there, and the procedure works without it."""
        origins = np.asarray(origins, dtype=float).reshape(-1, 3)
        k = len(origins)
        targets = origins
        if self.hold is not None:
            targets = origins + self.hold
        elif self.noise and self.rng is not None and self.beam.position_jitter_in > 0:
            scale = self.beam.position_jitter_in * INCH
            targets = origins + scale * self.rng.standard_normal(origins.shape)
        axes = rows(direction, k)
        if self.robot is None:  # a bare scene (tests): the sonar is wherever it is put
            ok = np.ones(k, dtype=bool)
            where, axis, depth = targets, axes, np.zeros(k)
        else:
            # Planned as commanded (the margin absorbs the arm's tracking error), then
            # taken with the error, from the same base placement; each pose taken is
            # checked by MuJoCo's collision pass (Robot.sonar_poses).
            moved = targets is not origins
            ok, where, axis, depth = self.robot.sonar_poses(
                origins, axes, heading, targets if moved else None, self.scene
            )
        taken = np.flatnonzero(ok)
        ranges = np.full(k, np.nan)
        index = np.full(k, -1)
        echoes = None
        if len(taken):
            echoes = sonar.cast_pings(
                self.model,
                self.data,
                where[taken],
                axis[taken],
                self.rng,
                self.noise,
                beam=self.beam,
                sides=side,
            )
            ranges[taken] = echoes.ranges
            index[taken] = np.arange(len(taken))
        return Line(origins, ok.copy(), ranges, ok, depth, echoes, index)

    def keep(self, line: Line, used=None) -> None:
        """Keep the pings of ``line`` that the procedure used (``used``: a mask or indices;
        None: all of them), and count their poses."""
        sel = np.arange(len(line)) if used is None else np.asarray(used)
        if sel.dtype == bool:
            sel = np.flatnonzero(sel)
        if self.robot is not None:
            self.poses.tally(line.ok[sel], line.depth[sel])
        sel = sel[line.taken[sel]]
        if len(sel) and line.echoes is not None:
            self.kept.append((line.echoes, line.index[sel], line.commanded[sel]))

    def pings(self) -> list[Ping]:
        """Every ping kept, in the order kept."""
        return [p for echoes, idx, _ in self.kept for p in echoes.pings(idx.tolist())]

    def commanded(self) -> np.ndarray:
        """(n, 3) the commanded origin of each ping kept, in the same order."""
        if not self.kept:
            return np.zeros((0, 3))
        return np.concatenate([c for _, _, c in self.kept])


def rows(v, k: int) -> np.ndarray:
    """``v`` as (k, 3) rows: one (3,) vector repeated, or (k, 3) as it is."""
    v = np.asarray(v, dtype=float)
    return v.reshape(k, 3) if v.size == 3 * k and v.ndim == 2 else np.repeat(v.reshape(1, 3), k, 0)


def columns(*cols) -> np.ndarray:
    """1-D arrays of one length (or scalars) as the columns of an (n, len(cols)) array:
    ``np.c_`` without its parsing, which costs more than a short line's arithmetic."""
    n = max(np.size(c) for c in cols)
    out = np.empty((n, len(cols)))
    for j, c in enumerate(cols):
        out[:, j] = c
    return out
