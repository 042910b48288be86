"""Overhead vision: what a ceiling depth camera sees of the object and the robot.

The paper's ceiling camera sees the whole laboratory through a fish-eye lens; its image
is coarse and 2-D, good for finding objects and planning approaches, not for identifying
them (Tan, section 3). Here the camera is a depth camera 3 m up: a pinhole whose pixels
are rays cast with ``mj_multiRay`` through a grid of floor points. Each pixel returns a
range, hence a hit point and its height above the floor. The segmentation reads no body
or geom ids, names or catalog dimensions; geom ids only spare rays, with the same
ranges: ``mj_multiRay`` gives each ray the nearest of its geoms' own distances, so a ray
that cannot meet the object or the robot (it passes their geoms' bounding spheres) sees
the empty laboratory's range, cached with the room image's background, and a window
ray that met the scenery or nothing has its background range already.

**Segmentation by height.** A pixel is *raised* when its height exceeds the empty
laboratory's by more than ``RAISED_Z`` (0.1 in). The empty laboratory (floor, walls,
waste box: the fixed scenery, geom group 0) is the camera's background image, taken once
per model without noise as a calibration would. Raised pixels are grouped into
8-connected blobs; the blob under the robot's base position (its odometry, which HERO
knew from dead reckoning) is the robot; the largest other blob is the object. Holes
inside the object's blob (an open box's low floor, dropped pixels) are filled: the
silhouette is the object's outline as seen from above.

**Pixel noise** (``rng`` given; :class:`PixelNoise`): every pixel's range gets Gaussian
noise (sigma 0.5 mm, so the 2.5 mm height threshold is 5 sigma above a floor pixel), and
0.5 % of pixels return nothing (dropouts, which count as not raised). Without ``rng`` the
camera is ideal. The background image is noise-free.

**Three images.** A coarse room image (``ROOM_PIXEL``, 5 cm) finds the object's blob and
is what a recording shows; a window around the blob at ``MID_PIXEL`` (6 mm) segments the
object; every window pixel on or next to the silhouette's edge is then re-cast as 4 x 4
rays at ``FINE_PIXEL`` (1.5 mm), so the edges -- hence the near faces, from which the
sensing positions stand 6 in -- are right to a few hundredths of an inch at a fraction of
the rays a full fine image would need. Each pixel stands where its ray really met the
object (no parallax for tall objects) and is weighted by the floor area it covers there.

**The object frame** (docs/design.md): origin at the silhouette's centroid. Its axes come
from the silhouette's edges and principal axes: the minimum-area rectangle around the
convex hull of the silhouette pixels (rotating calipers over the hull's edges), so a box's
frame follows its faces at any yaw. The candidate 0 deg directions are the rectangle's
long axis, both ways; for a square rectangle (sides within ``SQUARE_TOL``) all four side
normals. A silhouette that is not box-like (it covers less than ``RECT_FILL`` of its
rectangle: a tapered lying cup, a bottle) takes the major axis of its second moments
instead, which every pixel helps to place (the rectangle of a tapered outline rests on
its short ends and is off by up to 2 deg). Of the candidates, the paper's rule picks the
one whose half of the silhouette (the side of the rectangle's mid-line across that
direction) has the most pixels. Candidates within
``HALF_TIE`` of the best tie, and then the one nearest world +x is taken; the tie is
reported, not hidden: :attr:`Sighting.symmetries` lists the rotations (0, 90, 180, 270)
that map the silhouette onto itself (its support function within ``SYM_TOL``) and that
the half rule cannot tell apart. A sensing orientation ``theta`` and ``theta + g`` for a
``g`` in it are indistinguishable to the camera. A *round* silhouette (its width the same
in every direction within ``ROUND_TOL``) has no axis at all: :attr:`Sighting.round` is
True, the 0 deg direction is world +x and every rotation is a symmetry.

The robot's pose is its base odometry (joints ``base_x``, ``base_y``, ``base_yaw``): a
2-D blob cannot tell the robot's heading.
"""

from __future__ import annotations

import collections
import math
import weakref
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import ndimage
from scipy.spatial import ConvexHull, QhullError

from hero_sim.errors import SimulationError
from hero_sim.senses.raycast import ray_geoms
from hero_sim.units import in_to_m

