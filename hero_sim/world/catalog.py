"""The object catalog: Table 7's objects (plus two Table 8 facings) and user objects.

An :class:`ObjectSpec` describes one *object as placed*: a physical object (its shape,
dimensions in inches, wall thickness, mass) plus how it stands on the floor (placement)
and where its opening or top points (facing). Placements of one physical object share a
``geometry_key`` and therefore one generated mesh (see :mod:`hero_sim.world.meshes`).

Dimensions are given in the object's *own frame* (the frame of its mesh): z is the axis
that is vertical when the object stands upright, the origin is the centre of its base.

* cup: ``top_diameter`` (rim, outside), ``bottom_diameter`` (base, outside), ``height``;
  the opening is the own +z face (the rim).
* can, bottle: ``diameter``, ``height``; closed.
* box, open-box: ``size = (x, y, z)``; an open box's opening is its own +x face (the
  y-by-z face), so ``size[0]`` is the depth of the box from opening to back.

Placement and facing (angles in the object frame of ``docs/design.md``, before yaw):

* ``upright``: own z up. ``upside-down``: own z down. ``lying``: own z horizontal.
* ``facing`` (degrees): for lying cups, cans and bottles, where the top (rim, lid, neck)
  points; for open boxes with the opening sideways, where the opening faces; for upright
  and upside-down boxes, where their own +x axis points.
* ``opening``: where the opening faces as placed -- ``"up"``, ``"down"``, ``"side"``, or
  ``None`` for closed objects. Cups get it from their placement. An open box lying down
  may have its opening up, down, or sideways (then ``facing`` says which side, and its
  long own z axis lies at ``facing - 90``).

Table 7's grasp labels are test data and are deliberately not stored here.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from cslearn.errors import UnknownNameError
from hero_sim.errors import ScenarioError
from hero_sim.robot.kinematics import reach

SHAPES = ("cup", "can", "bottle", "box", "open-box")
PLACEMENTS = ("upright", "lying", "upside-down")
OPENINGS = ("up", "down", "side")


@dataclass(frozen=True)
class Material:
    """What an object's surface is made of, as contact physics and the crush rule see it.

    Attributes:
        name: the material's name.
        pad_friction: static friction of the robot's rubber finger pads against it.
        floor_friction: static friction of the laboratory floor (vinyl tile) against it;
            also used against the robot's bare painted-metal parts.
        crush_n: normal force (N) of one pad above which a wall of it dents, buckles or
            crushes (the ``crushed`` rule on the measured pad forces).

    Values and their sources: ``models/hero/README.md`` ("Materials").
    """

    name: str
    pad_friction: float
    floor_friction: float
    crush_n: float


#: The material table (sources in models/hero/README.md, "Materials").
MATERIALS: dict[str, Material] = {
    m.name: m
    for m in (
        Material("aluminium", pad_friction=0.7, floor_friction=0.35, crush_n=25.0),
        Material("PET", pad_friction=0.6, floor_friction=0.3, crush_n=20.0),
        Material("polypropylene", pad_friction=0.5, floor_friction=0.3, crush_n=60.0),
        Material("polystyrene foam", pad_friction=0.8, floor_friction=0.45, crush_n=12.0),
        Material("cardboard", pad_friction=0.7, floor_friction=0.45, crush_n=40.0),
        Material("paper", pad_friction=0.6, floor_friction=0.4, crush_n=25.0),
    )
}
#: The material of a user object that names none, by shape.
DEFAULT_MATERIAL: dict[str, str] = {
    "cup": "polypropylene",
    "can": "aluminium",
    "bottle": "PET",
    "box": "cardboard",
    "open-box": "cardboard",
}

# Default walls for user objects that give no mass or wall: (wall in inches,
# areal density in kg/m^2 of the wall). Reasons in models/objects/README.md.
WALLS: dict[str, tuple[float, float]] = {
    "cup": (0.08, 1.9),  # polypropylene tumbler wall, 2 mm at ~950 kg/m^3
    "can": (0.004, 0.30),  # aluminium can, ~0.1 mm wall at 2700 kg/m^3 (+ thicker ends)
    "bottle": (0.012, 0.55),  # PET bottle, ~0.4 mm at 1380 kg/m^3
    "box": (0.118, 0.55),  # single-wall corrugated board, 3 mm
    "open-box": (0.118, 0.55),
}


@dataclass(frozen=True)
class ObjectSpec:
    """One object as placed on the floor. Lengths in inches, mass in kg, angles in degrees.

    Attributes:
        slug: the object's name (catalog slug or user name).
        shape: one of :data:`SHAPES`.
        placement: one of :data:`PLACEMENTS`.
        geometry_key: names the physical object; placements of one object share it and
            its mesh. Catalog keys name a folder under ``models/objects/``.
        mass: kilograms.
        height: cups, cans, bottles: own-z length in inches.
        diameter: cans and bottles: body diameter in inches.
        top_diameter, bottom_diameter: cups: outside rim and base diameters in inches.
        size: boxes and open boxes: own (x, y, z) extents in inches.
        wall: wall thickness in inches (cup wall, box board, can sheet).
        bottom: cups: thickness of the base in inches.
        facing: degrees, see the module docstring.
        opening: ``"up"``, ``"down"``, ``"side"`` or ``None`` (closed), as placed.
        contents_mass: kg of loose contents inside a closed object (tennis balls),
            part of ``mass``; their inertia is modelled as balls on the axis.
        description: the paper's wording, for people.
        material: a name in :data:`MATERIALS` (empty: the shape's default,
            :data:`DEFAULT_MATERIAL`); decides friction and the crush force.
    """

    slug: str
    shape: str
    placement: str
    geometry_key: str
    mass: float
    height: float | None = None
    diameter: float | None = None
    top_diameter: float | None = None
    bottom_diameter: float | None = None
    size: tuple[float, float, float] | None = None
    wall: float = 0.08
    bottom: float | None = None
    facing: float = 0.0
    opening: str | None = None
    contents_mass: float = 0.0
    description: str = ""
    material: str = ""

    @property
    def surface(self) -> Material:
        """The object's :class:`Material` (its ``material``, else its shape's default)."""
        return MATERIALS[self.material or DEFAULT_MATERIAL[self.shape]]

    @property
    def is_open(self) -> bool:
        """True when the object has an opening (cups, open boxes)."""
        return self.opening is not None

    @property
    def open_top(self) -> bool:
        """True when the opening faces up as placed (a hole seen from above)."""
        return self.opening == "up"

    @property
    def extent_own(self) -> tuple[float, float, float]:
        """Bounding-box size (x, y, z) in inches in the object's own frame."""
        if self.shape in ("box", "open-box"):
            assert self.size is not None
            return self.size
        d = self.top_diameter if self.shape == "cup" else self.diameter
        d = max(d, self.bottom_diameter or 0.0)
        return (d, d, self.height)


