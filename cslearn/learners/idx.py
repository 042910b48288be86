"""IDX (Norton 1989, "Generating better decision trees", IJCAI-89): a cost-sensitive
ID3 that chooses by information gained per unit of cost, ΔI / C, looking ``depth`` tests
ahead.

With ``depth = 1`` the test is the one of greatest ΔI(F) / C(F) (Norton's greedy rule).
With ``depth = n`` every candidate F is scored by the best subtree of n levels rooted at
it, as the ratio of the information that subtree gains to what it costs, both expected
over the node's examples S::

    G_n(S, F) = ΔI_S(F) + Σ_v p_v G_{n-1}(S_v, F*_v)
    K_n(S, F) = C(F)    + Σ_v p_v K_{n-1}(S_v, F*_v)
    F*_v      = argmax_G  G_{n-1}(S_v, G) / K_{n-1}(S_v, G)     (G_0 = K_0 = 0)

and the test of greatest G_n / K_n wins (ties within ``tie_tolerance``: the test this
node had before, else the first declared, as :func:`cslearn.measures.choose`). S_v are
the examples knowing F's value v and p_v = |S_v| / |S| (examples lacking F gain nothing
further, as in :mod:`cslearn.tree`'s gain). Below the node, a feature of a group tested
above costs 0 and the probe's ``cost_after`` prices moves (:class:`~cslearn.lookahead.PathCosts`).
Only the ``beam`` best candidates by ΔI / C are expanded at each level (bounded work).

The rest is CS-ID3's loop (lazy path, memory, discrimination, ``error_cost``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..features import Feature
from ..library import Library
from ..lookahead import PathCosts
from ..measures import GAIN_EPS, TIE_TOLERANCE, choose, norton
from ..tree import gains
from .cs_id3 import CSID3
from .params import integer_param

MAX_DEPTH = 4
DEFAULT_BEAM = 8


class NortonSearch:
    """The n-step ΔI / C choice of IDX over one library (see the module doc)."""

    def __init__(
        self, library: Library, depth: int, beam: int = DEFAULT_BEAM, tolerance: float = 0.1
    ):
        self.library = library
        self.depth = depth
        self.beam = beam
        self.tolerance = tolerance
        self.evaluations = 0  # subtrees scored, for benchmarks

    def subtree(
        self, idx: np.ndarray, cand: np.ndarray, trail: tuple[int, ...], costs: PathCosts, n: int
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(positions into ``cand`` expanded, their G_n, their K_n) at the examples
        ``idx`` after the hypothetical tests ``trail``."""
        g = gains(self.library, idx, cand)
        c = costs.at(trail)[cand]
        ok = np.flatnonzero(g > GAIN_EPS)
        if not ok.size:
            return ok, np.zeros(0), np.zeros(0)
        with np.errstate(divide="ignore"):
            ratio = norton(g[ok], c[ok])
        pick = ok[np.argsort(-ratio, kind="stable")[: self.beam]]
        big_g, big_k = g[pick].astype(float), c[pick].astype(float)
        if n <= 1:
            return pick, big_g, big_k
        codes = self.library.codes
        for r, p in enumerate(pick.tolist()):
            col = int(cand[p])
            rest = cand[cand != col]
            values = codes[idx, col]
            for v in np.unique(values[values >= 0]).tolist():
                child = idx[values == v]
                self.evaluations += 1
                pos, cg, ck = self.subtree(child, rest, (*trail, col), costs, n - 1)
                if not pos.size:
                    continue
                best = choose(cg, ck, norton, 0.0)
                if best is None:
                    continue
                share = child.size / idx.size
                big_g[r] += share * cg[best]
                big_k[r] += share * ck[best]
        return pick, big_g, big_k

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
        """Position (into ``cand``) of the test of greatest G_n / K_n, or None (a leaf)."""
        pick, big_g, big_k = self.subtree(idx, cand, (), costs, self.depth)
        if not pick.size:
            return None
        pref = None
        if preferred is not None:
            hit = np.flatnonzero(pick == preferred)
            pref = int(hit[0]) if hit.size else None
        best = choose(big_g, big_k, norton, self.tolerance, pref)
        return None if best is None else int(pick[best])


class IDX(CSID3):
    """IDX: CS-ID3's loop choosing by ΔI / C with ``depth`` tests of lookahead (1: the
    greedy ratio) and ``beam`` candidates expanded per level; ``c``, ``fallback``,
    ``tie_tolerance``, ``identification`` and ``error_cost`` as CS-ID3's."""

    name = "idx"

    def __init__(
        self,
        features: Sequence[Feature],
        depth: int = 2,
        beam: int = DEFAULT_BEAM,
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
        identification: str = "path",
        error_cost: float | None = None,
    ):
        super().__init__(
            features,
            measure="i/c",
            c=c,
            fallback=fallback,
            tie_tolerance=tie_tolerance,
            identification=identification,
            error_cost=error_cost,
        )
        self.depth = integer_param("depth", depth, 1, MAX_DEPTH, meaning="lookahead tests")
        self.beam = integer_param("beam", beam, 1, 64, meaning="candidates expanded")

    @property
    def searching(self) -> bool:
        return self.depth > 1

    def make_search(self, library: Library) -> NortonSearch:
        return NortonSearch(library, self.depth, self.beam, self.tie_tolerance)