#: Height of the camera above the floor (m).
CEILING_Z = 3.0
#: Half-size of the room the coarse image covers (m), centred on the world origin.
ROOM_HALF = 3.0
#: Pixel pitch of the coarse room image (m): every catalog object (2 in and up) spans a ray.
ROOM_PIXEL = 0.05
#: Room image pitch (m) used when the coarse image sees no object: the smallest allowed
#: user object (0.25 in) cannot fall between two of its rays.
ROOM_PIXEL_SMALL = 0.006
#: Pixel pitch of the window around the object (m).
MID_PIXEL = 0.006
#: Sub-pixels per window pixel along each axis at the silhouette's edge.
SUBDIVIDE = 4
#: Pitch of the edge pixels (m); 1.5 mm = 0.06 in.
FINE_PIXEL = MID_PIXEL / SUBDIVIDE
#: Margin of the window around the coarse blob (m), beyond one room pixel.
FINE_MARGIN = 0.01
#: A pixel this far above the empty laboratory is raised: 0.1 in.
RAISED_Z = in_to_m(0.1)
#: Blobs within this distance (m) of the robot's base position are the robot.
ROBOT_SEARCH = 0.1
#: Halves within this fraction of the pixels of the best candidate tie (design.md).
HALF_TIE = 0.02
#: Round: the silhouette's widths over all directions differ by at most this fraction of
#: the largest, plus two edge pixels.
ROUND_TOL = 0.02
#: Square: the rectangle's sides differ by at most this fraction, plus two edge pixels.
SQUARE_TOL = 0.02
#: A silhouette covering less of its minimum-area rectangle than this is not box-like:
#: its axis is the major axis of its second moments (when they do not tie within
#: ``MOMENT_TIE``), not the rectangle's edges. Boxes and lying cans cover 94-100 %,
#: tapered lying cups and bottles 80-86 %.
RECT_FILL = 0.9
MOMENT_TIE = 0.1
#: A rotation maps the silhouette onto itself when its support function moves by at most
#: this fraction of the largest extent, plus two edge pixels.
SYM_TOL = 0.01
#: The four sensing orientations (deg): the rotations symmetries are drawn from.
QUARTER_TURNS = (0, 90, 180, 270)

#: Geom groups the camera sees: static world (0), object meshes (1), robot visuals (2).
CAMERA_GROUPS = np.array([1, 1, 1, 0, 0, 0], dtype=np.uint8)
#: The fixed scenery of the empty laboratory (its background image).
SCENERY_GROUPS = np.array([1, 0, 0, 0, 0, 0], dtype=np.uint8)

BACKGROUND, OBJECT, ROBOT = 0, 1, 2


@dataclass(frozen=True)
class PixelNoise:
    """The depth camera's noise (applied only when ``observe`` gets an ``rng``).

    Attributes:
        range_sigma_m: Gaussian noise of every pixel's range (m).
        dropout: probability that a pixel returns nothing (then it is not raised).
    """

    range_sigma_m: float = 0.0005
    dropout: float = 0.005


NOISE = PixelNoise()


@dataclass(frozen=True)
class Image:
    """One overhead image: a height map and a label per pixel.

    Attributes:
        heights: (ny, nx) height above the floor where each pixel's ray met the scene (m).
        labels: (ny, nx) uint8 from segmentation: 0 background, 1 object, 2 robot.
        x0, y0: world coordinates (m) of the floor point of pixel [0, 0].
        pitch: pixel size on the floor (m). Row index grows with y, column index with x.
        hit_xy: (ny, nx, 2) world (x, y) where each pixel's ray met the scene.
        valid: (ny, nx) False where the pixel returned nothing (noise dropouts).
    """

    heights: np.ndarray
    labels: np.ndarray
    x0: float
    y0: float
    pitch: float
    hit_xy: np.ndarray = field(repr=False, default=None)
    valid: np.ndarray = field(repr=False, default=None)

    def pixel_xy(self, mask: np.ndarray) -> np.ndarray:
        """World (x, y) of the floor points of the pixels selected by ``mask``; (n, 2)."""
        rows, cols = np.nonzero(mask)
        return np.column_stack([self.x0 + cols * self.pitch, self.y0 + rows * self.pitch])


@dataclass(frozen=True)
class Sighting:
    """What the ceiling camera saw.

    Attributes:
        center: (x, y) of the object's silhouette centroid, world frame (m).
        axis_deg: world direction of the object's 0 deg axis (degrees, [0, 360)).
        robot_pose: (x, y, yaw) of the robot base (m, m, rad).
        support_deg, support_m: object-frame angles (deg) and the silhouette's extent (m)
            from the centre along each; :meth:`near_face` interpolates it.
        pixels: number of object pixels in the window (at edge-pixel resolution).
        symmetries: rotations (deg, of 0, 90, 180, 270) of the object frame the camera
            cannot tell from the frame it chose: each maps the silhouette onto itself and
            its half has as many pixels. Always holds 0.
        round: the silhouette is round (no axis; 0 deg is world +x; every rotation is a
            symmetry).
        extent_m: sides of the minimum-area rectangle along the 0 deg axis and across
            (m); for a round silhouette, its mean width twice.
        front_share: share of the pixels in the half the 0 deg axis points to.
        room: the coarse room image (for recording).
        window: the object window, at ``MID_PIXEL``.
    """

    center: tuple[float, float]
    axis_deg: float
    robot_pose: tuple[float, float, float]
    support_deg: np.ndarray = field(repr=False)
    support_m: np.ndarray = field(repr=False)
    pixels: int = 0
    symmetries: tuple[int, ...] = (0,)
    round: bool = False
    extent_m: tuple[float, float] = (0.0, 0.0)
    front_share: float = 0.5
    room: Image | None = field(default=None, repr=False)
    window: Image | None = field(default=None, repr=False)
    # near_face's answers by angle: a grasp's scans and plan ask for the same few faces
    # again and again, and each answer interpolates round the silhouette.
    _faces: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def direction(self, theta_deg: float) -> np.ndarray:
        """Unit vector (world x, y) of object-frame angle ``theta_deg``."""
        a = math.radians(self.axis_deg + theta_deg)
        return np.array([math.cos(a), math.sin(a)])

    def near_face(self, theta_deg: float) -> float:
        """Distance (m) from the centre to the silhouette's edge along object-frame theta.

        It is the silhouette's support function: the farthest extent of any object pixel
        along that direction, so a sonar standing ``d`` beyond it is ``d`` from the
        nearest part of the object facing it.
        """
        t = float(theta_deg)
        # setdefault: a sighting unpickled from before the memo existed has none yet.
        faces = self.__dict__.setdefault("_faces", {})
        face = faces.get(t)
        if face is None:
            face = float(np.interp(t % 360.0, self.support_deg, self.support_m, period=360.0))
            faces[t] = face
        return face

    def world_point(self, theta_deg: float, distance_m: float) -> np.ndarray:
        """World (x, y) of the point ``distance_m`` beyond the near face along theta."""
        r = self.near_face(theta_deg) + distance_m
        return np.asarray(self.center) + r * self.direction(theta_deg)