def _cup(slug, key, placement, height, top, bottom, wall, base, mass, facing=0.0, text=""):
    opening = {"upright": "up", "upside-down": "down", "lying": "side"}[placement]
    return ObjectSpec(
        slug,
        "cup",
        placement,
        key,
        mass,
        height=height,
        top_diameter=top,
        bottom_diameter=bottom,
        wall=wall,
        bottom=base,
        facing=facing,
        opening=opening,
        description=text,
    )


def _can(
    slug, key, shape, placement, height, diameter, wall, mass, facing=0.0, contents=0.0, text=""
):
    return ObjectSpec(
        slug,
        shape,
        placement,
        key,
        mass,
        height=height,
        diameter=diameter,
        wall=wall,
        facing=facing,
        contents_mass=contents,
        description=text,
    )


def _box(slug, key, shape, placement, size, mass, wall=0.118, facing=0.0, opening=None, text=""):
    return ObjectSpec(
        slug,
        shape,
        placement,
        key,
        mass,
        size=size,
        wall=wall,
        facing=facing,
        opening=opening,
        description=text,
    )


# Dimensions and masses: sources and reasoning in models/objects/README.md.
_OPEN_BOX = dict(key="open-box-9x4x5", shape="open-box", size=(5.0, 4.0, 9.0), mass=0.060)
_MAG_BOX = dict(key="magazine-box-9x4x7", shape="open-box", size=(7.0, 4.0, 9.0), mass=0.080)

