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
    """The window around the room image's object blob, segmented and edge-refined."""
    xy = room.hit_xy[room.labels == OBJECT]
    margin = room.pitch + FINE_MARGIN
    lo, hi = xy.min(0) - margin, xy.max(0) + margin
    mid = (lo + hi) / 2
    half = float(max(hi - lo)) / 2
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
        model, data, (x0, y0, n), MID_PIXEL, background, pixels_seen(rays, dist, rng)
    )
    inside = fill_holes(window.labels == OBJECT)
    if not inside.any():
        raise SimulationError("overhead vision lost the object in its close-up window")

    # Re-cast every window pixel the edge may cross as S x S sub-pixels: outside pixels
    # next to an inside one (diagonals too: a corner may cut one), and inside pixels with
    # a 4-neighbour outside (a straight edge that crosses a pixel always leaves one; only
    # the silhouette's concave corners, never on its hull, can be missed).
    s = SUBDIVIDE
    band = square_filter(inside, np.logical_or) & ~erode_cross(inside)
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
    sub_h, _, sub_valid = cast_pixels(model, data, origin, sub, CAMERA_GROUPS, rng)
    sub_bg = np.repeat(background.reshape(n, n)[rows, cols], s * s)
    sub_raised = sub_valid & (sub_h > sub_bg + RAISED_Z)

    # The fine mask and heights: interior window pixels repeated, edge pixels re-cast.
    fine = blocks(inside & ~band, s)
    fine_h = blocks(window.heights, s)
    fr = (rows[:, None, None] * s + np.arange(s)[None, :, None]).repeat(s, 2).ravel()
    fc = (cols[:, None, None] * s + np.arange(s)[None, None, :]).repeat(s, 1).ravel()
    fine[fr, fc] = sub_raised
    fine_h[fr, fc] = sub_h
    fine = fill_holes(fine)
    blobs, count = ndimage.label(fine, structure=np.ones((3, 3), bool))
    if count > 1:  # a stray edge pixel of noise: keep the object's blob
        sizes = np.bincount(blobs.ravel())
        sizes[0] = 0
        fine = blobs == int(np.argmax(sizes))
    edge = fine & ~square_filter(fine, np.logical_and)

    r, c = np.nonzero(fine)
    g = np.column_stack([x0 + off[0] + c * FINE_PIXEL, y0 + off[0] + r * FINE_PIXEL])
    scale = (CEILING_Z - fine_h[r, c]) / CEILING_Z
    # The ray from the camera through floor point g meets height z at this xy.
    points = origin[:2] + (g - origin[:2]) * scale[:, None]
    # The edge pixels are some of the same pixels, in the same (row-major) order.
    return Silhouette(points, scale**2, points[edge[r, c]]), window
