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

The catalog's objects, materials and per-shape defaults are data:
``models/objects/catalog.toml``, beside the meshes it describes. Table 7's grasp labels
are test data and are deliberately not stored there.
"""

from __future__ import annotations

import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, replace
from typing import Any

from cslearn.errors import UnknownNameError
from hero_sim.assets import OBJECTS_DIR
from hero_sim.errors import ScenarioError, SimulationError
from hero_sim.readers import read_name, read_number
from hero_sim.robot.kinematics import reach
from hero_sim.world.plausible import (
    MAX_WALL_IN,
    MIN_FOOTPRINT_IN,
    cup_wall_limit,
    mass_range,
    shell_area_m2,
)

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
            return self.box_size()
        (d,) = self.dims("top_diameter" if self.shape == "cup" else "diameter")
        d = max(d, self.bottom_diameter or 0.0)
        (height,) = self.dims("height")
        return (d, d, height)

    def dims(self, *names: str) -> list[float]:
        """The named dimensions (inches), each of which the object's shape requires.

        Raises:
            SimulationError: one of them is not set (a spec built by hand for another shape).
        """
        values = [getattr(self, name) for name in names]
        missing = [name for name, v in zip(names, values) if v is None]
        if missing:
            raise SimulationError(
                f"object {self.slug!r} ({self.shape}) has no {', '.join(missing)}"
            )
        return values

    def box_size(self) -> tuple[float, float, float]:
        """A box's own (x, y, z) size in inches."""
        if self.size is None:
            raise SimulationError(f"object {self.slug!r} ({self.shape}) has no size")
        return self.size


_CUP_OPENING = {"upright": "up", "upside-down": "down", "lying": "side"}
_NUMBERS = (
    *("height", "diameter", "top_diameter", "bottom_diameter"),
    *("wall", "bottom", "mass", "contents_mass"),
)


def _placed(entry: Mapping[str, Any], objects: Mapping[str, Mapping[str, Any]]) -> ObjectSpec:
    """One ``[[placements]]`` entry of the catalog file with its physical object's data."""
    physical = objects[entry["object"]]
    shape, placement = physical["shape"], entry["placement"]
    dims: dict[str, Any] = {k: float(v) for k, v in physical.items() if k in _NUMBERS}
    if "size" in physical:
        dims["size"] = tuple(float(v) for v in physical["size"])
    return ObjectSpec(
        entry["slug"],
        shape,
        placement,
        entry["object"],
        facing=float(entry.get("facing", 0.0)),
        opening=_CUP_OPENING[placement] if shape == "cup" else entry.get("opening"),
        description=entry["text"],
        material=physical["material"],
        **dims,
    )


# The catalog's data: models/objects/catalog.toml (package data, beside the meshes).
with (OBJECTS_DIR / "catalog.toml").open("rb") as _file:
    _DATA: dict[str, Any] = tomllib.load(_file)

#: The material table (sources in models/hero/README.md, "Materials").
MATERIALS: dict[str, Material] = {
    name: Material(name, **{k: float(v) for k, v in values.items()})
    for name, values in _DATA["materials"].items()
}
#: The material of a user object that names none, by shape.
DEFAULT_MATERIAL: dict[str, str] = {s: d["material"] for s, d in _DATA["shapes"].items()}
#: Default walls for user objects that give no mass or wall, by shape: (wall in inches,
#: areal density in kg/m^2 of the wall). Reasons in models/objects/README.md.
WALLS: dict[str, tuple[float, float]] = {
    s: (float(d["wall"]), float(d["areal_density"])) for s, d in _DATA["shapes"].items()
}