_ALL_SHAPES: tuple[ObjectSpec, ...] = (
    # --- training objects (Table 7) ---
    _cup(
        "coffee-cup-8oz",
        "coffee-cup-8oz",
        "upright",
        3.1,
        3.5,
        2.1,
        0.09,
        0.12,
        0.004,
        text="8 oz. Styrofoam coffee cup",
    ),
    _can(
        "soda-can-upright",
        "soda-can-12oz",
        "can",
        "upright",
        4.83,
        2.6,
        0.004,
        0.015,
        text="12 oz. soda can (upright)",
    ),
    _can(
        "soda-can-lying",
        "soda-can-12oz",
        "can",
        "lying",
        4.83,
        2.6,
        0.004,
        0.015,
        text="12 oz. soda can (lying down)",
    ),
    _cup(
        "tumbler-16oz-upright",
        "tumbler-16oz",
        "upright",
        5.25,
        3.5,
        2.4,
        0.08,
        0.12,
        0.045,
        text="16 oz. short plastic tumbler (upright)",
    ),
    _cup(
        "tumbler-16oz-lying",
        "tumbler-16oz",
        "lying",
        5.25,
        3.5,
        2.4,
        0.08,
        0.12,
        0.045,
        text="16 oz. short plastic tumbler (lying down)",
    ),
    _cup(
        "tumbler-32oz-upright",
        "tumbler-32oz",
        "upright",
        7.0,
        4.2,
        2.9,
        0.08,
        0.12,
        0.085,
        text="32 oz. plastic tumbler (upright)",
    ),
    _cup(
        "tumbler-32oz-lying",
        "tumbler-32oz",
        "lying",
        7.0,
        4.2,
        2.9,
        0.08,
        0.12,
        0.085,
        text="32 oz. plastic tumbler (lying down)",
    ),
    _can(
        "tennis-can-upright",
        "tennis-can",
        "can",
        "upright",
        8.5,
        2.9,
        0.03,
        0.21,
        contents=0.172,
        text="Tennis ball can (upright)",
    ),
    _can(
        "tennis-can-lying",
        "tennis-can",
        "can",
        "lying",
        8.5,
        2.9,
        0.03,
        0.21,
        contents=0.172,
        text="Tennis ball can (lying down)",
    ),
    _box(
        "open-box-upright-side",
        _OPEN_BOX["key"],
        "open-box",
        "upright",
        _OPEN_BOX["size"],
        _OPEN_BOX["mass"],
        facing=0.0,
        opening="side",
        text="9x4x5 in. open cardboard box (upright, facing sideways)",
    ),
    _box(
        "open-box-lying-up",
        _OPEN_BOX["key"],
        "open-box",
        "lying",
        _OPEN_BOX["size"],
        _OPEN_BOX["mass"],
        opening="up",
        text="9x4x5 in. open box (lying down, facing up)",
    ),
    _box(
        "open-box-lying-side",
        _OPEN_BOX["key"],
        "open-box",
        "lying",
        _OPEN_BOX["size"],
        _OPEN_BOX["mass"],
        facing=90.0,
        opening="side",
        text="9x4x5 in. open box (lying down, facing sideways)",
    ),
    _box(
        "open-box-lying-down",
        _OPEN_BOX["key"],
        "open-box",
        "lying",
        _OPEN_BOX["size"],
        _OPEN_BOX["mass"],
        opening="down",
        text="9x4x5 in. open box (lying down, facing down)",
    ),
    _box(
        "closed-box-11x9x12",
        "closed-box-11x9x12",
        "box",
        "upright",
        (11.0, 9.0, 12.0),
        0.30,
        text="11x9x12 in. closed cardboard box",
    ),
    # --- extra facings for the Table 8 simulation (section 3.2) ---
    _box(
        "open-box-upright-side-180",
        _OPEN_BOX["key"],
        "open-box",
        "upright",
        _OPEN_BOX["size"],
        _OPEN_BOX["mass"],
        facing=180.0,
        opening="side",
        text="9x4x5 in. open box (upright, facing sideways, opposite direction)",
    ),
    _box(
        "open-box-lying-side-180",
        _OPEN_BOX["key"],
        "open-box",
        "lying",
        _OPEN_BOX["size"],
        _OPEN_BOX["mass"],
        facing=270.0,
        opening="side",
        text="9x4x5 in. open box (lying down, facing sideways, opposite direction)",
    ),
    # --- test objects (Table 7) ---
    _box(
        "closed-box-2x2x2",
        "closed-box-2x2x2",
        "box",
        "upright",
        (2.0, 2.0, 2.0),
        0.010,
        wall=0.03,
        text="2x2x2 in. closed cardboard box",
    ),
    _can(
        "soda-bottle-upright",
        "soda-bottle-16oz",
        "bottle",
        "upright",
        8.25,
        2.65,
        0.012,
        0.025,
        text="16 oz. soda bottle (upright)",
    ),
    _can(
        "soda-bottle-lying",
        "soda-bottle-16oz",
        "bottle",
        "lying",
        8.25,
        2.65,
        0.012,
        0.025,
        facing=180.0,
        text="16 oz. soda bottle (lying down)",
    ),
    _cup(
        "tumbler-20oz-upright",
        "tumbler-20oz",
        "upright",
        6.25,
        3.6,
        2.5,
        0.08,
        0.12,
        0.055,
        text="20 oz. plastic tumbler (upright)",
    ),
    _cup(
        "tumbler-20oz-lying",
        "tumbler-20oz",
        "lying",
        6.25,
        3.6,
        2.5,
        0.08,
        0.12,
        0.055,
        text="20 oz. plastic tumbler (lying down)",
    ),
    _cup(
        "tumbler-20oz-upside-down",
        "tumbler-20oz",
        "upside-down",
        6.25,
        3.6,
        2.5,
        0.08,
        0.12,
        0.055,
        text="20 oz. plastic tumbler (upside down)",
    ),
    _box(
        "magazine-box-upright-side",
        _MAG_BOX["key"],
        "open-box",
        "upright",
        _MAG_BOX["size"],
        _MAG_BOX["mass"],
        facing=0.0,
        opening="side",
        text="9x4x7 in. cardboard magazine box (upright, facing sideways)",
    ),
    _box(
        "magazine-box-upright-up",
        _MAG_BOX["key"],
        "open-box",
        "lying",
        _MAG_BOX["size"],
        _MAG_BOX["mass"],
        opening="up",
        text="9x4x7 in. magazine box (upright, facing up): standing on its closed back",
    ),
    _box(
        "magazine-box-lying-side",
        _MAG_BOX["key"],
        "open-box",
        "lying",
        _MAG_BOX["size"],
        _MAG_BOX["mass"],
        facing=90.0,
        opening="side",
        text="9x4x7 in. magazine box (lying down, facing sideways)",
    ),
    _box(
        "magazine-box-upside-down-side",
        _MAG_BOX["key"],
        "open-box",
        "upside-down",
        _MAG_BOX["size"],
        _MAG_BOX["mass"],
        facing=0.0,
        opening="side",
        text="9x4x7 in. magazine box (upside down, facing sideways)",
    ),
    _box(
        "closed-box-10x10x10",
        "closed-box-10x10x10",
        "box",
        "upright",
        (10.0, 10.0, 10.0),
        0.27,
        text="10x10x10 in. closed cardboard box",
    ),
)

