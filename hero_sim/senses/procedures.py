"""The seven sensing procedures of Table 4, each a real motion of the wrist sonar.

A procedure instance runs at a sensing position ``(d, theta)``: the sonar stands on the
ray from the object centre at object-frame angle ``theta``, ``d`` inches beyond the
silhouette's near face as overhead vision saw it, facing the object. Every ping is cast
from where :meth:`Robot.pose_sonar` really put the site; features are computed from the
pose the robot *commanded* (what it believes), so the arm's positioning jitter is a real
measurement error. Nothing here reads catalog dimensions: the only inputs are the
sighting (centre, axis, near faces) and the pings.

A procedure poses and casts its pings in a few batches (:meth:`ArmSonar.cast`: every pose
of a batch planned at once, every ping of it cast in one ray-engine call, the noise of
all of them drawn together): a sweep's two sides together, first as many angles as the
silhouette lets it expect, then a few more at a time; one scan row; the D-Scan's next
line on each side; a survey line. Pings cast past a sweep's end are not kept.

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
  is the extent from the first to the last run of at least two such pings: how deep the
  object reaches away from the sensor, as an angle (an open top's near and far rims
  and the opening between them are all the object's).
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

A procedure that hears no echo of the object at all (a sweep with no object ping, an
H-Scan whose first row is silent, a D-Scan with no echo above the floor gate: a flat
disc lower than the gates) measures nothing: its features are unknown (None), not 0.

Costs are Table 4's durations; moving to the position is priced by
:mod:`hero_sim.robot.motion`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from cslearn.errors import UnknownNameError
from cslearn.features import Value
from hero_sim.robot import motion
from hero_sim.senses.arm_sonar import ArmSonar, PoseStats
from hero_sim.senses.scans import d_scan, h_scan
from hero_sim.senses.sonar import BEAM, BeamModel, Ping
from hero_sim.senses.sweeps import h_sweep, s_sweep, v_sweep
from hero_sim.senses.table4 import (
    D_SCAN_MARGIN_IN,
    DISTANCES,
    GROUP_PATTERN,
    MAX_SWEEP_DEG,
    ORIENTATIONS,
    POSITIONS,
    PROCEDURES,
    SCAN_STANDOFF_IN,
    SWEEP_HEIGHT_IN,
    SWEEP_WIDENING_DEG,
    V_SWEEP_HEIGHT_IN,
    Procedure,
    feature_name,
    group_name,
    parse_feature,
    position_features,
    position_label,
    procedures_at,
    sensing_geometry,
)
from hero_sim.senses.vision import observe
from hero_sim.units import in_to_m

__all__ = [
    "BEAM",
    "DISTANCES",
    "D_SCAN_MARGIN_IN",
    "MAX_SWEEP_DEG",
    "ORIENTATIONS",
    "POSITIONS",
    "PROCEDURES",
    "SCAN_STANDOFF_IN",
    "SWEEP_HEIGHT_IN",
    "SWEEP_WIDENING_DEG",
    "V_SWEEP_HEIGHT_IN",
    "PoseStats",
    "Procedure",
    "ProcedureResult",
    "Tour",
    "feature_name",
    "group_name",
    "measure_all",
    "parse_feature",
    "position_features",
    "position_label",
    "run_feature",
    "run_procedure",
]


# ------------------------------------------------------------------------ running


@dataclass
class ProcedureResult:
    """One procedure instance: its feature values and everything it cast.

    Attributes:
        procedure: the Table 4 procedure.
        distance_in, theta_deg: the sensing position.
        values: feature name (with position) -> value (None: it cannot be measured here).
        seconds: the cost of the procedure (its Table 4 duration).
        pings: every ping in order (for sonar maps and recording).
        commanded: (n, 3) commanded sonar origins (m), the robot's belief, per ping.
    """

    procedure: Procedure
    distance_in: float
    theta_deg: float
    values: dict[str, Value | None]
    seconds: float
    pings: list[Ping] = field(default_factory=list, repr=False)
    commanded: np.ndarray | None = field(default=None, repr=False)
    poses: PoseStats = field(default_factory=lambda: PoseStats(), repr=False)

    @property
    def group(self) -> str:
        return group_name(self.procedure.name, self.distance_in, self.theta_deg)


def _park(s: ArmSonar, sighting, d: float, theta: float) -> None:
    """Leave the robot standing at the sensing position, sonar level (no ping)."""
    if s.robot is None:
        return
    import mujoco

    spot, u, _ = sensing_geometry(sighting, d, theta)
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
        m = GROUP_PATTERN.match(procedure)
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
    s = ArmSonar(world, rng, noise, beam)
    d, t = float(distance_in), float(theta_deg)
    f = proc.features
    if proc.name.startswith("H-Sweep"):
        values = {f[0]: h_sweep(s, sighting, d, t, 1.0 if proc.name.endswith("1") else 5.0)}
    elif proc.name.startswith("V-Sweep"):
        values = {f[0]: v_sweep(s, sighting, d, t, 1.0 if proc.name.endswith("1") else 5.0)}
    elif proc.name == "S-Sweep-1":
        values = {f[0]: s_sweep(s, sighting, d, t, 1.0)}
    elif proc.name == "H-Scan-0.3":
        w, hole = h_scan(s, sighting, d, t)
        values = {"Width": w, "Front-Hole?": hole}
    else:
        h, dp, hole = d_scan(s, sighting, d, t)
        values = {"Height": h, "Depth": dp, "Top-Hole?": hole}
    _park(s, sighting, d, t)
    named = {feature_name(k, d, t): _value(v) for k, v in values.items()}
    return ProcedureResult(proc, d, t, named, proc.seconds, s.pings(), s.commanded(), poses=s.poses)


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

    values: dict[str, Value | None]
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
        for proc in procedures_at(d):
            r = run_procedure(world, proc.name, d, t, sighting=sighting, rng=rng, noise=noise)
            results.append(r)
            values.update(r.values)
    moving = motion.tour_cost(sighting, order).seconds
    sensing = sum(r.seconds for r in results)
    poses = PoseStats()
    for r in results:
        poses.add(r.poses)
    return Tour(values, results, sensing, moving, time.perf_counter() - t0, poses)
