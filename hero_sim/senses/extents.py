"""What a line of pings says: runs of echoing pings, the object's extent along the line,
openings (dips) and the beam-footprint correction of an extent."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from hero_sim.senses.sonar import BeamModel
from hero_sim.senses.table4 import HOLE_DEPTH_IN, SCAN_STEP_IN
from hero_sim.units import in_to_m


def merged_runs(on: Sequence[bool] | np.ndarray, max_gap: int) -> list[tuple[int, int]]:
    """(first, last) index of each run of ``on``, runs closer than ``max_gap`` merged."""
    runs: list[list[int]] = []
    for i, v in enumerate(on):
        if not v:
            continue
        if runs and i - runs[-1][1] <= max_gap:
            runs[-1][1] = i
        else:
            runs.append([i, i])
    return [(r[0], r[1]) for r in runs]


def main_extent(on: np.ndarray, min_run: int = 2) -> tuple[int, int] | None:
    """First and last index of the object in a scan line: from the first run of at least
    ``min_run`` echoing pings to the last one (what lies between, holes included, is the
    object). A lone echo beyond the ends -- a beam that jittered wide -- is not."""
    runs = [r for r in merged_runs(on, 1) if r[1] - r[0] + 1 >= min_run]
    if not runs:
        return None
    return runs[0][0], runs[-1][1]


def count_dips(ranges: Sequence[float | None] | np.ndarray) -> int:
    """Pings whose echo is deeper than nearer echoes on both sides by HOLE_DEPTH_IN."""
    r = np.array([np.nan if x is None else x for x in ranges], dtype=float)
    if len(r) < 3:
        return 0
    big = np.where(np.isnan(r), np.inf, r)
    left = np.minimum.accumulate(big)
    right = np.minimum.accumulate(big[::-1])[::-1]
    depth = in_to_m(HOLE_DEPTH_IN)
    nearer_both = np.maximum(
        np.concatenate(([np.inf], left[:-1])), np.concatenate((right[1:], [np.inf]))
    )
    return int(np.sum(~np.isnan(r) & (r - nearer_both > depth)))


def edge_corrected_extent(pos: np.ndarray, ranges: np.ndarray, beam: BeamModel) -> float:
    """Extent (m) between the first and last object ping, plus one step (each edge lies
    somewhere between an echoing ping and the silent one before it), less the beam's
    footprint ``2 r sin(half-angle)`` at the edge pings' mean range ``r``."""
    r_edge = 0.5 * (ranges[0] + ranges[-1])
    footprint = 2.0 * r_edge * math.sin(math.radians(beam.half_angle_deg))
    return max(0.0, float(pos[-1] - pos[0]) + in_to_m(SCAN_STEP_IN) - footprint)


def bracketed(missing: Sequence[bool] | np.ndarray, i0: int, i1: int) -> bool:
    """Whether a line's object extent ``i0..i1`` has a ping taken just outside each end
    (or ends at the line's end): then its edges were found, not cut off by a pose the
    robot could not take."""
    n = len(missing)
    return (i0 == 0 or not missing[i0 - 1]) and (i1 == n - 1 or not missing[i1 + 1])