# What each physical object is made of (the paper's words: Styrofoam cup, plastic
# tumblers, cardboard boxes; a soda can is aluminium, soda bottles and 1990s tennis ball
# cans PET; the 2 in box is paperboard, taken as paper).
_MATERIAL_OF = {
    "coffee-cup-8oz": "polystyrene foam",
    "soda-can-12oz": "aluminium",
    "tumbler-16oz": "polypropylene",
    "tumbler-20oz": "polypropylene",
    "tumbler-32oz": "polypropylene",
    "tennis-can": "PET",
    "soda-bottle-16oz": "PET",
    "open-box-9x4x5": "cardboard",
    "magazine-box-9x4x7": "cardboard",
    "closed-box-10x10x10": "cardboard",
    "closed-box-11x9x12": "cardboard",
    "closed-box-2x2x2": "paper",
}
_ALL: tuple[ObjectSpec, ...] = tuple(
    replace(o, material=_MATERIAL_OF[o.geometry_key]) for o in _ALL_SHAPES
)

#: Every catalog object by slug.
CATALOG: dict[str, ObjectSpec] = {o.slug: o for o in _ALL}

#: Table 7's 14 training objects, in Table 7 order.
TRAINING: tuple[str, ...] = (
    "coffee-cup-8oz",
    "soda-can-upright",
    "soda-can-lying",
    "tumbler-16oz-upright",
    "tumbler-16oz-lying",
    "tumbler-32oz-upright",
    "tumbler-32oz-lying",
    "tennis-can-upright",
    "tennis-can-lying",
    "open-box-upright-side",
    "open-box-lying-up",
    "open-box-lying-side",
    "open-box-lying-down",
    "closed-box-11x9x12",
)
#: The open box facing two more directions, for the Table 8 simulation (section 3.2).
TABLE8_EXTRA: tuple[str, ...] = ("open-box-upright-side-180", "open-box-lying-side-180")
#: Table 7's 11 test objects, in Table 7 order.
TEST: tuple[str, ...] = (
    "closed-box-2x2x2",
    "soda-bottle-upright",
    "soda-bottle-lying",
    "tumbler-20oz-upright",
    "tumbler-20oz-lying",
    "tumbler-20oz-upside-down",
    "magazine-box-upright-side",
    "magazine-box-upright-up",
    "magazine-box-lying-side",
    "magazine-box-upside-down-side",
    "closed-box-10x10x10",
)
#: The geometry keys of the catalog, each a folder of committed assets.
GEOMETRY_KEYS: tuple[str, ...] = tuple(dict.fromkeys(o.geometry_key for o in _ALL))


