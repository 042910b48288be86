"""Moving procedures: what it costs the base to go from one pose to another.

A move is *turn, drive, turn* at HERO-2000-like speeds plus a fixed localisation overhead:
the robot turns toward where it is going, drives straight (around the object on a circle
when the straight line would come too close to it), turns to face the object, and then
spends ``LOCALISE_S`` re-locating itself and the object (an overhead image and a few
positioning sonar pings -- the paper's "amount of vision processing, the number of sonar
sweeps involved for precise positioning").

The HERO 2000's base speeds are not in any public source we found; the
figures below are calibrated to the paper:

* the calibration tour (:data:`TOUR`: from 35 in at 0 deg, the 24 in ring, the 16 in
  ring, the 6 in ring, each counter-clockwise from 0 deg) measuring all 72 features
  costs 4192 s of sensing plus about 840 s of moving, about the 5030 s ID3 paid per
  object in Table 8;
* the move of figure 12, from (35 in, 250 deg) to (26 in, 270 deg), takes about 53 s.

Both are met with ``DRIVE_IN_PER_S`` = 2.6 in/s, ``TURN_DEG_PER_S`` = 10 deg/s and
``LOCALISE_S`` = 34 s (``tools/bench_sonar.py`` prints the figures; the tests check
them on a catalog object).

Poses are base poses ``(x, y, yaw)`` in metres and radians, world frame. The base may be
moved kinematically (:func:`drive` default) or driven physically by its servos.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from hero_sim.units import INCH, in_to_m

DRIVE_IN_PER_S = 2.6
TURN_DEG_PER_S = 10.0
LOCALISE_S = 34.0
#: Horizontal distance from the base centre to the sonar when the robot stands at a
#: sensing position with the sonar level and the arm at its preferred reach: shoulder
#: 0.16 m ahead of the base centre + 0.30 m wrist reach + 0.084 m wrist-to-sonar
#: (models/hero/robot.xml; tests/test_motion.py checks it against Robot.pose_sonar).
SONAR_STANDOFF_M = 0.544
#: The base keeps its centre this far beyond the object's silhouette when going around
#: it: half the 16.5 in base width plus 2 in.
CLEARANCE_M = in_to_m(16.5 / 2 + 2.0)
#: Where the calibration tour starts: (distance_in, theta_deg).
TOUR_START: tuple[float, float] = (35.0, 0.0)
#: The calibration tour: the 12 sensing positions, ring by ring.
TOUR: tuple[tuple[int, int], ...] = tuple((d, t) for d in (24, 16, 6) for t in (0, 90, 180, 270))


@dataclass(frozen=True)
class MoveCost:
    """What one move costs and why.

    Attributes:
        seconds: the total: turns + drive + localisation.
        turn_deg: total turning (deg).
        drive_in: path length driven (in).
        localise_s: the fixed overhead.
        detour: True when the path went around the object.
    """

    seconds: float
    turn_deg: float
    drive_in: float
    localise_s: float
    detour: bool = False


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def stand_pose(sighting, beyond_face_m: float, theta_deg: float) -> tuple[float, float, float]:
    """The base pose with the sonar ``beyond_face_m`` beyond the near face along theta.

    ``sighting`` is anything with ``center``, ``direction(theta)`` and
    ``near_face(theta)`` (a :class:`~hero_sim.senses.vision.Sighting`). The base faces the
    object, its centre :data:`SONAR_STANDOFF_M` behind the sonar.
    """
    u = sighting.direction(theta_deg)
    r = sighting.near_face(theta_deg) + beyond_face_m + SONAR_STANDOFF_M
    c = np.asarray(sighting.center)
    return (float(c[0] + r * u[0]), float(c[1] + r * u[1]), math.atan2(-u[1], -u[0]))


def base_pose_for(sighting, distance_in: float, theta_deg: float) -> tuple[float, float, float]:
    """The base pose that puts the sonar at sensing position ``(d, theta)``, facing the object."""
    return stand_pose(sighting, in_to_m(distance_in), theta_deg)


def obstacle_of(sighting) -> tuple[float, float, float]:
    """The disc the base centre must stay out of: the silhouette's extent plus clearance."""
    return (sighting.center[0], sighting.center[1], float(np.max(sighting.support_m)) + CLEARANCE_M)


