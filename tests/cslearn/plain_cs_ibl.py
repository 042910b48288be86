"""The plain CS-IBL (one Python step per measurement over row-major tables), kept as the
reference the vectorised :class:`cslearn.learners.CSIBL` must decide exactly like.

It recomputes the value probabilities over the whole library for every new library,
gathers the distances of every example at every identification and discriminates over
the differences of every saved example (see test_ibl_equivalence.py).
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from cslearn.features import Feature, Value
from cslearn.framework import Notes, ObjectState
from cslearn.learners.distance import Distances, InstanceLearner, distances, nearest_class
from cslearn.learners.params import number_param, optional_number_param
from cslearn.library import BoolArray, FloatArray, IntArray, Library
from cslearn.lookahead import fuller_example


class IncrementalDistances:
    """:func:`distances` for every saved example, updated feature by feature.

    CS-IBL asks for distances after every measurement; recomputing them over the whole
    library each time costs O(examples x known features) per step.
    """

    def __init__(self, library: Library):
        self.library = library
        self.known: set[str] = set()
        self.shared = np.zeros(len(library))
        self.n_missing = (library.codes >= 0).sum(axis=1).astype(float)
        self.known_mask = np.zeros(len(library.features), bool)
        self.gone: BoolArray | None = None  # unavailable on the new object

    def update(self, values: Mapping[str, Value]) -> None:
        lib = self.library
        for name, value in values.items():
            if name in self.known or name not in lib.index:
                continue
            self.known.add(name)
            j = lib.index[name]
            self.known_mask[j] = True
            self.shared += lib.column_difference(name, value) ** 2
            self.n_missing -= lib.codes[:, j] >= 0

    def view(self, idx: IntArray) -> Distances:
        """Squared distances of the examples ``idx``; ``missing`` is computed lazily by rows."""
        shared, nm = self.shared[idx], self.n_missing[idx]
        return Distances(
            idx=idx, now=shared + 0.25 * nm, low=shared, high=shared + nm, missing=None
        )

    def missing_rows(self, rows: IntArray) -> BoolArray:
        """Bool (len(rows) x features): known in the example, not in the new one, and not
        unavailable on it (see :meth:`unavailable`)."""
        out: BoolArray = (self.library.codes[rows] >= 0) & ~self.known_mask[None, :]
        if self.gone is not None:
            out &= ~self.gone[None, :]
        return out

    def unavailable(self, names: Collection[str]) -> None:
        """Features the new object cannot be measured for: never missing, so never chosen
        (their distance terms stay those of unknowns)."""
        lib = self.library
        if names:
            self.gone = np.zeros(len(lib.features), bool)
            self.gone[[lib.index[n] for n in names if n in lib.index]] = True


@dataclass
class DistanceNotes(Notes):
    """CS-IBL's notes on one object: the distances of every saved example to it, kept
    up to date as its values become known (None until the first identification)."""

    dist: IncrementalDistances | None = None


@dataclass
class Match:
    """What CS-IBL identified (see the module doc).

    Attributes:
        idx: the saved examples of the classes not excluded.
        dist: their squared distances to the new example, with bounds.
        now, low, high: the Euclidean distances and their bounds (empty without examples).
        ident: positions (into ``idx``) of the identified examples.
        label: the class the stopping rule predicts, or None.
        choice: the feature to measure next, or None.
    """

    idx: IntArray
    dist: Distances
    now: FloatArray
    low: FloatArray
    high: FloatArray
    ident: IntArray
    label: str | None = None
    choice: str | None = None


class PlainCSIBL(InstanceLearner[DistanceNotes, Match]):
    """CS-IBL with match distance ``d`` and discrimination distance ``c`` (both 0: the
    most cost-sensitive version, as in section 2.3)."""

    name = "cs-ibl-plain"

    def __init__(
        self,
        features: Sequence[Feature],
        d: float = 0.0,
        c: float = 0.0,
        error_cost: float | None = None,
    ):
        super().__init__(features)
        self.d = number_param("d", d, meaning="match distance")
        self.c = number_param("c", c, allow_inf=True, meaning="discrimination distance")
        self.error_cost = optional_number_param("error_cost", error_cost, "cost of an error")
        self._p_cache: tuple[int, list[np.ndarray]] | None = None

    def _value_probabilities(self) -> list[FloatArray]:
        """Per feature: the fraction of saved examples (knowing it) in each branch code."""
        lib = self.library
        if self._p_cache is None or self._p_cache[0] != lib.version:
            probs = []
            codes = lib.codes
            for j in range(len(self.features)):
                col = codes[:, j]
                col = col[col >= 0]
                counts = np.bincount(col, minlength=int(lib.ncodes[j]) + 1).astype(float)
                probs.append(counts / col.size if col.size else counts)
            self._p_cache = (lib.version, probs)
        return self._p_cache[1]

    def new_notes(self) -> DistanceNotes:
        return DistanceNotes()

    def identify(self, state: ObjectState[DistanceNotes]) -> Match:
        lib = self.library
        inc = state.notes.dist
        if inc is None:
            inc = state.notes.dist = IncrementalDistances(lib)
        inc.update(state.values)
        inc.unavailable(state.unavailable)
        idx = lib.indices_without(state.excluded)
        dist = inc.view(idx)
        none = np.zeros(0)
        if idx.size == 0:
            return Match(idx, dist, none, none, none, np.zeros(0, dtype=np.int64))
        # Distances compared as Euclidean distances (square roots of the sums).
        now, low, high = np.sqrt(dist.now), np.sqrt(dist.low), np.sqrt(dist.high)
        ident = np.flatnonzero(now <= now.min() + self.d + 1e-12)
        info = Match(idx, dist, now, low, high, ident)
        # Stopping rule: an identified example whose upper bound beats every other class.
        labels = lib.labels[idx]
        other_low = self._other_low(idx, labels, low)[labels[ident]]
        wins = ident[high[ident] < other_low]
        if wins.size:
            best = wins[np.lexsort((wins, high[wins]))[0]]
            info.label = lib.classes[labels[best]]
            return info
        has_missing = inc.missing_rows(idx[ident]).any(axis=1)
        cands = ident[has_missing]
        if cands.size == 0:
            chosen = ident[np.argmin(now[ident])]
            other = ~lib.works[idx, labels[chosen]] if lib.multiple else labels != labels[chosen]
            blocking = np.flatnonzero(other & (low <= high[chosen] + 1e-12))
            cands = blocking[inc.missing_rows(idx[blocking]).any(axis=1)]
        if cands.size:
            info.choice = self._choose(state, idx, inc, now, cands)
        return info

    def _other_low(self, idx: IntArray, labels: IntArray, low: FloatArray) -> FloatArray:
        """Per class: the least lower bound among the examples of ``idx`` of another class
        (with several classes seen to work on an example: the examples not seen to work
        with it)."""
        k = len(self.library.classes)
        if self.library.multiple:
            works = self.library.works[idx]
            return np.array([low[~works[:, c]].min(initial=np.inf) for c in range(k)])
        class_low = np.full(k, np.inf)
        np.minimum.at(class_low, labels, low)
        order = np.argsort(class_low)
        second = class_low[order[1]] if k > 1 else np.inf
        out = np.full(k, class_low[order[0]])
        out[order[0]] = second
        return out

    def _choose(
        self,
        state: ObjectState[DistanceNotes],
        idx: IntArray,
        inc: IncrementalDistances,
        now: FloatArray,
        cands: IntArray,
    ) -> str:
        """Equations 1 and 2 over the candidate examples; the chosen example's best feature."""
        lib = self.library
        probs = self._value_probabilities()
        nf = len(self.features)
        codes = lib.codes[idx[cands]]  # (m, F)
        miss = inc.missing_rows(idx[cands])
        p = np.zeros(codes.shape)
        for j in np.flatnonzero(miss.any(axis=0)):
            rows = miss[:, j]
            p[rows, j] = probs[j][codes[rows, j]]
        cost_cols = np.flatnonzero(miss.any(axis=0))
        costs = np.full(nf, np.inf)
        for j in cost_cols:
            costs[j] = state.cost(self.features[j].name)
        with np.errstate(divide="ignore", invalid="ignore"):
            key = np.where(costs > 0, p / np.where(costs > 0, costs, 1.0), np.inf)
        key = np.where(miss, key, -np.inf)
        order = np.argsort(-key, axis=1, kind="stable")  # decreasing P/C, ties by feature order
        ps = np.take_along_axis(np.where(miss, p, 1.0), order, axis=1)
        cs = np.take_along_axis(np.where(miss, costs[None, :], 0.0), order, axis=1)
        before = np.cumprod(np.concatenate([np.ones((ps.shape[0], 1)), ps[:, :-1]], axis=1), axis=1)
        success = ps.prod(axis=1)
        expected_cost = (cs * before).sum(axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.where(
                expected_cost > 0, success / np.where(expected_cost > 0, expected_cost, 1), np.inf
            )
        d = now[cands]
        discount = 1.0 - (d - d.min()) / (d.max() - d.min() + 1.0)
        score = np.where(np.isinf(ratio), np.inf, ratio * discount)
        # Best score; ties: nearer, then earlier example.
        best = min(range(cands.size), key=lambda r: (-score[r], d[r], cands[r]))
        return self.features[int(order[best, 0])].name

    def predict(self, state: ObjectState[DistanceNotes], info: Match) -> str | None:
        if info.label is not None:
            return info.label
        if info.idx.size and info.choice is None:
            return nearest_class(self.library, info.idx, info.now)
        return None

    def select(self, state: ObjectState[DistanceNotes], info: Match) -> str | None:
        return info.choice

    def discriminate(self, state: ObjectState[DistanceNotes], error: bool) -> str | None:
        if not error or not len(self.library):
            return None
        lib = self.library
        idx = np.arange(len(lib))
        values = {k: v for k, v in state.values.items() if k in lib.index}
        _, diff = lib.differences(values, idx)
        gap = np.sqrt((diff**2).sum(axis=1))
        other = ~lib.agreeing(state.worked)
        conflicting = np.flatnonzero(other & (gap <= self.c + 1e-9))
        if not conflicting.size:
            return fuller_example(state, self.features, self.error_cost, error)
        dist = distances(lib, conflicting, state.values)
        closest = conflicting[int(np.argmin(dist.now))]
        row = lib.codes[closest]
        theirs = [f for j, f in enumerate(self.features) if row[j] >= 0]
        return state.cheapest(theirs) or state.cheapest(self.features)
