"""The ceiling depth camera: its rays, its pixel noise, its cached background images and
the segmentation of an image by height (see :mod:`hero_sim.senses.vision`)."""

from __future__ import annotations

import collections
import math
import weakref
from dataclasses import dataclass, field, replace

import numpy as np
from scipy import ndimage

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
#: In the room image, blobs within this distance (m) of the object's largest blob are
#: the object too: two room pixels, so a 1 in rod or a thin rim the coarse rays meet
#: only here and there stays one object.
OBJECT_GAP = 2 * ROOM_PIXEL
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
    hit_xy: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)

    def pixel_xy(self, mask: np.ndarray) -> np.ndarray:
        """World (x, y) of the floor points of the pixels selected by ``mask``; (n, 2)."""
        rows, cols = np.nonzero(mask)
        return np.column_stack([self.x0 + cols * self.pitch, self.y0 + rows * self.pitch])


@dataclass(frozen=True)
class Rays:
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


def camera_rays(origin, floor_xy) -> Rays:
    """The rays from ``origin`` through floor points ``floor_xy`` (n, 2)."""
    n = len(floor_xy)
    vec = np.empty((n, 3))
    # A tiny offset keeps grid rays off mesh vertices and edges exactly (api-notes.md).
    vec[:, 0] = floor_xy[:, 0] - origin[0] + 1.3e-7
    vec[:, 1] = floor_xy[:, 1] - origin[1] + 0.7e-7
    vec[:, 2] = -origin[2]
    vec /= np.linalg.norm(vec, axis=1, keepdims=True)
    return Rays(origin, vec, origin[2] / -vec[:, 2])


def ray_ranges(model, data, rays: Rays, groups, only=None) -> tuple[np.ndarray, np.ndarray]:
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


def pixels_seen(rays: Rays, dist, rng=None, noise: PixelNoise = NOISE):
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


def cast_pixels(model, data, origin, floor_xy, groups, rng=None, noise: PixelNoise = NOISE):
    """Cast the camera's rays from ``origin`` through floor points ``floor_xy`` (n, 2);
    :func:`pixels_seen`'s (heights, hit_xy, valid)."""
    rays = camera_rays(origin, floor_xy)
    return pixels_seen(rays, ray_ranges(model, data, rays, groups)[0], rng, noise)


@dataclass(frozen=True)
class Movers:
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


def movers_of(model) -> Movers:
    """The model's :class:`Movers` (computed once per model)."""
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
    found = Movers(mask, geoms, aabb[:, :3].copy(), radius, bool(still and not plane))
    _MOVERS[model] = found
    return found


def camera_ranges(model, data, rays: Rays, scenery: np.ndarray, grid, pitch: float):
    """The ranges the camera sees along the rays of a fixed grid (``(x0, y0, n)`` and
    ``pitch``, as :func:`floor_grid` lays them out), given their cached ranges to the fixed
    scenery.

    Only rays that may meet a mover (:func:`rays_near_movers`) are cast against everything. The
    others meet none, and ``mj_multiRay`` takes each ray's range as the nearest of its
    geoms' own ray-geom distances, so theirs is exactly ``scenery``.
    """
    movers = movers_of(model)
    near = rays_near_movers(movers, data, rays, grid, pitch) if movers.cached else None
    if near is None:
        return ray_ranges(model, data, rays, CAMERA_GROUPS)[0]
    dist = scenery.copy()
    dist[near] = ray_ranges(model, data, rays, CAMERA_GROUPS, near)[0]
    return dist


def rays_near_movers(movers: Movers, data, rays: Rays, grid, pitch: float) -> np.ndarray | None:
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


def floor_grid(center_xy, half: float, pitch: float):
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


def camera_view(center_xy, half: float, pitch: float):
    """The key, grid corner and size ``(x0, y0, n)`` and :class:`Rays` of the camera
    above ``center_xy`` looking at ``center +- half``, cached by view."""
    key = (float(center_xy[0]), float(center_xy[1]), float(half), float(pitch))
    view = _VIEWS.get(key)
    if view is None:
        x0, y0, n, floor = floor_grid(center_xy, half, pitch)
        origin = np.array([center_xy[0], center_xy[1], CEILING_Z])
        view = _VIEWS[key] = (key, (x0, y0, n), camera_rays(origin, floor))
        while len(_VIEWS) > 4:  # the room at its two pitches is all observe looks at
            del _VIEWS[next(iter(_VIEWS))]
    return view


