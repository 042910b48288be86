"""The seven sensing procedures of Table 4, each a real motion of the wrist sonar.

A procedure instance runs at a sensing position ``(d, theta)``: the sonar stands on the
ray from the object centre at object-frame angle ``theta``, ``d`` inches beyond the
silhouette's near face as overhead vision saw it, facing the object. Every ping is cast
from where :meth:`Robot.pose_sonar` really put the site; features are computed from the
pose the robot *commanded* (what it believes), so the arm's positioning jitter is a real
measurement error. Nothing here reads catalog dimensions: the only inputs are the
sighting (centre, axis, near faces) and the pings.

How each procedure derives its features (heights above the floor, in inches):

* ``H-Sweep-1`` / ``H-Sweep-5`` -> ``Width-Degree-1`` / ``-5``: the sonar, 1 in above the
  floor with its beam level, turns in 1 deg (5 deg) steps out from the direction of the
  object centre to each side until ``GAP_DEG`` (3 deg, at least 2 pings) of pings in a
  row hear no object. The arm holds still during a sweep (one positioning error per
  sweep); each ping is still posed through ``pose_sonar``. A ping "hears the object"
  when its echo is nearer than the range gate (the far side of the silhouette plus
  2 in). Object pings less than ``GAP_DEG`` apart form one run (a lost ping does not
  split the object); the feature is the extent of the run through the start,
  ``(last - first) + step``: the object's angular width plus the beam's systematic
  widening (:data:`SWEEP_WIDENING_DEG`, two half-angles).
* ``V-Sweep-1`` / ``-5`` -> ``Height-Degree-1`` / ``-5``: from the same spot, the beam
  tilts up from level in 1 deg (5 deg) steps until ``GAP_DEG`` without the object; the
  feature is the elevation extent of the object pings (the range gate is divided by the
  cosine of the tilt).
* ``S-Sweep-1`` -> ``Depth-Degree-1``: the sonar is raised to 18 in (above every catalog
  object by more than the minimum range) at the 6 in position and tilts from straight
  down toward the object in 1 deg steps, up to 10 deg below level (no early stop). A
  ping hears the object when its echo is nearer than the floor could be along the
  steepest ray of a beam 3 sigma wider than nominal, with 0.5 in to spare. The feature
  is the extent of the longest run of such pings: how deep the object reaches away
  from the sensor, as an angle.
* ``H-Scan-0.3`` -> ``Width``, ``Front-Hole?``: the sonar, beam level toward the object,
  steps sideways across the silhouette (plus 1.5 in each side) in 0.3 in steps -- each
  step a new arm position -- in rows 1 in apart from 1 in above the floor until a row
  hears nothing. In each row the object spans from the first to the last run of at
  least two echoing pings (a lone echo past an edge is a beam that jittered wide). A
  row's width is that span ``(last - first) + 0.3`` less the beam's footprint
  ``2 r sin(half-angle)`` at the edge pings' range ``r``; ``Width`` is the widest row (a
  tapered cup is widest at its rim). ``Front-Hole?``: some row below the top row has at
  least two pings whose echo is more than ``HOLE_DEPTH_IN`` (1 in) deeper than nearer
  echoes on *both* sides in that row -- the beam went into an opening framed by walls.
  (The top row is no evidence: a beam just over an open cup's near rim sees its far
  inside wall.)
* ``D-Scan-0.3`` -> ``Height``, ``Depth``, ``Top-Hole?``: a survey pass with the beam
  pointing down from 24 in, in 1 in steps along the line through the centre at
  ``theta``, finds the top (a cup's rim hides its inside from that high); the scan pass
  then steps in 0.3 in along that line and along parallel lines 1 in apart (out to each
  side until a line sees nothing), 6 in above the surveyed top, from 2 in before the
  near face to 2 in past the far face. ``Height`` is the highest echo (sonar height
  minus range); ``Depth`` the widest line's span of pings echoing from more than 0.3 in
  above the floor, less the beam footprint as for ``Width``; ``Top-Hole?`` the dip test
  of ``Front-Hole?`` on a line at least 1 in inside the silhouette's sides (a line just
  past a lying cup's rim looks over the thin rim into its mouth).

Costs are Table 4's durations; moving to the position is priced by
:mod:`hero_sim.robot.motion`.
"""

from __future__ import annotations

import dataclasses
import math
import re
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from cslearn.errors import UnknownNameError
from cslearn.features import Feature, Kind, Value
from hero_sim.robot import motion
from hero_sim.senses import sonar
from hero_sim.senses.sonar import BEAM, BeamModel, Ping
from hero_sim.senses.vision import observe
from hero_sim.units import INCH, in_to_m

