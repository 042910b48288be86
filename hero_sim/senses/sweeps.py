"""The sweeps of Table 4 (H-, V- and S-Sweep): the wrist turns the beam in fixed steps
from one arm position (see :mod:`hero_sim.senses.procedures` for each procedure)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from hero_sim.senses.arm_sonar import ArmSonar, columns, rows
from hero_sim.senses.extents import merged_runs
from hero_sim.senses.scans import first_look
from hero_sim.senses.table4 import (
    GAP_DEG,
    MAX_SWEEP_DEG,
    MAX_SWEEP_PINGS,
    S_SWEEP_HEIGHT_IN,
    S_SWEEP_LAST_DEG,
    SCAN_STANDOFF_IN,
    SWEEP_HEIGHT_IN,
    V_SWEEP_HEIGHT_IN,
    sensing_geometry,
)
from hero_sim.units import in_to_m


def sweep(
    s: ArmSonar,
    make_dirs: Callable[[np.ndarray], np.ndarray],
    origin,
    sides: Sequence[np.ndarray],
    is_object: Callable[[np.ndarray, np.ndarray], np.ndarray],
    step: float,
    heading=None,
    early_stop: bool = True,
    expected: Sequence[int] | None = None,
) -> float | None:
    """Run a sweep and return the angular extent of the object's echoes.

    Each side of the sweep is an array of angles going outward from the start. Pings
    whose echoes are the object's form runs; runs less than ``GAP_DEG`` apart are one (a
    lost ping inside the object does not split it). With ``early_stop`` a side ends once
    a run has been followed by ``GAP_DEG`` without the object, and the run through (or
    nearest to) the start is the object; otherwise the whole side is swept and the object
    spans from its first run to its last (runs of one ping only when there is nothing
    else). No object ping at all: None (the sonar heard nothing).

    The sides are cast together, a batch of angles of each side per cast (``expected``: the
    first batch's size per side, where the side is expected to end; then ``2 GAP + 1``
    more at a time); pings past a side's end are not kept. ``make_dirs`` gives the beam
    axes of an array of angles, ``is_object`` which of their echo ranges (NaN: none) are
    the object's.

    A side ends early at a pose the robot cannot take. When it ends there while the
    object was still heard within ``GAP_DEG`` (its edge was not found), or the first pose
    is impossible, the extent cannot be measured here: None.
    """
    s.hold_position()
    gap = max(2, int(math.ceil(GAP_DEG / step)))
    walk = _Sides(sides, gap, early_stop, expected)
    while (batch := walk.next_batch()) is not None:
        line = s.cast(rows(origin, len(batch)), make_dirs(batch), heading)
        used, lost = walk.take(line.taken.tolist(), is_object(line.ranges, batch).tolist())
        s.keep(line, used)
        if lost:
            s.hold = None
            return None
    s.hold = None
    return _extent(walk.angles, walk.on, gap, step, early_stop)


class _Sides:
    """Where each side of a sweep stands: the next angles to cast, whether it has ended,
    and the object pings heard so far (see :func:`sweep`)."""

    def __init__(self, sides, gap: int, early_stop: bool, expected):
        self.sides, self.gap, self.early_stop = sides, gap, early_stop
        self.more = 2 * gap + 1 if early_stop else MAX_SWEEP_PINGS
        default = [3 * gap + 1 if early_stop else self.more] * len(sides)
        self.size = list(expected) if expected is not None else default
        self.cursor = [0] * len(sides)
        self.done = [False] * len(sides)
        self.seen, self.off = [False] * len(sides), [0] * len(sides)
        self.side_on: list[list[bool]] = [[] for _ in sides]
        self.angles: list[float] = []
        self.on: list[bool] = []
        self.parts: list = []
        self.batch = np.zeros(0)

    def next_batch(self) -> np.ndarray | None:
        """The angles of the next cast: the next few of every side still going."""
        c, n = self.cursor, self.size
        going = [j for j, a in enumerate(self.sides) if not self.done[j] and c[j] < len(a)]
        if not going:
            return None
        self.parts = [(j, self.sides[j][c[j] : c[j] + n[j]]) for j in going]
        self.batch = np.concatenate([part for _, part in self.parts])
        return self.batch

    def take(self, taken: list[bool], flags: list[bool]) -> tuple[list[int], bool]:
        """Follow each side through its pings of the last batch: the pings used (a side's
        up to where it ended) and whether the object's edge was lost to a pose the robot
        cannot take (then the sweep has no value)."""
        used: list[int] = []
        start, gap = 0, self.gap
        for j, part in self.parts:
            mine = self.side_on[j]
            for i in range(start, start + len(part)):
                used.append(i)
                if not taken[i]:
                    if not mine or any(mine[-gap:]):
                        return used, True
                    self.done[j] = True
                    break
                v = flags[i]
                self.angles.append(float(self.batch[i]))
                self.on.append(v)
                mine.append(v)
                if v:
                    self.seen[j], self.off[j] = True, 0
                elif self.seen[j] and self.early_stop:
                    self.off[j] += 1
                    if self.off[j] >= gap:
                        self.done[j] = True
                        break
            start += len(part)
            self.cursor[j] += len(part)
            self.size[j] = self.more
        return used, False


def _extent(
    angles: list[float], on: list[bool], gap: int, step: float, early_stop: bool
) -> float | None:
    """The angular extent of the object's run among the pings heard (see :func:`sweep`)."""
    order = np.argsort(angles, kind="stable")
    ang = np.asarray(angles)[order]
    flags = np.asarray(on)[order]
    runs = merged_runs(flags, gap)
    if not runs:  # no echo of the object: the sonar saw nothing, the extent is unknown
        return None
    if early_stop:
        mid = float(np.argmin(np.abs(ang)))
        first, last = min(
            runs,
            key=lambda r: 0 if r[0] <= mid <= r[1] else min(abs(r[0] - mid), abs(r[1] - mid)),
        )
    else:
        # The whole object, from its first echo to its last, whatever lies between: an
        # open top echoes at its near and its far rim, and the gap between them (the beam
        # looking into the opening) is the object's too. A lone echo is not the object.
        solid = [r for r in runs if r[1] > r[0]] or runs
        first, last = solid[0][0], solid[-1][1]
    return float(ang[last] - ang[first] + step)


