"""Distances between the new (partial) example and saved examples (section 2, item 1).

Per feature: 0/1 for non-numeric values, the normalised difference for numeric ones (0
within the expected error), 0.5 when either side is unknown. The distance runs over the
features known on at least one side. Because the new object's unmeasured features will
get values later, each saved example also has bounds: a feature the saved example knows
but the new one does not contributes 0 to the lower bound and 1 to the upper bound.
"""

from __future__ import annotations

from collections.abc import Hashable, Mapping
from dataclasses import dataclass

import numpy as np

from ..features import Value
from ..framework import IdentT, Learner, NotesT, ObjectState
from ..library import BoolArray, FloatArray, IntArray, Library, majority


@dataclass(frozen=True)
class Distances:
    """Squared distances of the examples ``idx`` to the new example, with bounds."""

    idx: IntArray
    now: FloatArray  # with 0.5 for unknowns
    low: FloatArray  # lower bound once the new object's missing features are measured
    high: FloatArray  # upper bound
    missing: BoolArray | None  # (examples x features): known in the example, not in the new one


def distances(library: Library, idx: IntArray, values: Mapping[str, Value]) -> Distances:
    values = {k: v for k, v in values.items() if k in library.index}
    cols, diff = library.differences(values, idx)
    shared = (diff**2).sum(axis=1)
    known_new = np.zeros(len(library.features), bool)
    known_new[cols] = True
    missing = (library.codes[idx] >= 0) & ~known_new[None, :]
    n_missing = missing.sum(axis=1)
    return Distances(
        idx=idx, now=shared + 0.25 * n_missing, low=shared, high=shared + n_missing, missing=missing
    )


def nearest_class(library: Library, idx: IntArray, dist: FloatArray) -> str | None:
    """Class of the nearest examples; ties: most common among them, then alphabetical."""
    if idx.size == 0:
        return None
    near = idx[dist <= dist.min() + 1e-12]
    if library.multiple:  # a class seen to work on all of them, where there is one
        return majority(library, near)
    counts = np.bincount(library.labels[near], minlength=len(library.classes))
    return min(library.classes[k] for k in np.flatnonzero(counts == counts.max()))


class InstanceLearner(Learner[NotesT, IdentT]):
    """Library updating shared by IBL and CS-IBL: save only mispredicted examples.

    The description compared for convergence is the library; it only grows, so its size
    identifies it.
    """

    def update(self, state: ObjectState[NotesT], error: bool) -> bool:
        if error:
            self.library.add(self.new_example(state))
        return error

    def description(self) -> Hashable:
        return len(self.library)
