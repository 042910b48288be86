"""The object catalog: slugs, dimensions against the paper and the gripper, user objects."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path

import pytest

from cslearn.errors import UnknownNameError
from hero_sim.errors import ScenarioError
from hero_sim.world.catalog import (
    CATALOG,
    DEFAULT_MATERIAL,
    GEOMETRY_KEYS,
    MATERIALS,
    PLACEMENTS,
    SHAPES,
    TABLE8_EXTRA,
    TEST,
    TRAINING,
    WALLS,
    ObjectSpec,
    get_object,
    object_from_table,
)

GRIPPER_MAX_IN = 3.5  # the HERO gripper's maximum opening (issue: 89 mm)

ISSUE_TRAINING = [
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
]
ISSUE_TEST = [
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
]


def test_slugs_are_the_issue_lists_in_table7_order():
    assert list(TRAINING) == ISSUE_TRAINING
    assert list(TEST) == ISSUE_TEST
    assert TABLE8_EXTRA == ("open-box-upright-side-180", "open-box-lying-side-180")
    assert set(CATALOG) == set(TRAINING) | set(TEST) | set(TABLE8_EXTRA)
    assert len(CATALOG) == 27


@pytest.mark.parametrize("slug", sorted(CATALOG))
def test_every_spec_is_well_formed(slug):
    o = CATALOG[slug]
    assert o.slug == slug and o.shape in SHAPES and o.placement in PLACEMENTS
    assert 0 < o.mass < 0.45 or slug.startswith("closed-box-1")  # HERO payload ~1 lb
    assert 0 < o.wall < min(o.extent_own) / 4
    if o.shape in ("cup", "open-box"):
        assert o.is_open
    else:
        assert not o.is_open


def test_placements_of_one_object_share_geometry_and_physics():
    by_key: dict[str, list[ObjectSpec]] = {}
    for o in CATALOG.values():
        by_key.setdefault(o.geometry_key, []).append(o)
    assert len(by_key) == 12
    fields = (
        "shape",
        "height",
        "diameter",
        "top_diameter",
        "bottom_diameter",
        "size",
        "wall",
        "bottom",
        "mass",
    )
    for group in by_key.values():
        assert len({tuple(getattr(o, f) for f in fields) for o in group}) == 1


def test_box_sizes_match_their_names():
    for slug in ("closed-box-11x9x12", "closed-box-2x2x2", "closed-box-10x10x10"):
        dims = tuple(float(v) for v in slug.rsplit("-", 1)[1].split("x"))
        assert sorted(CATALOG[slug].size) == sorted(dims)
    assert sorted(CATALOG["open-box-lying-up"].size) == [4.0, 5.0, 9.0]
    assert sorted(CATALOG["magazine-box-upright-up"].size) == [4.0, 7.0, 9.0]
    for slug in ("open-box-upright-side", "magazine-box-lying-side"):
        assert CATALOG[slug].wall * 25.4 == pytest.approx(3.0, abs=0.1)  # corrugated board


def test_dimensions_make_table7_grasps_plausible_for_the_gripper():
    can = CATALOG["soda-can-lying"]
    assert can.height > GRIPPER_MAX_IN > can.diameter  # no wrap on its long side (5 in)
    assert 2.5 < can.diameter < 2.7 and 4.7 < can.height < 4.9  # a 12 oz can
    assert CATALOG["tennis-can-upright"].diameter == pytest.approx(2.9)  # wraps
    assert min(CATALOG["open-box-upright-side"].size) >= 4.0 > GRIPPER_MAX_IN  # no wrap
    cube = CATALOG["closed-box-2x2x2"].size
    assert math.hypot(cube[0], cube[1]) < GRIPPER_MAX_IN  # wraps even corner to corner
    assert CATALOG["soda-bottle-upright"].diameter < GRIPPER_MAX_IN
    for slug in ("tumbler-16oz-upright", "tumbler-20oz-upright", "tumbler-32oz-upright"):
        t = CATALOG[slug]
        assert t.top_diameter > t.bottom_diameter  # tapered
        assert t.wall * 25.4 < 3.0  # a thin rim to pinch
        assert t.bottom_diameter < GRIPPER_MAX_IN  # an upside-down one is gripped by its base
    assert CATALOG["coffee-cup-8oz"].top_diameter <= GRIPPER_MAX_IN


def test_tumbler_capacity_matches_its_ounces():
    for slug, ounces in (
        ("tumbler-16oz-upright", 16),
        ("tumbler-20oz-upright", 20),
        ("tumbler-32oz-upright", 32),
        ("coffee-cup-8oz", 8),
    ):
        t = CATALOG[slug]
        h = t.height - t.bottom
        r1, r2 = t.bottom_diameter / 2 - t.wall, t.top_diameter / 2 - t.wall
        brim_in3 = math.pi * h / 3 * (r1 * r1 + r1 * r2 + r2 * r2)
        brim_oz = brim_in3 / 1.805  # 1 US fl oz = 1.805 in^3
        assert ounces <= brim_oz <= 1.25 * ounces


def test_table8_extras_face_opposite_to_their_pairs():
    for a, b in (
        ("open-box-upright-side", "open-box-upright-side-180"),
        ("open-box-lying-side", "open-box-lying-side-180"),
    ):
        oa, ob = CATALOG[a], CATALOG[b]
        assert (oa.geometry_key, oa.placement, oa.opening) == (
            ob.geometry_key,
            ob.placement,
            ob.opening,
        )
        assert (ob.facing - oa.facing) % 360 == 180


def test_get_object_unknown_lists_valid_slugs():
    with pytest.raises(UnknownNameError) as err:
        get_object("soda-can-sideways")
    assert "soda-can-lying" in str(err.value) and "closed-box-10x10x10" in str(err.value)
    assert get_object("soda-can-lying") is CATALOG["soda-can-lying"]


def test_user_objects_are_found_and_listed():
    squat = object_from_table(
        {"name": "squat-can", "shape": "can", "diameter": 2.5, "height": 5.0},
        "s.toml",
        "objects[0]",
    )
    assert get_object("squat-can", [squat]) is squat
    with pytest.raises(UnknownNameError) as err:
        get_object("squat", [squat])
    assert "squat-can" in str(err.value)


def test_object_from_table_reads_the_issue_example():
    o = object_from_table(
        {
            "name": "squat-can",
            "shape": "can",
            "diameter": 2.5,
            "height": 5.0,
            "placement": "upright",
            "facing": 0,
            "mass": 0.05,
        },
        "s.toml",
        "objects[0]",
    )
    assert (o.shape, o.diameter, o.height, o.placement, o.mass) == (
        "can",
        2.5,
        5.0,
        "upright",
        0.05,
    )
    assert o.geometry_key == "user-squat-can" and not o.is_open


def test_user_object_defaults_mass_from_its_material():
    cup = object_from_table(
        {"name": "c", "shape": "cup", "top_diameter": 3.5, "bottom_diameter": 2.4, "height": 5.25},
        "s",
        "objects[0]",
    )
    assert cup.opening == "up" and 0.02 < cup.mass < 0.08  # like the 16 oz tumbler
    box = object_from_table(
        {"name": "b", "shape": "open-box", "size": [5, 4, 9], "placement": "lying", "facing": "up"},
        "s",
        "objects[1]",
    )
    assert box.opening == "up" and box.mass == pytest.approx(
        CATALOG["open-box-lying-up"].mass, rel=0.25
    )


@pytest.mark.parametrize(
    "table, key, words",
    [
        ({"name": "x", "shape": "sphere"}, "objects[0].shape", ["cup", "open-box"]),
        ({"name": "x", "shape": "can", "height": 5}, "objects[0].diameter", ["diameter"]),
        (
            {"name": "x", "shape": "can", "diameter": 2, "height": 5, "colour": "red"},
            "objects[0].colour",
            ["diameter", "placement"],
        ),
        (
            {"name": "x", "shape": "can", "diameter": 2, "height": 5, "placement": "flat"},
            "objects[0].placement",
            ["upright", "lying", "upside-down"],
        ),
        (
            {"name": "x", "shape": "can", "diameter": -2, "height": 5},
            "objects[0].diameter",
            ["range"],
        ),
        ({"name": "x", "shape": "box", "size": [2, 2]}, "objects[0].size", ["[x, y, z]"]),
        (
            {
                "name": "x",
                "shape": "cup",
                "top_diameter": 3,
                "bottom_diameter": 2,
                "height": 4,
                "facing": "up",
            },
            "objects[0].facing",
            ["lying open-box"],
        ),
        (
            {
                "name": "x",
                "shape": "open-box",
                "size": [5, 4, 9],
                "placement": "lying",
                "facing": "north",
            },
            "objects[0].facing",
            ["up", "down"],
        ),
        (
            {"name": "soda-can-lying", "shape": "can", "diameter": 2, "height": 5},
            "objects[0].name",
            ["catalog"],
        ),
        (
            {"name": "x", "shape": "can", "diameter": 2, "height": 5, "mass": "heavy"},
            "objects[0].mass",
            ["number"],
        ),
    ],
)
def test_object_from_table_errors_name_key_and_choices(table, key, words):
    with pytest.raises(ScenarioError) as err:
        object_from_table(table, "my.toml", "objects[0]")
    assert err.value.key == key
    message = str(err.value)
    assert "my.toml" in message
    for word in words:
        assert word in message


def _described(value):
    """Every field as its repr, so 0 and 0.0 or a list and a tuple differ."""
    if dataclasses.is_dataclass(value):
        return {f.name: repr(getattr(value, f.name)) for f in dataclasses.fields(value)}
    return repr(value)


def test_the_catalog_file_gives_the_snapshot_field_for_field():
    """tests/data/catalog_snapshot.json holds every object, material and default as the
    catalog held them when they were written as code; the data file must give them exactly
    (types included), in the same order. A deliberate change to the catalog's data updates
    the snapshot in the same commit."""
    snapshot = json.loads(
        (Path(__file__).parents[2] / "data" / "catalog_snapshot.json").read_text()
    )
    assert list(CATALOG) == list(snapshot["objects"])
    assert {s: _described(o) for s, o in CATALOG.items()} == snapshot["objects"]
    assert {k: repr(m) for k, m in MATERIALS.items()} == snapshot["materials"]
    assert list(MATERIALS) == list(snapshot["materials"])
    assert snapshot["default_material"] == DEFAULT_MATERIAL
    assert {k: repr(v) for k, v in WALLS.items()} == snapshot["walls"]
    assert [list(TRAINING), list(TEST), list(TABLE8_EXTRA), list(GEOMETRY_KEYS)] == [
        snapshot["training"],
        snapshot["test"],
        snapshot["table8_extra"],
        snapshot["geometry_keys"],
    ]