# ---------------------------------------------------------------------------- rays
@dataclass(frozen=True)
class _Rays:
    """The camera's rays from ``origin`` through floor points.

    Attributes:
        origin: (3,) the pinhole.
        vec: (n, 3) unit directions.
        floor_range: (n,) range to the floor plane (z = 0): what a ray that hits nothing
            sees.
    """

    origin: np.ndarray
    vec: np.ndarray
    floor_range: np.ndarray


def _rays(origin, floor_xy) -> _Rays:
    """The rays from ``origin`` through floor points ``floor_xy`` (n, 2)."""
    n = len(floor_xy)
    vec = np.empty((n, 3))
    # A tiny offset keeps grid rays off mesh vertices and edges exactly (api-notes.md).
    vec[:, 0] = floor_xy[:, 0] - origin[0] + 1.3e-7
    vec[:, 1] = floor_xy[:, 1] - origin[1] + 0.7e-7
    vec[:, 2] = -origin[2]
    vec /= np.linalg.norm(vec, axis=1, keepdims=True)
    return _Rays(origin, vec, origin[2] / -vec[:, 2])


def _ranges(model, data, rays: _Rays, groups, only=None) -> tuple[np.ndarray, np.ndarray]:
    """Range along each ray (those ``only`` selects, else all) to the first surface of a
    geom in ``groups`` (``mj_multiRay``), the floor range where it meets nothing; and
    the geom it met (-1 for none)."""
    import mujoco

    vec = rays.vec if only is None else rays.vec[only]
    n = len(vec)
    geomid = np.full(n, -1, dtype=np.int32)
    dist = np.full(n, -1.0)
    if n:
        z = rays.origin[2]
        mujoco.mj_multiRay(
            model, data, rays.origin, vec.ravel(), groups, 1, -1, geomid, dist, None, n, 2 * z
        )
    floor = rays.floor_range if only is None else rays.floor_range[only]
    return np.where(dist >= 0, dist, floor), geomid


def _seen(rays: _Rays, dist, rng=None, noise: PixelNoise = NOISE):
    """What the camera reads of rays meeting the scene at ranges ``dist``: (heights,
    hit_xy, valid), the hit height above the floor, where it hit, and False for dropped
    pixels (only with ``rng``, which draws the pixel noise)."""
    n = len(dist)
    valid = np.ones(n, dtype=bool)
    if rng is not None:
        dist = dist + rng.normal(0.0, noise.range_sigma_m, n)
        valid = rng.random(n) >= noise.dropout
    pts = rays.origin + rays.vec * dist[:, None]
    return np.maximum(pts[:, 2], 0.0), pts[:, :2], valid


def _cast(model, data, origin, floor_xy, groups, rng=None, noise: PixelNoise = NOISE):
    """Cast the camera's rays from ``origin`` through floor points ``floor_xy`` (n, 2);
    :func:`_seen`'s (heights, hit_xy, valid)."""
    rays = _rays(origin, floor_xy)
    return _seen(rays, _ranges(model, data, rays, groups)[0], rng, noise)


@dataclass(frozen=True)
class _Movers:
    """What the camera sees of a model beyond its fixed scenery (object, robot).

    Attributes:
        scenery: (ngeom + 1,) True for the scenery's geoms (the last entry, for geom id
            -1, too): a ray that met one of them, or nothing, meets the same without
            the movers.
        geoms: (k,) the other geoms the camera sees, the movers.
        center, radius: (k, 3) the centres of their bounding boxes (geom frames) and (k,)
            bounding spheres around those boxes, plus a margin.
        cached: whether the scenery's ranges hold for good (no scenery geom moves) and
            rays past every sphere may take them (no mover is a plane).
    """

    scenery: np.ndarray
    geoms: np.ndarray
    center: np.ndarray
    radius: np.ndarray
    cached: bool


