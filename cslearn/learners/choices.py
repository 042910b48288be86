"""CS-ID3's lookahead choices at tree nodes (option ``lookahead``), memoised per node.

The search itself is :class:`cslearn.lookahead.Lookahead`; this keeps one per library,
builds the choice functions a tree step calls (:data:`cslearn.tree.Chooser`) for the
object's node (the probe's costs now) and for the nodes of the full tree (base costs,
a group on the path paid), and remembers each node's choice while its examples grow by
less than ``reevaluate`` (relative).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol

import numpy as np

from ..features import Feature
from ..library import BoolArray, FloatArray, IntArray, Library
from ..lookahead import PathCosts, group_mates
from ..measures import Measure, choose
from ..tree import Chooser, Path


class Search(Protocol):
    """A search that chooses a node's test (:class:`cslearn.lookahead.Lookahead` is one)."""

    library: Library

    def choose(
        self,
        idx: IntArray,
        cand: IntArray,
        costs: PathCosts,
        g: FloatArray | None = None,
        preferred: int | None = None,
        *,
        fallback: Callable[[], int | None] | None = None,
        path: Path | None = None,
        classes: BoolArray | None = None,
    ) -> int | None: ...


class SearchingLearner(Protocol):
    """What :class:`NodeChoices` reads of its learner (CS-ID3's parameters)."""

    features: list[Feature]
    library: Library
    measure_fn: Measure
    tie_tolerance: float

    def make_search(self, library: Library) -> Search: ...


class NodeChoices:
    """The lookahead's choices for one learner (see the module doc)."""

    def __init__(self, learner: SearchingLearner, reevaluate: float):
        self.learner = learner
        self.reevaluate = reevaluate
        self.search: Search | None = None  # made on first use, for the learner's library
        self.mates = group_mates(learner.features)
        # node key -> (library layout, first example, examples, choice)
        self.memo: dict[tuple[Any, ...], tuple[int, int, int, int | None]] = {}

    def cached(
        self,
        key_path: tuple[Any, ...],
        idx: IntArray,
        preferred: int | None,
        costs: FloatArray,
        decide: Callable[[], int | None],
    ) -> int | None:
        """A node's lookahead choice, kept while its examples grew by at most
        ``reevaluate`` (relative) since it was made, with the same costs.

        Examples are only ever added, so a node's set grows; re-running the search for
        every new example would cost a search per node per object, for estimates that
        move by 1/n. A node whose set shrank (classes excluded), was renumbered (numeric
        merges) or grew beyond the margin is searched again.
        """
        self.current_search()
        lib = self.learner.library
        key = (key_path, preferred, costs.tobytes())
        hit = self.memo.get(key)
        if hit is not None:
            layout, first, size, pos = hit
            n = idx.size
            if (
                layout == lib.layout
                and first == int(idx[0])
                and size <= n <= size * (1.0 + self.reevaluate)
            ):
                return pos
        if len(self.memo) > 50_000:
            self.memo.clear()
        pos = decide()
        self.memo[key] = (lib.layout, int(idx[0]), idx.size, pos)
        return pos

    def current_search(self) -> Search:
        """The search over the learner's library now (made again when it was replaced)."""
        lib = self.learner.library
        if self.search is None or self.search.library is not lib:
            self.search = self.learner.make_search(lib)
            self.memo.clear()
        return self.search

    def greedy(
        self, g: FloatArray, costs: PathCosts, candidates: IntArray, pref: int | None
    ) -> Callable[[], int | None]:
        """The paper's choice (the measure, I^2/C) where the lookahead has no significant
        gain to work with."""
        measure, tolerance = self.learner.measure_fn, self.learner.tie_tolerance
        return lambda: choose(g, costs.now[candidates], measure, tolerance, pref)

    def tree_chooser(self, path: Path, node_costs: FloatArray) -> Chooser:
        """The lookahead choice at a node of the full tree (base costs; a group on the path
        is paid)."""
        now = np.asarray(node_costs, float)
        if path:
            paid = self.mates[[c for c, _ in path]].any(axis=0)
            now = np.where(paid, 0.0, now)
        return self.chooser(("tree", path), now, PathCosts(self.learner.features, now), path)

    def chooser(
        self,
        key: tuple[Any, ...],
        now: FloatArray,
        costs: PathCosts,
        path: Path | None = None,
        classes: BoolArray | None = None,
    ) -> Chooser:
        """The choice function a tree step calls: the lookahead's choice under ``costs``,
        memoised under ``key`` (see :meth:`cached`), greedy where it finds no gain."""

        def choice(
            idx: IntArray, candidates: IntArray, g: FloatArray, pref: int | None
        ) -> int | None:
            return self.cached(
                key,
                idx,
                pref,
                now[candidates],
                lambda: self.current_search().choose(
                    idx,
                    candidates,
                    costs,
                    g,
                    pref,
                    fallback=self.greedy(g, costs, candidates, pref),
                    path=path,
                    classes=classes,
                ),
            )

        return choice


__all__ = ["NodeChoices", "Search", "SearchingLearner"]