def _path(
    p0: np.ndarray, p1: np.ndarray, obstacle
) -> tuple[float, float | None, float | None, bool]:
    """Length (m), start and end headings (rad) of the shortest path avoiding the disc."""
    seg = p1 - p0
    length = float(np.hypot(*seg))
    if length < 1e-9:
        return 0.0, None, None, False
    heading = math.atan2(seg[1], seg[0])
    if obstacle is None:
        return length, heading, heading, False
    c, rad = np.asarray(obstacle[:2]), float(obstacle[2])
    t = float(np.clip(np.dot(c - p0, seg) / length**2, 0.0, 1.0))
    if np.hypot(*(p0 + t * seg - c)) >= rad:
        return length, heading, heading, False

    r0, r1, t0, t1, sgn, arc = _detour(p0, p1, c, rad)
    total = math.sqrt(r0 * r0 - rad * rad) + math.sqrt(r1 * r1 - rad * rad) + rad * arc
    # Start heading: along the tangent from p0 to the circle, turning the way of the sweep.
    tp0 = c + rad * np.array([math.cos(t0), math.sin(t0)])
    h0 = math.atan2(*(tp0 - p0)[::-1])
    tp1 = c + rad * np.array([math.cos(t1), math.sin(t1)])
    h1 = math.atan2(*(p1 - tp1)[::-1])
    return total, h0, h1, True


def _detour(p0: np.ndarray, p1: np.ndarray, c: np.ndarray, rad: float):
    """Tangent - arc - tangent around the disc (``c``, ``rad``) from ``p0`` to ``p1``: their
    distances from the centre (an end inside is pushed to the rim), the polar angles where
    the tangents touch the disc, the sweep's sign and the arc (rad) between them."""

    def polar(p):
        v = p - c
        return max(float(np.hypot(*v)), rad), math.atan2(v[1], v[0])

    (r0, a0), (r1, a1) = polar(p0), polar(p1)
    g0, g1 = math.acos(rad / r0), math.acos(rad / r1)
    sweep = _wrap(a1 - a0)
    sgn = 1.0 if sweep >= 0 else -1.0
    arc = max(0.0, abs(sweep) - g0 - g1)
    return r0, r1, a0 + sgn * g0, a1 - sgn * g1, sgn, arc


def path_points(from_xy, to_xy, obstacle=None, arc_step: float = 0.05) -> np.ndarray:
    """The base centre's path (n, 2) from ``from_xy`` to ``to_xy``: the straight line, or,
    when it would come within the ``obstacle`` disc, tangent - arc - tangent around it
    (the path :func:`move_cost` prices), the arc sampled every ``arc_step`` m or finer."""
    p0, p1 = np.asarray(from_xy[:2], float), np.asarray(to_xy[:2], float)
    length, _, _, detour = _path(p0, p1, obstacle)
    if not detour:
        return np.array([p0, p1])
    c, rad = np.asarray(obstacle[:2], float), float(obstacle[2])
    _, _, t0, _, sgn, arc = _detour(p0, p1, c, rad)
    n = max(1, int(math.ceil(rad * arc / arc_step)))
    ts = t0 + sgn * np.linspace(0.0, arc, n + 1)
    ring = c + rad * np.c_[np.cos(ts), np.sin(ts)]
    return np.vstack([p0, ring, p1])


