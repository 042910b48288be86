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

Options used by the robot (Table 6): ``fallback="nearest"`` -- when a numeric value
matches no branch within its expected error, go back to the root (step 3f, "go to 2") and
follow the branch of the nearest value at every node from then on; the features measured
so far cost 0 there, so they are re-selected first. Numeric values merge within the
expected error in the library itself.

``identification="distance"`` (the robot's default) identifies as the framework defines it
(section 2, item 1; Table 2, d = 0) instead of by the path: the examples at the least
distance from *every* value known of the object, so the values a procedure reveals with
the selected feature (a D-Scan's Depth and Top-Hole? with its Height) count as well.
When some examples are consistent with all of them that least distance is 0 and they
are the ones identified; when none is, the best matched are (step 3f's nearest-neighbour
match), and selection goes on among the features not yet known. ``fallback`` plays no
part there. ``"path"`` (default) keeps the tree path, with which section 2.1.1 comes out
as printed.

Selection options beyond the paper (defaults off: the paper's CS-ID3):

* ``lookahead = k`` (0: greedy I^2/C) chooses the feature minimising the expected cost of
  classifying estimated over the library by a k-step search (:mod:`cslearn.lookahead`;
  ``lookahead_beam`` features expanded per node). Costs at the node are the probe's now;
  deeper, a procedure already on the hypothetical path costs 0 and the probe's
  ``cost_after`` (when it has one) prices moves along the path. The full tree compared
  for convergence is built with the same search (base costs), its decisions cached per
  node until the node's examples change.
* ``error_cost = E`` (None: not counted) is what a wrong first attempt costs (its
  recovery). After a prediction error the learner saves a fuller example: beyond the
  discrimination of Table 2 it measures the cheapest features still unknown while their
  total stays within E (c moves toward infinity as E grows; E >= every feature's cost
  sum is c = infinity). Rationale: one error costs E, and a complete example of the
  object that fooled the tree is what lets it find the test it lacked (the paper's
  section 5 remark on c = infinity). Runs then report ``total_cost_with_errors``.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..errors import InvalidTypeError
from ..features import Feature
from ..framework import Learner, Notes, ObjectState
from ..library import BoolArray, FloatArray, IntArray, Library, majority
from ..lookahead import (
    DEFAULT_BEAM,
    MAX_LOOKAHEAD,
    Lookahead,
    PathCosts,
    fuller_example,
    useful_features,
)
from ..measures import MEASURES, TIE_TOLERANCE, Measure, get_measure
from ..tree import (
    Chooser,
    CountCache,
    Node,
    Path,
    Step,
    build_tree,
    follow,
    gains_from_counts,
    node_step,
    signature,
)
from .choices import NodeChoices, Search
from .params import choice_param, integer_param, number_param, optional_number_param

#: ``identification``'s choices (see the module doc)
IDENTIFICATIONS = ("path", "distance")
#: ``fallback``'s choices (see :func:`cslearn.tree.follow`)
FALLBACKS = ("unknown", "nearest")


def _empty() -> IntArray:
    return np.zeros(0, dtype=np.int64)


@dataclass
class TreeNotes(Notes):
    """CS-ID3's notes on one object: the node of the tree being built for it (what
    :meth:`CSID3.identify` returns), and what it keeps from step to step.

    Attributes:
        idx: the examples at the node, of the classes not excluded.
        idx_all: the node's examples of every class (None: a nearest match, no node).
        cand: the feature columns not tested on the path.
        leaf: the node is a fallback leaf (no branch matched).
        step: the node's decision once predicted (a class, or a feature to test).
        path: the node's (column, branch code) pairs.
        nearest: matching by the nearest value from now on (Table 6, step 3f).
        excluded: the failed classes the path was started for (None: not started).
        consistent, consistent_cols: ``identification="distance"``: the examples
            consistent with the known values, and the columns already applied.
        useful: the features a fuller example measures (:func:`useful_features`).
        path_cost_rows: the lookahead's ``cost_after`` rows for this object.
    """

    idx: IntArray = field(default_factory=_empty)
    idx_all: IntArray | None = None
    cand: IntArray = field(default_factory=_empty)
    leaf: bool = False
    step: Step | None = None
    path: Path = ()
    nearest: bool = False
    excluded: frozenset[str] | None = None
    consistent: IntArray | None = None
    consistent_cols: tuple[int, ...] = ()
    useful: list[Feature] | None = None
    path_cost_rows: dict[int, FloatArray] | None = None


class CSID3(Learner[TreeNotes, TreeNotes]):
    """CS-ID3. Args: features; ``measure`` (a name of :data:`cslearn.measures.MEASURES`);
    ``c`` the discrimination distance (0; ``inf`` measures every feature); ``fallback``
    ``"unknown"`` or ``"nearest"``; ``tie_tolerance`` the relative score difference
    under which two features tie and the one declared first wins; ``identification``
    ``"path"`` or ``"distance"`` (see the module doc); ``lookahead`` (0: greedy),
    ``lookahead_beam`` and ``error_cost`` (None) as the module doc says.

    Every parameter is stored under its own name; :attr:`measure_fn` is the function
    ``measure`` names."""

    name = "cs-id3"
    CACHE_MIN = 64  # nodes with fewer examples are counted directly
    REEVALUATE = 0.05  # lookahead: a node's choice is searched again after 5 % more examples

    def __init__(
        self,
        features: Sequence[Feature],
        measure: str = "i2/c",
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
        identification: str = "path",
        lookahead: int = 0,
        lookahead_beam: int = DEFAULT_BEAM,
        error_cost: float | None = None,
    ):
        super().__init__(features)
        self.lookahead = integer_param("lookahead", lookahead, 0, MAX_LOOKAHEAD)
        self.lookahead_beam = integer_param("lookahead_beam", lookahead_beam, 1, 64)
        self.error_cost = optional_number_param("error_cost", error_cost, "cost of an error")
        self.identification = choice_param("identification", identification, IDENTIFICATIONS)
        self.tie_tolerance = number_param(
            "tie_tolerance", tie_tolerance, 0.0, 1.0, meaning="relative score difference"
        )
        self.fallback = choice_param("fallback", fallback, FALLBACKS)
        if not isinstance(measure, str):
            raise InvalidTypeError(f"measure must be one of {', '.join(MEASURES)}, not {measure!r}")
        self.measure = measure
        self.measure_fn: Measure = get_measure(measure)
        self.c = number_param("c", c, allow_inf=True, meaning="discrimination distance")
        self._tree_cache: tuple[int, Node] | None = None
        # path -> column tested there last time; a test is kept unless another is clearly
        # better (see cslearn.measures.choose), so the tree can converge.
        self.memory: dict[Path, int] = {}
        self.counts = CountCache(self.library)
        self.choices = NodeChoices(self, self.REEVALUATE)

    # ---- the five functions -----------------------------------------------------------------
    def new_notes(self) -> TreeNotes:
        return TreeNotes()

    def identify(self, state: ObjectState[TreeNotes]) -> TreeNotes:
        if self.identification == "distance":
            return self._identify_by_distance(state)
        notes = state.notes
        if notes.excluded != state.excluded:
            # (Re)start at the root: after a failure, over the other classes only (Table 6, 4).
            notes.excluded, notes.nearest = state.excluded, False
            self._to_root(state)
        return notes

    def _identify_by_distance(self, state: ObjectState[TreeNotes]) -> TreeNotes:
        """The framework's identification with d = 0 (section 2, Table 2): the examples at
        the least distance from every value known of the new object -- the ones consistent
        with all of them (distance 0) when there are any, else the best matched (Table 6,
        step 3f: nearest-neighbour match)."""
        lib, notes = self.library, state.notes
        values = {k: v for k, v in state.values.items() if k in lib.index}
        known = np.array(sorted(lib.index[k] for k in values), dtype=np.int64)
        codes = np.array(
            [lib.code_of(int(j), values[self.features[j].name]) for j in known], dtype=np.int64
        )
        # Distance 0 is having every known value: the examples (every class) of the node of
        # a path over the known (feature, value code) pairs, in any order. Kept from step
        # to step (it only shrinks as values become known); the pair set keys the count
        # cache (failed classes masked when read) and the test memory.
        consistent, done = notes.consistent, notes.consistent_cols
        if consistent is None:
            consistent = np.arange(len(lib))
        for j, code in zip(known.tolist(), codes.tolist()):
            if j not in done:
                consistent = consistent[lib.codes[consistent, j] == code]
        notes.consistent, notes.consistent_cols = consistent, tuple(known.tolist())
        idx = lib.indices_without(state.excluded, consistent)
        idx_all: IntArray | None = consistent
        nearest = False
        if not idx.size:  # none consistent: the best matched
            idx = lib.indices_without(state.excluded)
            if idx.size and values:
                _, diff = lib.differences(values, idx)
                dist = (diff**2).sum(axis=1)
                idx = idx[dist <= dist.min() + 1e-12]
            idx_all, nearest = None, True
        # Features asked for but not given (a probe may not know one) are not asked again.
        asked = [lib.index[k] for k in state.tried if k in lib.index]
        cand = np.setdiff1d(np.arange(len(self.features)), np.union1d(known, asked))
        notes.idx, notes.idx_all, notes.cand = idx, idx_all, cand
        notes.leaf, notes.step, notes.nearest = False, None, nearest
        notes.path = tuple(zip(known.tolist(), codes.tolist()))
        return notes

    def _to_root(self, state: ObjectState[TreeNotes]) -> None:
        """Start the path at the root, over the examples of the classes not excluded."""
        notes = state.notes
        notes.idx = self.library.indices_without(state.excluded)
        notes.idx_all = np.arange(len(self.library))
        notes.cand = np.arange(len(self.features))
        if state.unavailable:  # measured before, nothing to learn from asking again
            gone = [self.library.index[k] for k in state.unavailable if k in self.library.index]
            notes.cand = np.setdiff1d(notes.cand, gone)
        notes.leaf, notes.step, notes.path = False, None, ()

    def predict(self, state: ObjectState[TreeNotes], node: TreeNotes) -> str | None:
        if node.leaf:
            return majority(self.library, node.idx)
        cand = node.cand

        def costs(positive: BoolArray) -> FloatArray:
            # Asked now (costs depend on state), and only for features that could be chosen.
            return np.array([state.cost(self.features[j].name) for j in cand[positive]], float)

        # After a failure the library differs (classes excluded), and a nearest-match path
        # is not the tree's: no memory of tests there.
        remember = not state.excluded and not node.nearest
        memory = self.memory if remember else {}
        lib = self.library
        keep = None
        if state.excluded:
            keep = np.array([c not in state.excluded for c in lib.classes], bool)
        if self.counts.library is not lib:  # the library object was replaced
            self.counts = CountCache(lib)
        g = None
        if node.idx.size > self.CACHE_MIN and cand.size and node.idx_all is not None:
            table = self.counts.get(node.path, node.idx_all)
            g = gains_from_counts(table, cand, keep)
        chooser = self._lazy_chooser(state, node, keep) if self.searching else None
        step = node_step(
            lib,
            node.idx,
            cand,
            self.measure_fn,
            costs,
            self.tie_tolerance,
            memory.get(node.path),
            g,
            chooser=chooser,
        )
        if step.feature is not None and remember:
            self.memory[node.path] = step.feature
        node.step = step
        return step.label if step.feature is None else None

    def select(self, state: ObjectState[TreeNotes], node: TreeNotes) -> str | None:
        step = node.step
        if step is None or step.feature is None:
            return None
        return self.features[step.feature].name

    def measured(self, state: ObjectState[TreeNotes], feature: str) -> None:
        node = state.notes
        if self.identification == "distance":
            return  # identification starts again from every known value
        col = self.library.index[feature]
        value = state.values.get(feature)
        went = follow(self.library, node.idx, col, value, self.fallback)
        if went.nearest and not node.nearest:
            # Table 6, step 3f: no saved description matches within the expected error.
            # Go back to step 2 matching by nearest value from now on; the features
            # measured so far cost 0, so the path is re-selected from them first.
            node.nearest = True
            self._to_root(state)
            return
        idx_all = node.idx_all
        if not went.leaf and idx_all is not None:
            idx_all = idx_all[self.library.codes[idx_all, col] == went.code]
        node.idx, node.idx_all = went.idx, idx_all
        node.cand = node.cand[node.cand != col]
        node.leaf, node.step = went.leaf, None
        node.path = node.path + ((col, -1 if went.code is None else went.code),)

    def discriminate(self, state: ObjectState[TreeNotes], error: bool) -> str | None:
        if np.isinf(self.c):
            return state.next_of_all(self.features)  # c = infinity: every feature
        if not self.conflicting(state).size:
            return self._fuller_example(state, error)
        return state.cheapest(self.features)

    def update(self, state: ObjectState[TreeNotes], error: bool) -> bool:
        self.library.add(self.new_example(state))
        self.counts.added()
        return True

    def description(self) -> Hashable:
        return signature(self.tree())

    # ---- helpers ------------------------------------------------------------------------------
    def conflicting(self, state: ObjectState[TreeNotes]) -> IntArray:
        """Saved examples of another class within distance ``c`` of the new example.

        The distance is taken over the new example's features, with 0.5 where the saved
        example lacks the feature, so with c = 0 a conflicting example is one that has every
        value the new example has (and possibly more).
        """
        lib = self.library
        if not len(lib) or state.correct is None:
            return np.zeros(0, dtype=np.int64)
        other = np.flatnonzero(~lib.agreeing(state.worked))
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
        near: IntArray = other[dist <= self.c + 1e-9]
        return near

    def tree(self) -> Node:
        """The full tree this learner would build from its library (base feature costs)."""
        if self._tree_cache is None or self._tree_cache[0] != self.library.version:
            self._tree_cache = (
                self.library.version,
                build_tree(
                    self.library,
                    self.measure_fn,
                    tolerance=self.tie_tolerance,
                    memory=self.memory,
                    chooser_for=self.choices.tree_chooser if self.searching else None,
                ),
            )
        return self._tree_cache[1]

    # ---- selection options: lookahead and error cost (see the module doc) ---------------------
    @property
    def searching(self) -> bool:
        """Whether a search (:meth:`make_search`) chooses the tests instead of the measure."""
        return bool(self.lookahead)

    def make_search(self, library: Library) -> Search:
        """The search that chooses tests when :attr:`searching`: the lookahead here (a
        subclass may give its own: an object with the library as ``library`` and
        :meth:`Lookahead.choose`'s signature)."""
        return Lookahead(library, self.lookahead, self.lookahead_beam)

    def _lazy_chooser(
        self, state: ObjectState[TreeNotes], node: TreeNotes, classes: BoolArray | None
    ) -> Chooser:
        """The lookahead choice at the object's node, with the probe's costs now
        (``classes``: the mask of classes not excluded, None for all)."""
        now = np.full(len(self.features), np.inf)
        for j in node.cand.tolist():
            now[j] = state.cost(self.features[j].name)
        after = getattr(state.probe, "cost_after", None)
        rows = None
        if after is not None:
            if state.notes.path_cost_rows is None:
                state.notes.path_cost_rows = {}
            rows = state.notes.path_cost_rows
        costs = PathCosts(self.features, now, after, rows)
        path = None if node.nearest else node.path
        return self.choices.chooser(("lazy", node.path), now, costs, path, classes)

    def _fuller_example(self, state: ObjectState[TreeNotes], error: bool) -> str | None:
        if self.error_cost is None or not error:
            return None
        useful = state.notes.useful
        if useful is None:
            useful = state.notes.useful = useful_features(self.library)
        return fuller_example(state, self.features, self.error_cost, error, useful)


class CSID3Lookahead(CSID3):
    """CS-ID3 with ``lookahead = 2`` by default: a name of its own (``cs-id3-la``) so that
    one scenario can run it beside the greedy CS-ID3 on the same objects. Same options as
    CS-ID3 (a robot scenario gives it the robot's ``identification = "distance"`` and
    ``fallback = "nearest"`` in ``[params.cs-id3-la]``)."""

    name = "cs-id3-la"

    def __init__(
        self,
        features: Sequence[Feature],
        measure: str = "i2/c",
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
        identification: str = "path",
        lookahead: int = 2,
        lookahead_beam: int = DEFAULT_BEAM,
        error_cost: float | None = None,
    ):
        super().__init__(
            features,
            measure=measure,
            c=c,
            fallback=fallback,
            tie_tolerance=tie_tolerance,
            identification=identification,
            lookahead=lookahead,
            lookahead_beam=lookahead_beam,
            error_cost=error_cost,
        )
