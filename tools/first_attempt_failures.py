"""Why test objects were not grasped at the first attempt: a breakdown of a robot result.

    python tools/first_attempt_failures.py RESULT.json [--learner NAME]

RESULT.json is what ``cshero run SCENARIO --json RESULT.json`` writes for a robot
scenario with a test phase (``expanded``). Every first-attempt failure of the first test
pass is put in one of these kinds, from the robot's own record of the object:

* ``procedure``: the predicted grasp procedure (or No-Grab) is not the one that finally
  worked (``correct``): the tree did not generalise to this object;
* ``approach``: the right procedure from another approach orientation: with a silhouette
  that is symmetric end to end, vision cannot tell a 0 deg approach from a 180 deg one;
* ``execution``: the class that finally worked was the one predicted (the attempt failed
  by execution error, then succeeded on a later try).

It prints the kinds, the first failed grasp's cause, and the first-attempt rate per test
object over the runs. Not a benchmark: it reads a result, it runs nothing.
"""

from __future__ import annotations

import argparse
import collections
import json
import sys

from hero_sim.task.classes import NO_GRAB, parse_grasp_label


def procedure_of(label: str | None) -> str:
    return parse_grasp_label(label)[0] if label else "none"


def kind_of(obj: dict) -> str:
    predicted, correct = obj.get("predicted"), obj.get("correct")
    if procedure_of(predicted) != procedure_of(correct):
        return "procedure"
    if predicted != correct and parse_grasp_label(predicted)[1] is not None:
        return "approach"  # "*" would have let the robot pick any approach
    return "execution"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("result", help="a robot result document (cshero run ... --json PATH)")
    ap.add_argument("--learner", help="one learner of the result (default: every one)")
    args = ap.parse_args()
    try:
        with open(args.result) as f:
            doc = json.load(f)
        learners = doc["learners"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        where = f"first_attempt_failures: {args.result}"
        print(f"{where}: not a readable robot result ({e})", file=sys.stderr)
        return 2
    names = [args.learner] if args.learner else list(learners)
    for name in names:
        test = learners.get(name, {}).get("test")
        if not test:
            print(f"{name}: no test phase in this result", file=sys.stderr)
            continue
        objects = test["objects"]
        runs = len(test["per_run"])
        kinds: collections.Counter = collections.Counter()
        causes: collections.Counter = collections.Counter()
        per_object: dict[str, list[int]] = collections.defaultdict(lambda: [0, 0])
        for obj in objects:
            tally = per_object[obj["object"]]
            tally[1] += 1
            if obj["first_attempt_success"]:
                tally[0] += 1
                continue
            kind = kind_of(obj)
            kinds[kind] += 1
            grasps = obj.get("grasps") or []
            if procedure_of(obj.get("predicted")) == NO_GRAB:
                cause = "No-Grab predicted (a grasp picked it up)"
            else:
                cause = grasps[0]["cause"] if grasps else "no grasp executed"
            causes[(kind, cause or "?")] += 1
        failures = sum(kinds.values())
        firsts = [int(v) for v in test["per_run"]]
        print(
            f"{name}: {runs} runs, first attempt {sum(firsts) / max(runs, 1):.2f} of "
            f"{len(objects) // max(runs, 1)} (per run: {', '.join(map(str, firsts))}); "
            f"{failures} first-attempt failures"
        )
        for kind in ("procedure", "approach", "execution"):
            print(f"  {kind:<10} {kinds[kind]:>3}")
            for (k, cause), n in causes.most_common():
                if k == kind:
                    print(f"      first grasp {cause}: {n}")
        print("  first-attempt successes per test object:")
        for slug, (ok, n) in per_object.items():
            print(f"    {slug:<32} {ok}/{n}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
