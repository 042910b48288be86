"""The scans of Table 4 (H-Scan, D-Scan) and the survey that finds an object's top: the
arm steps the sonar along lines, each step a new arm position (see
:mod:`hero_sim.senses.procedures` for each procedure)."""

from __future__ import annotations

import math

import numpy as np

from hero_sim.senses.arm_sonar import ArmSonar, columns
from hero_sim.senses.extents import bracketed, count_dips, edge_corrected_extent, main_extent
from hero_sim.senses.table4 import (
    D_SCAN_MARGIN_IN,
    FLOOR_GATE_IN,
    HOLE_MIN_PINGS,
    MAX_ROWS,
    ROW_START_IN,
    ROW_STEP_IN,
    SCAN_MARGIN_IN,
    SCAN_STANDOFF_IN,
    SCAN_STEP_IN,
    SURVEY_CLEARANCE_IN,
    SURVEY_HEIGHT_IN,
    SURVEY_STEP_IN,
    sensing_geometry,
)
from hero_sim.units import INCH, in_to_m

DOWN = np.array([0.0, 0.0, -1.0])


def sonar_ceiling(s: ArmSonar) -> float:
    """The highest the sonar can look down from (m): the arm's reach at its preferred
    wrist distance (a bare scene without a robot: 36 in)."""
    if s.robot is None:
        return in_to_m(36.0)
    return s.robot.sonar_ceiling(s.robot.preferred_reach)


def survey_top(s: ArmSonar, sighting, theta: float, z: float) -> float | None:
    """The highest echo (m above the floor) of pings straight down from height ``z``,
    1 in apart along the line through the centre at ``theta`` (1 in past each face);
    None when no pose of the line could be taken."""
    u = sighting.direction(theta)
    c = np.asarray(sighting.center)
    heading = math.atan2(-u[1], -u[0])
    side = np.array([u[0], u[1], 0.0])
    near, far = sighting.near_face(theta), sighting.near_face(theta + 180.0)
    step = in_to_m(SURVEY_STEP_IN)
    a = np.arange(near + in_to_m(1.0), -(far + in_to_m(1.0)) - 1e-9, -step)
    line = s.cast(
        columns(c[0] + a * u[0], c[1] + a * u[1], np.full(len(a), z)), DOWN, heading, side
    )
    s.keep(line)
    if not line.taken.any():
        return None
    heard = line.ranges[~np.isnan(line.ranges)]
    return max(0.0, float(np.max(z - heard))) if len(heard) else 0.0


def first_look(s: ArmSonar, sighting, theta: float) -> float | None:
    """The object's top (m) as a survey from as high as the arm lifts the sonar sees it
    (the envelope's first look: nothing assumes how tall the object is)."""
    return survey_top(s, sighting, theta, sonar_ceiling(s))


def h_scan(s: ArmSonar, sighting, d: float, theta: float) -> tuple[float | None, bool | None]:
    spot, u, gate = sensing_geometry(sighting, d, theta)
    lateral = np.array([-u[1], u[0]])
    half = max(sighting.near_face(theta + 90.0), sighting.near_face(theta - 90.0)) + in_to_m(
        SCAN_MARGIN_IN
    )
    offsets = np.arange(-half, half + 1e-9, in_to_m(SCAN_STEP_IN))
    direction = np.array([-u[0], -u[1], 0.0])
    width = 0.0
    row_dips: list[int] = []
    cut = False  # a row lost an edge, or the rows stopped, at poses the robot cannot take
    for row in range(MAX_ROWS):
        z = in_to_m(ROW_START_IN + row * ROW_STEP_IN)
        xs, ys = spot[0] + offsets * lateral[0], spot[1] + offsets * lateral[1]
        cast = s.cast(columns(xs, ys, np.full(len(offsets), z)), direction)
        s.keep(cast)
        missing = ~cast.taken
        ranges = np.where(cast.ranges < gate, cast.ranges, np.nan)
        ext = main_extent(~np.isnan(ranges))
        if ext is None:
            cut = cut or bool(missing.any())
            break
        i0, i1 = ext
        if bracketed(missing, i0, i1):
            rr = np.array([ranges[i0], ranges[i1]])
            width = max(width, edge_corrected_extent(offsets[[i0, i1]], rr, s.beam))
        else:
            cut = True
        row_dips.append(count_dips(ranges[i0 : i1 + 1]))
    # The top row that still echoes is not evidence of an opening: a beam just over an
    # open cup's near rim looks down into it and sees its far inside wall.
    hole = max(row_dips[:-1], default=0) >= HOLE_MIN_PINGS
    if not row_dips:  # no row echoed: the sonar saw nothing, so nothing is known
        return None, None
    if cut:  # what was not scanned may hold the widest row or an opening
        return None, (True if hole else None)
    return width / INCH, hole