def get_object(slug: str, user_objects: Iterable[ObjectSpec] = ()) -> ObjectSpec:
    """The object named ``slug``: a user object of the scenario, else a catalog object.

    Raises:
        UnknownNameError: no such object; the message lists every valid name.
    """
    users = {o.slug: o for o in user_objects}
    if slug in users:
        return users[slug]
    if slug in CATALOG:
        return CATALOG[slug]
    raise UnknownNameError("object", slug, [*CATALOG, *users])


# ---------------------------------------------------------------- user objects


_KEYS = {
    "cup": {
        "name",
        "shape",
        "top_diameter",
        "bottom_diameter",
        "height",
        "placement",
        "facing",
        "mass",
        "wall",
        "bottom",
    },
    "can": {"name", "shape", "diameter", "height", "placement", "facing", "mass", "wall"},
    "bottle": {"name", "shape", "diameter", "height", "placement", "facing", "mass", "wall"},
    "box": {"name", "shape", "size", "placement", "facing", "mass", "wall"},
    "open-box": {"name", "shape", "size", "placement", "facing", "mass", "wall"},
}
for _keys in _KEYS.values():
    _keys.add("material")
_REQUIRED = {
    "cup": ("top_diameter", "bottom_diameter", "height"),
    "can": ("diameter", "height"),
    "bottle": ("diameter", "height"),
    "box": ("size",),
    "open-box": ("size",),
}
# Sizes beyond these are not objects the robot could meet on the floor; what the arm can
# sense is checked against its reach (``_check_reach``).
_MIN_IN, _MAX_IN = 0.25, 48.0
# What sensing asks of the arm (hero_sim.senses.procedures; a test checks they agree): a
# D-Scan looks down from 6 in above the top out to 2 in past the far face, and the first
# look, from as high as the arm lifts the sonar, needs the top 3 in (the sonar's minimum
# range) below it.
SCAN_STANDOFF_IN, SCAN_MARGIN_IN, MIN_RANGE_IN = 6.0, 2.0, 3.0
_INCH = 0.0254


def placed_extents(spec: ObjectSpec) -> tuple[float, float, float]:
    """(footprint long side, footprint short side, height) in inches of ``spec`` as placed."""
    x, y, z = spec.extent_own
    if spec.placement != "lying":
        a, b, h = x, y, z
    elif spec.shape == "open-box" and spec.opening in ("up", "down"):
        a, b, h = y, z, x  # on its back or its rim: own x is up
    else:
        a, b, h = x, z, y  # on its own -y side
    return max(a, b), min(a, b), h