_MOVERS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _movers(model) -> _Movers:
    """The model's :class:`_Movers` (computed once per model)."""
    import mujoco

    found = _MOVERS.get(model)
    if found is not None:
        return found
    scenery = ray_geoms(model, SCENERY_GROUPS)
    mask = np.zeros(model.ngeom + 1, bool)
    mask[scenery] = mask[-1] = True
    geoms = np.array([g for g in ray_geoms(model, CAMERA_GROUPS) if not mask[g]], np.int64)
    bodies = model.geom_bodyid[scenery]
    # Read only, to know whether the scenery's ranges may be cached: every scenery body
    # fixed to the world in the kinematic tree (``body_weldid``: the body it is rigidly
    # attached to through no joint; not an equality weld) and none a mocap body (which a
    # user could move between images). Nothing here holds or moves a body: in the
    # robot's scene nmocap is 0 and the one equality couples the two finger joints
    # (tests/hero_sim/grasping/test_grasping.py checks both).
    still = np.all(model.body_weldid[bodies] == 0) and np.all(model.body_mocapid[bodies] < 0)
    plane = np.any(model.geom_type[geoms] == mujoco.mjtGeom.mjGEOM_PLANE)
    aabb = model.geom_aabb[geoms]
    # The margin is far above rounding and far below any geom: the test only has to
    # keep every ray that might meet a mover.
    radius = np.linalg.norm(aabb[:, 3:], axis=1) * (1 + 1e-6) + 1e-6
    found = _Movers(mask, geoms, aabb[:, :3].copy(), radius, bool(still and not plane))
    _MOVERS[model] = found
    return found


def _camera_ranges(model, data, rays: _Rays, scenery: np.ndarray, grid, pitch: float):
    """The ranges the camera sees along the rays of a fixed grid (``(x0, y0, n)`` and
    ``pitch``, as :func:`_grid` lays them out), given their cached ranges to the fixed
    scenery.

    Only rays that may meet a mover (:func:`_near`) are cast against everything. The
    others meet none, and ``mj_multiRay`` takes each ray's range as the nearest of its
    geoms' own ray-geom distances, so theirs is exactly ``scenery``.
    """
    movers = _movers(model)
    near = _near(movers, data, rays, grid, pitch) if movers.cached else None
    if near is None:
        return _ranges(model, data, rays, CAMERA_GROUPS)[0]
    dist = scenery.copy()
    dist[near] = _ranges(model, data, rays, CAMERA_GROUPS, near)[0]
    return dist


def _near(movers: _Movers, data, rays: _Rays, grid, pitch: float) -> np.ndarray | None:
    """Indices of the grid's rays that pass through a mover's bounding sphere; None when
    a sphere reaches the camera's height (then any ray may meet it)."""
    g = movers.geoms
    xmat = data.geom_xmat[g].reshape(-1, 3, 3)
    center = data.geom_xpos[g] + np.einsum("kij,kj->ki", xmat, movers.center)
    r, o = movers.radius, rays.origin
    below = o[2] - center[:, 2] - r
    if np.any(below <= 0):
        return None
    # First the pixels of a box around each sphere's shadow on the floor: a ray meets the
    # sphere at a height z within cz +- r and within r of its centre in x and y; its floor
    # point is H / (H - z) times as far from below the camera (H its height).
    stretch = np.stack([o[2] / (below + 2 * r), o[2] / below], 1)[:, :, None]
    reach = np.stack([center[:, :2] - r[:, None], center[:, :2] + r[:, None]], 1) - o[:2]
    ends = (reach[:, :, None] * stretch[:, None]).reshape(len(g), 4, 2)
    x0, y0, n = grid
    first = np.floor((ends.min(1) + o[:2] - (x0, y0)) / pitch).astype(int).clip(0)
    last = np.ceil((ends.max(1) + o[:2] - (x0, y0)) / pitch).astype(int).clip(None, n - 1)
    seen = np.flatnonzero(np.all(first <= last, 1))  # the spheres over the grid
    box = np.zeros((n, n), bool)
    for k in seen:
        box[first[k, 1] : last[k, 1] + 1, first[k, 0] : last[k, 0] + 1] = True
    inside = np.flatnonzero(box)
    if not len(inside):  # no mover above the grid
        return inside
    # Then the rays among them whose line passes within r of a centre w away: a unit ray
    # does iff its length along w is at least sqrt(|w|^2 - r^2) (the camera is outside
    # every sphere). Products written out: a BLAS matmul here would wake its threads.
    w = center[seen] - o
    v = rays.vec[inside].T
    along = w[:, :1] * v[0] + w[:, 1:2] * v[1] + w[:, 2:] * v[2]
    along -= np.sqrt((w * w).sum(1) - r[seen] ** 2)[:, None]
    return inside[along.max(0) >= 0]