#: Every catalog object by slug, in the catalog file's order.
CATALOG: dict[str, ObjectSpec] = {
    e["slug"]: _placed(e, _DATA["objects"]) for e in _DATA["placements"]
}
#: Table 7's 14 training objects, in Table 7 order.
TRAINING: tuple[str, ...] = tuple(_DATA["sets"]["training"])
#: The open box facing two more directions, for the Table 8 simulation (section 3.2).
TABLE8_EXTRA: tuple[str, ...] = tuple(_DATA["sets"]["table8_extra"])
#: Table 7's 11 test objects, in Table 7 order.
TEST: tuple[str, ...] = tuple(_DATA["sets"]["test"])
#: The geometry keys of the catalog, each a folder of committed assets.
GEOMETRY_KEYS: tuple[str, ...] = tuple(dict.fromkeys(o.geometry_key for o in CATALOG.values()))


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
    _keys.update(("material", "replace"))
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
    return read_number(value, source, key, low, high)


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
    t = _UserTable(table, source, key)
    shape, name = _shape_and_name(t)
    placement = _choice(table.get("placement", "upright"), source, f"{key}.placement", PLACEMENTS)
    wall_default, areal_density = WALLS[shape]
    wall = t.num("wall", 0.002, MAX_WALL_IN[shape], wall_default)
    facing, opening = _facing(t, shape, placement)
    fields, smallest = _dimensions(t, shape, wall)
    if shape == "cup":
        opening = _CUP_OPENING[placement]
    elif shape == "open-box" and opening is None:
        opening = "side"
    if 2.5 * wall >= smallest:
        raise ScenarioError(
            source, f"{key}.wall", f"wall {wall} in is too thick for an object {smallest} in across"
        )
    if shape == "cup":
        _check_cup_wall(fields, wall, source, key)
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
    _check_footprint(spec, source, key)
    mass = t.num("mass", 1e-4, 20.0, None)
    if mass is None:
        # The walls' mass: area times the areal density, for the wall as thick as given.
        mass = _default_mass(spec, areal_density) * wall / wall_default
    else:
        _check_mass(spec, mass, (wall_default, areal_density), source, key)
    return _replace_mass(spec, mass)


def _check_mass(
    spec: ObjectSpec, mass: float, default_wall: tuple[float, float], source: str, key: str
) -> None:
    """Refuse a mass outside the plausible range for the object's material and size
    (``default_wall``: the shape's default wall, inches, and its kg/m^2)."""
    low, high = mass_range(
        spec.shape, spec.surface.name, _shell_dims(spec), spec.wall, *default_wall
    )
    if not low <= mass <= high:
        fill = "filled with liquid" if spec.is_open else "solid steel"
        raise ScenarioError(
            source,
            f"{key}.mass",
            f"{mass:g} kg is not a plausible mass for this {spec.surface.name} {spec.shape}: "
            f"between {low:.3g} kg (its surface in the thinnest sheet) and {high:.3g} kg "
            f"(its walls with the inside {fill}); "
            "see models/objects/README.md, Plausible objects",
        )


def _check_cup_wall(fields: Mapping[str, Any], wall: float, source: str, key: str) -> None:
    """Refuse a cup whose slanted wall leaves no room for its base disc or its rim."""
    top, bottom_d, h = fields["top_diameter"], fields["bottom_diameter"], fields["height"]
    limit = cup_wall_limit(top, bottom_d, h, fields["bottom"])
    if wall > limit:
        raise ScenarioError(
            source,
            f"{key}.wall",
            f"a wall of {wall:g} in cannot be built in a cup {top:g} in across the rim, "
            f"{bottom_d:g} in at the base and {h:g} in tall: across its slant it leaves no "
            f"room for the base or the rim; allowed range [0.002, {limit:.3f}] in "
            "(or a wider bottom_diameter or top_diameter)",
        )


def _check_footprint(spec: ObjectSpec, source: str, key: str) -> None:
    """Refuse an object whose footprint the ceiling camera could miss."""
    _, narrow, _ = placed_extents(spec)
    if narrow < MIN_FOOTPRINT_IN:
        raise ScenarioError(
            source,
            key,
            f"{narrow:g} in wide as placed is narrower than the ceiling camera is sure to "
            f"see: every side of the footprint must be at least {MIN_FOOTPRINT_IN:g} in",
        )


def _shell_dims(spec: ObjectSpec) -> tuple[float, ...]:
    """The dimensions :mod:`hero_sim.world.plausible` takes (inches)."""
    if spec.shape in ("box", "open-box"):
        return spec.box_size()
    if spec.shape == "cup":
        return tuple(spec.dims("top_diameter", "bottom_diameter", "height"))
    return tuple(spec.dims("diameter", "height"))


@dataclass(frozen=True)
class _UserTable:
    """One ``[[objects]]`` table with where it came from, for the error messages."""

    table: Mapping[str, Any]
    source: str
    key: str

    def num(
        self, field: str, low: float = _MIN_IN, high: float = _MAX_IN, default: float | None = None
    ) -> Any:
        """The number ``field`` within ``[low, high]`` (default: the size bounds), or
        ``default`` when the table leaves it out."""
        if field not in self.table:
            return default
        return _number(self.table[field], self.source, f"{self.key}.{field}", low, high)


