"""Every object that validation accepts builds its mesh, compiles in MuJoCo and senses;
one it cannot build is refused by name. Property test over the documented ranges of
every shape and placement."""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from hero_sim.errors import ScenarioError
from hero_sim.senses import procedures, vision
from hero_sim.world.catalog import object_from_table
from hero_sim.world.scene import World

pytestmark = pytest.mark.physics  # MuJoCo simulations

inches = st.floats(0.25, 14.0, allow_nan=False)
walls = st.one_of(st.none(), st.floats(0.002, 1.0))
placements = st.sampled_from(["upright", "lying", "upside-down"])


@st.composite
def tables(draw):
    shape = draw(st.sampled_from(["cup", "can", "bottle", "box", "open-box"]))
    t = {"name": "thing", "shape": shape, "placement": draw(placements)}
    if shape == "cup":
        t |= {"top_diameter": draw(inches), "bottom_diameter": draw(inches), "height": draw(inches)}
        bottom = draw(st.one_of(st.none(), st.floats(0.002, 1.0)))
        if bottom is not None:
            t["bottom"] = bottom
    elif shape in ("can", "bottle"):
        t |= {"diameter": draw(inches), "height": draw(inches)}
    else:
        t["size"] = [draw(inches), draw(inches), draw(inches)]
        if shape == "open-box" and t["placement"] == "lying":
            t["facing"] = draw(st.sampled_from([0.0, 90.0, "up", "down"]))
    wall = draw(walls)
    if wall is not None:
        t["wall"] = wall
    return t


def accepted(table):
    try:
        return object_from_table(table, "test", "objects[0]")
    except ScenarioError:
        return None


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(tables(), st.floats(0.0, 360.0))
def test_every_accepted_object_builds_compiles_and_senses(table, yaw):
    obj = accepted(table)
    assume(obj is not None)
    world = World(obj)
    world.place_object(0.0, 0.0, yaw)
    sighting = vision.observe(world, keep_images=False)
    r = procedures.run_procedure(
        world, "D-Scan-0.3", 6, 0, sighting=sighting, rng=np.random.default_rng(0), noise=True
    )
    assert {k.split("@")[0] for k in r.values} == {"Height", "Depth", "Top-Hole?"}


@pytest.mark.parametrize(
    "table, key",
    [
        # A dish 8 in across on a 0.5 in base: the base disc inside a wall this slanted
        # has no room.
        ({"shape": "cup", "top_diameter": 8, "bottom_diameter": 0.5, "height": 1}, "wall"),
        # A cone on its wide end: no rim is left inside the wall.
        ({"shape": "cup", "top_diameter": 0.6, "bottom_diameter": 6, "height": 0.5}, "wall"),
    ],
)
def test_a_shape_that_cannot_be_built_is_refused_by_key(table, key):
    with pytest.raises(ScenarioError, match=rf"objects\[0\]\.{key}.*allowed range \[0.002, 0.0"):
        object_from_table({"name": "thing", **table}, "test", "objects[0]")
