"""``cshero sense OBJECT``: measure every feature of an object at sensing positions.

Places the object at the origin (turned by ``--yaw`` degrees), looks at it with the
overhead camera, and runs every Table 4 procedure that applies at each position
(default: all 12), printing what vision saw and one line per feature and, with
``--json``, writing ``{"object", "yaw", "vision", "features", "costs"}`` where ``costs``
maps each feature to its procedure's duration in seconds (a procedure's features share
one cost; moving is not included) and ``vision`` is
:func:`hero_sim.senses.survey.vision_summary`.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from cslearn.errors import UnknownNameError
from hero_sim.errors import ScenarioError
from hero_sim.results import write_json
from hero_sim.scenarios.base import Table, read_toml
from hero_sim.scenarios.robot import placement_yaw
from hero_sim.senses.procedures import POSITIONS, position_label
from hero_sim.senses.survey import sense
from hero_sim.world.catalog import objects_of

from .outputs import check_writable, human_stream


def parse_positions(texts: list[str] | None) -> list[tuple[int, int]]:
    """``["6,90", "24,0"]`` -> ``[(6, 90), (24, 0)]``; None -> all 12 positions.

    Raises:
        UnknownNameError: a position that is not one of the 12 sensing positions.
    """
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
            raise UnknownNameError(
                "sensing position",
                text,
                [k.replace("in,", ",").replace("deg", "") for k in valid],
                where="--position",
            )
        out.append(valid[key])
    return out


def _scenario_settings(path: str | None, seed: int) -> tuple[bool, tuple, float]:
    """A scenario file's ``noise`` flag (default on), user objects and the yaw to sense at.

    ``placement_yaw`` is read as ``cshero run`` reads it; a list senses at its first yaw
    (the nominal placement), ``"random"`` at a yaw drawn uniformly from ``--seed``.
    """
    if path is None:
        return True, (), 0.0
    data = read_toml(path)
    noise = data.get("noise", True)
    if not isinstance(noise, bool):
        raise ScenarioError(path, "noise", "must be true or false")
    yaw = placement_yaw(Table(data, path))
    if yaw == "random":
        yaw = float(np.random.default_rng([seed, 8]).uniform(0.0, 360.0))
    elif isinstance(yaw, tuple):
        yaw = yaw[0]
    return noise, objects_of(data, path), float(yaw)


def main(args: argparse.Namespace) -> int:
    if args.seed < 0:
        raise UnknownNameError("seed", str(args.seed), ["an integer >= 0"], where="--seed")
    check_writable(args.json, "--json")
    if args.yaw is not None and not math.isfinite(args.yaw):
        raise UnknownNameError("yaw", str(args.yaw), ["a finite number of degrees"], where="--yaw")
    positions = parse_positions(args.position)
    noise, user_objects, scenario_yaw = _scenario_settings(args.scenario, args.seed)
    doc = sense(
        args.object,
        positions,
        noise=noise and not args.no_noise,
        seed=args.seed,
        user_objects=user_objects,
        yaw_deg=scenario_yaw if args.yaw is None else args.yaw,
    )
    out = human_stream(args.json)
    v = doc["vision"]
    shape = "round" if v["round"] else "x".join(f"{e:.2f}" for e in v["extent_in"]) + " in"
    print(
        f"vision: {shape}, 0 deg axis at {v['axis_deg']:.1f} deg (object yaw {doc['yaw']:g}), "
        f"symmetric under {', '.join(f'{g}' for g in v['symmetries'])} deg",
        file=out,
    )
    width = max(len(k) for k in doc["features"])
    for name, value in doc["features"].items():
        if value is None:  # the robot cannot take the poses this needs here
            shown = "n/a"
        else:
            shown = ("yes" if value else "no") if isinstance(value, bool) else f"{value:8.2f}"
        print(f"{name:<{width}}  {shown:>8}   {doc['costs'][name]:5.0f} s", file=out)
    p = doc["poses"]
    print(
        f"sonar poses: {p['checked']} checked, {p['refused']} refused, {p['colliding']} "
        f"colliding (max penetration {p['max_penetration_mm']:g} mm)",
        file=out,
    )
    if args.json:
        write_json(doc, args.json)
    return 0
