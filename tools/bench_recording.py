"""Benchmark: what Rerun recording costs per event and per object.

Feeds a synthetic event stream of a real run's size (default 20 objects x 10 procedures x
80 pings x 30 rays, plus body frames of 12 bodies for every ping, move step and grasp
step) to :class:`~hero_sim.experiments.recording.RerunRecorder` and prints events/s, the
recording time per object and per ping, and the file size. The events are built before
timing, so only the recorder is measured. Compare the time per object with a real run's
wall time per object (``--real-seconds-per-object``) to get the overhead; the goal is at
most 30 %.

    python tools/bench_recording.py
    python tools/bench_recording.py --objects 5 --real-seconds-per-object 2.5
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

# Runnable from a checkout without `pip install -e .`.
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hero_sim.experiments import events as ev
from hero_sim.experiments.recording import RerunRecorder
from hero_sim.experiments.synthetic_run import SyntheticRunSize, synthetic_events


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--objects", type=int, default=20)
    parser.add_argument("--procedures", type=int, default=10)
    parser.add_argument("--pings", type=int, default=80)
    parser.add_argument("--rays", type=int, default=30)
    parser.add_argument("--repeat", type=int, default=3, help="best of N recordings")
    parser.add_argument("--real-seconds-per-object", type=float, default=None,
                        help="a real run's wall time per object, to print the overhead")
    args = parser.parse_args()

    size = SyntheticRunSize(objects=args.objects, procedures=args.procedures,
                            pings=args.pings, rays=args.rays)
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
        print(f"overhead on a run of {args.real_seconds_per_object:.2f} s per object: "
              f"{per_object / args.real_seconds_per_object * 100:.1f} % (goal <= 30 %)")
    assert isinstance(events[-1], ev.RunFinished)


if __name__ == "__main__":
    main()
