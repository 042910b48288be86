"""What a user object must be to build and to exist: the bounds validation holds it to.

Pure arithmetic on the object's dimensions (inches) and mass (kg), so validation refuses
an object before anything is meshed. The bounds and their reasons are documented in
``models/objects/README.md`` ("Plausible objects"):

* **Buildable.** A cup's base disc sits inside its wall, which a steep taper slants: the
  wall, measured across horizontally (``wall / cos(taper)``), must leave at least
  ``MIN_INNER_IN`` of radius at the base, at the base's top and at the rim. Every
  footprint side as placed is at least ``MIN_FOOTPRINT_IN``: the ceiling camera's finest
  room image (6 mm pixels) cannot miss it.
* **Walls.** At most ``MAX_WALL_IN[shape]``: a can of 2 in walls is not a can.
* **Mass.** At least its surface at ``LIGHTEST_AREAL[material]`` (the thinnest common
  sheet of its material: it cannot weigh less than a shell of that), and at most the
  walls at the given wall plus the inside filled at ``MAX_FILL_DENSITY`` (open
  objects: cups, open boxes, whose contents would pour out, at most a dense liquid;
  closed ones, solid steel).
"""

from __future__ import annotations

import math

#: Inches of radius a cup's wall must leave free at its base and rim.
MIN_INNER_IN = 0.02
#: Inches: the narrowest footprint side the ceiling camera is sure to see.
MIN_FOOTPRINT_IN = 0.5
#: Thickest wall (inches) per shape.
MAX_WALL_IN = {"cup": 0.5, "can": 0.25, "bottle": 0.25, "box": 1.0, "open-box": 1.0}
#: kg/m^2 of the thinnest common sheet of each material: 0.1 mm aluminium, 0.2 mm PET,
#: 0.5 mm polypropylene, 2 mm foam at 50 kg/m^3, thin board, 80 g/m^2 paper.
LIGHTEST_AREAL = {
    "aluminium": 0.27,
    "PET": 0.28,
    "polypropylene": 0.45,
    "polystyrene foam": 0.1,
    "cardboard": 0.3,
    "paper": 0.08,
}
#: Densest filling (kg/m^3): open objects hold at most honey (1.4 kg/L) with margin;
#: closed ones at most solid steel.
MAX_FILL_DENSITY = {"open": 1500.0, "closed": 8000.0}
INCH = 0.0254


def cup_wall_limit(top_d: float, bottom_d: float, height: float, bottom: float) -> float:
    """The thickest wall (inches) a cup of these outside dimensions can be built with:
    the wall, across horizontally, leaves ``MIN_INNER_IN`` of radius at the base disc,
    at the base's top and at the rim."""
    r1, r2 = bottom_d / 2, top_d / 2
    cos = math.cos(math.atan2(r2 - r1, height))
    at_base_top = r1 + (r2 - r1) * bottom / height
    return max(0.0, (min(r1, at_base_top, r2) - MIN_INNER_IN) * cos)


def shell_area_m2(shape: str, dims: tuple[float, ...]) -> float:
    """Surface area (m^2) of the object's walls: ``dims`` are (top, bottom, height) for a
    cup, (diameter, height) for a can or bottle, the size for boxes (inches)."""
    if shape in ("box", "open-box"):
        x, y, z = (v * INCH for v in dims)
        return 2 * (x * y + x * z + y * z) - (y * z if shape == "open-box" else 0.0)
    if shape == "cup":
        top, bottom, h = dims
        r1, r2, h = bottom * INCH / 2, top * INCH / 2, h * INCH
        return math.pi * (r1 + r2) * math.hypot(h, r2 - r1) + math.pi * r1 * r1
    d, h = dims
    r, h = d * INCH / 2, h * INCH
    return 2 * math.pi * r * h + 2 * math.pi * r * r


def inside_volume_m3(shape: str, dims: tuple[float, ...], wall: float) -> float:
    """Volume (m^3) inside the walls (``wall`` inches thick)."""
    t = wall * INCH
    if shape in ("box", "open-box"):
        x, y, z = (v * INCH for v in dims)
        dx = x - (t if shape == "open-box" else 2 * t)
        return max(0.0, dx) * max(0.0, y - 2 * t) * max(0.0, z - 2 * t)
    if shape == "cup":
        top, bottom, h = dims
        r1, r2 = max(0.0, bottom * INCH / 2 - t), max(0.0, top * INCH / 2 - t)
        hh = max(0.0, h * INCH - t)
        return math.pi * hh * (r1 * r1 + r1 * r2 + r2 * r2) / 3
    d, h = dims
    r, hh = max(0.0, d * INCH / 2 - t), max(0.0, h * INCH - 2 * t)
    return math.pi * r * r * hh


def mass_range(
    shape: str,
    material: str,
    dims: tuple[float, ...],
    wall: float,
    default_wall: float,
    areal_density: float,
) -> tuple[float, float]:
    """(lightest, heaviest) plausible mass (kg): see the module doc. ``areal_density``
    is the shape's default wall's kg/m^2, at ``default_wall`` inches."""
    area = shell_area_m2(shape, dims)
    walls = area * areal_density * wall / default_wall
    fill = MAX_FILL_DENSITY["open" if shape in ("cup", "open-box") else "closed"]
    low = area * LIGHTEST_AREAL[material]
    return low, walls + inside_volume_m3(shape, dims, wall) * fill
