"""Table 4 of the paper as data: the sensing procedures, the positions they run at, the
names of the features they reveal, and the motion parameters they run with.

How each procedure moves the sonar and derives its features is told in
:mod:`hero_sim.senses.procedures`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass

from cslearn.errors import UnknownNameError
from cslearn.features import Feature, Kind
from hero_sim.senses.sonar import BEAM
from hero_sim.units import in_to_m

#: Sensing distances (in) and orientations (deg, object frame) of section 3.1.
DISTANCES: tuple[int, ...] = (6, 16, 24)
ORIENTATIONS: tuple[int, ...] = (0, 90, 180, 270)
#: The 12 sensing positions, (distance_in, theta_deg).
POSITIONS: tuple[tuple[int, int], ...] = tuple((d, t) for t in ORIENTATIONS for d in DISTANCES)

# Motion parameters of the procedures (inches, degrees).
SWEEP_HEIGHT_IN = 1.0  # H-sweeps: every catalog object stands at least 2 in tall
# V-sweeps: the lowest height from which the wrist tilts the beam up to MAX_SWEEP_DEG
# with the hand POSE_MARGIN_M clear of the floor (at 1 in it hit the floor past 3 deg;
# tests/hero_sim/robot/test_kinematics.py checks it); the sweep turns down from level
# too, to the object's foot.
V_SWEEP_HEIGHT_IN = 4.0
S_SWEEP_HEIGHT_IN = 18.0  # above the tallest catalog object (12 in) by the 6 in standoff
S_SWEEP_LAST_DEG = -10.0  # the S-sweep stops this far below horizontal
GAP_DEG = 3.0  # a sweep side ends after this many degrees of pings without the object
MAX_SWEEP_PINGS = 200  # a sweep side without early stop is cast at once
MAX_SWEEP_DEG = 85.0  # and never turns further than this from its start
GATE_MARGIN_IN = 2.0  # range gate beyond the far side of the silhouette
SCAN_STEP_IN = 0.3
SCAN_MARGIN_IN = 1.5  # H-Scan: beyond the silhouette's sides
ROW_START_IN = 1.0
ROW_STEP_IN = 1.0
MAX_ROWS = 40  # rows 1 in apart: up to 40 in, above anything the arm can sense
SURVEY_HEIGHT_IN = 24.0  # D-Scan survey height for objects at least 12 in lower
SURVEY_CLEARANCE_IN = 12.0  # taller ones: the survey is the first look, from up high
SURVEY_STEP_IN = 1.0
SCAN_STANDOFF_IN = 6.0  # D-Scan pass height above the surveyed top
D_SCAN_MARGIN_IN = 2.0  # D-Scan: beyond the near and far faces
FLOOR_GATE_IN = 0.3  # D-Scan: an echo this high above the floor is the object
HOLE_DEPTH_IN = 1.0  # a dip this much deeper than both sides is an opening
HOLE_MIN_PINGS = 2

#: The sweeps' systematic widening: an edge is heard as soon as the beam's rim touches
#: it, so a sweep reads the object's angular width plus two half-angles. Measured on
#: the catalog's cans and boxes at 6, 16 and 24 in: +10.5 to +12.9 deg (1 deg sweeps,
#: tests/test_procedures.py checks 16 in to +-2 deg). Upright cups read less, because a
#: sweep 1 in above the floor sees their narrow base, not their rim.
SWEEP_WIDENING_DEG = 2 * BEAM.half_angle_deg


@dataclass(frozen=True)
class Procedure:
    """One row of Table 4.

    Attributes:
        name: ASCII name used in groups (``H-Sweep-1``); ``label`` is the paper's.
        seconds: the procedure's duration (Table 4 "Speed"), its base cost.
        error: expected error of its numeric features (deg or in).
        features: the features it reveals (paper names without the degree sign).
        min_in, max_in: the distances it can run at.
    """

    name: str
    label: str
    seconds: float
    error: float
    features: tuple[str, ...]
    min_in: float
    max_in: float

    @property
    def at_6_only(self) -> bool:
        return self.max_in == self.min_in


PROCEDURES: dict[str, Procedure] = {
    p.name: p
    for p in (
        Procedure("H-Sweep-1", "H-Sweep-1°", 100.0, 3.0, ("Width-Degree-1",), 6, 127),
        Procedure("H-Sweep-5", "H-Sweep-5°", 45.0, 5.0, ("Width-Degree-5",), 6, 127),
        Procedure("V-Sweep-1", "V-Sweep-1°", 76.0, 3.0, ("Height-Degree-1",), 6, 127),
        Procedure("V-Sweep-5", "V-Sweep-5°", 42.0, 5.0, ("Height-Degree-5",), 6, 127),
        Procedure("S-Sweep-1", "S-Sweep-1°", 70.0, 3.0, ("Depth-Degree-1",), 6, 6),
        Procedure("H-Scan-0.3", "H-Scan-0.3", 105.0, 0.5, ("Width", "Front-Hole?"), 6, 6),
        Procedure("D-Scan-0.3", "D-Scan-0.3", 84.0, 0.5, ("Height", "Depth", "Top-Hole?"), 6, 6),
    )
}

#: Value ranges used to normalise numeric differences (Feature.low/high).
_RANGES: dict[str, tuple[float, float]] = {
    "Width-Degree": (0.0, 120.0),
    "Height-Degree": (0.0, 90.0),
    "Depth-Degree": (0.0, 90.0),
    "Width": (0.0, 14.0),
    "Height": (0.0, 14.0),
    "Depth": (0.0, 14.0),
}


def position_label(distance_in: float, theta_deg: float) -> str:
    """``"16in,90deg"``: the position suffix of feature and group names."""
    return f"{_num(distance_in)}in,{_num(theta_deg % 360)}deg"


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:g}"


def feature_name(feature: str, distance_in: float, theta_deg: float) -> str:
    """``Top-Hole?@6in,90deg``."""
    return f"{feature}@{position_label(distance_in, theta_deg)}"


def group_name(procedure: str, distance_in: float, theta_deg: float) -> str:
    """``D-Scan-0.3@6in,90deg``: the procedure instance that reveals a feature."""
    return f"{procedure}@{position_label(distance_in, theta_deg)}"


def procedures_at(distance_in: float) -> list[Procedure]:
    return [p for p in PROCEDURES.values() if p.min_in <= distance_in <= p.max_in]


def position_features(positions: Iterable[tuple[float, float]] = POSITIONS) -> list[Feature]:
    """The position-dependent features (72 for the 12 standard positions).

    Each feature's cost is its procedure's duration and its group the procedure instance
    at that position, so one D-Scan reveals Height, Depth and Top-Hole? together.
    """
    out = []
    for d, t in positions:
        for proc in procedures_at(d):
            for f in proc.features:
                base = f.rsplit("-", 1)[0] if "Degree" in f else f
                if f.endswith("?"):
                    kind, err, lo, hi = Kind.BOOLEAN, 0.0, 0.0, 1.0
                else:
                    kind, err = Kind.NUMERIC, proc.error
                    lo, hi = _RANGES[base]
                out.append(
                    Feature(
                        feature_name(f, d, t),
                        kind,
                        proc.seconds,
                        group_name(proc.name, d, t),
                        err,
                        lo,
                        hi,
                    )
                )
    return out


GROUP_PATTERN = re.compile(r"^(?P<p>[A-Za-z\-0-9.°]+)@(?P<d>[0-9.]+)in,(?P<t>[0-9.]+)deg$")
_NAME = re.compile(r"^(?P<f>[A-Za-z?\-0-9.]+)@(?P<d>[0-9.]+)in,(?P<t>[0-9.]+)deg$")


def parse_feature(name: str) -> tuple[str, Procedure, float, float]:
    """Split ``Width-Degree-1@24in,180deg`` into (feature, procedure, d, theta).

    Raises:
        UnknownNameError: not a position-dependent feature of Table 4.
    """
    m = _NAME.match(name)
    valid = [f for p in PROCEDURES.values() for f in p.features]
    if not m:
        raise UnknownNameError("feature", name, [f + "@<d>in,<theta>deg" for f in valid])
    feat, d, t = m["f"], float(m["d"]), float(m["t"])
    for proc in PROCEDURES.values():
        if feat in proc.features:
            if not proc.min_in <= d <= proc.max_in:
                raise UnknownNameError(
                    f"distance for {proc.name} ({proc.min_in:g}-{proc.max_in:g} in)",
                    f"{d:g}in",
                    [f"{proc.min_in:g}in"],
                )
            return feat, proc, d, t
    raise UnknownNameError("feature", feat, valid)


def sensing_geometry(sighting, distance_in: float, theta_deg: float):
    """Sonar spot (x, y), unit vector from the object toward it, gate (m)."""
    u = sighting.direction(theta_deg)
    spot = sighting.world_point(theta_deg, in_to_m(distance_in))
    far = sighting.near_face(theta_deg + 180.0)
    gate = in_to_m(distance_in) + sighting.near_face(theta_deg) + far + in_to_m(GATE_MARGIN_IN)
    return spot, u, gate
