"""One run of a learner over a sequence of objects, and the metrics of the paper.

Convergence rule (exactly as implemented by :func:`run_sequence`):

* after each object the learner's *description* is taken -- for trees the signature of the
  tree it would build from its library (tests, branches, leaf classes), for instance-based
  learners the library -- and compared with the description before the object;
* an object is an *event* when its first prediction was wrong or absent, or when it
  changed the description;
* the run has *converged* once ``window`` consecutive objects after the last event bring
  no event; the prefix "prior to convergence" is objects 1..last event (the last event
  included), and the objects after it (the window) give the asymptotic cost;
* a run that reaches ``max_objects`` first stops, is marked not converged, and its
  "prior to convergence" figures are taken over every object seen.

In section 2.1.1 this gives object 3 for ID3 and object 7 for CS-ID3 (figure 1f).

Total cost with errors: when the learner has an ``error_cost`` E (what a wrong first
attempt costs to recover from; see :class:`cslearn.learners.CSID3`), the metrics add
``total_cost_with_errors`` = total cost prior to convergence + E x total errors prior to
convergence -- the measuring and the recoveries the paper's section 5 weighs against each
other. Without one the key is absent (the paper's five measures, as before).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from itertools import count
from typing import Any

import numpy as np

from .errors import InvalidValueError
from .framework import AnyLearner, ObjectRecord, run_object
from .probe import Probe

DEFAULT_WINDOW = 100


@dataclass
class RunResult:
    """The records of one run and its metrics prior to convergence."""

    learner: str
    records: list[ObjectRecord] = field(default_factory=list)
    converged: bool = False
    prefix: int = 0  # objects prior to convergence
    window: int = DEFAULT_WINDOW
    error_cost: float | None = None  # what one error costs (the learner's), if it has one

    @property
    def prior(self) -> list[ObjectRecord]:
        return self.records[: self.prefix]

    @property
    def after(self) -> list[ObjectRecord]:
        return self.records[self.prefix :]

    @property
    def examples(self) -> int:
        """Objects seen prior to convergence."""
        return self.prefix

    @property
    def total_cost(self) -> float:
        return float(sum(r.cost for r in self.prior))

    @property
    def avg_cost(self) -> float:
        return self.total_cost / self.prefix if self.prefix else 0.0

    @property
    def total_errors(self) -> int:
        return int(sum(r.error for r in self.prior))

    @property
    def library_size(self) -> int:
        return self.prior[-1].library_size if self.prefix else 0

    @property
    def features_per_example(self) -> float:
        p = self.prior
        return float(np.mean([r.features_measured for r in p])) if p else 0.0

    @property
    def asymptotic_avg_cost(self) -> float | None:
        """Mean cost per object after the prefix (None when nothing came after it)."""
        a = self.after
        return float(np.mean([r.cost for r in a])) if a else None

    @property
    def total_cost_with_errors(self) -> float | None:
        """Total cost prior to convergence plus ``error_cost`` per error (None without)."""
        if self.error_cost is None:
            return None
        return self.total_cost + self.error_cost * self.total_errors

    def metrics(self) -> dict[str, Any]:
        extra = {}
        if self.error_cost is not None:
            extra = {"total_cost_with_errors": self.total_cost_with_errors}
        return {
            "avg_cost": self.avg_cost,
            "total_errors": self.total_errors,
            "examples": self.examples,
            "library_size": self.library_size,
            "total_cost": self.total_cost,
            "features_per_example": self.features_per_example,
            "asymptotic_avg_cost": self.asymptotic_avg_cost,
            "converged": self.converged,
            **extra,
        }


def _probes(source: Iterable[Probe] | Callable[[int], Probe]) -> Iterator[Probe]:
    if callable(source) and not hasattr(source, "__iter__"):
        return (source(i) for i in count())
    return iter(source)


def run_sequence(
    learner: AnyLearner,
    probes: Iterable[Probe] | Callable[[int], Probe],
    window: int = DEFAULT_WINDOW,
    max_objects: int = 10_000,
    rng: np.random.Generator | None = None,
    on_object: Callable[[ObjectRecord], None] | None = None,
) -> RunResult:
    """Feed objects to ``learner`` until it converges (see the module doc) or the limit.

    Args:
        learner: a fresh learner (or one with a library to continue from).
        probes: the objects, as an iterable of probes or a callable giving the i-th
            (0-based) probe.
        window: objects without error or description change that confirm convergence.
        max_objects: the object limit.
        rng: passed to :func:`run_object` for guessing classes (None: in label order).
        on_object: called with each record as it is made (progress, recording).
    """
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 1:
        raise InvalidValueError(f"window must be an integer >= 1, not {window!r}")
    error_cost = getattr(learner, "error_cost", None)
    result = RunResult(
        learner=learner.name,
        window=window,
        error_cost=None if error_cost is None else float(error_cost),
    )
    before = learner.description()
    last_event = 0
    for i, probe in enumerate(_probes(probes), start=1):
        if i > max_objects:
            break
        rec = run_object(learner, probe, index=i, rng=rng)
        result.records.append(rec)
        after = learner.description()
        if rec.error or after != before:
            last_event = i
        before = after
        if on_object is not None:
            on_object(rec)
        if i - last_event >= window:
            result.converged = True
            break
    result.prefix = last_event if result.converged else len(result.records)
    return result
