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

import math
from dataclasses import dataclass, field

import numpy as np

from hero_sim.errors import SimulationError
from hero_sim.senses.camera import (
    BACKGROUND,
    CAMERA_GROUPS,
    CEILING_Z,
    FINE_PIXEL,
    MID_PIXEL,
    NOISE,
    OBJECT,
    RAISED_Z,
    ROBOT,
    ROOM_HALF,
    ROOM_PIXEL,
    ROOM_PIXEL_SMALL,
    SCENERY_GROUPS,
    Image,
    PixelNoise,
    robot_pose,
    segment,
    take_image,
)
from hero_sim.senses.object_frame import frame_of
from hero_sim.senses.silhouette import window_silhouette

__all__ = [
    "BACKGROUND",
    "CAMERA_GROUPS",
    "CEILING_Z",
    "FINE_PIXEL",
    "MID_PIXEL",
    "NOISE",
    "OBJECT",
    "RAISED_Z",
    "ROBOT",
    "ROOM_HALF",
    "ROOM_PIXEL",
    "ROOM_PIXEL_SMALL",
    "SCENERY_GROUPS",
    "Image",
    "PixelNoise",
    "Sighting",
    "frame_of",
    "observe",
    "room_image",
    "segment",
    "take_image",
]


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

    def footprint_center(self) -> np.ndarray:
        """World (x, y) of the centre of the rectangle the silhouette spans along the
        frame's axes (the centroid, :attr:`center`, differs for a tapered outline)."""
        c = np.asarray(self.center, float)
        for theta in (0.0, 90.0):
            shift = (self.near_face(theta) - self.near_face(theta + 180.0)) / 2
            c = c + shift * self.direction(theta)
        return c

    def world_point(self, theta_deg: float, distance_m: float) -> np.ndarray:
        """World (x, y) of the point ``distance_m`` beyond the near face along theta."""
        r = self.near_face(theta_deg) + distance_m
        return np.asarray(self.center) + r * self.direction(theta_deg)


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
    sil, window = window_silhouette(model, data, room, rng)
    frame = frame_of(sil)
    pose = robot_pose(model, data)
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