def _check_reach(spec: ObjectSpec, source: str, key: str) -> None:
    """Refuse an object the arm cannot sense: too tall for the first look, or too tall
    and deep for a D-Scan to reach over it from outside (limits from the robot model)."""
    r = reach()
    across, _, height = placed_extents(spec)
    ceiling = r.ceiling(r.preferred) / _INCH
    if height + MIN_RANGE_IN > ceiling:
        raise ScenarioError(
            source,
            key,
            f"{height:g} in tall as placed is beyond what the robot can sense: the arm lifts "
            f"the wrist sonar to {ceiling:.1f} in (models/hero/robot.xml), and the first look "
            f"needs the top {MIN_RANGE_IN:g} in below it: at most "
            f"{ceiling - MIN_RANGE_IN:.1f} in tall",
        )
    can = r.over_reach((height + SCAN_STANDOFF_IN) * _INCH) / _INCH
    need = across + SCAN_MARGIN_IN
    if need > can:
        front = r.chassis_front - r.shoulder_ahead
        wrist = need * _INCH + front + 0.005
        top = (r.ceiling(wrist) if wrist < r.arm_length else 0.0) / _INCH - SCAN_STANDOFF_IN
        raise ScenarioError(
            source,
            key,
            f"{height:g} in tall and {across:g} in across as placed is beyond the arm's reach: "
            f"a D-Scan looks down from {SCAN_STANDOFF_IN:g} in above the top, where the arm "
            f"(models/hero/robot.xml) reaches {can:.1f} in past the chassis, and it must reach "
            f"{need:g} in ({SCAN_MARGIN_IN:g} in past the far face): at most "
            f"{max(0.0, can - SCAN_MARGIN_IN):.1f} in across at this height"
            + (f", or at most {top:.1f} in tall at this size" if top > 0 else ""),
        )


def _number(value: Any, source: str, key: str, low: float, high: float) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(source, key, f"expected a number, got {value!r}")
    if not low <= value <= high:
        raise ScenarioError(source, key, f"{value} is outside the valid range [{low}, {high}]")
    return float(value)


def _choice(value: Any, source: str, key: str, choices: Iterable[str]) -> str:
    choices = tuple(choices)
    if value not in choices:
        raise ScenarioError(
            source, key, f"invalid value {value!r}; valid choices: {', '.join(choices)}"
        )
    return value


