"""The result document of a scenario run (JSON, stable keys) and its typed view.

Document (other tools read these keys; add, never rename)::

    {"scenario": str, "kind": "simple" | "synthetic" | "robot", "seed": int,
     "learners": {NAME: LEARNER_BLOCK},            # single-domain scenarios
     "cells": [{"irrelevant", "cost_condition", "optimal_cost",
                "learners": {NAME: LEARNER_BLOCK without trace}}]}   # the synthetic grid

    LEARNER_BLOCK = {"avg_cost", "total_errors", "examples", "library_size", "total_cost",
                     "features_per_example", "asymptotic_avg_cost", "runs",
                     "converged_runs", "sd": {...}, "trace": [...]}
                    (+ "total_cost_with_errors" when the learner has an error_cost)

Figures are means over runs (``sd`` holds their standard deviations). The trace lists
every object of the first run: ``{"index", "object", "measured": [{"feature", "value",
"cost"}], "predicted", "correct", "cost", "error", "attempts": [...]}``. The robot kind adds
``"kind": "robot"`` and its own ``"test"`` block.
"""

from __future__ import annotations

import copy
import json
import os
import stat
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from cslearn.files import write_text_atomic
from cslearn.framework import ObjectRecord
from cslearn.runs import RunResult
from hero_sim.errors import OutputError

METRICS = (
    "avg_cost",
    "total_errors",
    "examples",
    "library_size",
    "total_cost",
    "features_per_example",
    "asymptotic_avg_cost",
)
#: metrics a learner block has only when every run reported them (``total_cost_with_errors``
#: when the learner has an ``error_cost``): the defaults' documents are as before
OPTIONAL_METRICS = ("total_cost_with_errors",)


def trace(records: Sequence[ObjectRecord]) -> list[dict]:
    """Per object: what was measured, predicted, which class was correct, the cost."""
    out = []
    for r in records:
        out.append(
            {
                "index": r.index,
                "object": r.name,
                "measured": [
                    {
                        "feature": m.feature,
                        "value": jsonable(m.value),
                        "cost": m.cost,
                        **(
                            {"revealed": {k: jsonable(v) for k, v in m.revealed.items()}}
                            if m.revealed
                            else {}
                        ),
                    }
                    for m in r.measurements
                ],
                "predicted": r.predicted,
                "correct": r.correct,
                "cost": r.cost,
                "error": r.error,
                "attempts": [
                    {"label": a.label, "success": a.success, "cost": a.cost, "cause": a.cause}
                    for a in r.attempts
                ],
            }
        )
    return out


def jsonable(v):
    if isinstance(v, (bool, str)) or v is None:
        return v
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, (int, float, np.integer, np.floating)):
        f = float(v)
        return int(f) if f.is_integer() and abs(f) < 2**53 else f
    return str(v)


def mean(values: Sequence[float | None]) -> float | None:
    vals = [float(v) for v in values if v is not None]
    return float(np.mean(vals)) if vals else None


def sd(values: Sequence[float | None]) -> float | None:
    vals = [float(v) for v in values if v is not None]
    return float(np.std(vals)) if vals else None


def metrics_block(per_run: Sequence[Mapping]) -> dict:
    """Means and standard deviations of :data:`METRICS` over runs' ``metrics()`` dicts,
    with the counts of runs and of converged runs."""
    block: dict = {m: mean([p[m] for p in per_run]) for m in METRICS}
    block["runs"] = len(per_run)
    block["converged_runs"] = int(sum(bool(p["converged"]) for p in per_run))
    block["sd"] = {m: sd([p[m] for p in per_run]) for m in METRICS}
    for m in OPTIONAL_METRICS:
        if per_run and all(m in p for p in per_run):
            block[m] = mean([p[m] for p in per_run])
            block["sd"][m] = sd([p[m] for p in per_run])
    return block


def learner_block(results: Sequence[RunResult], with_trace: bool = True) -> dict:
    """The block of one learner: metric means over ``results`` (and the first run's trace)."""
    block = metrics_block([r.metrics() for r in results])
    if with_trace:
        block["trace"] = trace(results[0].records) if results else []
    return block