def scenery_ranges(model, data, rays: Rays, key) -> tuple[np.ndarray, np.ndarray]:
    """Ranges and heights of the fixed scenery (the background image) along these rays,
    cached by key."""
    k = (id(model), key)
    hit = _SCENERY.get(k)
    if hit is not None and hit[0] is model:
        _SCENERY.move_to_end(k)
        return hit[1]
    dist = ray_ranges(model, data, rays, SCENERY_GROUPS)[0]
    _SCENERY[k] = (model, (dist, pixels_seen(rays, dist)[0]))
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
    key, grid, rays = camera_view(center_xy, half, pitch)
    scenery, background = scenery_ranges(model, data, rays, key)
    seen = pixels_seen(rays, camera_ranges(model, data, rays, scenery, grid, pitch), rng)
    return segmented_image(model, data, grid, pitch, background, seen)


def segmented_image(model, data, grid, pitch: float, background, seen, robot_room=None) -> Image:
    """The labelled depth image of the ``n`` x ``n`` pixels from ``grid = (x0, y0, n)``,
    from what the camera read (:func:`pixels_seen`), raised pixels judged against
    ``background``'s heights.

    Without ``robot_room`` (a room image), the object is the largest blob that is not the
    robot and every blob within ``OBJECT_GAP`` of it; with it (a close-up window), the
    object is every raised pixel that is not the robot's, the robot's being the blobs
    near the base or near the room image's robot pixels.
    """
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
    return replace(image, labels=segment(raised, image, robot_pose(model, data), robot_room))


def segment(raised: np.ndarray, image: Image, robot, robot_room: Image | None = None) -> np.ndarray:
    """Labels of the raised pixels: the robot's blob(s), then the object's.

    Args:
        raised: (ny, nx) bool, pixels above the empty laboratory.
        image: the image (for pixel positions).
        robot: ``(x, y, yaw)`` of the robot base, or None when there is no robot.
        robot_room: the room image whose robot pixels mark the robot's blobs here too;
            None: ``image`` is the room image, and its object is the largest other blob
            with the blobs near it (a thin or slender object seen at the room's pitch
            falls apart into several).
    """
    blobs, count = ndimage.label(raised, structure=np.ones((3, 3), bool))
    if count == 0:
        return np.zeros(raised.shape, np.uint8)
    robot_blobs = np.zeros(count + 1, bool)
    xy = image.hit_xy[raised]
    if robot is not None:
        near = np.hypot(xy[:, 0] - robot[0], xy[:, 1] - robot[1]) <= ROBOT_SEARCH
        robot_blobs[blobs[raised][near]] = True
    if robot_room is not None:
        robot_blobs[blobs[raised][near_robot_pixels(robot_room, xy)]] = True
    robot_blobs[0] = False
    label_of = np.zeros(count + 1, np.uint8)  # each blob's label, looked up at once
    label_of[robot_blobs] = ROBOT
    others = raised & ~robot_blobs[blobs]
    if robot_room is not None:
        return np.where(others, OBJECT, label_of[blobs]).astype(np.uint8)
    sizes = np.bincount(blobs.ravel(), minlength=count + 1)
    sizes[0] = 0
    sizes[robot_blobs] = 0
    if sizes.max() > 0:
        # The object's region: the largest blob grown by the gap, and what it reaches.
        reach = int(math.ceil(OBJECT_GAP / image.pitch))
        grown = ndimage.binary_dilation(others, np.ones((3, 3), bool), iterations=reach)
        parts = ndimage.label(grown, structure=np.ones((3, 3), bool))[0]
        largest = blobs == int(np.argmax(sizes))
        region = parts == parts[largest][0]
        label_of_px = label_of[blobs]
        label_of_px[others & region] = OBJECT
        return label_of_px
    return label_of[blobs]


def near_robot_pixels(room: Image, xy: np.ndarray) -> np.ndarray:
    """Which points ``xy`` (n, 2) lie within one room pixel of a robot pixel of ``room``."""
    robot = ndimage.binary_dilation(room.labels == ROBOT, np.ones((3, 3), bool))
    ij = np.rint((xy - (room.x0, room.y0)) / room.pitch).astype(int)
    ny, nx = robot.shape
    ok = (ij[:, 0] >= 0) & (ij[:, 0] < nx) & (ij[:, 1] >= 0) & (ij[:, 1] < ny)
    out = np.zeros(len(xy), bool)
    out[ok] = robot[ij[ok, 1], ij[ok, 0]]
    return out


def robot_pose(model, data) -> tuple[float, float, float] | None:
    """The base odometry (joints base_x, base_y, base_yaw); None when there is no robot."""
    import mujoco

    pose = []
    for name in ("base_x", "base_y", "base_yaw"):
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            return None
        pose.append(float(data.qpos[model.jnt_qposadr[jid]]))
    return pose[0], pose[1], pose[2]