#: Sensing distances (in) and orientations (deg, object frame) of section 3.1.
DISTANCES: tuple[int, ...] = (6, 16, 24)
ORIENTATIONS: tuple[int, ...] = (0, 90, 180, 270)
#: The 12 sensing positions, (distance_in, theta_deg).
POSITIONS: tuple[tuple[int, int], ...] = tuple((d, t) for t in ORIENTATIONS for d in DISTANCES)

# Motion parameters of the procedures (inches, degrees).
SWEEP_HEIGHT_IN = 1.0  # H-sweeps: every catalog object stands at least 2 in tall
# V-sweeps: the lowest height from which the wrist tilts the beam up to MAX_SWEEP_DEG
# with the hand POSE_MARGIN_M clear of the floor (at 1 in it hit the floor past 3 deg;
# tests/hero_sim/robot/test_kinematics.py checks it); the sweep turns down from level
# too, to the object's foot.
V_SWEEP_HEIGHT_IN = 4.0
S_SWEEP_HEIGHT_IN = 18.0  # above the tallest catalog object (12 in) by the 6 in standoff
S_SWEEP_LAST_DEG = -10.0  # the S-sweep stops this far below horizontal
GAP_DEG = 3.0  # a sweep side ends after this many degrees of pings without the object
MAX_SWEEP_PINGS = 200  # a sweep side without early stop is cast at once
MAX_SWEEP_DEG = 85.0  # and never turns further than this from its start
GATE_MARGIN_IN = 2.0  # range gate beyond the far side of the silhouette
SCAN_STEP_IN = 0.3
SCAN_MARGIN_IN = 1.5  # H-Scan: beyond the silhouette's sides
ROW_START_IN = 1.0
ROW_STEP_IN = 1.0
MAX_ROWS = 40  # rows 1 in apart: up to 40 in, above anything the arm can sense
SURVEY_HEIGHT_IN = 24.0  # D-Scan survey height for objects at least 12 in lower
SURVEY_CLEARANCE_IN = 12.0  # taller ones: the survey is the first look, from up high
SURVEY_STEP_IN = 1.0
SCAN_STANDOFF_IN = 6.0  # D-Scan pass height above the surveyed top
D_SCAN_MARGIN_IN = 2.0  # D-Scan: beyond the near and far faces
FLOOR_GATE_IN = 0.3  # D-Scan: an echo this high above the floor is the object
HOLE_DEPTH_IN = 1.0  # a dip this much deeper than both sides is an opening
HOLE_MIN_PINGS = 2

#: The sweeps' systematic widening: an edge is heard as soon as the beam's rim touches
#: it, so a sweep reads the object's angular width plus two half-angles. Measured on
#: the catalog's cans and boxes at 6, 16 and 24 in: +10.5 to +12.9 deg (1 deg sweeps,
#: tests/test_procedures.py checks 16 in to +-2 deg). Upright cups read less, because a
#: sweep 1 in above the floor sees their narrow base, not their rim.
SWEEP_WIDENING_DEG = 2 * BEAM.half_angle_deg


@dataclass(frozen=True)
class Procedure:
    """One row of Table 4.

    Attributes:
        name: ASCII name used in groups (``H-Sweep-1``); ``label`` is the paper's.
        seconds: the procedure's duration (Table 4 "Speed"), its base cost.
        error: expected error of its numeric features (deg or in).
        features: the features it reveals (paper names without the degree sign).
        min_in, max_in: the distances it can run at.
    """

    name: str
    label: str
    seconds: float
    error: float
    features: tuple[str, ...]
    min_in: float
    max_in: float

    @property
    def at_6_only(self) -> bool:
        return self.max_in == self.min_in


PROCEDURES: dict[str, Procedure] = {
    p.name: p
    for p in (
        Procedure("H-Sweep-1", "H-Sweep-1°", 100.0, 3.0, ("Width-Degree-1",), 6, 127),
        Procedure("H-Sweep-5", "H-Sweep-5°", 45.0, 5.0, ("Width-Degree-5",), 6, 127),
        Procedure("V-Sweep-1", "V-Sweep-1°", 76.0, 3.0, ("Height-Degree-1",), 6, 127),
        Procedure("V-Sweep-5", "V-Sweep-5°", 42.0, 5.0, ("Height-Degree-5",), 6, 127),
        Procedure("S-Sweep-1", "S-Sweep-1°", 70.0, 3.0, ("Depth-Degree-1",), 6, 6),
        Procedure("H-Scan-0.3", "H-Scan-0.3", 105.0, 0.5, ("Width", "Front-Hole?"), 6, 6),
        Procedure("D-Scan-0.3", "D-Scan-0.3", 84.0, 0.5, ("Height", "Depth", "Top-Hole?"), 6, 6),
    )
}