def document(
    scenario: str,
    kind: str,
    seed: int,
    learners: Mapping[str, dict] | None = None,
    cells: Sequence[dict] | None = None,
    **extra,
) -> dict:
    """The result document (``learners`` and/or ``cells``, plus any extra blocks)."""
    doc: dict = {"scenario": scenario, "kind": kind, "seed": int(seed)}
    doc["learners"] = dict(learners or {})
    if cells is not None:
        doc["cells"] = list(cells)
    doc.update(extra)
    return doc


#: Keys of a result document that vary from run to run (wall and CPU time), not results.
TIMING_KEYS = frozenset({"wall_seconds", "timing", "seconds"})


def without_timing(doc):
    """``doc`` with every :data:`TIMING_KEYS` entry removed, at any depth: what two runs
    with the same seed must agree on (the regression documents are compared so)."""
    if isinstance(doc, Mapping):
        return {k: without_timing(v) for k, v in doc.items() if k not in TIMING_KEYS}
    if isinstance(doc, list):
        return [without_timing(v) for v in doc]
    return doc


def to_json_text(doc: Mapping) -> str:
    """The document as the JSON text every writer uses (no NaN, numpy scalars as numbers)."""
    return json.dumps(doc, indent=1, allow_nan=False, default=jsonable) + "\n"


def write_json(doc: Mapping, target: str | Path) -> None:
    """Write ``doc`` to a file, atomically; to stdout for ``"-"``; and to an existing device
    or pipe (``/dev/stdout``) as a stream. A symlink's target is what is replaced."""
    text = to_json_text(doc)
    if str(target) == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    path = Path(target)
    try:
        mode = os.stat(path).st_mode
    except OSError:
        mode = 0
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        try:
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        except OSError as exc:
            raise OutputError(f"cannot write {target}: {exc.strerror or exc}") from None
        return
    write_atomic(path.resolve() if path.is_symlink() else path, text)


def write_atomic(target: str | Path, text: str) -> None:
    """Write ``text`` to ``target`` atomically (:func:`cslearn.files.write_text_atomic`): a
    reader sees the old file or the whole new one, never a part.

    Raises:
        OutputError: the folder is missing or not writable, or the disk is full.
    """
    try:
        write_text_atomic(target, text)
    except OSError as exc:
        raise OutputError(f"cannot write {target}: {exc.strerror or exc}") from None


# ---- the typed view -------------------------------------------------------------------------
@dataclass(frozen=True)
class LearnerSummary:
    """One learner's measures prior to convergence, means over its runs (Table 8's columns).

    Attributes mirror the document's learner block; ``None`` where a figure is undefined
    (no run converged, for the asymptotic cost).
    """

    name: str
    avg_cost: float
    total_errors: float
    examples: float
    library_size: float
    total_cost: float
    features_per_example: float
    asymptotic_avg_cost: float | None
    runs: int
    converged_runs: int
    total_cost_with_errors: float | None = None  # only with an error_cost

    @classmethod
    def from_block(cls, name: str, block: Mapping[str, Any]) -> LearnerSummary:
        return cls(
            name=name,
            runs=int(block["runs"]),
            converged_runs=int(block["converged_runs"]),
            **{m: block[m] for m in METRICS},
            **{m: block[m] for m in OPTIONAL_METRICS if m in block},
        )


@dataclass(frozen=True)
class ScenarioResult:
    """What :func:`hero_sim.run_scenario` returns.

    Attributes:
        scenario: the scenario's name.
        kind: ``simple``, ``synthetic`` or ``robot``.
        seed: the seed it ran with.
        document: the JSON result document (the keys of this module's doc).
        text: the human-readable report ``cshero run`` prints.
    """

    scenario: str
    kind: str
    seed: int
    document: Mapping[str, Any]
    text: str = ""

    @property
    def learners(self) -> dict[str, LearnerSummary]:
        """Per learner, its measures (single-domain scenarios; empty for the grid)."""
        return {
            n: LearnerSummary.from_block(n, b) for n, b in self.document.get("learners", {}).items()
        }

    @property
    def cells(self) -> list[dict]:
        """The synthetic grid's cells (empty otherwise)."""
        return list(self.document.get("cells", []))

    def to_json(self) -> dict:
        """A deep copy of the result document (what ``--json`` writes)."""
        return copy.deepcopy(dict(self.document))

    def write(self, target: str | Path) -> None:
        """Write the document as ``--json`` does (``"-"``: stdout)."""
        write_json(self.document, target)
