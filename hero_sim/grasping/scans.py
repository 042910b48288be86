"""The wrist sonar's scans before a grasp: the object's height profile along the approach
line (:func:`sonar_profile`, from a first look at how high to scan from,
:func:`look_height`) and its centre re-found across and along the line
(:func:`centre_on_object`). Every scan is planned in the robot's believed frame and
displaced by the base's localisation error; the arm really poses the sonar for each ping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from .noise import ExecutionError


@dataclass(frozen=True)
class Profile:
    """The object's top along the approach line, from the wrist sonar looking down.

    Attributes:
        s: distance along the approach line from the object centre toward the robot (m).
        z: height of the first return below the sonar at each ``s`` (m; 0 = floor).
    """

    s: np.ndarray
    z: np.ndarray

    @property
    def top(self) -> float:
        """The highest point seen (m)."""
        return float(self.z.max())

    def front_edge(self, near: float, window: float) -> tuple[float, float]:
        """``(height, s)`` of the top's front edge within ``window`` inside ``near``.

        The height is the highest return in that band; ``s`` the outermost point that
        comes within 3 mm of it.
        """
        band = (self.s >= near - window) & (self.s <= near + PROFILE_STEP)
        if not band.any():
            return 0.0, near
        height = float(self.z[band].max())
        at_top = band & (self.z >= height - 0.003)
        return height, float(self.s[at_top].max())


SONAR_GROUPS = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)  # floor, room, object meshes
PROFILE_STEP = 0.0025  # m between sonar returns along the line
PROFILE_HEIGHT = 0.55  # m: the lowest profile height (above every catalog object)
_DOWN = np.array([0.0, 0.0, -1.0])


def sonar_profile(
    world,
    sighting,
    theta_deg: float,
    error: ExecutionError | None = None,
    pivot=None,
    offset: float = 0.0,
    height: float | None = None,
) -> Profile:
    """Scan the wrist sonar along the approach line, looking down, and read the top.

    The arm carries the sonar along the line from beyond the near face to beyond the far
    face (as in a D-Scan), pinging straight down at each step with ``mj_ray`` against the
    floor, room and object meshes (never the robot). The line is planned in the robot's
    believed frame (``offset`` m to the left of vision's centre line); with a base
    localisation ``error`` the rays really start where the displaced robot puts them
    (turned about ``pivot``, the believed base position, and shifted). ``height`` is where
    the sonar looks down from (default: :func:`look_height`).
    """
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    s = np.arange(-far - 0.01, near + 0.01, PROFILE_STEP)
    if height is None:
        height = look_height(world, sighting, theta_deg, error, pivot)
    origins, beams, dists = _down_line(world, sighting, theta_deg, s, height, error, pivot, offset)
    hit = dists >= 0
    z = np.zeros_like(s)
    z[hit] = origins[hit, 2] + beams[hit, 2] * dists[hit]
    return Profile(s=s, z=np.maximum(z, 0.0))


def look_height(world, sighting, theta_deg: float, error=None, pivot=None) -> float:
    """A first look from as high as the arm lifts the sonar: the profile runs from
    :data:`PROFILE_HEIGHT`, or 0.15 m above a taller object's top."""
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    s = np.arange(-far - 0.01, near + 0.01, PROFILE_STEP)[:: max(1, int(0.0254 / PROFILE_STEP))]
    ceiling = world.robot.sonar_ceiling(world.robot.preferred_reach)
    origins, _, dists = _down_line(world, sighting, theta_deg, s, ceiling, error, pivot)
    height = PROFILE_HEIGHT
    for origin_z, dist in zip(origins[:, 2].tolist(), dists.tolist()):
        if dist >= 0:
            height = max(height, origin_z - dist + 0.15)
    return float(height)


def _down_line(world, sighting, theta_deg, s, height, error, pivot, offset=0.0):
    """The wrist sonar pinging straight down from ``height`` at the points ``s`` m along
    the approach line (from vision's centre toward the robot, ``offset`` m to its left),
    planned in the believed frame and displaced by the base's localisation ``error``:
    ``(origins, beams, distances)``, a distance -1 where the ping met nothing."""
    # Python floats, not numpy scalars: the same IEEE double arithmetic, without numpy's
    # per-operation overhead (a line has up to a hundred points).
    cx, cy = (float(c) for c in sighting.center)
    u = sighting.direction(theta_deg)  # from the centre toward the robot
    ux, uy = float(u[0]), float(u[1])
    vx, vy = -uy, ux  # to the left of the approach
    displace = _displacer(error, pivot)
    points = []
    for si in s.tolist():
        # A hair off the line keeps rays off mesh edges (rays through vertices can miss).
        x = cx + si * ux + offset * vx + 1.1e-6
        y = cy + si * uy + offset * vy + 0.7e-6
        if displace is not None:
            x, y = displace(x, y)
        points.append((x, y, height))
    origins, beams, _ = world.robot.sonar_down_line(points, math.atan2(-u[1], -u[0]))
    # The rays meet only the floor, room and object (never the robot), so they can be
    # cast after the arm has visited every point.
    m, d, ray = world.model, world.data, mujoco.mj_ray
    geomid = np.array([-1], dtype=np.int32)
    dists = np.array(
        [
            ray(m, d, origin, beam, SONAR_GROUPS, 1, -1, geomid)
            for origin, beam in zip(origins, beams)
        ]
    )
    return origins, beams, dists


def _displacer(error: ExecutionError | None, pivot):
    """Where points planned in the believed frame really are, as ``(x, y) -> (x, y)``:
    turned by the heading error about ``pivot`` (the believed base position; None: about
    each point itself) and shifted by the position error. The turn's cosine and sine are
    taken once for the many points of a scan. None when there is no error."""
    if error is None or error.is_zero:
        return None
    dx, dy, dyaw = error.base
    c, s = math.cos(dyaw), math.sin(dyaw)
    fixed = None if pivot is None else (pivot[0], pivot[1])

    def displace(x: float, y: float) -> tuple[float, float]:
        px, py = (x, y) if fixed is None else fixed
        rx, ry = x - px, y - py
        return px + c * rx - s * ry + dx, py + s * rx + c * ry + dy

    return displace


RAISED = 0.003  # m: a sonar return this far above the floor is the object
EDGE_SPLITS = 8  # bisections of an edge between two sonar samples (2.5 mm / 256)


class Ranger:
    """Single downward sonar pings at believed-frame points (for centring scans)."""

    def __init__(self, world, error: ExecutionError | None, pivot, height: float):
        self.m, self.d = world.model, world.data
        self.height = height
        self.displace = _displacer(error, pivot)
        self.geomid = np.array([-1], dtype=np.int32)
        self._point = np.array([0.0, 0.0, height])  # mj_ray's origin, refilled per ping

    def z(self, x: float, y: float) -> float:
        x, y = x + 1.1e-6, y + 0.7e-6
        if self.displace is not None:
            x, y = self.displace(x, y)
        point = self._point
        point[0], point[1] = x, y
        dist = mujoco.mj_ray(self.m, self.d, point, _DOWN, SONAR_GROUPS, 1, -1, self.geomid)
        return self.height - dist if dist >= 0 else 0.0

    def extent(self, origin, direction, lo: float, hi: float) -> tuple[float, float] | None:
        """Outermost ``t`` in ``[lo, hi]`` along ``origin + t * direction`` where the sonar
        sees the object (``(t_min, t_max)``), edges refined by bisection; None if nothing."""
        ts = np.arange(lo, hi + PROFILE_STEP / 2, PROFILE_STEP).tolist()
        ox, oy = float(origin[0]), float(origin[1])
        dx, dy = float(direction[0]), float(direction[1])

        def sees(t: float) -> bool:
            return self.z(ox + t * dx, oy + t * dy) > RAISED

        # Only the outermost samples that see the object matter, so the scan looks in
        # from each end and stops at the first return (a ping changes nothing).
        i0 = next((i for i, t in enumerate(ts) if sees(t)), None)
        if i0 is None:
            return None
        i1 = next((i for i in range(len(ts) - 1, i0, -1) if sees(ts[i])), i0)

        def refine(inside: float, outside: float) -> float:
            for _ in range(EDGE_SPLITS):
                mid = 0.5 * (inside + outside)
                if sees(mid):
                    inside = mid
                else:
                    outside = mid
            return 0.5 * (inside + outside)

        t0 = refine(ts[i0], ts[i0 - 1]) if i0 > 0 else ts[i0]
        t1 = refine(ts[i1], ts[i1 + 1]) if i1 + 1 < len(ts) else ts[i1]
        return t0, t1


@dataclass(frozen=True)
class _Centred:
    """Vision's sighting with its centre moved to where the wrist sonar found the object
    (the robot's believed frame); directions and faces are vision's."""

    sighting: Any
    center: tuple[float, float]

    def direction(self, theta_deg: float) -> np.ndarray:
        return self.sighting.direction(theta_deg)

    def near_face(self, theta_deg: float) -> float:
        return self.sighting.near_face(theta_deg)


def centre_on_object(
    world, sighting, theta_deg: float, error, pivot, height: float = PROFILE_HEIGHT
) -> tuple[object, float]:
    """Find the object with the wrist sonar before a grasp: ``(view, lateral shift m)``.

    A scan across the approach line through vision's centre finds the object's sides,
    one along the line its near face (edges bisected to a hundredth of a millimetre).
    Where they differ from vision's silhouette -- because the base is not quite where it
    believes -- the robot moves its plan by the difference, as HERO's grasp scripts
    re-found objects with the wrist sonar. Without error the shifts are the sonar's
    disagreement with vision, a fraction of a millimetre.
    """
    center = np.asarray(sighting.center, dtype=float)
    u = sighting.direction(theta_deg)
    v = np.array([-u[1], u[0]])
    ranger = Ranger(world, error, pivot, height)
    left, right = sighting.near_face(theta_deg + 90.0), sighting.near_face(theta_deg - 90.0)
    across = ranger.extent(center, v, -right - CENTRE_MARGIN, left + CENTRE_MARGIN)
    shift_t = 0.0
    if across is not None:
        shift_t = 0.5 * (across[0] + across[1]) - 0.5 * (left - right)
    line = center + shift_t * v
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    along = ranger.extent(line, u, -far - CENTRE_MARGIN, near + CENTRE_MARGIN)
    shift_s = 0.0
    if along is not None:
        shift_s = along[1] - near
    moved = center + shift_s * u + shift_t * v
    return _Centred(sighting, (float(moved[0]), float(moved[1]))), shift_t


CENTRE_MARGIN = 0.03  # m beyond vision's silhouette that a centring scan looks
