"""``cshero grasp-matrix [--objects SLUG,...|train|test|all] [--scenario PATH] [--json PATH]
[--trials N] [--seed S] [--workers W]``.

Runs every grasp procedure on each object from each approach orientation, in physics,
and prints which succeeded beside the grasps Table 7 of the paper lists. Table 7 is shown
for comparison only: nothing here decides an outcome from it.

With ``--trials N`` every (object, procedure, approach) runs N perturbed trials: the
object lies at a perturbed placement (0.5 in, 5 deg), the base arrives with localisation
error (0.25 in, 1 deg) and the arm tracks with joint noise
(:class:`hero_sim.grasping.noise.GraspNoise` defaults). The JSON then adds, per object,
``rates[procedure][orientation]`` and ``attempts`` (one record per trial), and the
robot's touch-sensor verdicts that disagree with the referee's.
"""

from __future__ import annotations

import argparse
import multiprocessing
import sys
import time

from cslearn.errors import UnknownNameError
from hero_sim.errors import CSHeroError
from hero_sim.grasping.noise import GraspNoise
from hero_sim.grasping.referee import Referee
from hero_sim.reports.grasp_matrix import (
    agrees,
    format_matrix,
    format_rates,
    meets_targets,
    object_row,
    object_trials,
)
from hero_sim.results import write_json
from hero_sim.scenarios.base import read_toml
from hero_sim.sweep.executors import quiet_worker, workers_start_quiet
from hero_sim.world.catalog import TABLE8_EXTRA, TEST, TRAINING, get_object, objects_of

from .outputs import check_writable, human_stream


def select_objects(text: str, user_objects=()) -> list[str]:
    """Slugs named by ``--objects``; unknown names raise :class:`UnknownNameError`."""
    sets = {
        "train": list(TRAINING),
        "test": list(TEST),
        "all": list(TRAINING) + list(TABLE8_EXTRA) + list(TEST),
    }
    if text in sets:
        return sets[text]
    slugs = [s.strip() for s in text.split(",") if s.strip()]
    if not slugs:
        raise UnknownNameError("object set", text, list(sets), where="--objects")
    for slug in slugs:
        get_object(slug, user_objects)  # raises with the valid slugs
    return slugs


_WORKER: dict = {}


def _row(job):
    """One object's row (in a worker process, or in this one)."""
    slug, user_objects, trials, seed = job
    referee = _WORKER.get("referee")
    if referee is None or referee.user_objects != tuple(user_objects):
        referee = _WORKER["referee"] = Referee(user_objects=user_objects)
    before = referee.simulated
    if trials > 0:
        row = object_trials(referee, slug, trials, GraspNoise(), seed)
    else:
        row = object_row(referee, slug)
    return slug, row, referee.simulated - before


def _rows(jobs: list, workers: int, start: float) -> tuple[dict, int]:
    """Every object's row, in this process or a pool of ``workers``; the grasps simulated.

    An interruption or an error stops the pool's workers at once (their objects are
    lost: the matrix keeps nothing of an unfinished run)."""
    rows: dict = {}
    simulated = 0
    pool = None
    if workers > 1:
        with workers_start_quiet():
            pool = multiprocessing.get_context("spawn").Pool(workers, initializer=quiet_worker)
    finished = False
    try:
        results = pool.imap(_row, jobs) if pool else map(_row, jobs)
        for i, (slug, row, n) in enumerate(results, 1):
            rows[slug] = row
            simulated += n
            print(
                f"[{i}/{len(jobs)}] {slug}: {', '.join(row['succeeded'])} "
                f"({time.perf_counter() - start:.1f} s)",
                file=sys.stderr,
            )
        finished = True
    finally:
        if pool:
            if finished:
                pool.close()
            else:
                pool.terminate()
            pool.join()
    return rows, simulated


def main(args: argparse.Namespace) -> int:
    check_writable(args.json, "--json")
    if args.trials < 0 or args.workers < 1:
        raise CSHeroError(
            f"--trials must be >= 0 and --workers >= 1 (got {args.trials} and {args.workers})"
        )
    user_objects = objects_of(read_toml(args.scenario), args.scenario) if args.scenario else ()
    slugs = select_objects(args.objects, user_objects)
    jobs = [(slug, user_objects, args.trials, args.seed) for slug in slugs]
    start = time.perf_counter()
    rows, simulated = _rows(jobs, args.workers, start)
    listed = [r for r in rows.values() if r["expected"]]
    agreement = sum(agrees(r) for r in listed) / len(listed) if listed else 0.0
    doc = {"objects": rows, "agreement": agreement}
    deepest = max((r["max_penetration_mm"] for r in rows.values()), default=0.0)
    warned = sorted({w for r in rows.values() for w in r["warnings"]})
    elapsed = time.perf_counter() - start
    if args.trials > 0:
        attempts = sum(len(r["attempts"]) for r in rows.values())
        disagreements = [
            {"object": slug, **a} for slug, r in rows.items() for a in r["sensor_disagreements"]
        ]
        met = {slug: meets_targets(r) for slug, r in rows.items()}
        doc.update(
            trials=args.trials,
            seed=args.seed,
            targets_met=met,
            sensor_agreement=1.0 - len(disagreements) / attempts if attempts else 1.0,
            sensor_disagreements=disagreements,
        )
        text = format_rates(rows)
        judged = [v for v in met.values() if v is not None]
        summary = (
            f"targets met on {sum(judged)}/{len(judged)} objects ({args.trials} trials); "
            f"touch sensors agree with the referee on {doc['sensor_agreement']:.3f} of "
            f"{attempts} attempts ({len(disagreements)} disagreements); "
            f"{simulated} grasps simulated in {elapsed:.1f} s; deepest contact "
            f"{deepest:.2f} mm; MuJoCo warnings: {', '.join(warned) or 'none'}"
        )
    else:
        text = format_matrix(rows)
        summary = (
            f"agreement with Table 7: {agreement:.3f} ({sum(agrees(r) for r in listed)}/"
            f"{len(listed)} objects); {simulated} grasps simulated in "
            f"{elapsed:.1f} s; deepest contact {deepest:.2f} mm; "
            f"MuJoCo warnings: {', '.join(warned) or 'none'}"
        )
    out = human_stream(args.json)
    print(text, file=out)
    print(summary, file=out)
    if args.json:
        write_json(doc, args.json)
    return 0