def _grid(center_xy, half: float, pitch: float):
    """Floor points of a square grid ``center +- half`` (m): (x0, y0, n, points (n*n, 2))."""
    n = int(math.ceil(2 * half / pitch - 1e-9)) + 1
    x0 = center_xy[0] - (n - 1) * pitch / 2
    y0 = center_xy[1] - (n - 1) * pitch / 2
    gx, gy = np.meshgrid(x0 + pitch * np.arange(n), y0 + pitch * np.arange(n))
    return x0, y0, n, np.column_stack([gx.ravel(), gy.ravel()])


#: The rays of fixed views (the room images), by view: (key, (x0, y0, n), rays).
_VIEWS: dict = {}
#: Background images of the empty laboratory (the fixed scenery's ranges and heights),
#: per (model, view); models are kept alive by the cache so their ids stay theirs. At
#: most 16 entries and :data:`_SCENERY_BYTES` (a fine room image's entry is 16 MB).
_SCENERY: collections.OrderedDict = collections.OrderedDict()
_SCENERY_BYTES = 64 * 2**20


def _view(center_xy, half: float, pitch: float):
    """The key, grid corner and size ``(x0, y0, n)`` and :class:`_Rays` of the camera
    above ``center_xy`` looking at ``center +- half``, cached by view."""
    key = (float(center_xy[0]), float(center_xy[1]), float(half), float(pitch))
    view = _VIEWS.get(key)
    if view is None:
        x0, y0, n, floor = _grid(center_xy, half, pitch)
        origin = np.array([center_xy[0], center_xy[1], CEILING_Z])
        view = _VIEWS[key] = (key, (x0, y0, n), _rays(origin, floor))
        while len(_VIEWS) > 4:  # the room at its two pitches is all observe looks at
            del _VIEWS[next(iter(_VIEWS))]
    return view


def _scenery(model, data, rays: _Rays, key) -> tuple[np.ndarray, np.ndarray]:
    """Ranges and heights of the fixed scenery (the background image) along these rays,
    cached by key."""
    k = (id(model), key)
    hit = _SCENERY.get(k)
    if hit is not None and hit[0] is model:
        _SCENERY.move_to_end(k)
        return hit[1]
    dist = _ranges(model, data, rays, SCENERY_GROUPS)[0]
    _SCENERY[k] = (model, (dist, _seen(rays, dist)[0]))
    while len(_SCENERY) > 1 and (
        len(_SCENERY) > 16
        or sum(d.nbytes + h.nbytes for _, (d, h) in _SCENERY.values()) > _SCENERY_BYTES
    ):
        _SCENERY.popitem(last=False)
    return _SCENERY[k][1]


def take_image(model, data, center_xy, half: float, pitch: float, rng=None) -> Image:
    """One segmented depth image of the square ``center +- half`` (m).

    The camera is a pinhole at ``CEILING_Z`` above ``center_xy``; pixel (j, i) is the ray
    through floor point (x0 + i*pitch, y0 + j*pitch). Labels come from
    :func:`segment` (the largest raised blob that is not the robot is the object).
    """
    key, grid, rays = _view(center_xy, half, pitch)
    scenery, background = _scenery(model, data, rays, key)
    seen = _seen(rays, _camera_ranges(model, data, rays, scenery, grid, pitch), rng)
    return _segmented(model, data, grid, pitch, background, seen)


def _segmented(model, data, grid, pitch: float, background, seen) -> Image:
    """The labelled depth image of the ``n`` x ``n`` pixels from ``grid = (x0, y0, n)``,
    from what the camera read (:func:`_seen`), raised pixels judged against
    ``background``'s heights."""
    x0, y0, n = grid
    heights, hit_xy, valid = seen
    raised = (valid & (heights > background + RAISED_Z)).reshape(n, n)
    image = Image(
        heights.reshape(n, n),
        np.zeros((n, n), np.uint8),
        x0,
        y0,
        pitch,
        hit_xy.reshape(n, n, 2),
        valid.reshape(n, n),
    )
    return replace(image, labels=segment(raised, image, _robot_pose(model, data)))


def segment(raised: np.ndarray, image: Image, robot) -> np.ndarray:
    """Labels of the raised pixels: the robot's blob(s), then the largest other blob.

    Args:
        raised: (ny, nx) bool, pixels above the empty laboratory.
        image: the image (for pixel positions).
        robot: ``(x, y, yaw)`` of the robot base, or None when there is no robot.
    """
    blobs, count = ndimage.label(raised, structure=np.ones((3, 3), bool))
    if count == 0:
        return np.zeros(raised.shape, np.uint8)
    robot_blobs = set()
    if robot is not None:
        xy = image.hit_xy[raised]
        near = np.hypot(xy[:, 0] - robot[0], xy[:, 1] - robot[1]) <= ROBOT_SEARCH
        robot_blobs = set(np.unique(blobs[raised][near]).tolist())
    sizes = np.bincount(blobs.ravel(), minlength=count + 1)
    sizes[0] = 0
    label_of = np.zeros(count + 1, np.uint8)  # each blob's label, looked up at once
    for b in robot_blobs:
        label_of[b] = ROBOT
        sizes[b] = 0
    if sizes.max() > 0:
        label_of[int(np.argmax(sizes))] = OBJECT
    return label_of[blobs]