#: Value ranges used to normalise numeric differences (Feature.low/high).
_RANGES: dict[str, tuple[float, float]] = {
    "Width-Degree": (0.0, 120.0),
    "Height-Degree": (0.0, 90.0),
    "Depth-Degree": (0.0, 90.0),
    "Width": (0.0, 14.0),
    "Height": (0.0, 14.0),
    "Depth": (0.0, 14.0),
}


def position_label(distance_in: float, theta_deg: float) -> str:
    """``"16in,90deg"``: the position suffix of feature and group names."""
    return f"{_num(distance_in)}in,{_num(theta_deg % 360)}deg"


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def feature_name(feature: str, distance_in: float, theta_deg: float) -> str:
    """``Top-Hole?@6in,90deg``."""
    return f"{feature}@{position_label(distance_in, theta_deg)}"


def group_name(procedure: str, distance_in: float, theta_deg: float) -> str:
    """``D-Scan-0.3@6in,90deg``: the procedure instance that reveals a feature."""
    return f"{procedure}@{position_label(distance_in, theta_deg)}"


def _procedures_at(distance_in: float) -> list[Procedure]:
    return [p for p in PROCEDURES.values() if p.min_in <= distance_in <= p.max_in]


def position_features(positions: Iterable[tuple[float, float]] = POSITIONS) -> list[Feature]:
    """The position-dependent features (72 for the 12 standard positions).

    Each feature's cost is its procedure's duration and its group the procedure instance
    at that position, so one D-Scan reveals Height, Depth and Top-Hole? together.
    """
    out = []
    for d, t in positions:
        for proc in _procedures_at(d):
            for f in proc.features:
                base = f.rsplit("-", 1)[0] if "Degree" in f else f
                if f.endswith("?"):
                    kind, err, lo, hi = Kind.BOOLEAN, 0.0, 0.0, 1.0
                else:
                    kind, err = Kind.NUMERIC, proc.error
                    lo, hi = _RANGES[base]
                out.append(
                    Feature(
                        feature_name(f, d, t),
                        kind,
                        proc.seconds,
                        group_name(proc.name, d, t),
                        err,
                        lo,
                        hi,
                    )
                )
    return out


_GROUP = re.compile(r"^(?P<p>[A-Za-z\-0-9.°]+)@(?P<d>[0-9.]+)in,(?P<t>[0-9.]+)deg$")
_NAME = re.compile(r"^(?P<f>[A-Za-z?\-0-9.]+)@(?P<d>[0-9.]+)in,(?P<t>[0-9.]+)deg$")


def parse_feature(name: str) -> tuple[str, Procedure, float, float]:
    """Split ``Width-Degree-1@24in,180deg`` into (feature, procedure, d, theta).

    Raises:
        UnknownNameError: not a position-dependent feature of Table 4.
    """
    m = _NAME.match(name)
    valid = [f for p in PROCEDURES.values() for f in p.features]
    if not m:
        raise UnknownNameError("feature", name, [f + "@<d>in,<theta>deg" for f in valid])
    feat, d, t = m["f"], float(m["d"]), float(m["t"])
    for proc in PROCEDURES.values():
        if feat in proc.features:
            if not proc.min_in <= d <= proc.max_in:
                raise UnknownNameError(
                    f"distance for {proc.name} ({proc.min_in:g}-{proc.max_in:g} in)",
                    f"{d:g}in",
                    [f"{proc.min_in:g}in"],
                )
            return feat, proc, d, t
    raise UnknownNameError("feature", feat, valid)


# ------------------------------------------------------------------------ running


@dataclass
class ProcedureResult:
    """One procedure instance: its feature values and everything it cast.

    Attributes:
        procedure: the Table 4 procedure.
        distance_in, theta_deg: the sensing position.
        values: feature name (with position) -> value.
        seconds: the cost of the procedure (its Table 4 duration).
        pings: every ping in order (for sonar maps and recording).
        commanded: (n, 3) commanded sonar origins (m), the robot's belief, per ping.
    """

    procedure: Procedure
    distance_in: float
    theta_deg: float
    values: dict[str, Value]
    seconds: float
    pings: list[Ping] = field(default_factory=list, repr=False)
    commanded: np.ndarray | None = field(default=None, repr=False)
    poses: PoseStats = field(default_factory=lambda: PoseStats(), repr=False)

    @property
    def group(self) -> str:
        return group_name(self.procedure.name, self.distance_in, self.theta_deg)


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