def _shape_and_name(t: _UserTable) -> tuple[str, str]:
    """The table's shape and name, once its keys are the ones its shape takes."""
    source, key, table = t.source, t.key, t.table
    shape = _choice(table.get("shape"), source, f"{key}.shape", SHAPES)
    unknown = sorted(set(table) - _KEYS[shape])
    if unknown:
        raise ScenarioError(
            source,
            f"{key}.{unknown[0]}",
            f"unknown key for shape '{shape}'; valid keys: {', '.join(sorted(_KEYS[shape]))}",
        )
    name = read_name(table.get("name"), source, f"{key}.name", "an object name")
    replaces = table.get("replace", False)
    if not isinstance(replaces, bool):
        raise ScenarioError(source, f"{key}.replace", f"expected true or false, got {replaces!r}")
    if name in CATALOG and not replaces:
        raise ScenarioError(
            source,
            f"{key}.name",
            f"'{name}' is a catalog object; choose another name, or set replace = true "
            "to use this definition in its place",
        )
    for field in _REQUIRED[shape]:
        if field not in table:
            raise ScenarioError(
                source,
                f"{key}.{field}",
                f"missing; shape '{shape}' needs {', '.join(_REQUIRED[shape])}",
            )
    return shape, name


def _facing(t: _UserTable, shape: str, placement: str) -> tuple[float, str | None]:
    """``facing`` in degrees, or a lying open box's ``"up"``/``"down"`` (its opening)."""
    source, key = t.source, t.key
    facing_raw = t.table.get("facing", 0)
    if not isinstance(facing_raw, str):
        return _number(facing_raw, source, f"{key}.facing", -360.0, 360.0) % 360.0, None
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
    return 0.0, _choice(facing_raw, source, f"{key}.facing", ("up", "down"))


def _dimensions(t: _UserTable, shape: str, wall: float) -> tuple[dict[str, Any], float]:
    """The shape's dimensions (ObjectSpec fields) and the smallest of them."""
    source, key = t.source, t.key
    if shape == "cup":
        fields = dict(
            top_diameter=t.num("top_diameter"),
            bottom_diameter=t.num("bottom_diameter"),
            height=t.num("height"),
            bottom=t.num("bottom", 0.002, 2.0, wall),
        )
        if fields["bottom"] >= fields["height"] / 2:
            raise ScenarioError(
                source,
                f"{key}.bottom",
                f"base {fields['bottom']} in is too thick for a cup {fields['height']} in tall",
            )
        return fields, min(fields["top_diameter"], fields["bottom_diameter"], fields["height"])
    if shape in ("can", "bottle"):
        fields = dict(diameter=t.num("diameter"), height=t.num("height"))
        return fields, min(fields.values())
    size = t.table["size"]
    if not isinstance(size, (list, tuple)) or len(size) != 3:
        raise ScenarioError(source, f"{key}.size", "expected [x, y, z] in inches")
    dims = tuple(
        _number(v, source, f"{key}.size[{i}]", _MIN_IN, _MAX_IN) for i, v in enumerate(size)
    )
    return {"size": dims}, min(dims)


def objects_of(data: Mapping[str, Any], source: str) -> tuple[ObjectSpec, ...]:
    """The user objects of a parsed scenario file: its ``[[objects]]`` tables.

    Raises:
        ScenarioError: ``objects`` is not an array of tables, or an object is invalid.
    """
    tables = data.get("objects", [])
    if not isinstance(tables, list):
        raise ScenarioError(source, "objects", "must be an array of [[objects]] tables")
    found: dict[str, ObjectSpec] = {}
    for i, t in enumerate(tables):
        obj = object_from_table(t, source, f"objects[{i}]")
        if obj.slug in found:
            raise ScenarioError(source, f"objects[{i}].name", f"{obj.slug!r} is defined twice")
        found[obj.slug] = obj
    return tuple(found.values())


def _replace_mass(spec: ObjectSpec, mass: float) -> ObjectSpec:
    return replace(spec, mass=round(mass, 6))


def _default_mass(spec: ObjectSpec, areal_density: float) -> float:
    """Mass of the object's walls at its shape's default wall: surface area (m^2) times
    the areal density (kg/m^2)."""
    return shell_area_m2(spec.shape, _shell_dims(spec)) * areal_density
