"""``cshero sense OBJECT``: measure every feature of an object at sensing positions.

Places the object at the origin, looks at it with the overhead camera, and runs every
Table 4 procedure that applies at each position (default: all 12), printing one line per
feature and, with ``--json``, writing ``{"object", "features", "costs"}`` where
``costs`` maps each feature to its procedure's duration in seconds (a procedure's
features share one cost; moving is not included).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from cslearn.errors import ScenarioError, UnknownNameError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("object", metavar="OBJECT", help="catalog slug, or an [[objects]] name with --scenario")
    parser.add_argument("--position", action="append", metavar="D,THETA", default=None,
                        help="sensing position: distance in inches (6, 16, 24) and orientation in degrees "
                             "(0, 90, 180, 270); repeatable (default: all 12)")
    parser.add_argument("--no-noise", action="store_true", help="ideal sonar and arm (no noise)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the sonar noise (default 0)")
    parser.add_argument("--scenario", metavar="PATH", help="scenario file whose [[objects]] define OBJECT")
    parser.add_argument("--json", metavar="PATH", help="also write the result as JSON here")


def parse_positions(texts: list[str] | None) -> list[tuple[int, int]]:
    """``["6,90", "24,0"]`` -> ``[(6, 90), (24, 0)]``; None -> all 12 positions.

    Raises:
        UnknownNameError: a position that is not one of the 12 sensing positions.
    """
    from hero_sim.senses.procedures import POSITIONS, position_label

    if not texts:
        return list(POSITIONS)
    valid = {position_label(d, t): (d, t) for d, t in POSITIONS}
    out = []
    for text in texts:
        try:
            d, t = (float(x) for x in text.replace(" ", "").split(","))
            key = position_label(d, t)
        except ValueError:
            key = text
        if key not in valid:
            raise UnknownNameError("sensing position", text, [k.replace("in,", ",").replace("deg", "")
                                                              for k in valid], where="--position")
        out.append(valid[key])
    return out


def _scenario_settings(path: str | None) -> tuple[bool, tuple]:
    """A scenario file's ``noise`` flag (default on) and its user objects."""
    if path is None:
        return True, ()
    from hero_sim.experiments.scenario import read_toml
    from hero_sim.world.catalog import objects_of

    data = read_toml(path)
    noise = data.get("noise", True)
    if not isinstance(noise, bool):
        raise ScenarioError(path, "noise", "must be true or false")
    return noise, objects_of(data, path)


def sense(slug: str, positions, *, noise: bool, seed: int, user_objects=()) -> dict:
    """Measure ``slug`` at ``positions``; the JSON document of the command."""
    import numpy as np

    from hero_sim.senses import procedures, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    obj = get_object(slug, user_objects)
    world = World(obj)
    sighting = vision.observe(world, keep_images=False)
    rng = np.random.default_rng(seed)
    features, costs = {}, {}
    for d, t in positions:
        for proc in procedures.PROCEDURES.values():
            if proc.min_in <= d <= proc.max_in:
                r = procedures.run_procedure(world, proc.name, d, t, sighting=sighting, rng=rng, noise=noise)
                features.update(r.values)
                costs.update({k: r.seconds for k in r.values})
    return {"object": obj.slug, "features": features, "costs": costs}


def main(args: argparse.Namespace) -> int:
    positions = parse_positions(args.position)
    noise, user_objects = _scenario_settings(args.scenario)
    doc = sense(args.object, positions, noise=noise and not args.no_noise, seed=args.seed,
                user_objects=user_objects)
    width = max(len(k) for k in doc["features"])
    for name, value in doc["features"].items():
        shown = ("yes" if value else "no") if isinstance(value, bool) else f"{value:8.2f}"
        print(f"{name:<{width}}  {shown:>8}   {doc['costs'][name]:5.0f} s")
    if args.json:
        Path(args.json).write_text(json.dumps(doc, indent=2) + "\n")
    return 0