def _robot_pose(model, data) -> tuple[float, float, float] | None:
    """The base odometry (joints base_x, base_y, base_yaw); None when there is no robot."""
    import mujoco

    pose = []
    for name in ("base_x", "base_y", "base_yaw"):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            return None
        pose.append(float(data.qpos[model.jnt_qposadr[jid]]))
    return tuple(pose)


# ---------------------------------------------------------------------------- silhouette
@dataclass(frozen=True)
class Silhouette:
    """The object's pixels at edge resolution: positions, weights, edge points."""

    points: np.ndarray  # (n, 2) world xy where each pixel's ray met the object
    weights: np.ndarray  # (n,) floor area each stands for, relative to a floor pixel
    edge: np.ndarray  # (k, 2) points of the pixels on the silhouette's edge


def _fill_holes(mask: np.ndarray) -> np.ndarray:
    """``ndimage.binary_fill_holes(mask)``, by labelling instead of its iterated dilation:
    the background's 4-connected parts that reach no border are the holes."""
    parts, count = ndimage.label(~mask)
    outside = np.zeros(count + 1, bool)
    for edge in (parts[0], parts[-1], parts[:, 0], parts[:, -1]):
        outside[edge] = True
    outside[0] = False  # the mask itself
    return ~outside[parts]


def _square(mask: np.ndarray, op) -> np.ndarray:
    """``op`` over each pixel's 3 x 3 neighbourhood, pixels outside the image unset:
    ``ndimage.binary_erosion`` (``op`` ``np.logical_and``) or ``binary_dilation``
    (``np.logical_or``) by a 3 x 3 square, in two 1-D passes."""
    p = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), bool)
    p[1:-1, 1:-1] = mask
    rows = op(op(p[:, :-2], p[:, 1:-1]), p[:, 2:])
    return op(op(rows[:-2], rows[1:-1]), rows[2:])


def _erode_cross(mask: np.ndarray) -> np.ndarray:
    """``ndimage.binary_erosion`` by the 4-neighbour cross: a pixel and its 4
    neighbours set, pixels outside the image unset."""
    p = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), bool)
    p[1:-1, 1:-1] = mask
    return mask & p[:-2, 1:-1] & p[2:, 1:-1] & p[1:-1, :-2] & p[1:-1, 2:]


def _blocks(a: np.ndarray, s: int) -> np.ndarray:
    """Each pixel of ``a`` as an ``s`` x ``s`` block (``np.kron`` with ones, without its
    multiplications)."""
    return np.repeat(np.repeat(a, s, 0), s, 1)


