"""Vision sees the whole object: thin-walled, slender and flat user objects at yaws and
offsets nobody tuned for, footprint within 0.25 in and centre within 5 mm
(tools/check_vision.py sweeps every degree)."""

import numpy as np
import pytest

from hero_sim.senses import vision
from hero_sim.world.catalog import object_from_table
from hero_sim.world.objects import placed_bounds
from hero_sim.world.scene import World

SIDE_IN, CENTRE_MM = 0.25, 5.0

pytestmark = pytest.mark.physics  # MuJoCo simulations

OBJECTS = {
    # A straight-walled cup: its 0.08 in base is below the raised height, so from above
    # it is a thin ring.
    "pail": {"shape": "cup", "top_diameter": 4.6, "bottom_diameter": 4.6, "height": 4.2},
    "rod": {"shape": "can", "diameter": 0.9, "height": 7.7, "placement": "lying"},
    "coaster": {"shape": "can", "diameter": 4.2, "height": 0.28},
    "crate": {
        "shape": "open-box",
        "size": [2.5, 6.5, 8.5],
        "placement": "lying",
        "facing": "up",
        "wall": 0.07,
    },
}


def user(name):
    return object_from_table({"name": name, **OBJECTS[name]}, "test", name)


@pytest.mark.parametrize("name", sorted(OBJECTS))
def test_footprint_at_untuned_yaws_and_offsets(name):
    obj = user(name)
    world = World(obj)
    rng = np.random.default_rng(sum(map(ord, name)))
    for _ in range(4):
        yaw = float(rng.uniform(0, 360))
        x, y = rng.uniform(-0.1, 0.1, 2)
        world.place_object(x, y, yaw)
        for cam in (None, np.random.default_rng(rng.integers(2**32))):
            s = vision.observe(world, rng=cam, keep_images=False)
            lo, hi = placed_bounds(obj)
            true = np.sort(hi[:2] - lo[:2])
            seen = np.sort(s.extent_m)
            assert np.abs(seen - true).max() <= SIDE_IN * 0.0254, (yaw, seen, true)
            centre = np.hypot(*(s.footprint_center() - (x, y)))
            assert centre <= CENTRE_MM / 1000, (yaw, centre)


def test_a_ring_is_seen_filled():
    """The ring's inside (the base, too low to be raised) is within its outline."""
    world = World(user("pail"))
    world.place_object(0.05, -0.03, 23.0)
    s = vision.observe(world)
    # Pixels count floor area; the rim, 4.2 in nearer the camera, covers 7 % more. The
    # ring alone would be a tenth of the disc.
    area = s.pixels * vision.FINE_PIXEL**2
    disc = np.pi * (4.6 * 0.0254 / 2) ** 2
    assert 0.95 * disc < area < 1.12 * disc
    assert s.round