def sweep_angles(limit: float, step: float) -> np.ndarray:
    return np.arange(0.0, limit + 1e-9, step)


def expected_pings(half_width: float, distance: float, beam, step: float) -> int:
    """Pings of one side of a sweep until its end, as the silhouette lets one expect: out
    to where the beam's rim (one sigma of jitter wide) leaves an object ``half_width``
    (m) across at ``distance`` (m), then ``GAP_DEG``."""
    gap = max(2, int(math.ceil(GAP_DEG / step)))
    edge = math.degrees(math.atan2(half_width, distance)) + beam.half_angle_deg
    return int(math.ceil((edge + beam.edge_jitter_deg) / step)) + gap + 1


def h_sweep(s: ArmSonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = sensing_geometry(sighting, d, theta)
    origin = np.array([spot[0], spot[1], in_to_m(SWEEP_HEIGHT_IN)])
    yaw0 = math.atan2(-u[1], -u[0])

    def make_dirs(a):
        y = yaw0 + np.radians(a)
        return columns(np.cos(y), np.sin(y), np.zeros(len(a)))

    def is_object(r, a):
        return r < gate  # NaN (no echo) is not

    angles = sweep_angles(MAX_SWEEP_DEG, step)
    near = in_to_m(d) + sighting.near_face(theta)
    expected = [
        expected_pings(sighting.near_face(theta + sign * 90.0), near, s.beam, step)
        for sign in (1.0, -1.0)
    ]
    return sweep(s, make_dirs, origin, [angles, -angles[1:]], is_object, step, expected=expected)


def v_sweep(s: ArmSonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = sensing_geometry(sighting, d, theta)
    h = in_to_m(V_SWEEP_HEIGHT_IN)
    origin = np.array([spot[0], spot[1], h])
    # Below level the floor echoes: as for the S-Sweep, a ping hears the object only
    # when nearer than the floor along the steepest ray of a beam 3 sigma wide.
    edge = math.radians(s.beam.half_angle_deg + 3 * s.beam.edge_jitter_deg)
    margin = in_to_m(0.5)

    def make_dirs(a):
        e = np.radians(a)
        return columns(-u[0] * np.cos(e), -u[1] * np.cos(e), np.sin(e))

    def is_object(r, a):
        e = np.radians(a)
        steepest = edge - e  # depression of the beam's lowest ray
        floor = h / np.sin(np.minimum(math.pi / 2, np.maximum(steepest, 1e-9))) - margin
        near = r < gate / np.maximum(0.1, np.cos(e))
        return near & ((steepest <= 0) | (r < floor))

    angles = sweep_angles(MAX_SWEEP_DEG, step)
    return sweep(s, make_dirs, origin, [angles, -angles[1:]], is_object, step)


def s_sweep(s: ArmSonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = sensing_geometry(sighting, d, theta)
    # Above the object by the standoff at least: a first look finds its top.
    top = first_look(s, sighting, theta)
    if top is None:
        return None
    h = max(in_to_m(S_SWEEP_HEIGHT_IN), top + in_to_m(SCAN_STANDOFF_IN))
    origin = np.array([spot[0], spot[1], h])
    heading = math.atan2(-u[1], -u[0])
    # The robot's worst case for the floor: the steepest ray of a beam 3 sigma wide,
    # and 0.5 in to spare for range noise.
    edge = math.radians(s.beam.half_angle_deg + 3 * s.beam.edge_jitter_deg)
    margin = in_to_m(0.5)

    def make_dirs(a):  # a: degrees from straight down toward the object
        e = np.radians(a)
        return columns(-u[0] * np.sin(e), -u[1] * np.sin(e), -np.cos(e))

    def is_object(r, a):
        dip = math.pi / 2 - np.radians(a)  # depression of the axis below horizontal
        floor = h / np.sin(np.minimum(math.pi / 2, dip + edge))
        return r < floor - margin

    angles = sweep_angles(90.0 + S_SWEEP_LAST_DEG, step)
    return sweep(s, make_dirs, origin, [angles], is_object, step, heading, early_stop=False)