def d_scan(
    s: ArmSonar, sighting, d: float, theta: float
) -> tuple[float | None, float | None, bool | None]:
    u = sighting.direction(theta)
    c = np.asarray(sighting.center)
    heading = math.atan2(-u[1], -u[0])
    down = DOWN
    side = np.array([u[0], u[1], 0.0])  # ray pattern's first rays along the scan line
    near, far = sighting.near_face(theta), sighting.near_face(theta + 180.0)

    def line(lo, hi, step):
        return np.arange(hi, lo - 1e-9, -step)  # from the sensor's side across the object

    # Survey: find the top from high above (the rim of a cup hides its inside from
    # there). A first look from as high as the arm reaches tells how tall the object
    # is; the survey then runs from SURVEY_HEIGHT_IN, or from that first look itself
    # when the object stands within SURVEY_CLEARANCE_IN of that height.
    top = first_look(s, sighting, theta)
    if top is None:
        return None, None, None
    if top + in_to_m(SURVEY_CLEARANCE_IN) <= in_to_m(SURVEY_HEIGHT_IN):
        low = survey_top(s, sighting, theta, in_to_m(SURVEY_HEIGHT_IN))
        top = top if low is None else low
    z = top + in_to_m(SCAN_STANDOFF_IN)
    pos = line(
        -(far + in_to_m(D_SCAN_MARGIN_IN)), near + in_to_m(D_SCAN_MARGIN_IN), in_to_m(SCAN_STEP_IN)
    )
    lateral = np.array([-u[1], u[0]])
    # Only lines well inside the silhouette may find the top's opening: a line just past
    # a lying cup's rim looks over the thin rim into its mouth.
    inner = max(sighting.near_face(theta + 90.0), sighting.near_face(theta - 90.0)) - in_to_m(1.0)
    height = depth = 0.0
    dips = 0
    cut = False  # a line lost an end, or the lines stopped, at poses the robot cannot take
    # Lines 1 in apart, out from the centre line to each side until one sees nothing
    # above the floor: a lying tumbler is highest and deepest at its rim, off-centre.
    nxt = {1.0: 0, -1.0: 1}  # each side's next line, until one sees nothing
    while nxt:
        lines = [(sign, k) for sign, k in nxt.items()]
        offs = [sign * k * in_to_m(ROW_STEP_IN) for sign, k in lines]
        pts = np.concatenate(
            [
                columns(b[0] + pos * u[0], b[1] + pos * u[1], np.full(len(pos), z))
                for b in (c + off * lateral for off in offs)
            ]
        )
        cast = s.cast(pts, down, heading, side)
        s.keep(cast)
        for j, ((sign, k), off) in enumerate(zip(lines, offs)):
            seg = slice(j * len(pos), (j + 1) * len(pos))
            missing, ranges = ~cast.taken[seg], cast.ranges[seg]
            heights = z - ranges
            ext = main_extent(np.nan_to_num(heights, nan=-1.0) > in_to_m(FLOOR_GATE_IN))
            nxt[sign] = k + 1
            if ext is None or k + 1 >= MAX_ROWS:
                del nxt[sign]
            if ext is None:
                cut = cut or bool(missing.any())
                continue
            i0, i1 = ext
            if not bracketed(missing, i0, i1):
                cut = True
            depth = max(depth, edge_corrected_extent(-pos[[i0, i1]], ranges[[i0, i1]], s.beam))
            height = max(height, float(np.nanmax(heights[i0 : i1 + 1])))
            if abs(off) <= max(0.0, inner) + 1e-9:
                dips = max(dips, count_dips(ranges[i0 : i1 + 1]))
    hole = dips >= HOLE_MIN_PINGS
    if height == 0.0:  # no line saw anything above the floor gate: nothing is known
        return None, None, None
    if cut:  # the object's extent, its top or its opening may lie where it was not scanned
        return None, None, (True if hole else None)
    return height / INCH, depth / INCH, hole