class _Sonar:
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
        axes = _rows(direction, len(origins))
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


def _rows(v, k: int) -> np.ndarray:
    """``v`` as (k, 3) rows: one (3,) vector repeated, or (k, 3) as it is."""
    v = np.asarray(v, dtype=float)
    return v.reshape(k, 3) if v.size == 3 * k and v.ndim == 2 else np.repeat(v.reshape(1, 3), k, 0)


def _merged_runs(on: Sequence[bool], max_gap: int) -> list[tuple[int, int]]:
    """(first, last) index of each run of ``on``, runs closer than ``max_gap`` merged."""
    runs: list[list[int]] = []
    for i, v in enumerate(on):
        if not v:
            continue
        if runs and i - runs[-1][1] <= max_gap:
            runs[-1][1] = i
        else:
            runs.append([i, i])
    return [(r[0], r[1]) for r in runs]


def _sweep(
    s: _Sonar,
    make_dir: Callable[[float], np.ndarray],
    origin,
    sides: Sequence[Sequence[float]],
    is_object: Callable[[Ping, float], bool],
    step: float,
    heading=None,
    early_stop: bool = True,
) -> float | None:
    """Run a sweep and return the angular extent of the object's echoes.

    Each side of the sweep is a list of angles going outward from the start. Pings whose
    echoes are the object's form runs; runs less than ``GAP_DEG`` apart are one (a lost
    ping inside the object does not split it). With ``early_stop`` a side ends once a run
    has been followed by ``GAP_DEG`` without the object, and the run through (or nearest
    to) the start is the object; otherwise the whole side is swept and the longest run
    is the object.

    A side ends early at a pose the robot cannot take. When it ends there while the
    object was still heard within ``GAP_DEG`` (its edge was not found), or the first pose
    is impossible, the extent cannot be measured here: None.
    """
    s.hold_position()
    gap = max(2, int(math.ceil(GAP_DEG / step)))
    angles: list[float] = []
    on: list[bool] = []
    # Pings are cast a chunk of angles at a time; those past a side's end are discarded.
    chunk = 3 * gap + 1 if early_stop else MAX_SWEEP_PINGS
    for side in sides:
        seen, off, done = False, 0, False
        mark = len(on)
        for c0 in range(0, len(side), chunk):
            part = side[c0 : c0 + chunk]
            origins = _rows(origin, len(part))
            pings = s.ping_line(origins, np.array([make_dir(a) for a in part]), heading)
            for i, (a, p) in enumerate(zip(part, pings)):
                if p is None:
                    s.discard(pings[i + 1 :])
                    if len(on) == mark or any(on[max(mark, len(on) - gap) :]):
                        s.hold = None
                        return None
                    done = True
                    break
                v = is_object(p, a)
                angles.append(float(a))
                on.append(v)
                if v:
                    seen, off = True, 0
                elif seen and early_stop:
                    off += 1
                    if off >= gap:
                        s.discard(pings[i + 1 :])
                        done = True
                        break
            if done:
                break
    s.hold = None
    order = np.argsort(angles, kind="stable")
    ang = np.asarray(angles)[order]
    flags = np.asarray(on)[order]
    runs = _merged_runs(flags, gap)
    if not runs:
        return 0.0
    if early_stop:
        start = float(np.argmin(np.abs(ang)))
        first, last = min(
            runs,
            key=lambda r: 0 if r[0] <= start <= r[1] else min(abs(r[0] - start), abs(r[1] - start)),
        )
    else:
        first, last = max(runs, key=lambda r: (ang[r[1]] - ang[r[0]], -r[0]))
    return float(ang[last] - ang[first] + step)


def _main_extent(on: np.ndarray, min_run: int = 2) -> tuple[int, int] | None:
    """First and last index of the object in a scan line: from the first run of at least
    ``min_run`` echoing pings to the last one (what lies between, holes included, is the
    object). A lone echo beyond the ends -- a beam that jittered wide -- is not."""
    runs = [r for r in _merged_runs(on, 1) if r[1] - r[0] + 1 >= min_run]
    if not runs:
        return None
    return runs[0][0], runs[-1][1]


def _geometry(sighting, distance_in: float, theta_deg: float):
    """Sonar spot (x, y), unit vector from the object toward it, gate (m)."""
    u = sighting.direction(theta_deg)
    spot = sighting.world_point(theta_deg, in_to_m(distance_in))
    far = sighting.near_face(theta_deg + 180.0)
    gate = in_to_m(distance_in) + sighting.near_face(theta_deg) + far + in_to_m(GATE_MARGIN_IN)
    return spot, u, gate


