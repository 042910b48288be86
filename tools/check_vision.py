"""Overhead vision against the placed object's true footprint, over every yaw: prints figures.

    python tools/check_vision.py [--step DEG] [--objects NAME ...] [--seed N] [--no-noise]

Each object -- slender, thin-walled and flat user objects defined here, plus a few catalog
ones -- is placed at yaws 0, step, ... 359 deg, each time at an offset of up to 4 in
drawn from ``--seed``, and seen by the ceiling camera (``vision.observe``) without noise
and with the camera's pixel noise (its stream also drawn from ``--seed``). The truth is
the placed mesh's footprint (``objects.placed_bounds``: its length and width along the
object frame, and its centre at the placement point). Vision's footprint is the
rectangle its support function spans along its 0 deg axis (``Sighting.extent_m``, and
its centre, ``Sighting.footprint_center``). The frame's axis may be the
footprint's length or width: the sides are compared sorted.

Prints, per object, the worst error of length, width and centre with noise off and the
share of noisy placements within the bounds (0.25 in for length and width, 5 mm for the
centre), then the totals. Asserts nothing; tests/hero_sim/senses/test_vision_whole.py
keeps a subset at random yaws.
"""

from __future__ import annotations

import argparse
import math
import time
import zlib

import numpy as np

#: The bounds a placement must meet.
SIDE_IN, CENTRE_MM = 0.25, 5.0
#: How far (in) from the world origin an object is placed.
OFFSET_IN = 4.0

#: User objects, as a scenario's [[objects]] tables; every one is unseen by the tuning.
USER_OBJECTS = [
    # slender
    {"name": "rod-8x1", "shape": "can", "diameter": 1.0, "height": 8.0, "placement": "lying"},
    {"name": "stick-box", "shape": "box", "size": [0.75, 0.6, 9.0], "placement": "lying"},
    {"name": "pen-bottle", "shape": "bottle", "diameter": 1.2, "height": 7.5, "placement": "lying"},
    # thin-walled
    {"name": "bucket-5", "shape": "cup", "top_diameter": 5, "bottom_diameter": 5, "height": 5},
    {"name": "jar-3", "shape": "cup", "top_diameter": 3.0, "bottom_diameter": 3.0, "height": 4.0},
    {
        "name": "tray-open-up",
        "shape": "open-box",
        "size": [3.0, 7.0, 9.0],
        "placement": "lying",
        "facing": "up",
        "wall": 0.06,
    },
    # flat
    {"name": "disc-5", "shape": "can", "diameter": 5.0, "height": 0.3},
    {"name": "plate-box", "shape": "box", "size": [6.0, 4.0, 0.3]},
    {"name": "dish", "shape": "cup", "top_diameter": 6.0, "bottom_diameter": 4.5, "height": 0.9},
]
CATALOG_OBJECTS = [
    "soda-can-lying",
    "tumbler-20oz-upright",
    "open-box-lying-up",
    "magazine-box-lying-side",
]


def user_objects():
    from hero_sim.world.catalog import object_from_table

    return [object_from_table(t, "tools/check_vision.py", t["name"]) for t in USER_OBJECTS]


def footprint_error(sighting, obj, x: float, y: float) -> tuple[float, float, float]:
    """(|length error| in, |width error| in, centre error mm) of one sighting of ``obj``
    placed at (x, y) (m), which ``rest_qpos`` makes its footprint's centre."""
    from hero_sim.world.objects import placed_bounds

    lo, hi = placed_bounds(obj)
    true = sorted([hi[0] - lo[0], hi[1] - lo[1]])
    seen = sorted(sighting.extent_m)
    centre = sighting.footprint_center() - (x, y)
    m = 0.0254
    return (
        abs(seen[1] - true[1]) / m,
        abs(seen[0] - true[0]) / m,
        float(np.hypot(*centre)) * 1000,
    )


def sweep(obj, yaws, seed: int):
    """Errors over the yaws, noise off and on: two (n, 3) arrays, and failures."""
    from hero_sim.errors import SimulationError
    from hero_sim.senses import vision
    from hero_sim.world.scene import World

    world = World(obj)
    rng = np.random.default_rng([seed, zlib.crc32(obj.slug.encode())])
    errs = {False: [], True: []}
    failed = 0
    for yaw in yaws:
        r, phi = OFFSET_IN * 0.0254 * math.sqrt(rng.uniform()), rng.uniform(0, 2 * math.pi)
        x, y = r * math.cos(phi), r * math.sin(phi)
        world.place_object(x, y, float(yaw))
        cam = np.random.default_rng(rng.integers(2**63))
        for noisy in (False, True):
            try:
                s = vision.observe(world, rng=cam if noisy else None, keep_images=False)
            except SimulationError:
                failed += 1
                errs[noisy].append((math.inf,) * 3)
                continue
            errs[noisy].append(footprint_error(s, obj, x, y))
    return np.array(errs[False]), np.array(errs[True]), failed


def within(e: np.ndarray) -> np.ndarray:
    return (e[:, 0] <= SIDE_IN) & (e[:, 1] <= SIDE_IN) & (e[:, 2] <= CENTRE_MM)


def main() -> None:
    from hero_sim.world.catalog import CATALOG

    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--step", type=float, default=1.0, help="yaw step (deg)")
    ap.add_argument("--objects", nargs="*", default=None, help="names (default: all)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    objs = user_objects() + [CATALOG[s] for s in CATALOG_OBJECTS]
    if args.objects:
        objs = [o for o in objs if o.slug in args.objects]
    yaws = np.arange(0.0, 360.0, args.step)
    print(
        f"{len(yaws)} yaws per object, offsets up to {OFFSET_IN:g} in; bounds: length and "
        f"width {SIDE_IN} in, centre {CENTRE_MM:g} mm"
    )
    print(f"{'object':24s} {'worst length':>12s} {'width':>7s} {'centre':>8s}   noisy within")
    t0 = time.perf_counter()
    all_clean, all_noisy = [], []
    for obj in objs:
        clean, noisy, failed = sweep(obj, yaws, args.seed)
        all_clean.append(clean)
        all_noisy.append(noisy)
        w = clean.max(0)
        ok = within(noisy).mean()
        print(
            f"{obj.slug:24s} {w[0]:9.3f} in {w[1]:7.3f} {w[2]:6.1f}mm   {100 * ok:5.1f} %"
            f"   clean within {100 * within(clean).mean():5.1f} %"
            + (f"  ({failed} sightings failed)" if failed else "")
        )
    clean, noisy = np.vstack(all_clean), np.vstack(all_noisy)
    w = clean.max(0)
    print(
        f"\nnoise off, worst of {len(clean)}: length {w[0]:.3f} in, width {w[1]:.3f} in, "
        f"centre {w[2]:.1f} mm; within bounds {100 * within(clean).mean():.1f} %"
    )
    print(
        f"with camera noise: {100 * within(noisy).mean():.1f} % of {len(noisy)} placements "
        f"within bounds (worst length {noisy[:, 0].max():.3f} in, width "
        f"{noisy[:, 1].max():.3f} in, centre {noisy[:, 2].max():.1f} mm)"
    )
    print(f"{time.perf_counter() - t0:.0f} s wall time")


if __name__ == "__main__":
    main()
