"""Where a robot run's wall time goes, and what recording it costs.

Usage::

    python tools/bench_robot.py [SCENARIO] [--learner NAME] [--runs N]

Prepares the scenario's physics (vision, grasps, noise-free sensing) once, then runs the
first N runs of the learner serially and splits their wall time into:

* physics  -- grasp simulations (MuJoCo stepping inside the referee);
* raycast  -- sonar pings and overhead vision (mj_multiRay);
* learner  -- the learner's own work (selection, trees, updates), i.e. the run's wall
  time outside the probe;
* rest     -- the probe's bookkeeping: moving costs, stand poses, memo look-ups.

Then it runs the first run again with a Rerun recording and prints the overhead, for the
run phase alone and for the whole run as a user waits for it (the physics prepared up
front plus the run; target: at most 30 %). A recording re-simulates each distinct grasp
once to show its motion and casts the pings of every procedure it shows, so the run phase
alone, which otherwise reads noise-free values from the prepared records, grows much more.
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.robot import execute_run, prepare_knowledge
from hero_sim.task.runner import plan_runs


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="quickstart")
    ap.add_argument("--learner", default="cs-id3")
    ap.add_argument("--runs", type=int, default=1)
    args = ap.parse_args()
    sc = load_scenario(args.scenario)

    t0 = time.perf_counter()
    knowledge = prepare_knowledge(sc)
    prepare = time.perf_counter() - t0
    specs = plan_runs(sc.task(), [args.learner], sc.seed, knowledge)[: args.runs]
    totals = {"wall": 0.0, "physics": 0.0, "raycast": 0.0, "probe": 0.0}
    objects = 0
    for spec in specs:
        out = execute_run(spec)
        totals["wall"] += out["wall_seconds"]
        for k in ("physics", "raycast", "probe"):
            totals[k] += out["timing"][k]
        objects += out["objects"]
    wall = totals["wall"]
    learner = wall - totals["probe"]
    rest = totals["probe"] - totals["physics"] - totals["raycast"]
    print(
        f"{args.scenario}, {args.learner}: {len(specs)} run(s), {objects} objects; "
        f"physics prepared up front in {prepare:.2f} s"
    )
    print(f"{'part':<10}{'seconds':>10}{'share':>9}{'ms/object':>12}")
    for name, sec in (
        ("physics", totals["physics"]),
        ("raycast", totals["raycast"]),
        ("learner", learner),
        ("rest", rest),
        ("total", wall),
    ):
        print(
            f"{name:<10}{sec:>10.3f}{100 * sec / wall:>8.1f}%{1000 * sec / max(objects, 1):>12.2f}"
        )

    with tempfile.TemporaryDirectory() as tmp:
        spec = specs[0]
        plain = execute_run(spec)["wall_seconds"]
        recorded_spec = dataclasses.replace(spec, record_path=str(Path(tmp) / "bench.rrd"))
        recorded = execute_run(recorded_spec)["wall_seconds"]
        size = (Path(tmp) / "bench.rrd").stat().st_size
    print(
        f"recording, run phase only: {plain:.3f} s without, {recorded:.3f} s with "
        f"(+{100 * (recorded / plain - 1):.0f} %), file {size / 1e6:.1f} MB"
    )
    whole_plain, whole_rec = prepare + plain, prepare + recorded
    print(
        f"recording, whole run (physics prepared + run): {whole_plain:.2f} s without, "
        f"{whole_rec:.2f} s with (+{100 * (whole_rec / whole_plain - 1):.0f} %; target <= 30 %)"
    )


if __name__ == "__main__":
    main()