def _steps(limit: float, step: float) -> np.ndarray:
    return np.arange(0.0, limit + 1e-9, step)


def _h_sweep(s: _Sonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = _geometry(sighting, d, theta)
    origin = np.array([spot[0], spot[1], in_to_m(SWEEP_HEIGHT_IN)])
    yaw0 = math.atan2(-u[1], -u[0])

    def make_dir(a):
        y = yaw0 + math.radians(a)
        return np.array([math.cos(y), math.sin(y), 0.0])

    angles = _steps(MAX_SWEEP_DEG, step)
    return _sweep(
        s,
        make_dir,
        origin,
        [angles, -angles[1:]],
        lambda p, a: p.range is not None and p.range < gate,
        step,
    )


def _v_sweep(s: _Sonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = _geometry(sighting, d, theta)
    h = in_to_m(V_SWEEP_HEIGHT_IN)
    origin = np.array([spot[0], spot[1], h])
    # Below level the floor echoes: as for the S-Sweep, a ping hears the object only
    # when nearer than the floor along the steepest ray of a beam 3 sigma wide.
    edge = math.radians(s.beam.half_angle_deg + 3 * s.beam.edge_jitter_deg)
    margin = in_to_m(0.5)

    def make_dir(a):
        e = math.radians(a)
        return np.array([-u[0] * math.cos(e), -u[1] * math.cos(e), math.sin(e)])

    def is_object(p, a):
        e = math.radians(a)
        if p.range is None or p.range >= gate / max(0.1, math.cos(e)):
            return False
        steepest = edge - e  # depression of the beam's lowest ray
        return steepest <= 0 or p.range < h / math.sin(min(math.pi / 2, steepest)) - margin

    angles = _steps(MAX_SWEEP_DEG, step)
    return _sweep(s, make_dir, origin, [angles, -angles[1:]], is_object, step)


def _s_sweep(s: _Sonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = _geometry(sighting, d, theta)
    # Above the object by the standoff at least: a first look finds its top.
    top = _first_look(s, sighting, theta)
    if top is None:
        return None
    h = max(in_to_m(S_SWEEP_HEIGHT_IN), top + in_to_m(SCAN_STANDOFF_IN))
    origin = np.array([spot[0], spot[1], h])
    heading = math.atan2(-u[1], -u[0])
    # The robot's worst case for the floor: the steepest ray of a beam 3 sigma wide,
    # and 0.5 in to spare for range noise.
    edge = math.radians(s.beam.half_angle_deg + 3 * s.beam.edge_jitter_deg)
    margin = in_to_m(0.5)

    def make_dir(a):  # a: degrees from straight down toward the object
        e = math.radians(a)
        return np.array([-u[0] * math.sin(e), -u[1] * math.sin(e), -math.cos(e)])

    def is_object(p, a):
        if p.range is None:
            return False
        dip = math.pi / 2 - math.radians(a)  # depression of the axis below horizontal
        floor = h / math.sin(min(math.pi / 2, dip + edge))
        return p.range < floor - margin

    angles = _steps(90.0 + S_SWEEP_LAST_DEG, step)
    return _sweep(s, make_dir, origin, [angles], is_object, step, heading, early_stop=False)


def _ceiling(s: _Sonar) -> float:
    """The highest the sonar can look down from (m): the arm's reach at its preferred
    wrist distance (a bare scene without a robot: 36 in)."""
    if s.robot is None:
        return in_to_m(36.0)
    return s.robot.sonar_ceiling(s.robot.preferred_reach)


def _survey(s: _Sonar, sighting, theta: float, z: float) -> float | None:
    """The highest echo (m above the floor) of pings straight down from height ``z``,
    1 in apart along the line through the centre at ``theta`` (1 in past each face);
    None when no pose of the line could be taken."""
    u = sighting.direction(theta)
    c = np.asarray(sighting.center)
    heading = math.atan2(-u[1], -u[0])
    side = np.array([u[0], u[1], 0.0])
    near, far = sighting.near_face(theta), sighting.near_face(theta + 180.0)
    top, taken = 0.0, 0
    step = in_to_m(SURVEY_STEP_IN)
    a = np.arange(near + in_to_m(1.0), -(far + in_to_m(1.0)) - 1e-9, -step)
    for p in s.ping_line(
        np.c_[c[0] + a * u[0], c[1] + a * u[1], np.full(len(a), z)], _DOWN, heading, side
    ):
        if p is None:
            continue
        taken += 1
        if p.range is not None:
            top = max(top, z - p.range)
    return top if taken else None


def _first_look(s: _Sonar, sighting, theta: float) -> float | None:
    """The object's top (m) as a survey from as high as the arm lifts the sonar sees it
    (the envelope's first look: nothing assumes how tall the object is)."""
    return _survey(s, sighting, theta, _ceiling(s))


_DOWN = np.array([0.0, 0.0, -1.0])


def _dips(ranges: Sequence[float | None]) -> int:
    """Pings whose echo is deeper than nearer echoes on both sides by HOLE_DEPTH_IN."""
    r = np.array([np.nan if x is None else x for x in ranges], dtype=float)
    if len(r) < 3:
        return 0
    big = np.where(np.isnan(r), np.inf, r)
    left = np.minimum.accumulate(big)
    right = np.minimum.accumulate(big[::-1])[::-1]
    depth = in_to_m(HOLE_DEPTH_IN)
    nearer_both = np.maximum(np.r_[np.inf, left[:-1]], np.r_[right[1:], np.inf])
    return int(np.sum(~np.isnan(r) & (r - nearer_both > depth)))


def _edge_corrected_extent(pos: np.ndarray, ranges: np.ndarray, beam: BeamModel) -> float:
    """Extent (m) between the first and last object ping, plus one step (each edge lies
    somewhere between an echoing ping and the silent one before it), less the beam's
    footprint ``2 r sin(half-angle)`` at the edge pings' mean range ``r``."""
    r_edge = 0.5 * (ranges[0] + ranges[-1])
    footprint = 2.0 * r_edge * math.sin(math.radians(beam.half_angle_deg))
    return max(0.0, float(pos[-1] - pos[0]) + in_to_m(SCAN_STEP_IN) - footprint)


def _bracketed(missing: Sequence[bool], i0: int, i1: int) -> bool:
    """Whether a line's object extent ``i0..i1`` has a ping taken just outside each end
    (or ends at the line's end): then its edges were found, not cut off by a pose the
    robot could not take."""
    n = len(missing)
    return (i0 == 0 or not missing[i0 - 1]) and (i1 == n - 1 or not missing[i1 + 1])


def _h_scan(s: _Sonar, sighting, d: float, theta: float) -> tuple[float | None, bool | None]:
    spot, u, gate = _geometry(sighting, d, theta)
    lateral = np.array([-u[1], u[0]])
    half = max(sighting.near_face(theta + 90.0), sighting.near_face(theta - 90.0)) + in_to_m(
        SCAN_MARGIN_IN
    )
    offsets = np.arange(-half, half + 1e-9, in_to_m(SCAN_STEP_IN))
    direction = np.array([-u[0], -u[1], 0.0])
    width = 0.0
    row_dips: list[int] = []
    cut = False  # a row lost an edge, or the rows stopped, at poses the robot cannot take
    for row in range(MAX_ROWS):
        z = in_to_m(ROW_START_IN + row * ROW_STEP_IN)
        line = np.c_[spot[0] + offsets * lateral[0], spot[1] + offsets * lateral[1]]
        pings = s.ping_line(np.c_[line, np.full(len(offsets), z)], direction)
        missing = [p is None for p in pings]
        ranges = [
            p.range if p is not None and p.range is not None and p.range < gate else None
            for p in pings
        ]
        ext = _main_extent(np.array([r is not None for r in ranges]))
        if ext is None:
            cut = cut or any(missing)
            break
        i0, i1 = ext
        if _bracketed(missing, i0, i1):
            rr = np.array([ranges[i0], ranges[i1]])
            width = max(width, _edge_corrected_extent(offsets[[i0, i1]], rr, s.beam))
        else:
            cut = True
        row_dips.append(_dips(ranges[i0 : i1 + 1]))
    # The top row that still echoes is not evidence of an opening: a beam just over an
    # open cup's near rim looks down into it and sees its far inside wall.
    hole = max(row_dips[:-1], default=0) >= HOLE_MIN_PINGS
    if cut:  # what was not scanned may hold the widest row or an opening
        return None, (True if hole else None)
    return width / INCH, hole


def _d_scan(
    s: _Sonar, sighting, d: float, theta: float
) -> tuple[float | None, float | None, bool | None]:
    u = sighting.direction(theta)
    c = np.asarray(sighting.center)
    heading = math.atan2(-u[1], -u[0])
    down = _DOWN
    side = np.array([u[0], u[1], 0.0])  # ray pattern's first rays along the scan line
    near, far = sighting.near_face(theta), sighting.near_face(theta + 180.0)

    def line(lo, hi, step):
        return np.arange(hi, lo - 1e-9, -step)  # from the sensor's side across the object

    # Survey: find the top from high above (the rim of a cup hides its inside from
    # there). A first look from as high as the arm reaches tells how tall the object
    # is; the survey then runs from SURVEY_HEIGHT_IN, or from that first look itself
    # when the object stands within SURVEY_CLEARANCE_IN of that height.
    top = _first_look(s, sighting, theta)
    if top is None:
        return None, None, None
    if top + in_to_m(SURVEY_CLEARANCE_IN) <= in_to_m(SURVEY_HEIGHT_IN):
        low = _survey(s, sighting, theta, in_to_m(SURVEY_HEIGHT_IN))
        top = top if low is None else low
    z = top + in_to_m(SCAN_STANDOFF_IN)
    pos = line(
        -(far + in_to_m(D_SCAN_MARGIN_IN)), near + in_to_m(D_SCAN_MARGIN_IN), in_to_m(SCAN_STEP_IN)
    )
    lateral = np.array([-u[1], u[0]])
    # Only lines well inside the silhouette may find the top's opening: a line just past
    # a lying cup's rim looks over the thin rim into its mouth.
    inner = max(sighting.near_face(theta + 90.0), sighting.near_face(theta - 90.0)) - in_to_m(1.0)
    height = depth = 0.0
    dips = 0
    cut = False  # a line lost an end, or the lines stopped, at poses the robot cannot take
    # Lines 1 in apart, out from the centre line to each side until one sees nothing
    # above the floor: a lying tumbler is highest and deepest at its rim, off-centre.
    for sign in (1.0, -1.0):
        for k in range(0 if sign > 0 else 1, MAX_ROWS):
            off = sign * k * in_to_m(ROW_STEP_IN)
            base = c + off * lateral
            pts = np.c_[base[0] + pos * u[0], base[1] + pos * u[1], np.full(len(pos), z)]
            pings = s.ping_line(pts, down, heading, side)
            missing = [p is None for p in pings]
            ranges = [None if p is None else p.range for p in pings]
            heights = np.array([np.nan if r is None else z - r for r in ranges])
            ext = _main_extent(np.nan_to_num(heights, nan=-1.0) > in_to_m(FLOOR_GATE_IN))
            if ext is None:
                cut = cut or any(missing)
                break
            i0, i1 = ext
            if not _bracketed(missing, i0, i1):
                cut = True
            depth = max(
                depth,
                _edge_corrected_extent(-pos[[i0, i1]], np.array([ranges[i0], ranges[i1]]), s.beam),
            )
            height = max(height, float(np.nanmax(heights[i0 : i1 + 1])))
            if abs(off) <= max(0.0, inner) + 1e-9:
                dips = max(dips, _dips(ranges[i0 : i1 + 1]))
    hole = dips >= HOLE_MIN_PINGS
    if cut:  # the object's extent, its top or its opening may lie where it was not scanned
        return None, None, (True if hole else None)
    return height / INCH, depth / INCH, hole


def _park(s: _Sonar, sighting, d: float, theta: float) -> None:
    """Leave the robot standing at the sensing position, sonar level (no ping)."""
    if s.robot is None:
        return
    import mujoco

    spot, u, _ = _geometry(sighting, d, theta)
    s.robot.pose_sonar(
        np.array([spot[0], spot[1], in_to_m(SWEEP_HEIGHT_IN + 4.0)]), [-u[0], -u[1], 0.0]
    )
    mujoco.mj_kinematics(s.model, s.data)


def run_procedure(
    world,
    procedure: str,
    *where,
    sighting=None,
    rng: np.random.Generator | None = None,
    noise: bool = True,
    beam: BeamModel = BEAM,
) -> ProcedureResult:
    """Run one procedure instance on a world and return all its feature values.

    Two call forms::

        run_procedure(world, "D-Scan-0.3", 6, 90, sighting=s, rng=rng)
        run_procedure(world, "D-Scan-0.3@6in,90deg", s, rng=rng)   # a feature group

    Args:
        world: a :class:`~hero_sim.world.scene.World` (or anything with ``model``, ``data``
            and optionally ``robot``).
        procedure: a Table 4 name (``"D-Scan-0.3"``; the paper's ``°`` labels work too),
            or a group name with its position.
        where: ``distance_in, theta_deg`` (optionally followed by the sighting), or, with
            a group name, just the optional sighting.
        sighting: the overhead sighting to work from (taken now when omitted).
        rng: the generator for all noise; required when ``noise`` is on.
        noise: False gives the ideal sonar and arm.

    Raises:
        UnknownNameError: an unknown procedure, or a distance outside its range.
    """
    if "@" in procedure:
        m = _GROUP.match(procedure)
        if not m:
            raise UnknownNameError(
                "procedure instance", procedure, [p + "@<d>in,<theta>deg" for p in PROCEDURES]
            )
        procedure, distance_in, theta_deg = m["p"], float(m["d"]), float(m["t"])
        rest = where
    else:
        if len(where) < 2:
            raise TypeError("run_procedure(world, procedure, distance_in, theta_deg, ...)")
        distance_in, theta_deg, rest = float(where[0]), float(where[1]), where[2:]
    if rest:
        sighting = rest[0]
    proc = PROCEDURES.get(procedure) or next(
        (p for p in PROCEDURES.values() if p.label == procedure), None
    )
    if proc is None:
        raise UnknownNameError("sensing procedure", procedure, PROCEDURES)
    if not proc.min_in <= distance_in <= proc.max_in:
        raise UnknownNameError(
            f"distance for {proc.name} (inches)",
            f"{distance_in:g}",
            [f"{proc.min_in:g}" if proc.at_6_only else f"{proc.min_in:g}-{proc.max_in:g}"],
        )
    if sighting is None:
        sighting = observe(world, keep_images=False)
    s = _Sonar(world, rng, noise, beam)
    d, t = float(distance_in), float(theta_deg)
    f = proc.features
    if proc.name.startswith("H-Sweep"):
        values = {f[0]: _h_sweep(s, sighting, d, t, 1.0 if proc.name.endswith("1") else 5.0)}
    elif proc.name.startswith("V-Sweep"):
        values = {f[0]: _v_sweep(s, sighting, d, t, 1.0 if proc.name.endswith("1") else 5.0)}
    elif proc.name == "S-Sweep-1":
        values = {f[0]: _s_sweep(s, sighting, d, t, 1.0)}
    elif proc.name == "H-Scan-0.3":
        w, hole = _h_scan(s, sighting, d, t)
        values = {"Width": w, "Front-Hole?": hole}
    else:
        h, dp, hole = _d_scan(s, sighting, d, t)
        values = {"Height": h, "Depth": dp, "Top-Hole?": hole}
    _park(s, sighting, d, t)
    named = {feature_name(k, d, t): _value(v) for k, v in values.items()}
    return ProcedureResult(
        proc, d, t, named, proc.seconds, s.pings, np.array(s.commanded), poses=s.poses
    )


def _value(v) -> Value | None:
    """A feature value as reported: None (cannot be measured here) stays None."""
    if v is None:
        return None
    return bool(v) if isinstance(v, (bool, np.bool_)) else round(float(v), 4)


def run_feature(world, feature: str, **kwargs) -> ProcedureResult:
    """Run the procedure instance that measures ``feature`` (e.g. ``Top-Hole?@6in,90deg``)."""
    _, proc, d, t = parse_feature(feature)
    return run_procedure(world, proc.name, d, t, **kwargs)


@dataclass
class Tour:
    """Every feature at every position: Table 8's complete object data.

    Attributes:
        values: all feature values (72 for the standard positions).
        results: the procedure instances in the order they ran.
        sensing_seconds: the sum of the procedures' durations.
        moving_seconds: the moving cost of the tour (:func:`hero_sim.robot.motion.tour_cost`).
        wall_seconds: how long the simulation took.
        poses: the sonar poses of every procedure (:class:`PoseStats`).
    """

    values: dict[str, Value]
    results: list[ProcedureResult]
    sensing_seconds: float
    moving_seconds: float
    wall_seconds: float
    poses: PoseStats = field(default_factory=lambda: PoseStats())

    @property
    def seconds(self) -> float:
        return self.sensing_seconds + self.moving_seconds


def measure_all(
    world,
    *,
    sighting=None,
    rng: np.random.Generator | None = None,
    noise: bool = True,
    positions: Sequence[tuple[float, float]] | None = None,
) -> Tour:
    """Measure every feature at every position, visiting them in the calibration tour order.

    Args:
        world: the world with the object placed.
        sighting: the overhead sighting (taken now when omitted).
        rng, noise: as for :func:`run_procedure`.
        positions: the positions to visit (default: all 12, in ``motion.TOUR`` order).
    """
    t0 = time.perf_counter()
    if sighting is None:
        sighting = observe(world, keep_images=False)
    order = list(motion.TOUR if positions is None else positions)
    results, values = [], {}
    for d, t in order:
        for proc in _procedures_at(d):
            r = run_procedure(world, proc.name, d, t, sighting=sighting, rng=rng, noise=noise)
            results.append(r)
            values.update(r.values)
    moving = motion.tour_cost(sighting, order).seconds
    sensing = sum(r.seconds for r in results)
    poses = PoseStats()
    for r in results:
        poses.add(r.poses)
    return Tour(values, results, sensing, moving, time.perf_counter() - t0, poses)
