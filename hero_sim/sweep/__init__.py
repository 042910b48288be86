"""Sweeps of independent runs: executors (serial, process pool, Ray), the streamed
JSON-lines file that makes them resumable, and the progress display.

A run is a small picklable spec with a stable ``key`` and a top-level function
``fn(spec) -> dict``; :func:`run_sweep` runs them all and returns their results in spec
order. The modules, in the order a run meets them:

* :mod:`.specs` -- :class:`~.specs.RunSpec`, run keys, and which runs record where.
* :mod:`.options` -- :class:`SweepOptions`, a scenario's choice of executor and recordings.
* :mod:`.run` -- :func:`run_sweep`: send the runs, store each result, resume.
* :mod:`.executors` -- serial, process-pool and Ray executors, and the worker side
  (:func:`report_objects`).
* :mod:`.stream` -- the JSON-lines file: its header, :func:`read_stream`, the appender.
* :mod:`.identity` -- what a stream's header records, and the refusal of another sweep's.
* :mod:`.progress` -- the progress bar on stderr.
"""

from hero_sim.defaults import DEFAULT_RECORD_FIRST, DEFAULT_RUNS_DIR, EXECUTORS

from .executors import (
    ProcessExecutor,
    RayExecutor,
    SerialExecutor,
    SweepRunError,
    make_executor,
    report_objects,
)
from .identity import canonical, file_digest, first_difference, sweep_identity_of
from .options import SweepOptions
from .run import run_sweep
from .specs import jsonl_path_for, recording_paths
from .stream import read_stream

__all__ = [
    "DEFAULT_RECORD_FIRST",
    "DEFAULT_RUNS_DIR",
    "EXECUTORS",
    "ProcessExecutor",
    "RayExecutor",
    "SerialExecutor",
    "SweepOptions",
    "SweepRunError",
    "canonical",
    "file_digest",
    "first_difference",
    "jsonl_path_for",
    "make_executor",
    "read_stream",
    "recording_paths",
    "report_objects",
    "run_sweep",
    "sweep_identity_of",
]
