"""The sweeps of Table 4 (H-, V- and S-Sweep): the wrist turns the beam in fixed steps
from one arm position (see :mod:`hero_sim.senses.procedures` for each procedure)."""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np

from hero_sim.senses.arm_sonar import ArmSonar, rows
from hero_sim.senses.extents import merged_runs
from hero_sim.senses.scans import first_look
from hero_sim.senses.sonar import Ping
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
    make_dir: Callable[[float], np.ndarray],
    origin,
    sides: Sequence[Sequence[float] | np.ndarray],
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
            origins = rows(origin, len(part))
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
    runs = merged_runs(flags, gap)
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


def sweep_angles(limit: float, step: float) -> np.ndarray:
    return np.arange(0.0, limit + 1e-9, step)


def h_sweep(s: ArmSonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = sensing_geometry(sighting, d, theta)
    origin = np.array([spot[0], spot[1], in_to_m(SWEEP_HEIGHT_IN)])
    yaw0 = math.atan2(-u[1], -u[0])

    def make_dir(a):
        y = yaw0 + math.radians(a)
        return np.array([math.cos(y), math.sin(y), 0.0])

    angles = sweep_angles(MAX_SWEEP_DEG, step)
    return sweep(
        s,
        make_dir,
        origin,
        [angles, -angles[1:]],
        lambda p, a: p.range is not None and p.range < gate,
        step,
    )


def v_sweep(s: ArmSonar, sighting, d: float, theta: float, step: float) -> float | None:
    spot, u, gate = sensing_geometry(sighting, d, theta)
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

    angles = sweep_angles(MAX_SWEEP_DEG, step)
    return sweep(s, make_dir, origin, [angles, -angles[1:]], is_object, step)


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

    def make_dir(a):  # a: degrees from straight down toward the object
        e = math.radians(a)
        return np.array([-u[0] * math.sin(e), -u[1] * math.sin(e), -math.cos(e)])

    def is_object(p, a):
        if p.range is None:
            return False
        dip = math.pi / 2 - math.radians(a)  # depression of the axis below horizontal
        floor = h / math.sin(min(math.pi / 2, dip + edge))
        return p.range < floor - margin

    angles = sweep_angles(90.0 + S_SWEEP_LAST_DEG, step)
    return sweep(s, make_dir, origin, [angles], is_object, step, heading, early_stop=False)
