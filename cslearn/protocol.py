"""Turney's evaluation protocol for classifiers with test costs (Turney 1995, JAIR 2,
section 4): train, then classify unseen objects, and report the average *total* cost --
the tests paid plus the misclassification cost -- normalised by the standard cost.

* Training: the learner meets the training objects through the Table 1 loop
  (:func:`cslearn.framework.run_object`), as it learns in use.
* Testing: each test object is classified once by the tree the learner built
  (:meth:`~cslearn.learners.CSID3.tree`, walked through the object's probe, paying what
  the probe charges: :func:`cslearn.tree.classify`); it is misclassified when the
  predicted class fails (``probe.attempt``) or there is none. The learner does not learn
  from test objects.
* Total cost of an object: its test cost + E if misclassified; E the error cost.
* Standard cost (Turney's normaliser): T + E x min_c (1 − f_c), T the cost of measuring
  every test (here: what measuring every feature of the object costs through its probe,
  in ID3's order, :meth:`~cslearn.framework.ObjectState.next_of_all`, averaged over the
  test objects) and f_c the fraction of test objects for which class c works. A classifier
  that tests everything and guesses the best single class costs at most this; a value
  below 1 beats it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .framework import Learner, ObjectRecord, ObjectState, run_object
from .probe import Probe
from .tree import Node, classify


@dataclass(frozen=True)
class Outcome:
    """One test object: what classifying it cost, and whether the class worked."""

    cost: float
    correct: bool


def train(learner: Learner[Any, Any], probes: Sequence[Probe]) -> int:
    """Run the training objects through the Table 1 loop; returns the errors made."""
    return sum(run_object(learner, p, index=i + 1).error for i, p in enumerate(probes))


def classify_all(
    tree: Node, learner: Learner[Any, Any], probes: Sequence[Probe], fallback: str = "unknown"
) -> list[Outcome]:
    """Classify each test object with ``tree`` (over the learner's library)."""
    out = []
    for p in probes:
        label, cost, _ = classify(tree, learner.library, p, fallback)
        ok = label is not None and bool(p.attempt(label).success)
        out.append(Outcome(cost=float(cost), correct=ok))
    return out


def all_tests_cost(probe: Probe) -> float:
    """What measuring every feature of the object costs through ``probe`` (ID3's order)."""
    state = ObjectState(probe, ObjectRecord(index=0, name=""))
    while (f := state.next_of_all(probe.features)) is not None:
        state.measure(f)
    return state.record.measure_cost


def best_class_share(probes: Sequence[Probe], labels: Sequence[str]) -> float:
    """max over classes c of the fraction of ``probes`` on which c works."""
    if not probes:
        return 0.0
    shares = [np.mean([bool(p.attempt(c).success) for p in probes]) for c in labels]
    return float(max(shares))


def standard_cost(all_tests: float, best_share: float, error_cost: float) -> float:
    """Turney's standard cost: T + E x (1 − the best single class's share)."""
    return float(all_tests + error_cost * (1.0 - best_share))


def total_cost(outcomes: Sequence[Outcome], error_cost: float) -> dict[str, float]:
    """Average test cost, error rate, and average total cost at error cost E."""
    n = max(1, len(outcomes))
    test = sum(o.cost for o in outcomes) / n
    errors = sum(not o.correct for o in outcomes) / n
    return {"test_cost": test, "error_rate": errors, "total_cost": test + error_cost * errors}


def mean_ci95(values: Sequence[float]) -> tuple[float, float]:
    """The mean and the half-width of its 95 % confidence interval (Student's t; 0 for
    one value)."""
    x = np.asarray(values, float)
    if x.size < 2:
        return float(x.mean()) if x.size else float("nan"), 0.0
    t = T95[min(x.size - 1, len(T95)) - 1]
    return float(x.mean()), float(t * x.std(ddof=1) / np.sqrt(x.size))


#: Student's t at 97.5 % for 1 .. 30 degrees of freedom (more: 30's)
T95 = (
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
    2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
)  # fmt: skip
