"""The grasp matrix: every Table 5 grasp from every approach on objects, run in physics by
the referee, beside Table 7 of the paper (an explicit comparison; nothing decides from it).

:func:`object_row` runs each grasp once at the nominal placement without noise;
:func:`object_trials` runs perturbed trials (placement, base and arm noise) and reports
success rates.
"""

from __future__ import annotations

import collections
import zlib

import numpy as np

from hero_sim.grasping.noise import draw_error, perturbed_placement
from hero_sim.grasping.table5 import APPROACHES, GRASPS, NO_GRAB

from .paper import paper_table

#: A grasp "works" on an object when its best approach succeeds in this fraction of trials.
RATE_OK = 0.9
#: On a No-Grab object no grasp may succeed in more than this fraction of trials.
NO_GRAB_MAX = 0.0

SHORT = {
    "Front-Pinch": "FP",
    "Front-Wrap": "FW",
    "Top-Pinch": "TP",
    "Top-Vert-Grip": "TV",
    "Top-Hor-Grip": "TH",
    "No-Grab": "NG",
}


def object_row(referee, slug: str) -> dict:
    """One object's entry of the JSON document, from grasps run in physics."""
    outcomes = referee.outcomes(slug)
    by_orientation = {
        f"{theta:g}": [p for p in GRASPS if res[p].success] for theta, res in outcomes.items()
    }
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
        "expected": list(paper_table("table7")["grasps"].get(slug, ())),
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
        orient = " ".join(
            "+".join(SHORT[p] for p in v) or "-" for v in row["by_orientation"].values()
        )
        mark = "yes" if agrees(row) else ("n/a" if not row["expected"] else "NO")
        lines.append(
            f"{slug:30s} {', '.join(row['expected']) or '?':28s} "
            f"{', '.join(row['succeeded']):34s} {orient:28s} {mark}"
        )
    return "\n".join(lines)


def _seed_for(seed: int, slug: str) -> list[int]:
    """A generator seed per object, so results do not depend on the order or the workers."""
    return [int(seed), zlib.crc32(slug.encode("utf-8"))]


def object_trials(referee, slug: str, trials: int, noise, seed: int = 0) -> dict:
    """One object's perturbed trials: ``trials`` presentations, each grasp from each approach.

    Each trial places the object at a perturbed placement (seen afresh by overhead
    vision) and runs every procedure from every approach on it, each attempt with its
    own drawn base and arm error; every attempt is simulated live from that state.
    Draws come from one generator per object (``seed`` and the slug).

    Returns:
        The row: ``rates[procedure][orientation]`` (fraction of trials that succeeded),
        ``attempts`` (one record per attempt), ``best`` (best approach's rate per
        procedure), ``succeeded`` (procedures whose best rate is at least
        :data:`RATE_OK`, else ``["No-Grab"]``), ``expected`` (Table 7), the deepest
        contact, warnings, and the attempts where the robot's touch sensors disagreed
        with the referee.
    """
    rng = np.random.default_rng(_seed_for(seed, slug))
    wins = {p: {f"{t:g}": 0 for t in APPROACHES} for p in GRASPS}
    attempts = []
    deepest = 0.0
    warnings: set[str] = set()
    for trial in range(trials):
        placement = perturbed_placement(referee.placement, noise, rng)
        for p in GRASPS:
            for theta in APPROACHES:
                error = draw_error(noise, rng)
                o = referee.attempt(slug, p, theta, placement=placement, error=error)
                wins[p][f"{theta:g}"] += bool(o.success)
                deepest = max(deepest, o.max_penetration)
                warnings.update(o.warnings)
                attempts.append(attempt_record(o, theta, trial, placement))
    rates = {p: {k: v / trials for k, v in by.items()} for p, by in wins.items()}
    best = {p: max(by.values()) for p, by in rates.items()}
    succeeded = [p for p in GRASPS if best[p] >= RATE_OK] or [NO_GRAB]
    disagree = [a for a in attempts if a["success"] != a["perceived"]]
    return {
        "expected": list(paper_table("table7")["grasps"].get(slug, ())),
        "succeeded": succeeded,
        "by_orientation": {
            f"{t:g}": [p for p in GRASPS if rates[p][f"{t:g}"] >= RATE_OK] for t in APPROACHES
        },
        "rates": rates,
        "best": best,
        "attempts": attempts,
        "sensor_disagreements": disagree,
        "max_penetration_mm": round(deepest * 1000.0, 2),
        "warnings": sorted(warnings),
    }


def attempt_record(o, theta, trial: int, placement) -> dict:
    """One attempt of the grasp matrix as JSON."""
    return {
        "procedure": o.procedure,
        "orientation": float(theta),
        "trial": trial,
        "success": bool(o.success),
        "cause": o.cause,
        "rise_in": round(o.lift_height / 0.0254, 3),
        "held_s": round(o.held_time, 3),
        "drift_mm": round(o.drift_mm, 2),
        "drift_deg": round(o.drift_deg, 2),
        "pads_touch": list(o.touches),
        "pad_force_n": round(o.pad_force_n, 2),
        "pad_forces_n": [round(f, 2) for f in o.pad_forces_n],
        "pushed_mm": round(o.pushed_mm, 2),
        "perceived": bool(o.perceived),
        "centre_error_mm": None if o.centre_error_mm is None else round(o.centre_error_mm, 2),
        "wall_load_n": round(o.wall_load_n, 2),
        "placement": [round(float(v), 5) for v in placement],
    }


def meets_targets(row: dict) -> bool | None:
    """Whether a trials row meets the grasp targets: every Table 7 grasp at least
    :data:`RATE_OK` from its best approach; No-Grab objects no grasp above
    :data:`NO_GRAB_MAX` (None for objects Table 7 does not list)."""
    expected = row["expected"]
    if not expected:
        return None
    if NO_GRAB in expected:
        return max(row["best"].values()) <= NO_GRAB_MAX
    return all(row["best"][p] >= RATE_OK for p in expected if p != NO_GRAB)


def format_rates(rows: dict[str, dict]) -> str:
    """The perturbed matrix as text: best-approach success rate per procedure."""
    head = " ".join(f"{SHORT[p]:>4s}" for p in GRASPS)
    lines = [f"{'object':30s} {'Table 7':28s} {head}  target"]
    for slug, row in rows.items():
        ok = meets_targets(row)
        mark = "n/a" if ok is None else ("yes" if ok else "NO")
        rates = " ".join(f"{row['best'][p]:4.1f}" for p in GRASPS)
        lines.append(f"{slug:30s} {', '.join(row['expected']) or '?':28s} {rates}  {mark}")
    return "\n".join(lines)
