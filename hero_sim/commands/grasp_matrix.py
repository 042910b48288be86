"""``cshero grasp-matrix [--objects SLUG,...|train|test|all] [--scenario PATH] [--json PATH]``.

Runs every grasp procedure on each object from each approach orientation, in physics,
and prints which succeeded beside the grasps Table 7 of the paper lists. Table 7 is shown
for comparison only: nothing here decides an outcome from it.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
import time

from cslearn.errors import UnknownNameError

#: Table 7 of the paper: the grasps it lists per object (the 9x4x5 box's two extra
#: facings of Table 8 take the procedure of their mirror facing). Comparison data only.
TABLE7: dict[str, tuple[str, ...]] = {
    "coffee-cup-8oz": ("Front-Wrap",),
    "soda-can-upright": ("Front-Wrap",),
    "soda-can-lying": ("Top-Vert-Grip", "Top-Hor-Grip"),
    "tumbler-16oz-upright": ("Top-Pinch",),
    "tumbler-16oz-lying": ("Front-Pinch",),
    "tumbler-32oz-upright": ("Top-Pinch",),
    "tumbler-32oz-lying": ("Front-Pinch",),
    "tennis-can-upright": ("Front-Wrap",),
    "tennis-can-lying": ("Top-Vert-Grip", "Top-Hor-Grip"),
    "open-box-upright-side": ("Front-Pinch",),
    "open-box-lying-up": ("Top-Pinch",),
    "open-box-lying-side": ("Front-Pinch",),
    "open-box-lying-down": ("No-Grab",),
    "closed-box-11x9x12": ("No-Grab",),
    "open-box-upright-side-180": ("Front-Pinch",),
    "open-box-lying-side-180": ("Front-Pinch",),
    "closed-box-2x2x2": ("Front-Wrap",),
    "soda-bottle-upright": ("Front-Wrap",),
    "soda-bottle-lying": ("Top-Vert-Grip", "Top-Hor-Grip"),
    "tumbler-20oz-upright": ("Top-Pinch",),
    "tumbler-20oz-lying": ("Front-Pinch",),
    "tumbler-20oz-upside-down": ("Top-Vert-Grip",),
    "magazine-box-upright-side": ("Front-Pinch",),
    "magazine-box-upright-up": ("Top-Pinch",),
    "magazine-box-lying-side": ("Front-Pinch",),
    "magazine-box-upside-down-side": ("Front-Pinch",),
    "closed-box-10x10x10": ("No-Grab",),
}

SHORT = {"Front-Pinch": "FP", "Front-Wrap": "FW", "Top-Pinch": "TP", "Top-Vert-Grip": "TV",
         "Top-Hor-Grip": "TH", "No-Grab": "NG"}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--objects", default="all", metavar="SLUG,...|train|test|all",
                        help="objects to run: comma-separated slugs or a set name (default all 27)")
    parser.add_argument("--scenario", metavar="PATH",
                        help="scenario file whose [[objects]] may be named in --objects")
    parser.add_argument("--json", metavar="PATH", help="write the matrix as JSON to PATH ('-': stdout)")


def select_objects(text: str, user_objects=()) -> list[str]:
    """Slugs named by ``--objects``; unknown names raise :class:`UnknownNameError`."""
    from hero_sim.world.catalog import TABLE8_EXTRA, TEST, TRAINING, get_object

    sets = {"train": list(TRAINING), "test": list(TEST),
            "all": list(TRAINING) + list(TABLE8_EXTRA) + list(TEST)}
    if text in sets:
        return sets[text]
    slugs = [s.strip() for s in text.split(",") if s.strip()]
    if not slugs:
        raise UnknownNameError("object set", text, list(sets), where="--objects")
    for slug in slugs:
        get_object(slug, user_objects)  # raises with the valid slugs
    return slugs


def object_row(referee, slug: str) -> dict:
    """One object's entry of the JSON document, from grasps run in physics."""
    from hero_sim.hands.grasping import GRASPS, NO_GRAB

    outcomes = referee.outcomes(slug)
    by_orientation = {f"{theta:g}": [p for p in GRASPS if res[p].success]
                      for theta, res in outcomes.items()}
    succeeded = [p for p in GRASPS if any(p in v for v in by_orientation.values())]
    failures = {}
    for p in GRASPS:
        if p not in succeeded:
            causes = collections.Counter(res[p].cause for res in outcomes.values())
            failures[p] = causes.most_common(1)[0][0]
    if not succeeded:
        succeeded = [NO_GRAB]  # verified: nothing picks it up
    penetration = max(o.max_penetration for res in outcomes.values() for o in res.values())
    warnings = sorted({w for res in outcomes.values() for o in res.values() for w in o.warnings})
    return {
        "expected": list(TABLE7.get(slug, ())),
        "succeeded": succeeded,
        "by_orientation": by_orientation,
        "failures": failures,
        "max_penetration_mm": round(penetration * 1000.0, 2),
        "warnings": warnings,
    }


def agrees(row: dict) -> bool:
    """Whether every grasp Table 7 lists for the object succeeded in physics."""
    return bool(row["expected"]) and set(row["expected"]) <= set(row["succeeded"])


def format_matrix(rows: dict[str, dict]) -> str:
    """The matrix as text: per object Table 7's grasps, physics' grasps, per orientation."""
    lines = [f"{'object':30s} {'Table 7':28s} {'physics':34s} {'0/90/180/270 deg':28s} ok"]
    for slug, row in rows.items():
        orient = " ".join("+".join(SHORT[p] for p in v) or "-"
                          for v in row["by_orientation"].values())
        mark = "yes" if agrees(row) else ("n/a" if not row["expected"] else "NO")
        lines.append(f"{slug:30s} {', '.join(row['expected']) or '?':28s} "
                     f"{', '.join(row['succeeded']):34s} {orient:28s} {mark}")
    return "\n".join(lines)


def main(args: argparse.Namespace) -> int:
    from hero_sim.experiments.scenario import read_toml
    from hero_sim.world.catalog import objects_of
    from hero_sim.hands.referee import Referee

    user_objects = objects_of(read_toml(args.scenario), args.scenario) if args.scenario else ()
    slugs = select_objects(args.objects, user_objects)
    referee = Referee(user_objects=user_objects)
    rows = {}
    start = time.perf_counter()
    for i, slug in enumerate(slugs, 1):
        rows[slug] = object_row(referee, slug)
        print(f"[{i}/{len(slugs)}] {slug}: {', '.join(rows[slug]['succeeded'])} "
              f"({time.perf_counter() - start:.1f} s)", file=sys.stderr)
    listed = [r for r in rows.values() if r["expected"]]
    agreement = sum(agrees(r) for r in listed) / len(listed) if listed else 0.0
    doc = {"objects": rows, "agreement": agreement}
    text = format_matrix(rows)
    deepest = max((r["max_penetration_mm"] for r in rows.values()), default=0.0)
    warned = sorted({w for r in rows.values() for w in r["warnings"]})
    summary = (f"agreement with Table 7: {agreement:.3f} ({sum(agrees(r) for r in listed)}/"
               f"{len(listed)} objects); {referee.simulated} grasps simulated in "
               f"{time.perf_counter() - start:.1f} s; deepest contact {deepest:.2f} mm; "
               f"MuJoCo warnings: {', '.join(warned) or 'none'}")
    out = sys.stderr if args.json == "-" else sys.stdout
    print(text, file=out)
    print(summary, file=out)
    if args.json == "-":
        json.dump(doc, sys.stdout, indent=2)
        print()
    elif args.json:
        with open(args.json, "w") as fh:
            json.dump(doc, fh, indent=2)
    return 0
