"""The object's silhouette at edge resolution: the window around the room image's
object blob, segmented and its edge pixels re-cast finer (see
:mod:`hero_sim.senses.vision`)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from hero_sim.errors import SimulationError
from hero_sim.senses.camera import (
    CAMERA_GROUPS,
    CEILING_Z,
    FINE_MARGIN,
    FINE_PIXEL,
    MID_PIXEL,
    OBJECT,
    RAISED_Z,
    ROBOT,
    SCENERY_GROUPS,
    SUBDIVIDE,
    Image,
    camera_rays,
    cast_pixels,
    floor_grid,
    movers_of,
    pixels_seen,
    ray_ranges,
    segmented_image,
)

#: Times the close-up window may grow to take in the whole object.
GROW_TRIES = 6
#: A part of the fine mask of at most this many pixels (at 1.5 mm), farther than
#: SPECK_GAP pixels from a larger part, is a noise speck, not the object's.
SPECK = 2
SPECK_GAP = 4
#: Gaps of the fine mask's outline up to this many pixels (1.5 mm each) are bridged.
BRIDGE = 2


@dataclass(frozen=True)
class Silhouette:
    """The object's pixels at edge resolution: positions, weights, edge points."""

    points: np.ndarray  # (n, 2) world xy where each pixel's ray met the object
    weights: np.ndarray  # (n,) floor area each stands for, relative to a floor pixel
    edge: np.ndarray  # (k, 2) points of the pixels on the silhouette's edge


def fill_holes(mask: np.ndarray) -> np.ndarray:
    """``ndimage.binary_fill_holes(mask)``, by labelling instead of its iterated dilation:
    the background's 4-connected parts that reach no border are the holes."""
    parts, count = ndimage.label(~mask)
    outside = np.zeros(count + 1, bool)
    for edge in (parts[0], parts[-1], parts[:, 0], parts[:, -1]):
        outside[edge] = True
    outside[0] = False  # the mask itself
    return ~outside[parts]


def square_filter(mask: np.ndarray, op) -> np.ndarray:
    """``op`` over each pixel's 3 x 3 neighbourhood, pixels outside the image unset:
    ``ndimage.binary_erosion`` (``op`` ``np.logical_and``) or ``binary_dilation``
    (``np.logical_or``) by a 3 x 3 square, in two 1-D passes."""
    p = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), bool)
    p[1:-1, 1:-1] = mask
    rows = op(op(p[:, :-2], p[:, 1:-1]), p[:, 2:])
    return op(op(rows[:-2], rows[1:-1]), rows[2:])


def erode_cross(mask: np.ndarray) -> np.ndarray:
    """``ndimage.binary_erosion`` by the 4-neighbour cross: a pixel and its 4
    neighbours set, pixels outside the image unset."""
    p = np.zeros((mask.shape[0] + 2, mask.shape[1] + 2), bool)
    p[1:-1, 1:-1] = mask
    return mask & p[:-2, 1:-1] & p[2:, 1:-1] & p[1:-1, :-2] & p[1:-1, 2:]


def blocks(a: np.ndarray, s: int) -> np.ndarray:
    """Each pixel of ``a`` as an ``s`` x ``s`` block (``np.kron`` with ones, without its
    multiplications)."""
    return np.repeat(np.repeat(a, s, 0), s, 1)


def window_silhouette(model, data, room: Image, rng) -> tuple[Silhouette, Image]:
    """The window around the room image's object pixels, segmented and edge-refined.

    While the object's pixels reach the window's border (the coarse room image may have
    met only part of a thin or slender object), the window is taken again around what it
    saw, doubled toward each side they reach, at most ``GROW_TRIES`` times.
    """
    xy = room.hit_xy[room.labels == OBJECT]
    margin = room.pitch + FINE_MARGIN
    lo, hi = xy.min(0) - margin, xy.max(0) + margin
    for _ in range(GROW_TRIES):
        sil, window, touches = window_at(model, data, room, rng, lo, hi)
        if not touches.any():
            break
        size = float(max(hi - lo))
        lo = sil.points.min(0) - margin - size * touches[:2]
        hi = sil.points.max(0) + margin + size * touches[2:]
    return sil, window


def window_image(model, data, room: Image, rng, mid, half):
    """The segmented window ``mid +- half`` and its noise-free background heights."""
    origin = np.array([mid[0], mid[1], CEILING_Z])
    x0, y0, n, floor = floor_grid(mid, half, MID_PIXEL)
    rays = camera_rays(origin, floor)
    dist, geomid = ray_ranges(model, data, rays, CAMERA_GROUPS)
    # The window moves with the object: its background is not cached but cast here. A
    # ray that met the scenery (or nothing) meets the same without the movers (the same
    # geoms' nearest distance): only those that met a mover are cast again.
    scenery = dist.copy()
    mover = np.flatnonzero(~movers_of(model).scenery[geomid])
    scenery[mover] = ray_ranges(model, data, rays, SCENERY_GROUPS, mover)[0]
    background = pixels_seen(rays, scenery)[0]
    window = segmented_image(
        model, data, (x0, y0, n), MID_PIXEL, background, pixels_seen(rays, dist, rng), room
    )
    return window, background.reshape(n, n), origin


