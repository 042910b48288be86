"""Minimum total cost tree (Ling, Yang, Wang & Zhang 2004, "Decision trees with minimal
costs", ICML): a tree that splits on the test which most reduces the *total* cost of the
training examples -- the tests they pay plus the misclassifications they suffer -- and
stops where no test reduces it.

At a node with examples S (n of them), with every misclassification costing E (the
scenario's ``error_cost``; one cost for every pair of classes), the cost of a leaf is::

    L(S) = E * (n - n_majority(S))

and the cost of splitting on F, whose cost is C(F) now (0 once known or paid)::

    T(S, F) = C(F) * n_known(F) + Σ_v L(S_v) + E * (n_unknown - n_unknown,majority(S))

S_v the examples knowing value v of F; the examples lacking F stay at the node (Ling et
al.'s "internal node" strategy for missing values: they are not passed down, and are
classified by the node's majority class). The test of greatest reduction
L(S) - T(S, F) > 0 is chosen (ties within ``tie_tolerance`` of the best: the node's
previous test, else the first declared); none positive: a leaf. E is what makes the tree
grow: with a small E a costly test is not worth its errors saved.

The rest is CS-ID3's loop (lazy path, memory, discrimination, saving every example). The
same E drives the fuller example after an error and the reported total cost with errors.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..errors import InvalidValueError
from ..features import Feature
from ..library import Library
from ..lookahead import PathCosts
from ..measures import TIE_TOLERANCE
from .cs_id3 import CSID3

DEFAULT_ERROR_COST = 1000.0


def leaf_cost(labels: np.ndarray, k: int, error_cost: float) -> float:
    """L(S): ``error_cost`` per example not of the most common class among ``labels``."""
    if labels.size == 0:
        return 0.0
    return float(error_cost * (labels.size - np.bincount(labels, minlength=k).max()))


def split_costs(
    library: Library, idx: np.ndarray, cand: np.ndarray, cost: np.ndarray, error_cost: float
) -> np.ndarray:
    """T(S, F) for every column of ``cand`` (costs ``cost``) over the examples ``idx``."""
    k = len(library.classes)
    y = library.labels[idx].astype(np.int64)
    node_major = int(np.bincount(y, minlength=k).argmax()) if y.size else 0
    out = np.empty(cand.size)
    for r, col in enumerate(cand.tolist()):
        codes = library.codes[idx, col].astype(np.int64)
        known = codes >= 0
        width = int(codes.max(initial=-1)) + 1
        table = np.bincount(codes[known] * k + y[known], minlength=width * k).reshape(width, k)
        wrong_known = float((table.sum(axis=1) - table.max(axis=1, initial=0)).sum())
        unknown = y[~known]
        wrong_unknown = float(unknown.size - np.count_nonzero(unknown == node_major))
        out[r] = cost[r] * known.sum() + error_cost * (wrong_known + wrong_unknown)
    return out


class MinCostSearch:
    """Ling et al.'s choice at a node: the greatest positive reduction of total cost."""

    def __init__(self, library: Library, error_cost: float, tolerance: float = TIE_TOLERANCE):
        self.library = library
        self.error_cost = error_cost
        self.tolerance = tolerance

    def choose(
        self,
        idx: np.ndarray,
        cand: np.ndarray,
        costs: PathCosts,
        g: np.ndarray | None = None,
        preferred: int | None = None,
        fallback: Callable[[], int | None] | None = None,
        path: object = None,
        classes: object = None,
    ) -> int | None:
        """Position (into ``cand``) of the test to split on, or None (a leaf)."""
        if not idx.size or not cand.size:
            return None
        lib = self.library
        leaf = leaf_cost(lib.labels[idx].astype(np.int64), len(lib.classes), self.error_cost)
        c = costs.at(())[cand]
        finite = np.isfinite(c)
        reduction = np.full(cand.size, -np.inf)
        if finite.any():
            reduction[finite] = leaf - split_costs(
                lib, idx, cand[finite], c[finite], self.error_cost
            )
        best = float(reduction.max())
        if not best > 1e-9:
            return None
        tied = reduction >= best * (1.0 - self.tolerance) - 1e-9
        if preferred is not None and 0 <= preferred < cand.size and tied[preferred]:
            return int(preferred)
        return int(np.flatnonzero(tied)[0])


class MinCost(CSID3):
    """The minimum total cost tree: ``error_cost`` E (default 1000) is what one
    misclassification costs; ``c``, ``fallback``, ``tie_tolerance`` and ``identification`` as
    CS-ID3's."""

    name = "mincost"

    def __init__(
        self,
        features: Sequence[Feature],
        error_cost: float = DEFAULT_ERROR_COST,
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
        identification: str = "path",
    ):
        super().__init__(
            features,
            c=c,
            fallback=fallback,
            tie_tolerance=tie_tolerance,
            identification=identification,
            error_cost=error_cost,
        )
        if self.error_cost is None:  # the check lets None through; this learner needs E
            raise InvalidValueError("error_cost of mincost must be a finite number >= 0, not None")
        self.total_error_cost: float = self.error_cost

    @property
    def searching(self) -> bool:
        return True

    def make_search(self, library: Library) -> MinCostSearch:
        return MinCostSearch(library, self.total_error_cost, self.tie_tolerance)