def object_from_table(table: Mapping[str, Any], source: str, key: str) -> ObjectSpec:
    """A user object from one ``[[objects]]`` table of a scenario file.

    Args:
        table: the parsed TOML table (``name``, ``shape``, dimensions in inches, ...).
        source: the scenario file, for error messages.
        key: the table's dotted key, e.g. ``"objects[0]"``; errors name ``key.field``.

    Raises:
        ScenarioError: a missing or unknown key, a bad value, or a name that clashes with
            a catalog object; the message names the key and the valid choices.
    """
    if not isinstance(table, Mapping):
        raise ScenarioError(source, key, "expected a table with name, shape and dimensions")
    shape = _choice(table.get("shape"), source, f"{key}.shape", SHAPES)
    unknown = sorted(set(table) - _KEYS[shape])
    if unknown:
        raise ScenarioError(
            source,
            f"{key}.{unknown[0]}",
            f"unknown key for shape '{shape}'; valid keys: {', '.join(sorted(_KEYS[shape]))}",
        )
    name = table.get("name")
    if not isinstance(name, str) or not name.strip():
        raise ScenarioError(source, f"{key}.name", "expected a non-empty string")
    if name in CATALOG:
        raise ScenarioError(
            source, f"{key}.name", f"'{name}' is a catalog object; choose another name"
        )
    for field in _REQUIRED[shape]:
        if field not in table:
            raise ScenarioError(
                source,
                f"{key}.{field}",
                f"missing; shape '{shape}' needs {', '.join(_REQUIRED[shape])}",
            )
    placement = _choice(table.get("placement", "upright"), source, f"{key}.placement", PLACEMENTS)
    wall_default, areal_density = WALLS[shape]

    def num(field, low=_MIN_IN, high=_MAX_IN, default=None):
        if field not in table:
            return default
        return _number(table[field], source, f"{key}.{field}", low, high)

    wall = num("wall", 0.002, 2.0, wall_default)
    facing_raw = table.get("facing", 0)
    opening: str | None = None
    if isinstance(facing_raw, str):
        if shape != "open-box" or placement != "lying":
            hint = (
                " (an open box's opening is its +x face, size[0] deep; one with the "
                'opening up rests on its back: placement = "lying", facing = "up")'
                if shape == "open-box"
                else ""
            )
            raise ScenarioError(
                source,
                f"{key}.facing",
                f"{facing_raw!r} is only valid for a lying open-box; give degrees (a number){hint}",
            )
        opening = _choice(facing_raw, source, f"{key}.facing", ("up", "down"))
        facing = 0.0
    else:
        facing = _number(facing_raw, source, f"{key}.facing", -360.0, 360.0) % 360.0
    fields: dict[str, Any] = {}
    if shape == "cup":
        fields = dict(
            top_diameter=num("top_diameter"),
            bottom_diameter=num("bottom_diameter"),
            height=num("height"),
            bottom=num("bottom", 0.002, 2.0, wall),
        )
        opening = {"upright": "up", "upside-down": "down", "lying": "side"}[placement]
        smallest = min(fields["top_diameter"], fields["bottom_diameter"], fields["height"])
    elif shape in ("can", "bottle"):
        fields = dict(diameter=num("diameter"), height=num("height"))
        smallest = min(fields.values())
    else:
        size = table["size"]
        if not isinstance(size, (list, tuple)) or len(size) != 3:
            raise ScenarioError(source, f"{key}.size", "expected [x, y, z] in inches")
        fields = dict(
            size=tuple(
                _number(v, source, f"{key}.size[{i}]", _MIN_IN, _MAX_IN) for i, v in enumerate(size)
            )
        )
        smallest = min(fields["size"])
        if shape == "open-box" and opening is None:
            opening = "side"
    if shape == "cup" and fields["bottom"] >= fields["height"] / 2:
        raise ScenarioError(
            source,
            f"{key}.bottom",
            f"base {fields['bottom']} in is too thick for a cup {fields['height']} in tall",
        )
    if 2.5 * wall >= smallest:
        raise ScenarioError(
            source, f"{key}.wall", f"wall {wall} in is too thick for an object {smallest} in across"
        )
    material = _choice(
        table.get("material", DEFAULT_MATERIAL[shape]), source, f"{key}.material", MATERIALS
    )
    spec = ObjectSpec(
        name,
        shape,
        placement,
        f"user-{name}",
        0.0,
        wall=wall,
        facing=facing,
        opening=opening,
        material=material,
        **fields,
    )
    _check_reach(spec, source, key)
    mass = num("mass", 1e-4, 20.0, None)
    if mass is None:
        mass = _default_mass(spec, areal_density)
    return _replace_mass(spec, mass)


def objects_of(data: Mapping[str, Any], source: str) -> tuple[ObjectSpec, ...]:
    """The user objects of a parsed scenario file: its ``[[objects]]`` tables.

    Raises:
        ScenarioError: ``objects`` is not an array of tables, or an object is invalid.
    """
    tables = data.get("objects", [])
    if not isinstance(tables, list):
        raise ScenarioError(source, "objects", "must be an array of [[objects]] tables")
    return tuple(object_from_table(t, source, f"objects[{i}]") for i, t in enumerate(tables))


def _replace_mass(spec: ObjectSpec, mass: float) -> ObjectSpec:
    return replace(spec, mass=round(mass, 6))


def _default_mass(spec: ObjectSpec, areal_density: float) -> float:
    """Mass of the object's walls: surface area (m^2) times the areal density (kg/m^2)."""
    inch = 0.0254
    if spec.shape in ("box", "open-box"):
        x, y, z = (v * inch for v in spec.size)
        area = 2 * (x * y + x * z + y * z) - (y * z if spec.shape == "open-box" else 0.0)
    elif spec.shape == "cup":
        r1, r2 = spec.bottom_diameter * inch / 2, spec.top_diameter * inch / 2
        h = spec.height * inch
        slant = math.hypot(h, r2 - r1)
        area = math.pi * (r1 + r2) * slant + math.pi * r1 * r1  # side + base
    else:
        r, h = spec.diameter * inch / 2, spec.height * inch
        area = 2 * math.pi * r * h + 2 * math.pi * r * r
    return area * areal_density
