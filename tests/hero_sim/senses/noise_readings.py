"""Repeated noisy readings of sensing procedures: what the noise-distribution test
compares (``tests/hero_sim/senses/test_noise_distribution.py``) and
``tools/record_noise_reference.py`` records from a checkout. Uses only APIs every checkout
of the project has (``run_procedure``, ``observe``)."""

from __future__ import annotations

import numpy as np

#: (object, yaw, procedure, distance in, theta deg): every procedure, near and far.
CASES = (
    ("tumbler-16oz-upright", 0.0, "H-Sweep-1", 6, 0),
    ("tumbler-16oz-upright", 0.0, "H-Sweep-5", 6, 0),
    ("tumbler-16oz-upright", 0.0, "V-Sweep-1", 6, 0),
    ("tumbler-16oz-upright", 0.0, "V-Sweep-5", 6, 0),
    ("tumbler-16oz-upright", 0.0, "S-Sweep-1", 6, 0),
    ("tumbler-16oz-upright", 0.0, "H-Scan-0.3", 6, 0),
    ("tumbler-16oz-upright", 0.0, "D-Scan-0.3", 6, 0),
    ("open-box-lying-side", 30.0, "H-Sweep-1", 16, 90),
    ("open-box-lying-side", 30.0, "V-Sweep-5", 24, 90),
    ("open-box-lying-side", 30.0, "H-Scan-0.3", 6, 0),
    ("open-box-lying-side", 30.0, "D-Scan-0.3", 6, 90),
    ("soda-can-lying", 0.0, "S-Sweep-1", 6, 90),
)


def readings(cases, n: int, first_seed: int = 0) -> dict:
    """``{case key: {feature: {"clean": value, "noisy": [values]}}}``: each case's
    noise-free values and ``n`` noisy readings, reading ``i`` with its own generator
    ``numpy.random.default_rng(first_seed + i)``, from the noise-free sighting."""
    from hero_sim.senses import procedures, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    out: dict = {}
    worlds: dict = {}
    for slug, yaw, name, d, t in cases:
        if (slug, yaw) not in worlds:
            world = World(get_object(slug))
            world.place_object(0.0, 0.0, yaw)
            worlds[slug, yaw] = (world, vision.observe(world, keep_images=False))
        world, sighting = worlds[slug, yaw]
        clean = procedures.run_procedure(world, name, d, t, sighting=sighting, noise=False)
        feats = {k: {"clean": v, "noisy": []} for k, v in clean.values.items()}
        for seed in range(first_seed, first_seed + n):
            rng = np.random.default_rng(seed)
            r = procedures.run_procedure(world, name, d, t, sighting=sighting, rng=rng)
            for k, v in r.values.items():
                feats[k]["noisy"].append(v)
        out[f"{slug}@{yaw:g} {name}@{d}in,{t}deg"] = feats
    return out
