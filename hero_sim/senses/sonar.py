"""The wrist sonar: one beam model for every sensing procedure.

A ping casts a cone of rays from the sonar site along its beam axis in ONE call of
:func:`hero_sim.senses.raycast.multi_ray` (an Embree BVH of the scene, or ``mj_multiRay``
with ``HERO_SIM_RAYS=mujoco``; same answers), against geom groups 0 and 1 only (floor,
room and the objects' visual meshes -- never the robot, docs/design.md). The echo is the
nearest return inside the beam, as with a Polaroid 6500 ranging module, where the first
echo above threshold stops the clock:

* a ray *returns* when it hits a surface whose incidence angle (between the ray and the
  surface normal) is within ``incidence_cutoff_deg``; a surface hit more obliquely
  reflects the sound away (specular) and returns nothing -- but still blocks the ray;
* echoes nearer than ``min_range_in`` (transducer ringing) or farther than
  ``max_range_in`` are not heard;
* with noise on, each ping draws a beam-edge jitter (the cone's half-angle varies from
  ping to ping, as the echo threshold meets the beam's skirt at a different angle), a
  range error (a fraction of the range plus a constant), an arm positioning jitter of
  the origin (used by the procedures), and a dropout (no echo at all).

:func:`cast_pings` casts the pings of a scan line, a sweep or a whole procedure in one
ray cast and selects their echoes together (:class:`Echoes`, arrays); each ping is what
:func:`ping` gives from its pose, only the noise is drawn in another order: per batch,
each kind of draw for all its pings at once.

Every parameter lives in :class:`BeamModel`; :data:`BEAM` is the one instance used.
Every random draw comes from the ``numpy.random.Generator`` passed in.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from hero_sim.senses import raycast
from hero_sim.units import INCH

#: What the sonar sees: static world (0) and object visual meshes (1); never the robot.
SONAR_GROUPS = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)


@dataclass(frozen=True)
class BeamModel:
    """Every parameter of the sonar, in one place.

    Attributes:
        half_angle_deg: half-angle of the cone of rays. The Polaroid 6500 beam is about
            12 deg wide at -3 dB, so 6 deg.
        ring_fractions: radii of the rings of rays, as fractions of the half-angle (an
            axis ray is always cast too).
        ring_rays: rays per ring; multiples of 4 so that every ring has rays exactly in
            the beam's horizontal and vertical planes, where the sweeps find edges. 81
            rays in all: at 6 in the outer ring's rays are 0.12 in apart, close enough
            to find a cup's 0.08 in rim most of the time (49 rays missed it often enough
            to bias S-Sweep and D-Scan readings of cups).
        incidence_cutoff_deg: a ray returns only when it meets a surface within this angle
            of the surface normal. Webots' sonar uses 22.5 deg for smooth surfaces; the
            paper's cardboard, foam and can surfaces echo far more obliquely (figure 12
            reads a tennis can at 30 deg of elevation from 13 in, i.e. from its side wall
            at 30 deg incidence, and curved sides of cans are measured to their full
            width), so we use 70 deg: still well below the 78 deg or more at which a
            horizontal beam grazes the floor, so the floor never echoes in sweeps and
            side scans.
        min_range_in: nearest echo heard. The 6500's default blanking hides echoes
            nearer than about 6 in; scans at a 6 in standoff would then lose their own
            face echoes to noise, so the wrist unit runs with the blanking shortened (the
            module's BINH input) to 3 in.
        max_range_in: farthest echo heard: 35 ft.
        range_noise_frac: sigma of the range error as a fraction of the range (the 6500
            is quoted at +-1 % of reading; 0.5 % sigma).
        range_noise_in: constant part of the range error sigma (in).
        edge_jitter_deg: sigma of the per-ping jitter of the beam's half-angle. A
            Monte-Carlo of an idealised edge put it at 1.0-1.2 deg for Table 4's errors
            (shared notes); on the real meshes many noise-free 5 deg sweep readings sit
            within about 1 deg of a step, and 0.6 deg is what keeps 95 % of repeated
            readings within +-5 deg (tests/test_procedures.py).
        position_jitter_in: sigma (each axis) of the arm's positioning error of the sonar
            origin: drawn for every step of a scan (each 0.3 in step is a new arm
            position) and once per sweep (the wrist turns, the arm holds still).
        dropout: probability that a ping hears no echo at all.
    """

    half_angle_deg: float = 6.0
    ring_fractions: tuple[float, ...] = (0.25, 0.5, 0.75, 1.0)
    ring_rays: tuple[int, ...] = (8, 16, 24, 32)
    incidence_cutoff_deg: float = 70.0
    min_range_in: float = 3.0
    max_range_in: float = 420.0
    range_noise_frac: float = 0.005
    range_noise_in: float = 0.04
    edge_jitter_deg: float = 0.6
    position_jitter_in: float = 0.05
    dropout: float = 0.005

    @property
    def n_rays(self) -> int:
        return 1 + sum(self.ring_rays)

    def cone(self, half_angle_deg: float | None = None) -> np.ndarray:
        """Ray directions in the beam frame (z = axis, x = beam's "side"); shape (n, 3)."""
        a = math.radians(self.half_angle_deg if half_angle_deg is None else half_angle_deg)
        dirs = [np.array([0.0, 0.0, 1.0])]
        for frac, n in zip(self.ring_fractions, self.ring_rays):
            t = frac * a
            phi = 2 * np.pi * np.arange(n) / n
            dirs.append(
                np.c_[np.sin(t) * np.cos(phi), np.sin(t) * np.sin(phi), np.full(n, np.cos(t))]
            )
        return np.vstack(dirs)


#: The one beam model used by every procedure.
BEAM = BeamModel()


@dataclass(frozen=True)
class Ping:
    """One ping: the echo and, for recording, every ray of the cone.

    Attributes:
        origin, direction: where the sonar was and where its axis pointed (world, m).
        range: the echo range (m), or None when nothing was heard.
        directions: (n, 3) world directions of the cone's rays this ping.
        distances: (n,) hit distance of each ray (m), -1 for a miss.
        echoes: (n,) whether each ray returned an echo (incidence and range gates).
        geom: geom id of the echoing surface (-1 when no echo).
    """

    origin: np.ndarray
    direction: np.ndarray
    range: float | None
    directions: np.ndarray = field(repr=False)
    distances: np.ndarray = field(repr=False)
    echoes: np.ndarray = field(repr=False)
    geom: int = -1

    @property
    def range_in(self) -> float | None:
        """The echo range in inches (None when nothing was heard)."""
        return None if self.range is None else self.range / INCH

    @property
    def hits(self) -> np.ndarray:
        """(n,) whether each ray hit anything (echo or not)."""
        return self.distances >= 0

    @property
    def echo_point(self) -> np.ndarray | None:
        """Where the echo came from, along the beam axis (m), for sonar maps."""
        if self.range is None:
            return None
        return self.origin + self.range * self.direction


def beam_frame(direction, side=None) -> np.ndarray:
    """Rotation (3x3, columns x, y, z) with z along ``direction``.

    The beam's x axis is ``side`` made perpendicular to the axis; by default the horizontal
    direction perpendicular to the axis (world x for a vertical beam), so the rings'
    first rays lie in the sweep planes.
    """
    # Plain float arithmetic: this runs once per ping and numpy's per-call overhead
    # would dominate a 3-vector.
    side = None if side is None else (float(side[0]), float(side[1]), float(side[2]))
    row = _frame(float(direction[0]), float(direction[1]), float(direction[2]), side)
    return np.array(row).reshape(3, 3)


def _frame(zx: float, zy: float, zz: float, side) -> tuple[float, ...]:
    """:func:`beam_frame`'s matrix, row by row, from floats."""
    n = math.sqrt(zx * zx + zy * zy + zz * zz)
    zx, zy, zz = zx / n, zy / n, zz / n
    if side is None:
        sx, sy, sz = -zy, zx, 0.0  # up x z
        if sx * sx + sy * sy < 1e-18:
            sx, sy, sz = 1.0, 0.0, 0.0
    else:
        sx, sy, sz = side
    dot = sx * zx + sy * zy + sz * zz
    sx, sy, sz = sx - dot * zx, sy - dot * zy, sz - dot * zz
    n = math.sqrt(sx * sx + sy * sy + sz * sz)
    sx, sy, sz = sx / n, sy / n, sz / n
    yx, yy, yz = zy * sz - zz * sy, zz * sx - zx * sz, zx * sy - zy * sx
    return (sx, yx, zx, sy, yy, zy, sz, yz, zz)


def beam_frames(directions, sides=None) -> np.ndarray:
    """:func:`beam_frame` for ``k`` beams at once: (k, 3, 3), the same arithmetic on
    arrays (elementwise IEEE operations in the same order, so the same bits).

    Args:
        directions: (k, 3) beam axes.
        sides: None, one (3,) vector, or (k, 3) vectors fixing each pattern's roll.
    """
    z = np.asarray(directions, dtype=float).reshape(-1, 3)
    zx, zy, zz = z[:, 0], z[:, 1], z[:, 2]
    n = np.sqrt(zx * zx + zy * zy + zz * zz)
    zx, zy, zz = zx / n, zy / n, zz / n
    k = len(z)
    if sides is None:
        sx, sy, sz = -zy, zx.copy(), np.zeros(k)  # up x z
        vertical = sx * sx + sy * sy < 1e-18
        sx[vertical], sy[vertical] = 1.0, 0.0
    else:
        side = np.broadcast_to(np.asarray(sides, dtype=float), (k, 3))
        sx, sy, sz = side[:, 0], side[:, 1], side[:, 2]
    dot = sx * zx + sy * zy + sz * zz
    sx, sy, sz = sx - dot * zx, sy - dot * zy, sz - dot * zz
    n = np.sqrt(sx * sx + sy * sy + sz * sz)
    sx, sy, sz = sx / n, sy / n, sz / n
    yx, yy, yz = zy * sz - zz * sy, zz * sx - zx * sz, zx * sy - zy * sx
    return np.stack([sx, yx, zx, sy, yy, zy, sz, yz, zz], axis=1).reshape(k, 3, 3)


class _Cache:
    """Per-beam constants every ping reuses."""

    def __init__(self, beam: BeamModel):
        fr = [0.0]
        cphi = [1.0]
        sphi = [0.0]
        for frac, k in zip(beam.ring_fractions, beam.ring_rays):
            phi = 2 * np.pi * np.arange(k) / k
            fr += [frac] * k
            cphi += list(np.cos(phi))
            sphi += list(np.sin(phi))
        self.frac = np.array(fr)
        # Each ray's ring, and the rings' fractions: a cone's sines and cosines are taken
        # once per ring (the same products, so the same bits as per ray).
        self.rings, self.ring = np.unique(self.frac, return_inverse=True)
        self.cphi = np.array(cphi)
        self.sphi = np.array(sphi)
        self.nominal = beam.cone()
        self.cos_cut = math.cos(math.radians(beam.incidence_cutoff_deg))

    def cone(self, half_deg: float) -> np.ndarray:
        t = self.frac * math.radians(half_deg)
        out = np.empty((len(t), 3))
        st = np.sin(t)
        np.multiply(st, self.cphi, out=out[:, 0])
        np.multiply(st, self.sphi, out=out[:, 1])
        np.cos(t, out=out[:, 2])
        return out


_CACHES: dict[BeamModel, _Cache] = {}
_LAST: list = [None, None]  # the beam model asked for last, and its cache


def _cache(beam: BeamModel) -> _Cache:
    """The beam's :class:`_Cache`. The model is frozen, so the last one asked for is
    known by identity: hashing its eleven fields cost more than a ping's noise draws."""
    if _LAST[0] is not beam:
        _LAST[:] = beam, _CACHES.get(beam) or _CACHES.setdefault(beam, _Cache(beam))
    return _LAST[1]


def ping(
    model,
    data,
    origin,
    direction,
    rng: np.random.Generator | None = None,
    noise: bool = True,
    *,
    beam: BeamModel = BEAM,
    side=None,
    engine: str | None = None,
) -> Ping:
    """Cast one ping (one :func:`~hero_sim.senses.raycast.multi_ray`) and return its echo.

    Args:
        model, data: the compiled scene, with kinematics up to date.
        origin: (3,) sonar position, world frame (m).
        direction: (3,) beam axis (normalised here).
        rng: the generator for every noise draw; required when ``noise`` is on.
        noise: off gives the ideal beam: nominal half-angle, exact ranges, no dropout.
        beam: the beam model (default :data:`BEAM`).
        side: optional vector fixing the roll of the ray pattern (see :func:`beam_frame`).
        engine: the ray engine, ``"embree"`` or ``"mujoco"`` (default: ``$HERO_SIM_RAYS``,
            else Embree; see :mod:`hero_sim.senses.raycast`).

    Returns:
        The :class:`Ping`.
    """
    if noise and rng is None:
        raise ValueError("ping(noise=True) needs rng, a numpy.random.Generator")
    cache = _cache(beam)
    origin = np.asarray(origin, dtype=float)
    frame = beam_frame(direction, side)
    draw = rng if noise else None  # the generator of the noise draws, if any
    if draw is not None:
        half = max(0.5, beam.half_angle_deg + beam.edge_jitter_deg * float(draw.standard_normal()))
        local = cache.cone(half)
    else:
        local = cache.nominal
    dirs = local @ frame.T
    hits = raycast.multi_ray(
        model, data, origin, dirs, SONAR_GROUPS, 1, -1, beam.max_range_in * INCH, engine=engine
    )
    dist = hits.dist
    # Incidence: the angle between the ray and the surface normal, whichever way the
    # mesh's face winding makes the normal point. A ray that meets a surface too
    # obliquely returns nothing but is still blocked by it. Misses (-1) fail the
    # minimum range; the ray cast's cutoff already dropped what lies beyond the maximum.
    echo = (dist >= beam.min_range_in * INCH) & (np.abs(hits.cos) >= cache.cos_cut)
    rng_m: float | None = None
    geom = -1
    if echo.any() and not (draw is not None and draw.random() < beam.dropout):
        k = int(np.argmin(np.where(echo, dist, np.inf)))
        rng_m = float(dist[k])
        geom = int(hits.geom[k])
        if draw is not None:
            sigma = beam.range_noise_frac * rng_m + beam.range_noise_in * INCH
            rng_m = max(0.0, rng_m + sigma * float(draw.standard_normal()))
    return Ping(origin, frame[:, 2].copy(), rng_m, dirs, dist, echo, geom)


@dataclass(frozen=True)
class Echoes:
    """What ``k`` pings cast together heard (:func:`cast_pings`), as arrays.

    Attributes:
        origins, axes: (k, 3) where each ping started and its beam axis (world, m).
        ranges: (k,) echo ranges (m); NaN where nothing was heard.
        geoms: (k,) geom id of each echoing surface (-1 where nothing was heard).
        directions: (k, n, 3) world directions of every ray of each cone.
        distances: (k, n) hit distances (m), -1 for a miss.
        echoes: (k, n) whether each ray returned an echo.
    """

    origins: np.ndarray
    axes: np.ndarray
    ranges: np.ndarray
    geoms: np.ndarray
    directions: np.ndarray = field(repr=False)
    distances: np.ndarray = field(repr=False)
    echoes: np.ndarray = field(repr=False)

    def pings(self, which=None) -> list[Ping]:
        """The :class:`Ping` of each ping (``which``: indices of some of them)."""
        idx = range(len(self.ranges)) if which is None else which
        heard = ~np.isnan(self.ranges)
        rng_m = self.ranges.tolist()
        geoms = self.geoms.tolist()
        o, a, dirs = self.origins, self.axes, self.directions
        dist, echo = self.distances, self.echoes
        return [
            _ping(o[i], a[i], rng_m[i] if heard[i] else None, dirs[i], dist[i], echo[i], geoms[i])
            for i in idx
        ]


def cast_pings(
    model,
    data,
    origins,
    directions,
    rng: np.random.Generator | None = None,
    noise: bool = True,
    *,
    beam: BeamModel = BEAM,
    sides=None,
    engine: str | None = None,
) -> Echoes:
    """Cast ``k`` pings at once (one ray cast for all their rays): their :class:`Echoes`.

    Each ping is what :func:`ping` would hear from the same origin and direction, with
    the noise drawn for all ``k`` together, in this order: ``k`` standard normals for the
    beam-edge jitter, ``k`` uniforms for the dropouts, ``k`` standard normals for the
    range errors (one of each per ping, heard or not). The values differ from ``k`` calls
    of :func:`ping` on the same generator, with the same distribution.

    Args:
        origins: (k, 3) sonar positions (m).
        directions: (k, 3) beam axes, or one (3,) axis for all.
        sides: None, one (3,) vector, or (k, 3) vectors fixing the patterns' roll.
        rng, noise, beam, engine: as for :func:`ping`.
    """
    if noise and rng is None:
        raise ValueError("cast_pings(noise=True) needs rng, a numpy.random.Generator")
    cache = _cache(beam)
    origins = np.asarray(origins, dtype=float).reshape(-1, 3)
    k, n = len(origins), len(cache.frac)
    axes = np.asarray(directions, dtype=float)
    if axes.shape != (k, 3):
        axes = np.broadcast_to(axes, (k, 3))
    frames = beam_frames(axes, sides)
    draw = rng if noise else None  # the generator of the noise draws, if any
    edge = None if draw is None else draw.standard_normal(k)
    dirs = rotate_patterns(_cones(cache, beam, k, edge), frames)  # each local @ frame.T
    hits = raycast.cast_rays(
        model,
        data,
        np.repeat(origins, n, axis=0),
        dirs.reshape(-1, 3),
        SONAR_GROUPS,
        1,
        -1,
        beam.max_range_in * INCH,
        engine=engine,
    )
    dist = hits.dist.reshape(k, n)
    echo = (dist >= beam.min_range_in * INCH) & (np.abs(hits.cos.reshape(k, n)) >= cache.cos_cut)
    heard = echo.any(axis=1)
    nearest = np.argmin(np.where(echo, dist, np.inf), axis=1)
    rows = np.arange(k)
    ranges = dist[rows, nearest]
    geoms = hits.geom.reshape(k, n)[rows, nearest]
    if draw is not None:
        heard &= draw.random(k) >= beam.dropout
        sigma = beam.range_noise_frac * ranges + beam.range_noise_in * INCH
        ranges = np.maximum(0.0, ranges + sigma * draw.standard_normal(k))
    ranges[~heard] = np.nan
    geoms[~heard] = -1
    return Echoes(origins, frames[:, :, 2].copy(), ranges, geoms, dirs, dist, echo)


def ping_many(
    model, data, origins, directions, rng=None, noise: bool = True, **kwargs
) -> list[Ping]:
    """:func:`cast_pings` as a list of :class:`Ping` (same arguments)."""
    return cast_pings(model, data, origins, directions, rng, noise, **kwargs).pings()


def _cones(cache: _Cache, beam: BeamModel, k: int, edge: np.ndarray | None):
    """The ray patterns of ``k`` pings in their beam frames, (k, n, 3): each with the
    beam-edge jitter of its standard normal in ``edge``, or all nominal without it."""
    n = len(cache.frac)
    if edge is None:
        return np.broadcast_to(cache.nominal, (k, n, 3))
    half = np.maximum(0.5, beam.half_angle_deg + beam.edge_jitter_deg * edge)
    t = np.radians(half)[:, None] * cache.rings  # (k, rings)
    st = np.sin(t)[:, cache.ring]
    local = np.empty((k, n, 3))
    np.multiply(st, cache.cphi, out=local[:, :, 0])
    np.multiply(st, cache.sphi, out=local[:, :, 1])
    local[:, :, 2] = np.cos(t)[:, cache.ring]
    return local


def rotate_patterns(local: np.ndarray, frames: np.ndarray) -> np.ndarray:
    """``einsum("knj,kij->kni", local, frames)``, the same sums in the same order
    (``(j0 + j2) + j1``, as numpy's einsum adds three terms; bit for bit, tested) at half
    its cost."""
    out = (
        local[:, :, None, 0] * frames[:, None, :, 0] + local[:, :, None, 2] * frames[:, None, :, 2]
    )
    out += local[:, :, None, 1] * frames[:, None, :, 1]
    return out


def _ping(origin, direction, range_m, directions, distances, echoes, geom) -> Ping:
    """A :class:`Ping`, built without the frozen dataclass's per-field checks (a scan
    line makes many)."""
    p = object.__new__(Ping)
    p.__dict__.update(
        origin=origin,
        direction=direction,
        range=range_m,
        directions=directions,
        distances=distances,
        echoes=echoes,
        geom=geom,
    )
    return p
