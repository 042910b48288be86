"""The object frame of a silhouette: its centre, 0 deg axis, symmetries and support
function (the rules are told in :mod:`hero_sim.senses.vision`)."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from hero_sim.senses.camera import FINE_PIXEL
from hero_sim.senses.silhouette import Silhouette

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


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Vertices of the convex hull of ``points`` (counter-clockwise), or the points."""
    if len(points) < 3:
        return points
    try:
        return points[ConvexHull(points).vertices]
    except QhullError:  # all on one line
        return points


def support(hull: np.ndarray, center: np.ndarray, angles_deg: np.ndarray) -> np.ndarray:
    """The hull's extent from ``center`` along each world angle, plus half an edge pixel."""
    a = np.radians(angles_deg)
    dirs = np.stack([np.cos(a), np.sin(a)], 0)
    return ((hull - center) @ dirs).max(0) + FINE_PIXEL / 2


def min_area_rectangle(hull: np.ndarray) -> tuple[float, float, float, np.ndarray]:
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


def principal_axis(rel: np.ndarray, w: np.ndarray) -> float | None:
    """Direction (deg) of the major axis of the second moments; None when they tie."""
    cov = (rel * w[:, None]).T @ rel / w.sum()
    evals, evecs = np.linalg.eigh(cov)
    if evals[1] - evals[0] <= MOMENT_TIE * (evals[1] + evals[0]):
        return None
    return math.degrees(math.atan2(evecs[1, 1], evecs[0, 1]))


def nearest_world_x(angle_deg: float) -> tuple[float, float]:
    """Sort key: candidates nearest world +x first, then counter-clockwise of it."""
    a = (angle_deg + 180.0) % 360.0 - 180.0
    return (round(abs(a), 6), -a)


def frame_of(sil: Silhouette) -> dict:
    """The object frame of a silhouette: centre, axis, symmetries, roundness, support."""
    w = sil.weights
    center = (sil.points * w[:, None]).sum(0) / w.sum()
    hull = convex_hull(sil.edge)
    world_deg = np.arange(0.0, 360.0, 1.0)
    h = support(hull, center, world_deg)
    size = float(h.max())
    tol = 2 * FINE_PIXEL
    widths = h[:180] + h[180:]
    syms: tuple[int, ...]
    if widths.max() - widths.min() <= ROUND_TOL * widths.max() + tol:
        axis, syms, rnd = 0.0, QUARTER_TURNS, True
        extent = (float(widths.mean()),) * 2
        front = 0.5
    else:
        rnd = False
        ang, along, across, _ = min_area_rectangle(hull)
        if abs(along - across) <= SQUARE_TOL * max(along, across) + tol:
            cands = [ang + q for q in QUARTER_TURNS]
        else:
            major = ang if along > across else ang + 90.0
            area = w.sum() * FINE_PIXEL**2
            fill = area / ((along + FINE_PIXEL) * (across + FINE_PIXEL))
            principal = principal_axis(sil.points - center, w)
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
        chosen = min(tied, key=nearest_world_x)
        axis = chosen % 360.0
        front = shares[cands.index(chosen)]
        found = [0]
        for g in QUARTER_TURNS[1:]:
            if not any(abs(((c - axis - g) + 180.0) % 360.0 - 180.0) < 1e-6 for c in tied):
                continue
            if np.abs(np.roll(h, -g) - h).max() <= SYM_TOL * size + tol:
                found.append(g)
        syms = tuple(found)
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
        "support_m": support(hull, center, support_deg + axis),
        "symmetries": tuple(int(g) for g in syms),
        "round": rnd,
        "extent_m": (float(extent[0]), float(extent[1])),
        "front_share": float(front),
    }
