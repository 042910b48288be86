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

``identify="distance"`` (the robot's default) identifies as the framework defines it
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

import numpy as np

from ..features import Feature
from ..framework import Learner, ObjectState
from ..library import Library, majority
from ..lookahead import (
    DEFAULT_BEAM,
    Lookahead,
    PathCosts,
    check_error_cost,
    check_lookahead,
    fuller_example,
    group_mates,
    useful_features,
)
from ..measures import TIE_TOLERANCE, choose, get_measure
from ..tree import CountCache, Node, build_tree, follow, gains_from_counts, node_step, signature
from .params import number_param


class CSID3(Learner):
    """CS-ID3. Args: features; ``measure`` (a name of :data:`cslearn.measures.MEASURES`);
    ``c`` the discrimination distance (0; ``inf`` measures every feature); ``fallback``
    ``"unknown"`` or ``"nearest"``; ``tie_tolerance`` the relative score difference
    under which two features tie and the one declared first wins; ``identify``
    ``"path"`` or ``"distance"`` (see the module doc); ``lookahead`` (0: greedy),
    ``lookahead_beam`` and ``error_cost`` (None) as the module doc says."""

    name = "cs-id3"
    CACHE_MIN = 64  # nodes with fewer examples are counted directly
    REEVALUATE = 0.05  # lookahead: a node's choice is searched again after 5 % more examples
    PARAMS = (
        "measure",
        "c",
        "fallback",
        "tie_tolerance",
        "identify",
        "lookahead",
        "lookahead_beam",
        "error_cost",
    )

    def __init__(
        self,
        features: Sequence[Feature],
        measure: str = "i2/c",
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
        identify: str = "path",
        lookahead: int = 0,
        lookahead_beam: int = DEFAULT_BEAM,
        error_cost: float | None = None,
    ):
        super().__init__(features)
        self._init_selection(lookahead, lookahead_beam, error_cost)
        if identify not in ("path", "distance"):
            raise ValueError(f"identify must be 'path' or 'distance', not {identify!r}")
        self.identify_mode = identify
        self.tie_tolerance = number_param(
            "tie_tolerance", tie_tolerance, 0.0, 1.0, meaning="relative score difference"
        )
        if fallback not in ("unknown", "nearest"):
            raise ValueError(f"fallback must be 'unknown' or 'nearest', not {fallback!r}")
        self.measure_name = measure
        self.measure = get_measure(measure)
        self.c = number_param("c", c, allow_inf=True, meaning="discrimination distance")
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
        if self.identify_mode == "distance":
            return self._identify_by_distance(state)
        notes = state.notes
        if notes.get("excluded") != state.excluded:
            # (Re)start at the root: after a failure, over the other classes only (Table 6, 4).
            notes.update(excluded=state.excluded, nearest=False)
            self._to_root(state)
        return notes

    def _identify_by_distance(self, state: ObjectState) -> dict:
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
        consistent, done = notes.get("consistent"), notes.get("consistent_cols", ())
        if consistent is None:
            consistent = np.arange(len(lib))
        for j, code in zip(known.tolist(), codes.tolist()):
            if j not in done:
                consistent = consistent[lib.codes[consistent, j] == code]
        notes.update(consistent=consistent, consistent_cols=tuple(known.tolist()))
        idx = lib.indices_without(state.excluded, consistent)
        idx_all, nearest = consistent, False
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
        key = tuple(zip(known.tolist(), codes.tolist()))
        notes.update(
            idx=idx, idx_all=idx_all, cand=cand, leaf=False, step=None, path=key, nearest=nearest
        )
        return notes

    def _to_root(self, state: ObjectState) -> None:
        """Start the path at the root, over the examples of the classes not excluded."""
        state.notes.update(
            idx=self.library.indices_without(state.excluded),
            idx_all=np.arange(len(self.library)),
            cand=np.arange(len(self.features)),
            leaf=False,
            step=None,
            path=(),
        )

    def predict(self, state: ObjectState, node: dict) -> str | None:
        if node["leaf"]:
            return majority(self.library, node["idx"])
        cand = node["cand"]

        def costs(positive: np.ndarray) -> np.ndarray:
            # Asked now (costs depend on state), and only for features that could be chosen.
            return np.array([state.cost(self.features[j].name) for j in cand[positive]], float)

        # After a failure the library differs (classes excluded), and a nearest-match path
        # is not the tree's: no memory of tests there.
        remember = not state.excluded and not node["nearest"]
        memory = self.memory if remember else {}
        lib = self.library
        keep = None
        if state.excluded:
            keep = np.array([c not in state.excluded for c in lib.classes], bool)
        if self.counts.library is not lib:  # the library object was replaced
            self.counts = CountCache(lib)
        g = None
        if node["idx"].size > self.CACHE_MIN and cand.size and node["idx_all"] is not None:
            table = self.counts.get(node["path"], node["idx_all"])
            g = gains_from_counts(table, cand, keep)
        chooser = self._lazy_chooser(state, node, keep) if self.searching else None
        step = node_step(
            lib,
            node["idx"],
            cand,
            self.measure,
            costs,
            self.tie_tolerance,
            memory.get(node["path"]),
            g,
            chooser=chooser,
        )
        if step.feature is not None and remember:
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
        if self.identify_mode == "distance":
            return  # identification starts again from every known value
        col = self.library.index[feature]
        value = state.values.get(feature)
        went = follow(self.library, node["idx"], col, value, self.fallback)
        if went.nearest and not node["nearest"]:
            # Table 6, step 3f: no saved description matches within the expected error.
            # Go back to step 2 matching by nearest value from now on; the features
            # measured so far cost 0, so the path is re-selected from them first.
            node["nearest"] = True
            self._to_root(state)
            return
        idx_all = node["idx_all"]
        if not went.leaf:
            idx_all = idx_all[self.library.codes[idx_all, col] == went.code]
        node.update(
            idx=went.idx,
            idx_all=idx_all,
            cand=node["cand"][node["cand"] != col],
            leaf=went.leaf,
            step=None,
            path=node["path"] + ((col, went.code),),
        )

    def discriminate(self, state: ObjectState, error: bool) -> str | None:
        if np.isinf(self.c):
            return state.next_of_all(self.features)  # c = infinity: every feature
        if not self.conflicting(state).size:
            return self._fuller_example(state, error)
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
            self._tree_cache = (
                self.library.version,
                build_tree(
                    self.library,
                    self.measure,
                    tolerance=self.tie_tolerance,
                    memory=self.memory,
                    chooser_for=self._tree_chooser if self.searching else None,
                ),
            )
        return self._tree_cache[1]

    # ---- selection options: lookahead and error cost (see the module doc) ---------------------
    def _init_selection(self, lookahead, beam, error_cost) -> None:
        self.lookahead, self.lookahead_beam = check_lookahead(lookahead, beam)
        self.error_cost = check_error_cost(error_cost)
        self._search = None  # made on first use (make_search), for this library
        self._mates = group_mates(self.features)
        self._choices: dict[tuple, tuple] = {}  # node -> lookahead choice (see _cached)

    @property
    def searching(self) -> bool:
        """Whether a search (:meth:`make_search`) chooses the tests instead of the measure."""
        return bool(self.lookahead)

    def make_search(self, library: Library):
        """The search that chooses tests when :attr:`searching`: the lookahead here; the
        learners of :mod:`cslearn.learners.classic` give their own (an object with the
        library as ``library`` and :meth:`Lookahead.choose`'s signature)."""
        return Lookahead(library, self.lookahead, self.lookahead_beam)

    def _cached(self, key_path, idx, preferred, costs: np.ndarray, decide):
        """A node's lookahead choice, kept while its examples grew by at most
        :data:`REEVALUATE` (relative) since it was made, with the same costs.

        Examples are only ever added, so a node's set grows; re-running the search for
        every new example would cost a search per node per object, for estimates that
        move by 1/n. A node whose set shrank (classes excluded), was renumbered (numeric
        merges) or grew beyond the margin is searched again.
        """
        lib = self.library
        if self._search is None or self._search.library is not lib:
            self._search = self.make_search(lib)
            self._choices.clear()
        key = (key_path, preferred, costs.tobytes())
        hit = self._choices.get(key)
        if hit is not None:
            layout, first, size, pos = hit
            n = idx.size
            if (
                layout == lib.layout
                and first == int(idx[0])
                and size <= n <= size * (1.0 + self.REEVALUATE)
            ):
                return pos
        if len(self._choices) > 50_000:
            self._choices.clear()
        pos = decide()
        self._choices[key] = (lib.layout, int(idx[0]), idx.size, pos)
        return pos

    def _lazy_chooser(self, state: ObjectState, node: dict, classes):
        """The lookahead choice at the object's node, with the probe's costs now
        (``classes``: the mask of classes not excluded, None for all)."""
        cand = node["cand"]
        now = np.full(len(self.features), np.inf)
        for j in cand.tolist():
            now[j] = state.cost(self.features[j].name)
        after = getattr(state.probe, "cost_after", None)
        rows = state.notes.setdefault("path_cost_rows", {}) if after is not None else None
        costs = PathCosts(self.features, now, after, rows)
        path = None if node["nearest"] else node["path"]
        return self._chooser(("lazy", node["path"]), now, costs, path, classes)

    def _greedy(self, g, costs: PathCosts, candidates, pref):
        """The paper's choice (the measure, I^2/C) where the lookahead has no significant
        gain to work with."""
        return lambda: choose(g, costs.now[candidates], self.measure, self.tie_tolerance, pref)

    def _tree_chooser(self, path: tuple, node_costs: np.ndarray):
        """The lookahead choice at a node of the full tree (base costs; a group on the path
        is paid)."""
        now = np.asarray(node_costs, float)
        if path:
            paid = self._mates[[c for c, _ in path]].any(axis=0)
            now = np.where(paid, 0.0, now)
        return self._chooser(("tree", path), now, PathCosts(self.features, now), path)

    def _chooser(self, key: tuple, now: np.ndarray, costs: PathCosts, path=None, classes=None):
        """The choice function a tree step calls: the lookahead's choice under ``costs``,
        memoised under ``key`` (see :meth:`_cached`), greedy where it finds no gain."""

        def chooser(idx, candidates, g, pref):
            return self._cached(
                key,
                idx,
                pref,
                now[candidates],
                lambda: self._search.choose(
                    idx,
                    candidates,
                    costs,
                    g,
                    pref,
                    fallback=self._greedy(g, costs, candidates, pref),
                    path=path,
                    classes=classes,
                ),
            )

        return chooser

    def _fuller_example(self, state: ObjectState, error: bool) -> str | None:
        if self.error_cost is None or not error:
            return None
        useful = state.notes.get("useful")
        if useful is None:
            useful = state.notes["useful"] = useful_features(self.library)
        return fuller_example(state, self.features, self.error_cost, error, useful)


class CSID3Lookahead(CSID3):
    """CS-ID3 with ``lookahead = 2`` by default: a name of its own (``cs-id3-la``) so that
    one scenario can run it beside the greedy CS-ID3 on the same objects. Same options as
    CS-ID3 (a robot scenario gives it the robot's ``identify = "distance"`` and
    ``fallback = "nearest"`` in ``[params.cs-id3-la]``)."""

    name = "cs-id3-la"

    def __init__(self, features: Sequence[Feature], lookahead: int = 2, **options):
        super().__init__(features, lookahead=lookahead, **options)