def window_at(model, data, room: Image, rng, lo, hi) -> tuple[Silhouette, Image, np.ndarray]:
    """The silhouette in the window spanning ``lo`` .. ``hi``, and which of the window's
    borders (-x, -y, +x, +y) the object's pixels reach."""
    mid = (lo + hi) / 2
    half = float(max(hi - lo)) / 2
    window, background, origin = window_image(model, data, room, rng, mid, half)
    x0, y0 = window.x0, window.y0
    seen = window.labels == OBJECT
    if not seen.any():
        raise SimulationError("overhead vision lost the object in its close-up window")
    inside = fill_holes(seen)

    # Re-cast every window pixel the edge may cross as S x S sub-pixels: outside pixels
    # next to an inside one (diagonals too: a corner may cut one), and inside pixels with
    # a 4-neighbour outside (a straight edge that crosses a pixel always leaves one; only
    # the silhouette's concave corners, never on its hull, can be missed). Then the
    # outside neighbours of every re-cast pixel that met the object, until none is new:
    # a rim or a rod thinner than a window pixel is followed all along at the fine pitch.
    s = SUBDIVIDE
    band = square_filter(inside, np.logical_or) & ~erode_cross(inside)
    cast = np.zeros_like(inside)
    fine = blocks(inside & ~band, s)
    fine_h = blocks(window.heights, s)
    front = band
    while front.any():
        sub_raised, sub_h, rows, cols = refine(model, data, origin, window, background, front, rng)
        fr = (rows[:, None, None] * s + np.arange(s)[None, :, None]).repeat(s, 2).ravel()
        fc = (cols[:, None, None] * s + np.arange(s)[None, None, :]).repeat(s, 1).ravel()
        fine[fr, fc] = sub_raised
        fine_h[fr, fc] = sub_h
        cast |= front
        met = np.zeros_like(inside)
        met[rows, cols] = sub_raised.reshape(-1, s * s).any(1)
        front = square_filter(met, np.logical_or) & ~cast & ~inside
    fine = drop_specks(fine)
    # The outline from above: what the object's pixels enclose is the object's (an open
    # box's low floor, a thin-walled cup's base below the raised height), bridging the
    # gaps of up to BRIDGE pixels that dropouts leave in a thin rim.
    fine |= fill_holes(close_gaps(fine, BRIDGE))
    # Which borders (-x, -y, +x, +y) the object reaches.
    touches = np.array([fine[:, 0].any(), fine[0].any(), fine[:, -1].any(), fine[-1].any()])
    edge = fine & ~square_filter(fine, np.logical_and)

    off0 = -(s - 1) / 2 * FINE_PIXEL
    r, c = np.nonzero(fine)
    g = np.column_stack([x0 + off0 + c * FINE_PIXEL, y0 + off0 + r * FINE_PIXEL])
    scale = (CEILING_Z - fine_h[r, c]) / CEILING_Z
    # The ray from the camera through floor point g meets height z at this xy.
    points = origin[:2] + (g - origin[:2]) * scale[:, None]
    # The edge pixels are some of the same pixels, in the same (row-major) order.
    return Silhouette(points, scale**2, points[edge[r, c]]), window, touches


def refine(model, data, origin, window: Image, background, which, rng):
    """Re-cast the window pixels ``which`` selects as S x S sub-pixels: (raised, heights)
    of the sub-pixels, pixel after pixel in row-major order, and the pixels' rows, cols."""
    s = SUBDIVIDE
    rows, cols = np.nonzero(which)
    off = (np.arange(s) - (s - 1) / 2) * FINE_PIXEL
    sub_x = (window.x0 + cols * MID_PIXEL)[:, None, None] + off[None, None, :]
    sub_y = (window.y0 + rows * MID_PIXEL)[:, None, None] + off[None, :, None]
    sub = np.column_stack(
        [
            np.broadcast_to(sub_x, (len(rows), s, s)).ravel(),
            np.broadcast_to(sub_y, (len(rows), s, s)).ravel(),
        ]
    )
    sub_h, sub_xy, sub_valid = cast_pixels(model, data, origin, sub, CAMERA_GROUPS, rng)
    sub_bg = np.repeat(background[rows, cols], s * s)
    sub_raised = sub_valid & (sub_h > sub_bg + RAISED_Z)
    if window.labels.any():
        # The robot's pixels are not the object's, at the fine pitch either.
        robot = window.labels == ROBOT
        sub_raised &= ~np.repeat(robot[rows, cols], s * s)
    return sub_raised, sub_h, rows, cols


def close_gaps(mask: np.ndarray, k: int) -> np.ndarray:
    """Morphological closing by a (2k+1)-pixel square, pixels beyond the border unset."""
    p = np.pad(mask, k)
    grown = ndimage.binary_dilation(p, np.ones((3, 3), bool), iterations=k)
    return ndimage.binary_erosion(grown, np.ones((3, 3), bool), iterations=k, border_value=0)[
        k:-k, k:-k
    ]


def drop_specks(fine: np.ndarray) -> np.ndarray:
    """The fine mask without isolated noise: parts of at most ``SPECK`` pixels that lie
    farther than ``SPECK_GAP`` pixels from every larger part. Every other part is the
    object's, however many there are."""
    blobs, count = ndimage.label(fine, structure=np.ones((3, 3), bool))
    if count <= 1:
        return fine
    sizes = np.bincount(blobs.ravel())
    sizes[0] = 0
    big = sizes > SPECK
    big[0] = False
    if not big.any():
        return fine
    body = big[blobs]
    near = ndimage.binary_dilation(body, np.ones((3, 3), bool), iterations=SPECK_GAP)
    keep = body.copy()
    for b in np.flatnonzero(~big)[1:]:  # 0 is the background
        part = blobs == b
        if (part & near).any():
            keep |= part
    return keep
