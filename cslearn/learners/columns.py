"""Column-major tables of a library and distances kept per column, for CS-IBL at scale.

CS-IBL measures a feature and then identifies again over every saved example, dozens of
times per object. Over a row-major table each such step walks one strided column of
every example and gathers whole rows. Here the library is mirrored column by column, in
*positions* grouped by class (the examples added since the last grouping follow in a
short tail), and each example's value of a feature is stored as a key into a small
per-feature table of the values seen (the branch codes, or the distinct numeric values).
The squared difference of every example to a new value is then one lookup of a table
computed over the distinct values, and the least distance per class one reduction over
contiguous segments.

The arithmetic is the one of :meth:`cslearn.library.Library.column_difference`, value by
value (the same operations on the same numbers), accumulated feature by feature in the
order the values became known, so every distance is the same float as the plain
formulation's.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping

import numpy as np

from ..features import Value
from ..library import BoolArray, FloatArray, IntArray, Library

_UNKNOWN_SQ = 0.25  # (0.5)^2: the squared difference where the saved example lacks a value
_TAIL = 1024  # examples added after a grouping before the next one (at least)


class ColumnStore:
    """One library's tables by column, in class-grouped positions, synced by :meth:`sync`.

    Attributes:
        perm: position -> library row. Positions ``[0, base)`` are grouped by class
            (segments starting at ``starts``, of classes ``segment_class``); the rest are
            the examples added since, in library order.
        keys: (features x capacity) per position (as indices, so that a table lookup
            needs no conversion): 0 for unknown, else 1 + the index of
            the value in the feature's table (its branch code; for a numeric feature the
            index into ``values[j]``).
        values, value_codes: per numeric feature, its distinct values and their codes.
        known: per position, how many features the example knows.
        counts, sizes: per feature, how many examples know each code, and know it at all
            (CS-IBL's P_ij).
    """

    def __init__(self, library: Library):
        self.library = library
        self.numeric = {int(j) for j in np.flatnonzero(library.numeric_mask)}
        self.n = 0
        self.base = 0
        self.layout = -1
        self.version = -1
        self.perm = np.zeros(0, np.int64)
        self.labels = np.zeros(0, np.int64)  # per position
        self.starts = np.zeros(0, np.int64)
        self.segment_class = np.zeros(0, np.int64)
        self.keys = np.zeros((len(library.features), 0), np.int64)
        self.known = np.zeros(0, np.int64)
        self.values: dict[int, list[float]] = {}
        self.value_codes: dict[int, list[int]] = {}
        self._value_index: dict[int, dict[float, int]] = {}
        self.counts: list[FloatArray] = []
        self.sizes = np.zeros(len(library.features))
        self._probs: tuple[FloatArray, IntArray] | None = None
        self._not_class: dict[int, BoolArray] = {}

    def sync(self) -> None:
        """Take in the examples added since the last call (regroup all of them when the
        library renumbered codes, gained a class, or the tail grew long)."""
        lib = self.library
        if lib.version == self.version:
            return
        n = len(lib)
        if lib.layout != self.layout or n < self.n or n - self.base > max(_TAIL, self.base // 8):
            self._group(n)
        else:
            self._append(self.n, n)
        self.n, self.layout, self.version = n, lib.layout, lib.version
        self._probs = None
        self._not_class = {}

    def _group(self, n: int) -> None:
        lib = self.library
        codes = lib.codes
        perm = np.argsort(lib.labels, kind="stable").astype(np.int64)
        self.perm, self.base = perm, n
        self.labels = lib.labels[perm].astype(np.int64)
        cut = np.flatnonzero(np.diff(self.labels)) + 1 if n else np.zeros(0, np.int64)
        self.starts = np.concatenate([[0], cut]).astype(np.int64) if n else cut
        self.segment_class = self.labels[self.starts]
        self.keys = np.zeros((len(lib.features), max(16, n + n // 4)), np.int64)
        self.known = np.zeros(self.keys.shape[1], np.int64)
        self.known[:n] = (codes >= 0).sum(axis=1)[perm]
        self.values, self.value_codes, self._value_index = {}, {}, {}
        for j in range(len(lib.features)):
            col = codes[perm, j]
            if j in self.numeric:
                nums = lib.nums[perm, j]
                seen = col >= 0
                distinct, first, inverse = np.unique(
                    nums[seen], return_index=True, return_inverse=True
                )
                self.values[j] = [float(v) for v in distinct]
                self.value_codes[j] = [int(c) for c in col[seen][first]]
                self._value_index[j] = {v: k for k, v in enumerate(self.values[j])}
                key = np.zeros(n, np.int32)
                key[seen] = inverse.reshape(-1) + 1
                self.keys[j, :n] = key
            else:
                self.keys[j, :n] = col + 1
        self.counts = []
        for j in range(len(lib.features)):
            col = codes[:, j]
            col = col[col >= 0]
            self.counts.append(np.bincount(col, minlength=int(lib.ncodes[j]) + 1).astype(float))
            self.sizes[j] = col.size

    def _append(self, start: int, stop: int) -> None:
        """Examples ``[start, stop)`` of the library after the positions held."""
        lib = self.library
        if stop > self.keys.shape[1]:
            cap = max(16, stop + stop // 4)
            keys = np.zeros((self.keys.shape[0], cap), np.int64)
            keys[:, :start] = self.keys[:, :start]
            known = np.zeros(cap, np.int64)
            known[:start] = self.known[:start]
            self.keys, self.known = keys, known
        rows = np.arange(start, stop)
        self.perm = np.concatenate([self.perm, rows])
        self.labels = np.concatenate([self.labels, lib.labels[rows].astype(np.int64)])
        block = lib.codes[start:stop]
        self.known[start:stop] = (block >= 0).sum(axis=1)
        for j in range(len(lib.features)):
            col = block[:, j]
            if j in self.numeric:
                self.keys[j, start:stop] = [
                    self._numeric_key(j, float(lib.nums[r, j]), int(c)) if c >= 0 else 0
                    for r, c in zip(rows, col)
                ]
            else:
                self.keys[j, start:stop] = col + 1
            size = int(lib.ncodes[j]) + 1
            counts = self.counts[j]
            if counts.size < size:
                counts = self.counts[j] = np.concatenate([counts, np.zeros(size - counts.size)])
            col = col[col >= 0]
            if col.size:
                counts += np.bincount(col, minlength=size)
                self.sizes[j] += col.size

    def _numeric_key(self, j: int, x: float, code: int) -> int:
        index = self._value_index[j]
        k = index.get(x)
        if k is None:
            k = index[x] = len(self.values[j])
            self.values[j].append(x)
            self.value_codes[j].append(code)
        return k + 1

    def value_probabilities(self) -> tuple[FloatArray, IntArray]:
        """P_ij as one flat table and per-feature offsets: the fraction of the examples
        knowing feature j whose code is k is ``flat[offsets[j] + k]``."""
        if self._probs is None:
            parts = [c / s if s else c for c, s in zip(self.counts, self.sizes)]
            offsets = np.cumsum([0] + [p.size for p in parts[:-1]]).astype(np.int64)
            self._probs = (np.concatenate(parts), offsets)
        return self._probs

    def not_class(self, c: int) -> BoolArray:
        """Mask over the positions of the examples of another class than ``c`` (with
        several classes seen to work on an example: not seen to work with ``c``)."""
        mask = self._not_class.get(c)
        if mask is None:
            lib = self.library
            mask = ~lib.works[self.perm, c] if lib.multiple else self.labels != c
            self._not_class[c] = mask
        return mask

    def squared_differences(self, j: int, value: Value) -> FloatArray:
        """The table of squared differences to ``value`` on feature ``j``, indexed by key
        (0: unknown, 0.25)."""
        lib = self.library
        code = lib.code_of(j, value)
        if j in self.numeric:  # as Library.column_difference, over the distinct values
            d = np.abs(np.array(self.values[j]) - float(value)) / lib.spans[j]
            diff = np.where(np.array(self.value_codes[j]) == code, 0.0, np.minimum(d, 1.0))
            table: FloatArray = np.concatenate([[0.5], diff]) ** 2
        else:  # 1 for another value, 0 for the same
            table = np.ones(int(lib.ncodes[j]) + 1)
            table[0] = _UNKNOWN_SQ
            if code >= 0:
                table[code + 1] = 0.0
        return table


class ColumnDistances:
    """The squared distances of every saved example (by position of the store) to one new
    example, updated per newly known feature (as
    :class:`~cslearn.learners.distance.Distances`: ``now`` is ``shared + 0.25 *
    missing``, ``low`` is ``shared``, ``high`` is ``shared + missing``).

    Attributes:
        shared: per position, the sum of squared differences over the new example's
            known features (0.5 where the saved example lacks one).
        missing: per position, the features the example knows that the new one does not.
    """

    def __init__(self, store: ColumnStore):
        self.store = store
        n = store.n
        self.known: set[str] = set()
        self.known_mask = np.zeros(len(store.library.features), bool)
        self.shared = np.zeros(n)
        # small integers: one byte each when they fit (a cheap update per feature)
        self.missing: IntArray = store.known[:n].astype(
            np.int8 if len(self.known_mask) < 128 else np.int64
        )
        self._buffer = np.empty(n)
        self.gone: IntArray = np.zeros(0, np.int64)

    def update(self, values: Mapping[str, Value]) -> None:
        lib, store, n = self.store.library, self.store, self.store.n
        for name, value in values.items():
            if name in self.known or name not in lib.index:
                continue
            self.known.add(name)
            j = lib.index[name]
            self.known_mask[j] = True
            keys = store.keys[j, :n]
            # every key indexes its table, so no bound check is needed ("clip")
            self.shared += np.take(store.squared_differences(j, value), keys, mode="clip")
            known = keys > 0
            np.subtract(
                self.missing,
                known.view(np.int8) if self.missing.dtype == np.int8 else known,
                out=self.missing,
            )

    def unavailable(self, names: Collection[str]) -> None:
        """Features the new object cannot be measured for: never missing (see
        :meth:`has_missing`)."""
        index = self.store.library.index
        self.gone = np.array(sorted(index[n] for n in names if n in index), np.int64)

    def class_low(self, excluded: IntArray) -> FloatArray:
        """Per class: the least ``shared`` among its examples (inf for the classes
        ``excluded`` and those without examples)."""
        store = self.store
        out = np.full(len(store.library.classes), np.inf)
        if store.base:
            out[store.segment_class] = np.minimum.reduceat(self.shared[: store.base], store.starts)
        if store.n > store.base:
            np.minimum.at(out, store.labels[store.base :], self.shared[store.base :])
        out[excluded] = np.inf
        return out

    def now_squared(self) -> FloatArray:
        """The squared distances with 0.5 for unknowns, at every position (in a buffer
        that the next call overwrites)."""
        out: FloatArray = np.multiply(self.missing, _UNKNOWN_SQ, out=self._buffer)
        return np.add(self.shared, out, out=out)

    def now(self, pos: IntArray) -> FloatArray:
        """The Euclidean distances (with 0.5 for unknowns) at positions ``pos``."""
        out: FloatArray = np.sqrt(self.shared[pos] + _UNKNOWN_SQ * self.missing[pos])
        return out

    def high(self, pos: IntArray) -> FloatArray:
        """The upper bounds of the Euclidean distances at positions ``pos``."""
        out: FloatArray = np.sqrt(self.shared[pos] + self.missing[pos])
        return out

    def has_missing(self, pos: IntArray) -> BoolArray:
        """Mask over ``pos``: the example knows a feature the new one lacks and can still
        measure."""
        missing = self.missing[pos]
        if self.gone.size:
            missing = missing - (self.store.keys[np.ix_(self.gone, pos)] > 0).sum(axis=0)
        out: BoolArray = missing > 0
        return out

    def missing_rows(self, rows: IntArray) -> BoolArray:
        """Bool (len(rows) x features) over library rows: known in the example, not in the
        new one, and not unavailable on it."""
        out: BoolArray = (self.store.library.codes[rows] >= 0) & ~self.known_mask[None, :]
        if self.gone.size:
            out[:, self.gone] = False
        return out
