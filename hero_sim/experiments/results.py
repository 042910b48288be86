"""The result document of a run (JSON, stable keys) and its human-readable tables.

Document (other tools read these keys; add, never rename)::

    {"scenario": str, "kind": "simple" | "synthetic" | "robot", "seed": int,
     "learners": {NAME: LEARNER_BLOCK},            # single-domain scenarios
     "cells": [{"irrelevant", "cost_condition", "optimal_cost",
                "learners": {NAME: LEARNER_BLOCK without trace}}]}   # the synthetic grid

    LEARNER_BLOCK = {"avg_cost", "total_errors", "examples", "library_size", "total_cost",
                     "features_per_example", "asymptotic_avg_cost", "runs",
                     "converged_runs", "sd": {...}, "trace": [...]}

Figures are means over runs (``sd`` holds their standard deviations). The trace lists
every object of the first run: ``{"index", "object", "measured": [{"feature", "value",
"cost"}], "predicted", "correct", "cost", "error", "attempts": [...]}``. The robot kind adds
``"kind": "robot"`` and its own ``"test"`` block.
"""

from __future__ import annotations

import json
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TextIO

import numpy as np

from cslearn.framework import ObjectRecord
from cslearn.runs import RunResult

METRICS = (
    "avg_cost", "total_errors", "examples", "library_size", "total_cost",
    "features_per_example", "asymptotic_avg_cost",
)


def trace(records: Sequence[ObjectRecord]) -> list[dict]:
    """Per object: what was measured, predicted, which class was correct, the cost."""
    out = []
    for r in records:
        out.append({
            "index": r.index,
            "object": r.name,
            "measured": [
                {"feature": m.feature, "value": _jsonable(m.value), "cost": m.cost,
                 **({"revealed": {k: _jsonable(v) for k, v in m.revealed.items()}} if m.revealed else {})}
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
        })
    return out


def _jsonable(v):
    if isinstance(v, (bool, str)) or v is None:
        return v
    if isinstance(v, (np.bool_,)):
        return bool(v)
    if isinstance(v, (int, float, np.integer, np.floating)):
        f = float(v)
        return int(f) if f.is_integer() and abs(f) < 2**53 else f
    return str(v)


def _mean(values: Sequence[float | None]) -> float | None:
    vals = [float(v) for v in values if v is not None]
    return float(np.mean(vals)) if vals else None


def _sd(values: Sequence[float | None]) -> float | None:
    vals = [float(v) for v in values if v is not None]
    return float(np.std(vals)) if vals else None


def metrics_block(per_run: Sequence[Mapping]) -> dict:
    """Means and standard deviations of :data:`METRICS` over runs' ``metrics()`` dicts,
    with the counts of runs and of converged runs."""
    block: dict = {m: _mean([p[m] for p in per_run]) for m in METRICS}
    block["runs"] = len(per_run)
    block["converged_runs"] = int(sum(bool(p["converged"]) for p in per_run))
    block["sd"] = {m: _sd([p[m] for p in per_run]) for m in METRICS}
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


def write_json(doc: dict, target: str | Path) -> None:
    """Write ``doc`` to a file, or to stdout for ``"-"``."""
    text = json.dumps(doc, indent=1, allow_nan=False, default=_jsonable) + "\n"
    if str(target) == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        Path(target).write_text(text)


# ---- human-readable tables -------------------------------------------------------------------
def _fmt(v, digits: int = 1) -> str:
    if v is None:
        return "-"
    if isinstance(v, float) and math.isfinite(v):
        if v.is_integer() and abs(v) < 1e15:
            return str(int(v))  # counts and whole costs read better without decimals
        return f"{v:.{digits}f}"
    return str(v)


def format_learners(learners: Mapping[str, dict], optimal: float | None = None) -> str:
    """One line per learner with the measures prior to convergence."""
    head = (f"{'learner':8} {'errors':>7} {'examples':>8} {'avg cost':>9} {'total cost':>10} "
            f"{'library':>7} {'feat/ex':>7} {'asympt.':>8} {'conv':>5}")
    lines = [head, "-" * len(head)]
    for name, b in learners.items():
        lines.append(
            f"{name:8} {_fmt(b['total_errors']):>7} {_fmt(b['examples']):>8} "
            f"{_fmt(b['avg_cost']):>9} {_fmt(b['total_cost'], 0):>10} {_fmt(b['library_size']):>7} "
            f"{_fmt(b['features_per_example'], 2):>7} {_fmt(b['asymptotic_avg_cost']):>8} "
            f"{b['converged_runs']}/{b['runs']:<3}"
        )
    if optimal is not None:
        lines.append(f"optimal asymptotic cost per object: {optimal:.2f}")
    return "\n".join(lines)


def format_trace(name: str, block: dict, prefix: int | None = None) -> str:
    """The trace of one learner's first run, one object per line."""
    lines = [f"{name}: first run, object by object"]
    for t in block.get("trace", []):
        measured = ", ".join(f"{m['feature']}={m['value']}" for m in t["measured"]) or "-"
        mark = "x" if t["error"] else " "
        tail = "   <- converged after this object" if prefix is not None and t["index"] == prefix else ""
        lines.append(
            f"  {t['index']:3} {t['object'][:16]:16} {mark} predicted {str(t['predicted']):16} "
            f"correct {str(t['correct']):16} {t['cost']:7.0f}  [{measured}]{tail}"
        )
    return "\n".join(lines)


def format_cells(cells: Sequence[dict]) -> str:
    """The synthetic grid: one line per cell and learner (means over runs, sd of errors)."""
    head = (f"{'irr':>3} {'cond':>4} {'learner':8} {'errors':>13} {'avg cost':>9} "
            f"{'feat/ex':>7} {'examples':>8} {'asympt.':>8} {'optimal':>8} {'conv':>5}")
    lines = [head, "-" * len(head)]
    for c in cells:
        for name, b in c["learners"].items():
            sd = b["sd"]["total_errors"]
            lines.append(
                f"{c['irrelevant']:>3} {c['cost_condition']:>4} {name:8} "
                f"{_fmt(b['total_errors']):>6} ± {_fmt(sd):<5} {_fmt(b['avg_cost']):>9} "
                f"{_fmt(b['features_per_example'], 2):>7} {_fmt(b['examples'], 0):>8} "
                f"{_fmt(b['asymptotic_avg_cost']):>8} {_fmt(c.get('optimal_cost'), 2):>8} "
                f"{b['converged_runs']}/{b['runs']:<3}"
            )
    return "\n".join(lines)


def print_human(text: str, stream: TextIO) -> None:
    stream.write(text.rstrip("\n") + "\n")
    stream.flush()
