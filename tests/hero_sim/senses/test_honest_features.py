"""Honest features: what the sonar did not hear is unknown, and an open top's depth is
the whole object's, rim to rim, reading after noisy reading."""

import numpy as np
import pytest

from hero_sim.senses import procedures, vision
from hero_sim.world.catalog import object_from_table
from hero_sim.world.scene import World

pytestmark = pytest.mark.physics  # MuJoCo simulations


def world_of(table, yaw=0.0):
    world = World(object_from_table({"name": "thing", **table}, "test", "objects[0]"))
    world.place_object(0.0, 0.0, yaw)
    return world, vision.observe(world, keep_images=False)


def reading(world, sighting, name, d, theta, seed=None):
    rng = np.random.default_rng(0 if seed is None else seed)
    r = procedures.run_procedure(
        world, name, d, theta, sighting=sighting, rng=rng, noise=seed is not None
    )
    return r.values


def test_a_flat_disc_below_the_gates_has_unknown_height_and_depth():
    # 0.3 in tall: no D-Scan line sees it above the floor gate, no V-Sweep beam hears it.
    world, s = world_of({"shape": "can", "diameter": 4.6, "height": 0.3}, yaw=31.0)
    d = reading(world, s, "D-Scan-0.3", 6, 0)
    assert list(d.values()) == [None, None, None]
    (h,) = reading(world, s, "V-Sweep-1", 6, 0).values()
    assert h is None


def test_open_top_depth_degree_holds_under_noise():
    table = {"shape": "open-box", "size": [3.2, 5.5, 7.5], "placement": "lying", "facing": "up"}
    rng = np.random.default_rng(11)
    close = total = 0
    for _ in range(3):
        world, s = world_of(table, yaw=float(rng.uniform(0, 360)))
        for theta in (0, 90):
            (clean,) = reading(world, s, "S-Sweep-1", 6, theta).values()
            assert clean is not None and clean > 20.0  # rim to rim, not one wall
            for seed in range(6):
                (noisy,) = reading(world, s, "S-Sweep-1", 6, theta, seed=seed).values()
                total += 1
                close += noisy is not None and abs(noisy - clean) <= 3.0
    assert close >= 0.95 * total