def _silhouette(model, data, room: Image, rng) -> tuple[Silhouette, Image]:
    """The window around the room image's object blob, segmented and edge-refined."""
    xy = room.hit_xy[room.labels == OBJECT]
    margin = room.pitch + FINE_MARGIN
    lo, hi = xy.min(0) - margin, xy.max(0) + margin
    mid = (lo + hi) / 2
    half = float(max(hi - lo)) / 2
    origin = np.array([mid[0], mid[1], CEILING_Z])
    x0, y0, n, floor = _grid(mid, half, MID_PIXEL)
    rays = _rays(origin, floor)
    dist, geomid = _ranges(model, data, rays, CAMERA_GROUPS)
    # The window moves with the object: its background is not cached but cast here. A
    # ray that met the scenery (or nothing) meets the same without the movers (the same
    # geoms' nearest distance): only those that met a mover are cast again.
    scenery = dist.copy()
    mover = np.flatnonzero(~_movers(model).scenery[geomid])
    scenery[mover] = _ranges(model, data, rays, SCENERY_GROUPS, mover)[0]
    background = _seen(rays, scenery)[0]
    window = _segmented(model, data, (x0, y0, n), MID_PIXEL, background, _seen(rays, dist, rng))
    inside = _fill_holes(window.labels == OBJECT)
    if not inside.any():
        raise SimulationError("overhead vision lost the object in its close-up window")

    # Re-cast every window pixel the edge may cross as S x S sub-pixels: outside pixels
    # next to an inside one (diagonals too: a corner may cut one), and inside pixels with
    # a 4-neighbour outside (a straight edge that crosses a pixel always leaves one; only
    # the silhouette's concave corners, never on its hull, can be missed).
    s = SUBDIVIDE
    band = _square(inside, np.logical_or) & ~_erode_cross(inside)
    rows, cols = np.nonzero(band)
    off = (np.arange(s) - (s - 1) / 2) * FINE_PIXEL
    sub_x = (x0 + cols * MID_PIXEL)[:, None, None] + off[None, None, :]
    sub_y = (y0 + rows * MID_PIXEL)[:, None, None] + off[None, :, None]
    sub = np.column_stack(
        [
            np.broadcast_to(sub_x, (len(rows), s, s)).ravel(),
            np.broadcast_to(sub_y, (len(rows), s, s)).ravel(),
        ]
    )
    sub_h, _, sub_valid = _cast(model, data, origin, sub, CAMERA_GROUPS, rng)
    sub_bg = np.repeat(background.reshape(n, n)[rows, cols], s * s)
    sub_raised = sub_valid & (sub_h > sub_bg + RAISED_Z)

    # The fine mask and heights: interior window pixels repeated, edge pixels re-cast.
    fine = _blocks(inside & ~band, s)
    fine_h = _blocks(window.heights, s)
    fr = (rows[:, None, None] * s + np.arange(s)[None, :, None]).repeat(s, 2).ravel()
    fc = (cols[:, None, None] * s + np.arange(s)[None, None, :]).repeat(s, 1).ravel()
    fine[fr, fc] = sub_raised
    fine_h[fr, fc] = sub_h
    fine = _fill_holes(fine)
    blobs, count = ndimage.label(fine, structure=np.ones((3, 3), bool))
    if count > 1:  # a stray edge pixel of noise: keep the object's blob
        sizes = np.bincount(blobs.ravel())
        sizes[0] = 0
        fine = blobs == int(np.argmax(sizes))
    edge = fine & ~_square(fine, np.logical_and)

    r, c = np.nonzero(fine)
    g = np.column_stack([x0 + off[0] + c * FINE_PIXEL, y0 + off[0] + r * FINE_PIXEL])
    scale = (CEILING_Z - fine_h[r, c]) / CEILING_Z
    # The ray from the camera through floor point g meets height z at this xy.
    points = origin[:2] + (g - origin[:2]) * scale[:, None]
    # The edge pixels are some of the same pixels, in the same (row-major) order.
    return Silhouette(points, scale**2, points[edge[r, c]]), window


def _hull(points: np.ndarray) -> np.ndarray:
    """Vertices of the convex hull of ``points`` (counter-clockwise), or the points."""
    if len(points) < 3:
        return points
    try:
        return points[ConvexHull(points).vertices]
    except QhullError:  # all on one line
        return points


def _support(hull: np.ndarray, center: np.ndarray, angles_deg: np.ndarray) -> np.ndarray:
    """The hull's extent from ``center`` along each world angle, plus half an edge pixel."""
    a = np.radians(angles_deg)
    dirs = np.stack([np.cos(a), np.sin(a)], 0)
    return ((hull - center) @ dirs).max(0) + FINE_PIXEL / 2


def _min_area_rectangle(hull: np.ndarray) -> tuple[float, float, float, np.ndarray]:
    """Rotating calipers: (angle deg in [0, 90), side along it, side across, centre) of
    the smallest rectangle around the hull (one of its sides lies on a hull edge)."""
    if len(hull) < 3:
        d = hull[-1] - hull[0]
        a = math.degrees(math.atan2(d[1], d[0])) % 90.0
        return a, float(np.hypot(*d)), 0.0, (hull[0] + hull[-1]) / 2
    e = np.roll(hull, -1, 0) - hull
    ang = np.arctan2(e[:, 1], e[:, 0]) % (math.pi / 2)
    u = np.stack([np.cos(ang), np.sin(ang)], 0)
    v = np.stack([-np.sin(ang), np.cos(ang)], 0)
    pu, pv = hull @ u, hull @ v
    along, across = np.ptp(pu, 0), np.ptp(pv, 0)
    k = int(np.argmin(along * across))
    mid_u = (pu[:, k].max() + pu[:, k].min()) / 2
    mid_v = (pv[:, k].max() + pv[:, k].min()) / 2
    center = mid_u * u[:, k] + mid_v * v[:, k]
    return math.degrees(float(ang[k])), float(along[k]), float(across[k]), center


def _principal_axis(rel: np.ndarray, w: np.ndarray) -> float | None:
    """Direction (deg) of the major axis of the second moments; None when they tie."""
    cov = (rel * w[:, None]).T @ rel / w.sum()
    evals, evecs = np.linalg.eigh(cov)
    if evals[1] - evals[0] <= MOMENT_TIE * (evals[1] + evals[0]):
        return None
    return math.degrees(math.atan2(evecs[1, 1], evecs[0, 1]))


def _nearest_world_x(angle_deg: float) -> tuple[float, float]:
    """Sort key: candidates nearest world +x first, then counter-clockwise of it."""
    a = (angle_deg + 180.0) % 360.0 - 180.0
    return (round(abs(a), 6), -a)


