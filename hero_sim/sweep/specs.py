"""What a run of a sweep is, and where its outputs go.

A run is described by a small picklable *spec* with a stable string ``key`` (for instance
:class:`RunSpec`, keyed by :func:`run_key`). The recording policy says which runs of a
sweep write a Rerun recording and at which path (:func:`recording_paths`), and where a
result document's JSON-lines stream goes (:func:`jsonl_path_for`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hero_sim.defaults import DEFAULT_RECORD_FIRST, DEFAULT_RUNS_DIR


# ---------------------------------------------------------------------- specs
@dataclass(frozen=True)
class RunSpec:
    """One run of a sweep: what a worker needs to run it. Picklable.

    Args:
        key: stable id of the run within the sweep, e.g. ``"cs-id3/3"``; resume matches it.
        scenario: scenario key or path.
        seed: the scenario seed.
        run_index: which run of the scenario (derives the run's random stream).
        learner: the learner's name, when the sweep compares learners.
        record: the ``.rrd`` path this run writes, or None for no recording.
        n_objects: objects in this run, when known (for the progress bar).
        options: anything else the runner needs (picklable builtins).
    """

    key: str
    scenario: str
    seed: int
    run_index: int = 0
    learner: str = ""
    record: str | None = None
    n_objects: int | None = None
    options: Mapping[str, Any] = field(default_factory=dict)


def run_key(learner: str, run_index: int) -> str:
    """The conventional key of a run: ``<learner>/<run_index>`` (``run/<i>`` without one)."""
    return f"{learner or 'run'}/{run_index}"


# ---------------------------------------------------------------------- recording policy
def default_recording_path(
    scenario: str, seed: int, runs_dir: str | Path = DEFAULT_RUNS_DIR
) -> Path:
    """``runs/<scenario>-<seed>.rrd`` (a scenario given as a file path uses its stem)."""
    return Path(runs_dir) / f"{_slug(Path(scenario).stem)}-{seed}.rrd"


def recording_paths(
    keys: Sequence[str],
    scenario: str,
    seed: int,
    *,
    rrd: str | Path | None = None,
    record: bool = True,
    record_first: int | None = DEFAULT_RECORD_FIRST,
    runs_dir: str | Path = DEFAULT_RUNS_DIR,
) -> list[Path | None]:
    """Which runs of a sweep write a recording, and where.

    The first ``record_first`` runs in ``keys`` order record (None or a negative number:
    all of them; 0: none). When one run records, it writes ``rrd`` or
    ``runs/<scenario>-<seed>.rrd``; when several do, each path gets the run's key as a
    suffix: ``runs/<scenario>-<seed>-<key>.rrd``.

    Args:
        keys: the run keys in sweep order.
        scenario, seed: name the default path.
        rrd: ``--rrd PATH``, the base path instead of the default.
        record: False for ``--no-rrd``: nothing records.
        record_first: ``--record-first N``.
        runs_dir: folder of the default path.

    Returns:
        One entry per key: the path to record to, or None.
    """
    if not record or record_first == 0:
        return [None] * len(keys)
    n = len(keys) if record_first is None or record_first < 0 else min(record_first, len(keys))
    base = Path(rrd) if rrd is not None else default_recording_path(scenario, seed, runs_dir)
    if n == 1:
        return [base] + [None] * (len(keys) - 1)
    return [
        base.with_name(f"{base.stem}-{_slug(k)}{base.suffix or '.rrd'}") if i < n else None
        for i, k in enumerate(keys)
    ]


def jsonl_path_for(result_path: str | Path) -> Path:
    """The JSON-lines stream next to a result document: ``x.json`` -> ``x.jsonl``."""
    return Path(result_path).with_suffix(".jsonl")


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "-", str(text)).strip("-") or "run"
