"""The wrist sonar's scans before a grasp, with the sonar the sensing procedures use.

Every ping is a :func:`hero_sim.senses.sonar.ping_many` cone of the beam model
(:data:`hero_sim.senses.sonar.BEAM`: the 12 deg beam, its edge jitter, range error and
dropouts) from where the arm really puts the sonar (:meth:`Robot.sonar_poses`, the arm's
positioning jitter added to each commanded point, as in the Table 4 procedures), looking
straight down. The scans are planned in the robot's believed frame; with a base
localisation error the sonar really stands where the displaced robot puts it. There is no
exact ray: an edge is found between a ping that hears the object and one that does not,
blurred by the beam's footprint.

1. :func:`look_height` -- a first look along the approach line from as high as the arm
   lifts the sonar: how tall the object is, so the next scans run
   :data:`SCAN_STANDOFF` above its top. Steps, standoff and the floor gate are the
   D-Scan's (:mod:`hero_sim.senses.table4`).
2. :func:`centre_on_object` -- a line across the approach through vision's centre finds
   the object's sides, a line along it its near and far ends; the middle of each pair is
   the object's centre as the sonar sees it (the beam's footprint widens both ends alike),
   and the robot moves its plan by the difference from vision's. That takes out the base's
   localisation error, up to what the sonar can resolve.
3. :func:`sonar_profile` -- the object's height along the approach line (for the pinch
   grasps' rim and the top grasps' height), each return with its footprint radius so that
   an edge can be put back where it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hero_sim.senses import sonar
from hero_sim.senses.table4 import FLOOR_GATE_IN, SCAN_STANDOFF_IN, SCAN_STEP_IN, SURVEY_STEP_IN
from hero_sim.units import INCH

from .noise import ExecutionError

# As the Table 4 scans (D-Scan, H-Scan) move the sonar:
PROFILE_STEP = SCAN_STEP_IN * INCH  # m between pings along a scan line (0.3 in)
SCAN_STANDOFF = SCAN_STANDOFF_IN * INCH  # m: the scans run this far above the object's top
FLOOR_GATE = FLOOR_GATE_IN * INCH  # m: a return this far above the floor is the object
LOOK_STEP = SURVEY_STEP_IN * INCH  # m between the first look's pings (1 in)
CENTRE_MARGIN = 0.05  # m beyond vision's silhouette that a scan looks
EDGE_TOLERANCE = 0.003  # m below the highest return that still counts as the top's edge
EDGE_SIGMAS = 3.0  # ... plus this many sigmas of the sonar's range accuracy there
_DOWN = np.array([0.0, 0.0, -1.0])


@dataclass(frozen=True)
class Profile:
    """The object's top along the approach line, from the wrist sonar looking down.

    Attributes:
        s: distance along the approach line from the object centre toward the robot (m).
        z: height of the nearest return below the sonar at each ``s`` (m; 0 = floor or
            no return).
        footprint: the beam's footprint radius at each return's range (m; 0 for none):
            a return at ``s`` may come from anywhere that far from it.
        range_sigma: the sonar's range accuracy at each return's range (m, one sigma:
            the data sheet's figure the beam model draws its range error from; 0 for
            none, and for the ideal beam, whose ranges are exact). Empty: 0 everywhere.
    """

    s: np.ndarray
    z: np.ndarray
    footprint: np.ndarray
    range_sigma: np.ndarray = field(default_factory=lambda: np.zeros(0))

    @property
    def top(self) -> float:
        """The highest point seen (m)."""
        return float(self.z.max())

    def front_edge(self, near: float, window: float) -> tuple[float, float]:
        """``(height, s)`` of the top's front edge within ``window`` inside ``near``.

        The height is the highest return in that band; ``s`` the outermost point that
        comes within :data:`EDGE_TOLERANCE` of it -- widened by the sonar's range
        accuracy (:data:`EDGE_SIGMAS` sigmas), since the highest of several noisy returns
        off one flat top reads high, and a margin of a few millimetres would then leave
        the top's outer returns out and put the edge deep inside the object -- brought
        back by the beam's footprint there (the beam hears an edge before its axis is
        over it).
        """
        reach = float(self.footprint.max()) + PROFILE_STEP
        band = (self.s >= near - window) & (self.s <= near + reach)
        if not band.any():
            return 0.0, near
        height = float(self.z[band].max())
        highest = int(np.flatnonzero(band)[np.argmax(self.z[band])])
        sigma = float(self.range_sigma[highest]) if len(self.range_sigma) else 0.0
        at_top = np.flatnonzero(band & (self.z >= height - EDGE_TOLERANCE - EDGE_SIGMAS * sigma))
        outer = int(at_top[np.argmax(self.s[at_top])])
        return height, float(self.s[outer] - self.footprint[outer])


class DownScanner:
    """The wrist sonar pinging straight down at believed-frame points, for one attempt.

    Args:
        world: the scene.
        error: the attempt's :class:`~hero_sim.grasping.noise.ExecutionError`: the base's
            localisation error displaces every pose, and its ``sonar_seed`` seeds the
            sonar's noise (None: the ideal beam).
        pivot: the believed base position the heading error turns about (None: each
            point itself).
        heading: the base heading (rad) while scanning (facing the object).
        beam: the beam model.
    """

    def __init__(self, world, error, pivot, heading: float, beam=sonar.BEAM):
        self.world, self.heading, self.beam = world, heading, beam
        self.displace = _displacer(error, pivot)
        seed = None if error is None else error.sonar_seed
        self.rng = None if seed is None else np.random.default_rng(seed)
        self.tan_half = math.tan(math.radians(beam.half_angle_deg))

    def line(self, xy: np.ndarray, z: float, side=None) -> tuple[np.ndarray, np.ndarray]:
        """Ping down from height ``z`` at each believed-frame point of ``xy`` ((k, 2)):
        ``(heights, footprints)``, the height above the floor of each echo (NaN where the
        sonar heard nothing or the robot could not take the pose) and the beam's
        footprint radius at its range."""
        points = []
        displace = self.displace
        for x, y in np.asarray(xy, dtype=float).tolist():
            # A hair off the line keeps rays off mesh edges (rays through vertices can miss).
            x, y = x + 1.1e-6, y + 0.7e-6
            points.append(displace(x, y) if displace is not None else (x, y))
        origins = np.c_[np.asarray(points).reshape(-1, 2), np.full(len(points), z)]
        rng = self.rng
        noise = rng is not None
        targets = None
        if rng is not None and self.beam.position_jitter_in > 0:
            jitter = self.beam.position_jitter_in * INCH
            targets = origins + jitter * rng.standard_normal(origins.shape)
        robot, m, d = self.world.robot, self.world.model, self.world.data
        ok, where, axis, _ = robot.sonar_poses(origins, _DOWN, self.heading, targets)
        heights = np.full(len(origins), np.nan)
        footprints = np.zeros(len(origins))
        taken = np.flatnonzero(ok)
        if len(taken):
            pings = sonar.ping_many(
                m, d, where[taken], axis[taken], self.rng, noise, beam=self.beam, sides=side
            )
            for i, p in zip(taken.tolist(), pings):
                if p.range is not None:
                    heights[i] = where[i, 2] + axis[i, 2] * p.range
                    footprints[i] = p.range * self.tan_half
        return heights, footprints

    def extent(self, origin, direction, lo: float, hi: float, z: float):
        """Where along ``origin + t * direction`` (``t`` in ``[lo, hi]``) the sonar hears
        the object: ``(t_first, t_last)``, each edge half-way between the outermost ping
        that hears it and the silent one beyond; None if no ping does."""
        ts = np.arange(lo, hi + PROFILE_STEP / 2, PROFILE_STEP)
        o, u = np.asarray(origin, dtype=float), np.asarray(direction, dtype=float)
        side = np.array([u[0], u[1], 0.0])
        heights, _ = self.line(o[None, :2] + ts[:, None] * u[None, :2], z, side)
        seen = np.flatnonzero(np.nan_to_num(heights, nan=0.0) > FLOOR_GATE)
        if not len(seen):
            return None
        i0, i1 = int(seen[0]), int(seen[-1])
        t0 = 0.5 * (ts[i0] + ts[i0 - 1]) if i0 > 0 else float(ts[i0])
        t1 = 0.5 * (ts[i1] + ts[i1 + 1]) if i1 + 1 < len(ts) else float(ts[i1])
        return float(t0), float(t1)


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


def scanner_for(world, sighting, theta_deg: float, error=None, pivot=None) -> DownScanner:
    """The :class:`DownScanner` of an attempt from approach ``theta_deg``."""
    u = sighting.direction(theta_deg)
    return DownScanner(world, error, pivot, math.atan2(-u[1], -u[0]))


def look_height(scanner: DownScanner, sighting, theta_deg: float) -> float:
    """A first look along the approach line from as high as the arm lifts the sonar:
    the height (m) the next scans run from, :data:`SCAN_STANDOFF` above the highest
    return (above the floor if the sonar heard nothing)."""
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    s = np.arange(-far - 0.01, near + 0.01 + LOOK_STEP / 2, LOOK_STEP)
    ceiling = scanner.world.robot.sonar_ceiling(scanner.world.robot.preferred_reach)
    heights, _ = scanner.line(_on_line(sighting, theta_deg, s), ceiling)
    top = float(np.nanmax(heights)) if np.isfinite(heights).any() else 0.0
    return max(top, 0.0) + SCAN_STANDOFF


def _on_line(sighting, theta_deg: float, s: np.ndarray, offset: float = 0.0) -> np.ndarray:
    """Points ``s`` m along the approach line (from vision's centre toward the robot),
    ``offset`` m to its left: (k, 2)."""
    c = np.asarray(sighting.center, dtype=float)
    u = sighting.direction(theta_deg)
    v = np.array([-u[1], u[0]])
    return c[None, :] + s[:, None] * u[None, :] + offset * v[None, :]


def sonar_profile(
    scanner: DownScanner, sighting, theta_deg: float, height: float, offset: float = 0.0
) -> Profile:
    """Scan the wrist sonar along the approach line, looking down from ``height``, and
    read the top: from beyond the far face to beyond the near face (as in a D-Scan),
    ``offset`` m to the left of the (re-centred) centre line."""
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    s = np.arange(-far - CENTRE_MARGIN, near + CENTRE_MARGIN, PROFILE_STEP)
    u = sighting.direction(theta_deg)
    side = np.array([u[0], u[1], 0.0])
    heights, footprints = scanner.line(_on_line(sighting, theta_deg, s, offset), height, side)
    z = np.maximum(np.nan_to_num(heights, nan=0.0), 0.0)
    footprint = np.where(np.isnan(heights), 0.0, footprints)
    sigma = np.zeros_like(footprint)
    if scanner.rng is not None:  # the ideal beam (no noise seed) reads exact ranges
        beam = scanner.beam
        ranges = footprint / scanner.tan_half
        sigma = np.where(
            footprint > 0.0, beam.range_noise_frac * ranges + beam.range_noise_in * INCH, 0.0
        )
    return Profile(s=s, z=z, footprint=footprint, range_sigma=sigma)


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
    scanner: DownScanner, sighting, theta_deg: float, height: float
) -> tuple[Any, float]:
    """Find the object with the wrist sonar before a grasp: ``(view, lateral shift m)``.

    A line across the approach through vision's centre finds the object's sides, then one
    along the approach through the middle of those its ends. Where the middles differ
    from vision's silhouette -- because the base is not quite where it believes, and by
    what the sonar resolves -- the robot moves its plan by the difference, as HERO's
    grasp scripts re-found objects with the wrist sonar.
    """
    center = np.asarray(sighting.center, dtype=float)
    u = sighting.direction(theta_deg)
    v = np.array([-u[1], u[0]])
    left, right = sighting.near_face(theta_deg + 90.0), sighting.near_face(theta_deg - 90.0)
    across = scanner.extent(center, v, -right - CENTRE_MARGIN, left + CENTRE_MARGIN, height)
    shift_t = 0.0
    if across is not None:
        shift_t = 0.5 * (across[0] + across[1]) - 0.5 * (left - right)
    line = center + shift_t * v
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    along = scanner.extent(line, u, -far - CENTRE_MARGIN, near + CENTRE_MARGIN, height)
    shift_s = 0.0
    if along is not None:
        shift_s = 0.5 * (along[0] + along[1]) - 0.5 * (near - far)
    moved = center + shift_s * u + shift_t * v
    return _Centred(sighting, (float(moved[0]), float(moved[1]))), shift_t
