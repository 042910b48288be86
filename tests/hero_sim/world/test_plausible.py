"""Only plausible objects: mass for the material and envelope, a cup's contents, walls,
names; every catalog object is within the same bounds."""

import pytest

from hero_sim.errors import ScenarioError
from hero_sim.world.catalog import CATALOG, WALLS, object_from_table, objects_of
from hero_sim.world.plausible import cup_wall_limit, inside_volume_m3, mass_range


def make(**table):
    return object_from_table({"name": "thing", **table}, "s.toml", "objects[0]")


@pytest.mark.parametrize(
    "table, key",
    [
        (dict(shape="box", size=[2, 2, 2], mass=20.0), "mass"),  # 152 g/cm^3
        (dict(shape="box", size=[4, 3, 10], mass=0.0001), "mass"),  # 0.1 g of cardboard
        (dict(shape="cup", top_diameter=3.5, bottom_diameter=2.4, height=4.6, mass=1.0), "mass"),
        (dict(shape="can", diameter=6, height=5, wall=2.0), "wall"),
        (dict(shape="cup", top_diameter=8, bottom_diameter=0.5, height=1), "wall"),
        (dict(shape="can", diameter=0.3, height=3, placement="lying"), "objects[0]"),
    ],
)
def test_implausible_objects_are_refused_by_key(table, key):
    with pytest.raises(ScenarioError) as err:
        make(**table)
    named = key if key.startswith("objects") else f"objects[0].{key}"
    assert f"key '{named}'" in str(err.value)


def test_a_cup_holds_at_most_its_volume_of_liquid():
    cup = dict(shape="cup", top_diameter=3.5, bottom_diameter=2.4, height=4.6)
    litres = inside_volume_m3("cup", (3.5, 2.4, 4.6), 0.08) * 1000
    assert 0.4 < litres < 0.6
    make(**cup, mass=0.9 * litres)  # a full cup of water and its walls: fine
    with pytest.raises(ScenarioError, match="filled with liquid"):
        make(**cup, mass=2.0 * litres)


def test_default_mass_follows_the_wall():
    thin = make(shape="can", diameter=4, height=6)
    thick = make(shape="can", diameter=4, height=6, wall=0.2)
    assert thick.mass == pytest.approx(thin.mass * 0.2 / WALLS["can"][0], rel=1e-3)


def test_the_wall_limit_is_where_the_build_stops():
    # Straight walls: the radius, less the free margin; a steep taper leaves less.
    assert cup_wall_limit(3, 3, 4, 0.08) == pytest.approx(1.48)
    assert cup_wall_limit(8, 0.5, 1, 0.08) < 0.08 < cup_wall_limit(8, 3, 1, 0.08)


def test_names_are_unique_and_a_catalog_name_needs_replace():
    one = {"name": "mug", "shape": "can", "diameter": 3, "height": 4}
    with pytest.raises(ScenarioError, match=r"objects\[1\].name.*defined twice"):
        objects_of({"objects": [one, dict(one, height=5)]}, "s.toml")
    can = {"name": "soda-can-upright", "shape": "can", "diameter": 3, "height": 4}
    with pytest.raises(ScenarioError, match="replace = true"):
        objects_of({"objects": [can]}, "s.toml")
    (mine,) = objects_of({"objects": [dict(can, replace=True)]}, "s.toml")
    assert mine.diameter == 3 and mine.slug == "soda-can-upright"


@pytest.mark.parametrize("slug", sorted(CATALOG))
def test_every_catalog_object_is_within_the_bounds(slug):
    o = CATALOG[slug]
    dims = o.size or (
        (o.top_diameter, o.bottom_diameter, o.height)
        if o.shape == "cup"
        else (o.diameter, o.height)
    )
    low, high = mass_range(o.shape, o.surface.name, dims, o.wall, *WALLS[o.shape])
    assert low <= o.mass <= high
