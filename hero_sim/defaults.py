"""Defaults and limits that both the command line and the library use, in a module that
imports nothing: ``cshero --help`` shows them before anything heavy is loaded."""

from __future__ import annotations

from pathlib import Path

#: The scenario ``cshero run`` runs when none is named.
DEFAULT_SCENARIO = "quickstart"
#: Where a robot run's document, stream and recordings go by default.
DEFAULT_RUNS_DIR = Path("runs")
#: How many runs of a sweep are recorded by default: one recording is ~1 MB per object
#: (tools/bench_recording.py), so recording only the first run keeps a 256-run sweep from
#: writing gigabytes.
DEFAULT_RECORD_FIRST = 1
#: Where the runs of a sweep can go (:mod:`hero_sim.sweep.executors`).
EXECUTORS = ("process", "ray", "serial")
#: The largest seed: numpy seeds take any integer >= 0; JSON readers want 64 bits.
MAX_SEED = 2**63 - 1