def move_cost(from_pose, to_pose, obstacle=None) -> MoveCost:
    """The cost of moving the base from one pose to another (turn, drive, turn + overhead).

    Args:
        from_pose, to_pose: base poses ``(x, y, yaw)`` (m, m, rad).
        obstacle: optional ``(x, y, radius)`` disc (m) the base centre keeps out of; see
            :func:`obstacle_of`.
    """
    p0, p1 = np.asarray(from_pose[:2], float), np.asarray(to_pose[:2], float)
    length, h0, h1, detour = _path(p0, p1, obstacle)
    if h0 is None:  # turn on the spot
        turn = abs(_wrap(to_pose[2] - from_pose[2]))
    else:
        turn = abs(_wrap(h0 - from_pose[2])) + abs(_wrap(to_pose[2] - h1))
    turn_deg = math.degrees(turn)
    drive_in = length / INCH
    seconds = turn_deg / TURN_DEG_PER_S + drive_in / DRIVE_IN_PER_S + LOCALISE_S
    return MoveCost(seconds, turn_deg, drive_in, LOCALISE_S, detour)


def position_move_cost(sighting, from_position, to_position) -> MoveCost:
    """Moving cost between two sensing positions ``(d_in, theta_deg)`` of one object."""
    return move_cost(
        base_pose_for(sighting, *from_position),
        base_pose_for(sighting, *to_position),
        obstacle_of(sighting),
    )


def tour_cost(
    sighting, order: Sequence[tuple[float, float]] = TOUR, start: tuple[float, float] = TOUR_START
) -> MoveCost:
    """The summed moving cost of visiting ``order`` from ``start`` (positions as (d, theta))."""
    total = turn = drive = loc = 0.0
    prev = start
    for pos in order:
        c = position_move_cost(sighting, prev, pos)
        total, turn, drive, loc = (
            total + c.seconds,
            turn + c.turn_deg,
            drive + c.drive_in,
            loc + c.localise_s,
        )
        prev = pos
    return MoveCost(total, turn, drive, loc)


def drive(world, to_pose, *, physical: bool = False, obstacle=None) -> MoveCost:
    """Move the robot's base to ``to_pose`` and return the cost of the move.

    Kinematic by default (the base is set there). With ``physical=True`` the base servos
    follow the turn-drive-turn profile in simulated time at the model's speeds, and the
    robot ends wherever physics put it (read it from ``world.robot.base_pose``).
    """
    import mujoco

    robot = world.robot
    start = robot.base_pose
    cost = move_cost(start, to_pose, obstacle)
    if not physical:
        robot.set_base_pose(*to_pose)
        mujoco.mj_kinematics(world.model, world.data)
        return cost
    m, d = world.model, world.data
    # The priced path: straight when clear of the object, else around it (tangent, arc,
    # tangent); the base turns to each leg's heading, drives it, and turns at the end.
    pts = path_points(start, to_pose, obstacle)
    segs = []
    here = np.r_[pts[0], start[2]]
    for q in pts[1:]:
        if np.hypot(*(q - here[:2])) < 1e-6:
            continue
        heading = math.atan2(*(q - here[:2])[::-1])
        turned = np.r_[here[:2], here[2] + _wrap(heading - here[2])]
        segs.append((here, turned))
        here = np.r_[q, turned[2]]
        segs.append((turned, here))
    segs.append((here, np.r_[here[:2], here[2] + _wrap(to_pose[2] - here[2])]))
    ids = [int(m.actuator(n).id) for n in ("base_x", "base_y", "base_yaw")]
    for a, b in segs:
        dist = np.hypot(*(b[:2] - a[:2])) / INCH
        ang = abs(math.degrees(b[2] - a[2]))
        dur = max(dist / DRIVE_IN_PER_S, ang / TURN_DEG_PER_S)
        n = max(1, int(dur / m.opt.timestep))
        for k in range(1, n + 1):
            d.ctrl[ids] = a + (b - a) * (k / n)
            mujoco.mj_step(m, d)
    for _ in range(int(0.5 / m.opt.timestep)):  # settle
        mujoco.mj_step(m, d)
    return cost
