"""Benchmark: what Rerun recording costs per event and per object, and on real runs.

Feeds a synthetic event stream of a real run's size (default 20 objects x 10 procedures x
80 pings x 30 rays, plus body frames of 12 bodies for every ping, move step and grasp
step) to :class:`~hero_sim.recording.writer.RerunRecorder` and prints events/s, the
recording time per object and per ping, and the file size. The events are built before
timing, so only the recorder is measured. Compare the time per object with a real run's
wall time per object (``--real-seconds-per-object``) to get the overhead; the goal is at
most 30 %.

With ``--scenario NAME`` it times the first run of a real robot scenario instead (the
physics is prepared once, outside the timing), three ways: without observer, with an
observer that drops every event (what making the events costs the runner), and recorded
to an .rrd (everything recording costs, but the one-time ``import rerun`` of a process,
printed apart).

    python tools/bench_recording.py
    python tools/bench_recording.py --objects 5 --real-seconds-per-object 2.5
    python tools/bench_recording.py --scenario quickstart
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

# Runnable from a checkout without `pip install -e .`.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hero_sim import events as ev
from hero_sim.recording.writer import RerunRecorder
from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.robot import execute_run, prepare_knowledge
from hero_sim.task.runner import plan_runs, run_one
from tests.synthetic_events import SyntheticRunSize, synthetic_events


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=20)
    parser.add_argument("--procedures", type=int, default=10)
    parser.add_argument("--pings", type=int, default=80)
    parser.add_argument("--rays", type=int, default=30)
    parser.add_argument("--repeat", type=int, default=3, help="best of N recordings")
    parser.add_argument(
        "--real-seconds-per-object",
        type=float,
        default=None,
        help="a real run's wall time per object, to print the overhead",
    )
    parser.add_argument(
        "--scenario", default=None, help="time the first run of this robot scenario instead"
    )
    args = parser.parse_args()
    if args.scenario:
        bench_real_run(args.scenario, args.repeat)
        return

    size = SyntheticRunSize(
        objects=args.objects, procedures=args.procedures, pings=args.pings, rays=args.rays
    )
    events = list(synthetic_events(size))
    counts: dict[str, int] = {}
    for e in events:
        counts[type(e).__name__] = counts.get(type(e).__name__, 0) + 1
    n_pings = counts.get("PingRecord", 0)

    best = float("inf")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.rrd"
        for _ in range(args.repeat):
            start = time.perf_counter()
            recorder = RerunRecorder(path, "bench", 0)
            for e in events:
                recorder(e)
            recorder.close()  # RunFinished closed it already; this is a no-op then
            best = min(best, time.perf_counter() - start)
        size_mb = path.stat().st_size / 1e6

    per_object = best / args.objects
    print(f"events: {len(events)} ({', '.join(f'{k} {v}' for k, v in sorted(counts.items()))})")
    print(f"recording time: {best:.3f} s (best of {args.repeat})")
    print(f"events/s: {len(events) / best:,.0f}")
    print(f"per object: {per_object * 1e3:.1f} ms")
    if n_pings:
        print(f"per ping (all recording time / pings): {best / n_pings * 1e6:.1f} us")
    print(f"file: {size_mb:.1f} MB ({size_mb / args.objects:.2f} MB per object)")
    if args.real_seconds_per_object:
        print(
            f"overhead on a run of {args.real_seconds_per_object:.2f} s per object: "
            f"{per_object / args.real_seconds_per_object * 100:.1f} % (goal <= 30 %)"
        )
    assert isinstance(events[-1], ev.RunFinished)


def bench_real_run(name: str, repeat: int) -> None:
    scenario = load_scenario(name)
    knowledge = prepare_knowledge(scenario)
    spec = plan_runs(scenario.task(), scenario.learners[:1], scenario.seed, knowledge)[0]
    spec = replace(spec, with_trace=False)
    import_s = float(
        subprocess.run(
            [
                sys.executable,
                "-c",
                "import time; t = time.perf_counter(); import rerun; "
                "print(time.perf_counter() - t)",
            ],
            capture_output=True,
            text=True,
        ).stdout
    )

    with tempfile.TemporaryDirectory() as tmp:
        modes = {
            "no observer": lambda: run_one(spec),
            "events only (dropped)": lambda: run_one(spec, observer=lambda e: None),
            "recorded": lambda: execute_run(replace(spec, record_path=str(Path(tmp) / "run.rrd"))),
        }
        modes["recorded"]()  # pays `import rerun` and warms caches before timing
        best = {m: float("inf") for m in modes}
        objects = 0
        for _ in range(repeat):
            for mode, run in modes.items():
                start = time.perf_counter()
                out = run()
                best[mode] = min(best[mode], time.perf_counter() - start)
                objects = out["objects"]
        size_mb = (Path(tmp) / "run.rrd").stat().st_size / 1e6
    base = best["no observer"]
    print(f"{name}: first run ({spec.learner}), {objects} objects, best of {repeat}")
    for mode, seconds in best.items():
        print(
            f"  {mode:<22} {seconds:7.3f} s  ({seconds / objects * 1e3:6.1f} ms per object, "
            f"{(seconds / base - 1) * 100:+6.1f} % vs no observer)"
        )
    print(f"  import rerun (once per process): {import_s:.2f} s")
    print(f"  recording file: {size_mb:.2f} MB")


if __name__ == "__main__":
    main()
