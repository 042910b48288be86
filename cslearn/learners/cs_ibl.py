"""CS-IBL (Table 3, section 2.2): cost-sensitive instance-based learning.

The five functions:

* identify -- the saved examples (of classes not excluded) whose distance to the new
  example is within ``d`` of the closest one's (distance with 0.5 for unknowns);
* predict -- when, for an identified example, the upper bound of its distance is below the
  lower bound of every example of another class (the conservative stopping rule), its
  class; when no feature is left to measure, the class of the nearest example;
* select -- among the identified examples that still have features the new object lacks,
  the one maximising equation 1 (expected match success over expected match cost) times
  the distance discount of equation 2; then its feature maximising P_ij / C(F_j). When no
  identified example has a feature left, the examples of other classes that still block
  the stopping rule are the candidates (their features are what can rule them out);
* discriminate -- after a prediction error, while a saved example of another class is
  within distance ``c`` of the new example (over the new example's features, 0.5 where the
  saved one lacks a feature), measure the cheapest feature of the closest conflicting
  example that the new object lacks, else the cheapest new feature;
* update -- save the example only when the first prediction was wrong or absent.

P_ij is the fraction of saved examples knowing F_j whose value matches example i's.

Option ``error_cost = E`` (None: not counted), as in CS-ID3: after a prediction error,
once the discrimination above is done, the cheapest features still unknown are measured
while their total stays within E (a fuller saved example; c toward infinity), and runs
report ``total_cost_with_errors``. CS-ID3's ``lookahead`` does not apply here: CS-IBL
does not choose tests by the expected cost of a tree but by templates (equation 1).

At scale (10^5 examples) every step is a few contiguous passes over the examples: the
library is mirrored by column (:mod:`cslearn.learners.columns`), the squared distances
are updated per newly known feature, and square roots are taken only of the examples
whose squared distance can pass a threshold (the square root is monotone, so the test on
them is the test on all). The decisions are those of the step-by-step formulation above.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..features import Feature
from ..framework import Notes, ObjectState
from ..library import BoolArray, FloatArray, IntArray
from ..lookahead import fuller_example
from .columns import ColumnDistances, ColumnStore
from .distance import InstanceLearner, distances, nearest_class
from .params import number_param, optional_number_param

#: relative slack of a test on squared distances that selects the examples whose
#: (rounded) Euclidean distance is then tested exactly; far above any rounding
_SLACK = 1e-9
#: candidates beyond which CS-IBL bounds their scores before scoring them exactly
_PRUNE_FROM = 32


@dataclass
class DistanceNotes(Notes):
    """CS-IBL's notes on one object: the distances of every saved example to it, kept
    up to date as its values become known (None until the first identification), and
    which examples the excluded classes leave."""

    dist: ColumnDistances | None = None
    allowed: tuple[frozenset[str], BoolArray | None, IntArray] | None = None


@dataclass
class Match:
    """What CS-IBL identified (see the module doc).

    Attributes:
        examples: whether some saved example is of a class not excluded.
        ident: the identified examples (library rows, ascending).
        now: their Euclidean distances (0.5 for unknowns).
        label: the class the stopping rule predicts, or None.
        choice: the feature to measure next, or None.
    """

    examples: bool
    ident: IntArray
    now: FloatArray
    label: str | None = None
    choice: str | None = None


def within(squared: FloatArray, top: float, mask: BoolArray | None) -> IntArray:
    """Rows (of ``mask``, default all) whose Euclidean distance ``sqrt(squared)`` is at
    most ``top``: a cheap test on the squares, then the exact one on the few it keeps."""
    keep = squared <= top * top * (1.0 + _SLACK)
    if mask is not None:
        keep &= mask
    rows = np.flatnonzero(keep)
    out: IntArray = rows[np.sqrt(squared[rows]) <= top]
    return out


class CSIBL(InstanceLearner[DistanceNotes, Match]):
    """CS-IBL with match distance ``d`` and discrimination distance ``c`` (both 0: the
    most cost-sensitive version, as in section 2.3)."""

    name = "cs-ibl"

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
        self._columns: ColumnStore | None = None

    def _store(self) -> ColumnStore:
        """The column mirror of the current library, synced."""
        if self._columns is None or self._columns.library is not self.library:
            self._columns = ColumnStore(self.library)
        self._columns.sync()
        return self._columns

    def new_notes(self) -> DistanceNotes:
        return DistanceNotes()

    def _allowed(
        self, state: ObjectState[DistanceNotes], store: ColumnStore
    ) -> tuple[BoolArray | None, IntArray]:
        """Mask over the store's positions of the examples whose class is not excluded
        (None: all), and the excluded classes."""
        notes, lib = state.notes, self.library
        if notes.allowed is None or notes.allowed[0] != state.excluded:
            bad = np.array(
                sorted(lib.class_index[c] for c in state.excluded if c in lib.class_index),
                np.int64,
            )
            mask = ~np.isin(store.labels, bad) if bad.size else None
            notes.allowed = (state.excluded, mask, bad)
        return notes.allowed[1], notes.allowed[2]

    def identify(self, state: ObjectState[DistanceNotes]) -> Match:
        lib = self.library
        store = self._store()
        dist = state.notes.dist
        if dist is None:
            dist = state.notes.dist = ColumnDistances(store)
        dist.update(state.values)
        dist.unavailable(state.unavailable)
        ok, bad = self._allowed(state, store)
        empty = np.zeros(0, np.int64)
        if store.n == 0 or (ok is not None and not ok.any()):
            return Match(False, empty, np.zeros(0))
        now_sq = dist.now_squared()
        least = now_sq.min() if ok is None else now_sq.min(where=ok, initial=np.inf)
        # Distances compared as Euclidean distances (square roots of the sums).
        pos = within(now_sq, float(np.sqrt(least)) + self.d + 1e-12, ok)
        pos = pos[np.argsort(store.perm[pos])]  # in library order
        info = Match(True, store.perm[pos], dist.now(pos))
        # Stopping rule: an identified example whose upper bound beats every other class.
        labels = store.labels[pos]
        high = dist.high(pos)
        other_low = self._other_low(dist, np.unique(labels), ok, bad)
        wins = np.flatnonzero(high < np.array([other_low[int(c)] for c in labels]))
        if wins.size:
            best = wins[np.lexsort((info.ident[wins], high[wins]))[0]]
            info.label = lib.classes[labels[best]]
            return info
        cands = pos[dist.has_missing(pos)]
        if cands.size == 0:
            chosen = int(np.argmin(info.now))
            mask = store.not_class(int(labels[chosen]))
            blocking = within(dist.shared, float(high[chosen]) + 1e-12, _both(mask, ok))
            cands = blocking[dist.has_missing(blocking)]
        if cands.size:
            info.choice = self._choose(state, store, dist, cands)
        return info

    def _other_low(
        self, dist: ColumnDistances, classes: IntArray, ok: BoolArray | None, bad: IntArray
    ) -> dict[int, float]:
        """Per class of ``classes``: the least lower bound among the examples of another
        class (with several classes seen to work on an example: the examples not seen to
        work with it), over the classes not excluded (``bad``)."""
        if self.library.multiple:
            return {
                int(c): float(
                    np.sqrt(
                        dist.shared.min(
                            where=_both(dist.store.not_class(int(c)), ok), initial=np.inf
                        )
                    )
                )
                for c in classes
            }
        class_low = dist.class_low(bad)
        order = np.argsort(class_low)
        first = float(class_low[order[0]])
        second = float(class_low[order[1]]) if class_low.size > 1 else np.inf
        out = {int(c): first for c in classes}
        if int(order[0]) in out:
            out[int(order[0])] = second
        return {c: float(np.sqrt(v)) for c, v in out.items()}

    def _choose(
        self,
        state: ObjectState[DistanceNotes],
        store: ColumnStore,
        dist: ColumnDistances,
        cands: IntArray,
    ) -> str:
        """Equations 1 and 2 over the candidate examples (positions of the store); the
        chosen example's best feature."""
        d = dist.now(cands)
        rows = store.perm[cands]  # library rows
        table = self._table(state, store, dist, rows)
        miss, p, costs, key = table
        if rows.size == 1:  # one example: its first feature in decreasing P/C
            return self.features[int(np.argmax(key[0]))].name
        span = (float(d.min()), float(d.max()))
        if rows.size > _PRUNE_FROM:  # score exactly only those that can be best
            keep = self._bounded(table, d, span)
            rows, d = rows[keep], d[keep]
            miss, p, key = miss[keep], p[keep], key[keep]
        order, score = _scores(miss, p, costs, key, d, span)
        # Best score; ties: nearer, then earlier example.
        best = np.lexsort((rows, d, -score))[0]
        return self.features[int(order[best, 0])].name

    def _table(
        self,
        state: ObjectState[DistanceNotes],
        store: ColumnStore,
        dist: ColumnDistances,
        rows: IntArray,
    ) -> tuple[BoolArray, FloatArray, FloatArray, FloatArray]:
        """For the examples ``rows``: which features they know that the new object lacks,
        their P_ij there (0 elsewhere), the cost of every such feature now (inf for the
        others), and the selection key P_ij / C(F_j) (-inf where not missing)."""
        flat, offsets = store.value_probabilities()
        codes = self.library.codes[rows]  # (m, F)
        miss = dist.missing_rows(rows)
        p = np.where(miss, flat[offsets[None, :] + np.maximum(codes, 0)], 0.0)
        costs = np.full(len(self.features), np.inf)
        for j in np.flatnonzero(miss.any(axis=0)):
            costs[j] = state.cost(self.features[j].name)
        with np.errstate(divide="ignore", invalid="ignore"):
            key = np.where(costs > 0, p / np.where(costs > 0, costs, 1.0), np.inf)
        key = np.where(miss, key, -np.inf)
        return miss, p, costs, key

    @staticmethod
    def _bounded(
        table: tuple[BoolArray, FloatArray, FloatArray, FloatArray],
        d: FloatArray,
        span: tuple[float, float],
    ) -> IntArray:
        """Positions of the candidates that can have the best score.

        An example's success is the product of its P_ij, and its expected cost is at least
        the cost of its first feature (a sum of non-negative terms is at least each one,
        rounded or not): its score is at most that product over that cost, times its
        discount. The candidates with the greatest bounds are scored exactly; those whose
        bound is below the best of these cannot win.
        """
        miss, p, costs, key = table
        first = costs[np.argmax(key, axis=1)]
        low, high = span
        discount = 1.0 - (d - low) / (high - low + 1.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            bound = np.where(
                first > 0,
                np.where(miss, p, 1.0).prod(axis=1) / np.where(first > 0, first, 1.0),
                np.inf,
            )
        bound = bound * discount * (1.0 + _SLACK)
        top = np.argsort(-bound, kind="stable")[:_PRUNE_FROM]
        _, exact = _scores(miss[top], p[top], costs, key[top], d[top], span)
        keep = np.flatnonzero(bound >= float(exact.max()) * (1.0 - _SLACK))
        out: IntArray = np.union1d(keep, top)
        return out

    def predict(self, state: ObjectState[DistanceNotes], info: Match) -> str | None:
        if info.label is not None:
            return info.label
        if info.examples and info.choice is None:
            # the nearest examples are among the identified ones (d >= 0)
            return nearest_class(self.library, info.ident, info.now)
        return None

    def select(self, state: ObjectState[DistanceNotes], info: Match) -> str | None:
        return info.choice

    def discriminate(self, state: ObjectState[DistanceNotes], error: bool) -> str | None:
        if not error or not len(self.library):
            return None
        lib = self.library
        rows: IntArray = np.arange(len(lib))
        dist = state.notes.dist
        top = self.c + 1e-9
        if dist is not None and dist.store.n == len(lib) and np.isfinite(top * top):
            # Only the examples whose distance can be within c are compared in full.
            dist.update(state.values)
            keep = np.flatnonzero(dist.shared <= top * top * (1.0 + _SLACK))
            rows = np.sort(dist.store.perm[keep])
        values = {k: v for k, v in state.values.items() if k in lib.index}
        _, diff = lib.differences(values, rows)
        gap = np.sqrt((diff**2).sum(axis=1))
        other = ~lib.agreeing(state.worked, rows)
        conflicting = rows[other & (gap <= top)]
        if not conflicting.size:
            return fuller_example(state, self.features, self.error_cost, error)
        near = distances(lib, conflicting, state.values)
        closest = conflicting[int(np.argmin(near.now))]
        row = lib.codes[closest]
        theirs = [f for j, f in enumerate(self.features) if row[j] >= 0]
        return state.cheapest(theirs) or state.cheapest(self.features)


def _scores(
    miss: BoolArray,
    p: FloatArray,
    costs: FloatArray,
    key: FloatArray,
    d: FloatArray,
    span: tuple[float, float],
) -> tuple[IntArray, FloatArray]:
    """Per example (rows of the tables of :meth:`CSIBL._table`, at distances ``d``;
    ``span`` the least and greatest distance of all candidates): its features in the
    order of equation 1 (decreasing P/C, ties by feature order), and equation 1 times the
    discount of equation 2."""
    order: IntArray = np.argsort(-key, axis=1, kind="stable")
    ps = np.take_along_axis(np.where(miss, p, 1.0), order, axis=1)
    cs = np.take_along_axis(np.where(miss, costs[None, :], 0.0), order, axis=1)
    before = np.cumprod(np.concatenate([np.ones((ps.shape[0], 1)), ps[:, :-1]], axis=1), axis=1)
    success = ps.prod(axis=1)
    expected_cost = (cs * before).sum(axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(
            expected_cost > 0, success / np.where(expected_cost > 0, expected_cost, 1), np.inf
        )
    low, high = span
    discount = 1.0 - (d - low) / (high - low + 1.0)
    score: FloatArray = np.where(np.isinf(ratio), np.inf, ratio * discount)
    return order, score


def _both(mask: BoolArray, ok: BoolArray | None) -> BoolArray:
    return mask if ok is None else mask & ok
