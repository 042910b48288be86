"""CS-ID3 (Table 2, section 2.1): a lazy, cost-sensitive ID3 over partial examples.

The five functions:

* identify -- the examples at the current node of the tree being built for this object
  (distance 0: d = 0), starting at the root over the examples of the classes not excluded;
* predict -- one class left, or no feature with I > 0: the most common class (ties:
  alphabetical); an empty library gives no prediction;
* select -- the feature maximising the selection measure (I^2/C by default) with costs
  asked from the probe now; known features cost 0 and so come first when informative;
* discriminate -- while a saved example of another class has every value the new example
  has (distance <= c, c = 0), measure the next cheapest feature (Table 6, step 5);
* update -- save every example.

Only the path that classifies the current object is built (lazy evaluation). The
description compared for convergence is the full tree built from the library with the
features' base costs (:func:`cslearn.tree.build_tree`).

Options used by the robot (Table 6): ``fallback="nearest"`` follows the branch of the
nearest numeric value when no branch matches; numeric values merge within the expected
error in the library itself.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence

import numpy as np

from ..features import Feature
from ..framework import Learner, ObjectState
from ..library import majority
from ..measures import TIE_TOLERANCE, get_measure
from ..tree import CountCache, Node, build_tree, follow, gains_from_counts, node_step, signature


class CSID3(Learner):
    """CS-ID3. Args: features; ``measure`` (a name of :data:`cslearn.measures.MEASURES`);
    ``c`` the discrimination distance (0; ``inf`` measures every feature); ``fallback``
    ``"unknown"`` or ``"nearest"``; ``tie_tolerance`` the relative score difference
    under which two features tie and the one declared first wins."""

    name = "cs-id3"
    CACHE_MIN = 64  # nodes with fewer examples are counted directly
    PARAMS = ("measure", "c", "fallback", "tie_tolerance")

    def __init__(
        self,
        features: Sequence[Feature],
        measure: str = "i2/c",
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
    ):
        super().__init__(features)
        self.tie_tolerance = float(tie_tolerance)
        if fallback not in ("unknown", "nearest"):
            raise ValueError(f"fallback must be 'unknown' or 'nearest', not {fallback!r}")
        self.measure_name = measure
        self.measure = get_measure(measure)
        self.c = float(c)
        self.fallback = fallback
        self._tree_cache: tuple[int, Node] | None = None
        # path -> column tested there last time; a test is kept unless another is clearly
        # better (see cslearn.measures.choose), so the tree can converge.
        self.memory: dict[tuple, int] = {}
        self.counts = CountCache(self.library)

    # ---- the five functions -----------------------------------------------------------------
    def start(self, state: ObjectState) -> None:
        state.notes.clear()

    def identify(self, state: ObjectState) -> dict:
        notes = state.notes
        if notes.get("excluded") != state.excluded:
            # (Re)start at the root: after a failure, over the other classes only (Table 6, 4).
            notes.update(
                excluded=state.excluded,
                idx=self.library.indices_without(state.excluded),
                idx_all=np.arange(len(self.library)),
                cand=np.arange(len(self.features)),
                leaf=False,
                step=None,
                path=(),
            )
        return notes

    def predict(self, state: ObjectState, node: dict) -> str | None:
        if node["leaf"]:
            return majority(self.library, node["idx"])
        cand = node["cand"]

        def costs(positive: np.ndarray) -> np.ndarray:
            # Asked now (costs depend on state), and only for features that could be chosen.
            return np.array([state.cost(self.features[j].name) for j in cand[positive]], float)

        # After a failure the library differs (classes excluded): no memory of tests there.
        memory = self.memory if not state.excluded else {}
        lib = self.library
        keep = None
        if state.excluded:
            keep = np.array([c not in state.excluded for c in lib.classes], bool)
        if self.counts.library is not lib:  # the library object was replaced
            self.counts = CountCache(lib)
        g = None
        if node["idx"].size > self.CACHE_MIN and cand.size:
            table = self.counts.get(node["path"], node["idx_all"])
            g = gains_from_counts(table, cand, keep)
        step = node_step(lib, node["idx"], cand, self.measure, costs,
                         self.tie_tolerance, memory.get(node["path"]), g)
        if step.feature is not None and not state.excluded:
            self.memory[node["path"]] = step.feature
        node["step"] = step
        return step.label if step.feature is None else None

    def select(self, state: ObjectState, node: dict) -> str | None:
        step = node.get("step")
        if step is None or step.feature is None:
            return None
        return self.features[step.feature].name

    def measured(self, state: ObjectState, feature: str) -> None:
        node = state.notes
        col = self.library.index[feature]
        value = state.values.get(feature)
        went = follow(self.library, node["idx"], col, value, self.fallback)
        idx_all = node["idx_all"]
        if not went.leaf:
            idx_all = idx_all[self.library.codes[idx_all, col] == went.code]
        node.update(idx=went.idx, idx_all=idx_all, cand=node["cand"][node["cand"] != col],
                    leaf=went.leaf, step=None, path=node["path"] + ((col, went.code),))

    def discriminate(self, state: ObjectState, error: bool) -> str | None:
        if np.isinf(self.c):
            return state.next_of_all(self.features)  # c = infinity: every feature
        if not self.conflicting(state).size:
            return None
        return state.cheapest(self.features)

    def update(self, state: ObjectState, error: bool) -> bool:
        self.library.add(self.new_example(state))
        self.counts.added()
        return True

    def description(self) -> Hashable:
        return signature(self.tree())

    # ---- helpers ------------------------------------------------------------------------------
    def conflicting(self, state: ObjectState) -> np.ndarray:
        """Saved examples of another class within distance ``c`` of the new example.

        The distance is taken over the new example's features, with 0.5 where the saved
        example lacks the feature, so with c = 0 a conflicting example is one that has every
        value the new example has (and possibly more).
        """
        lib = self.library
        if not len(lib) or state.correct is None:
            return np.zeros(0, dtype=np.int64)
        other = np.flatnonzero(lib.labels != lib.class_index.get(state.correct, -1))
        values = {k: v for k, v in state.values.items() if k in lib.index}
        if self.c == 0.0:
            # Fast path: keep the examples that have every value the new example has.
            for name, value in values.items():
                col = lib.index[name]
                other = other[lib.codes[other, col] == lib.code_of(col, value)]
                if not other.size:
                    break
            return other
        _, diff = lib.differences(values, other)
        dist = np.sqrt((diff**2).sum(axis=1))
        return other[dist <= self.c + 1e-9]

    def tree(self) -> Node:
        """The full tree this learner would build from its library (base feature costs)."""
        if self._tree_cache is None or self._tree_cache[0] != self.library.version:
            self._tree_cache = (self.library.version, build_tree(
                self.library, self.measure, tolerance=self.tie_tolerance, memory=self.memory))
        return self._tree_cache[1]