def frame_of(sil: Silhouette) -> dict:
    """The object frame of a silhouette: centre, axis, symmetries, roundness, support."""
    w = sil.weights
    center = (sil.points * w[:, None]).sum(0) / w.sum()
    hull = _hull(sil.edge)
    world_deg = np.arange(0.0, 360.0, 1.0)
    h = _support(hull, center, world_deg)
    size = float(h.max())
    tol = 2 * FINE_PIXEL
    widths = h[:180] + h[180:]
    if widths.max() - widths.min() <= ROUND_TOL * widths.max() + tol:
        axis, syms, rnd = 0.0, QUARTER_TURNS, True
        extent = (float(widths.mean()),) * 2
        front = 0.5
    else:
        rnd = False
        ang, along, across, _ = _min_area_rectangle(hull)
        if abs(along - across) <= SQUARE_TOL * max(along, across) + tol:
            cands = [ang + q for q in QUARTER_TURNS]
        else:
            major = ang if along > across else ang + 90.0
            area = w.sum() * FINE_PIXEL**2
            fill = area / ((along + FINE_PIXEL) * (across + FINE_PIXEL))
            principal = _principal_axis(sil.points - center, w)
            if fill < RECT_FILL and principal is not None:
                # Not box-like (tapered, rounded): the major axis of the second moments,
                # which every pixel helps to place, is truer than the rectangle's edges.
                major = principal
            cands = [major, major + 180.0]
        # The halves of the rectangle around the silhouette along that axis.
        a0 = math.radians(cands[0])
        u = np.array([math.cos(a0), math.sin(a0)])
        v = np.array([-u[1], u[0]])
        pu, pv = hull @ u, hull @ v
        middle = (pu.max() + pu.min()) / 2 * u + (pv.max() + pv.min()) / 2 * v
        rel = sil.points - middle
        shares = []
        for c in cands:
            d = np.array([math.cos(math.radians(c)), math.sin(math.radians(c))])
            shares.append(float(w[rel @ d > 0].sum() / w.sum()))
        best = max(shares)
        tied = [c for c, sh in zip(cands, shares) if sh >= best - HALF_TIE]
        chosen = min(tied, key=_nearest_world_x)
        axis = chosen % 360.0
        front = shares[cands.index(chosen)]
        syms = [0]
        for g in QUARTER_TURNS[1:]:
            if not any(abs(((c - axis - g) + 180.0) % 360.0 - 180.0) < 1e-6 for c in tied):
                continue
            if np.abs(np.roll(h, -g) - h).max() <= SYM_TOL * size + tol:
                syms.append(g)
        syms = tuple(syms)
        turned = round((chosen - cands[0]) % 180.0) % 180 != 0  # a square's side normal
        extent = (float(np.ptp(pu)), float(np.ptp(pv)))
        if turned:
            extent = extent[::-1]
    axis = 0.0 if axis >= 360.0 - 1e-9 else axis
    support_deg = np.arange(0.0, 360.0, 1.0)
    return {
        "center": (float(center[0]), float(center[1])),
        "axis_deg": float(axis),
        "support_deg": support_deg,
        "support_m": _support(hull, center, support_deg + axis),
        "symmetries": tuple(int(g) for g in syms),
        "round": rnd,
        "extent_m": (float(extent[0]), float(extent[1])),
        "front_share": float(front),
    }


def observe(world, *, rng: np.random.Generator | None = None, keep_images: bool = True) -> Sighting:
    """Locate the object and the robot from the ceiling.

    Args:
        world: anything with ``.model`` and ``.data`` (a :class:`hero_sim.world.scene.World`).
        rng: draws the camera's pixel noise (:class:`PixelNoise`); None: an ideal camera.
        keep_images: keep the room and window images on the sighting (for recording).

    Raises:
        SimulationError: no object is in view.
    """
    import mujoco

    model, data = world.model, world.data
    mujoco.mj_kinematics(model, data)
    room = take_image(model, data, (0.0, 0.0), ROOM_HALF, ROOM_PIXEL, rng)
    if not (room.labels == OBJECT).any():
        room = take_image(model, data, (0.0, 0.0), ROOM_HALF, ROOM_PIXEL_SMALL, rng)
    if not (room.labels == OBJECT).any():
        raise SimulationError("overhead vision sees no object in the room; place one first")
    sil, window = _silhouette(model, data, room, rng)
    frame = frame_of(sil)
    pose = _robot_pose(model, data)
    return Sighting(
        robot_pose=pose if pose is not None else (0.0, 0.0, 0.0),
        pixels=len(sil.points),
        room=room if keep_images else None,
        window=window if keep_images else None,
        **frame,
    )


def room_image(world, rng: np.random.Generator | None = None) -> Image:
    """The coarse overhead image of the whole room (for recording and viewers).

    ``image.heights`` is a 2-D array of heights above the floor (m); ``image.labels``
    marks object (1) and robot (2) pixels. Row index grows with world y.
    """
    import mujoco

    mujoco.mj_kinematics(world.model, world.data)
    return take_image(world.model, world.data, (0.0, 0.0), ROOM_HALF, ROOM_PIXEL, rng)
