"""Unit conversions, in one place.

MuJoCo runs in SI (metres, radians, kilograms, seconds). Features and costs are
reported in the paper's units: inches, degrees, seconds.
"""

from __future__ import annotations

import math

INCH = 0.0254  # metres per inch


def in_to_m(inches: float) -> float:
    return inches * INCH


def m_to_in(metres: float) -> float:
    return metres / INCH


def deg_to_rad(degrees: float) -> float:
    return math.radians(degrees)


def rad_to_deg(radians: float) -> float:
    return math.degrees(radians)


def wrap_deg(degrees: float) -> float:
    """An angle in degrees wrapped to [0, 360)."""
    return degrees % 360.0
