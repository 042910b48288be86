"""CS-OPT: the test of the minimum expected-cost tree over the library, found exactly by
dynamic programming with branch and bound (as optimal decision-tree solvers such as
DL8.5 and MurTree search: memoised sub-problems, bounds that prune), within a bounded
amount of work per decision.

At the node being decided, S is the library read as rules, as the lookahead reads it
(:mod:`cslearn.lookahead`: every saved example consistent with the path, an example
lacking a split in every branch with its weight shared by the branch frequencies p_v,
refuted examples dropped). The expected cost of classifying from S is::

    V(S) = L(S)                                  when S is a leaf (below)
    V(S) = min_F  C_P(F) + Σ_v p_v V(S_v)        otherwise (minimum over the candidates)

C_P(F) the cost of F after the tests P above (0 for a feature of a group on P; the
probe's ``cost_after`` prices moves, :class:`~cslearn.lookahead.PathCosts`). S is a leaf
when its class entropy is 0, when its minority classes weigh at most
:data:`~cslearn.lookahead.NOISE` of it (rules the tree has outgrown), or when no
candidate has I > 0 there; then L(S) = 0. With ``error_cost = E``, L(S) = E x (S's
minority weight) and every node may also stop: V(S) = min(L(S), the best split) -- the
total cost of Turney's and Ling et al.'s protocols. The candidates at a node are the
features whose gain is significant there (:meth:`~cslearn.lookahead.Lookahead.significant`:
the G test at 5 %), so the tree is exact over them (a feature of no significant gain at a
node, a parity's half, is not tried); an impure node with none (too few rules to tell)
is valued at its entropy priced at the cheapest cost per bit
(:meth:`~cslearn.lookahead.Lookahead.horizon`), never at 0: a free stop there would make
a test that leads to thin nodes look cheap.

Search: depth-first, the candidates of a node in order of I^2/C, each child's value
memoised under its tests (their set, with the last test when moves make costs depend on
order) and its rules with their weights (a rule lacking two tests is weighted by the
branch frequencies met in the order they were made, so the same set of tests can leave
other weights: keyed by the set alone, a value would depend on which order the search
met first). Branch and bound: a candidate is abandoned as soon as its cost plus the
children summed so far reaches the best found at the node, and a child's sub-problem is
solved only under the budget what remains allows. At the node being decided, a candidate
is searched only under the bound within which it could still be chosen (the tolerance
above the best found before it).

Bound: at most ``max_work`` (example, split, column) cells are counted per decision
(:func:`~cslearn.lookahead.expand_wild`'s work). A decision whose search does not finish
within it falls back to the lookahead (k = 2, :class:`~cslearn.lookahead.Lookahead`),
and says so: :attr:`CSOpt.decisions` counts ``exact`` and ``fallback`` decisions and a
run's result reports them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..features import Feature
from ..library import Library
from ..lookahead import NOISE, Lookahead, PathCosts, expand_wild
from ..measures import GAIN_EPS, TIE_TOLERANCE, tan
from ..tree import entropy_of, gains
from .cs_id3 import CSID3
from .params import number_param

DEFAULT_MAX_WORK = 4_000_000
#: relative margin by which another test must beat the node's previous one (hysteresis:
#: estimates over a growing library drift, and a tree that swaps equal tests never
#: converges)
OPT_TOLERANCE = 0.01


class OverBudget(Exception):
    """The search of one decision reached its work bound."""


class OptimalSearch:
    """The exact minimum expected-cost choice (see the module doc)."""

    def __init__(
        self,
        library: Library,
        error_cost: float | None,
        max_work: float,
        decisions: dict[str, int],
        tolerance: float = OPT_TOLERANCE,
    ):
        self.library = library
        self.error_cost = error_cost
        self.max_work = max_work
        self.decisions = decisions
        self.tolerance = tolerance
        self.fallback_search = Lookahead(library, 2)
        self.work = 0.0
        self._memo: dict[object, float] = {}

    def _leaf_cost(self, minority: float) -> float:
        return 0.0 if self.error_cost is None else self.error_cost * minority

    def _key(
        self,
        trail: tuple[tuple[int, int], ...],
        costs: PathCosts,
        idx: np.ndarray,
        w: np.ndarray,
    ) -> object:
        """What V(S) depends on: the tests made (their set: the features left and the
        groups paid; with moves, the last one too, where the robot stands) and the rules
        with their weights. The weights are part of it because a rule lacking two tests
        is shared by the branch frequencies met in the order they were made: the same
        tests in another order can leave the same rules weighted otherwise."""
        rules = (idx.tobytes(), w.tobytes())
        if costs.after is None:
            return (frozenset(trail), rules)
        return (frozenset(trail), trail[-1][0] if trail else -1, rules)

    def value(
        self,
        idx: np.ndarray,
        w: np.ndarray,
        cand: np.ndarray,
        trail: tuple[tuple[int, int], ...],
        costs: PathCosts,
        h: float,
        g: np.ndarray,
        minority: float,
        bound: float = np.inf,
    ) -> float:
        """V(S) of the rules ``idx`` (weights ``w``) after ``trail``. When V(S) is at
        least ``bound`` the search may stop and return ``bound`` (the caller prunes)."""
        if h <= 0.0 or minority <= NOISE or not (g > GAIN_EPS).any():
            return self._leaf_cost(minority)
        significant = Lookahead.significant(g, float(w.sum()))
        if not significant.any():  # too few rules to tell: the entropy priced, not 0
            c = costs.at(tuple(col for col, _ in trail))[cand]
            horizon = Lookahead.horizon(h, g, c)
            return horizon if self.error_cost is None else min(horizon, self._leaf_cost(minority))
        key = self._key(trail, costs, idx, w)
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        # with an error cost, stopping here is one of the choices
        stop = np.inf if self.error_cost is None else self._leaf_cost(minority)
        cap = min(bound, stop)
        q, _ = self.q_values(idx, w, cand, np.flatnonzero(significant), trail, costs, cap)
        split = float(q.min()) if q.size else np.inf
        if split < cap:
            self._memo[key] = split
            return split
        if stop <= bound:  # stopping is best: exact
            self._memo[key] = float(stop)
        return float(cap)

    def q_values(
        self,
        idx: np.ndarray,
        w: np.ndarray,
        cand: np.ndarray,
        pick: np.ndarray,
        trail: tuple[tuple[int, int], ...],
        costs: PathCosts,
        bound: float = np.inf,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Q(S, F) = C_P(F) + Σ_v p_v V(S_v) for the candidates at ``pick``, searched in
        order of I^2/C; a candidate pruned at the best so far (or ``bound``) gets inf.
        Returns (Q by position of ``pick``, the order searched)."""
        c = costs.at(tuple(col for col, _ in trail))[cand]
        self.work += (idx.size + 256) * pick.size * cand.size
        if self.work > self.max_work:
            raise OverBudget
        children = expand_wild(self.library, idx, w, cand[pick], cand)
        g_here = gains(self.library, idx, cand)[pick]
        with np.errstate(divide="ignore", invalid="ignore"):
            order = np.argsort(-tan(g_here, c[pick]), kind="stable")
        q = np.full(pick.size, np.inf)
        best = bound
        for r in order.tolist():
            col = int(cand[pick[r]])
            total = float(c[pick[r]])
            codes, prob, rows, ws, h_v, g_v, mino = children[r]
            rest = cand != col
            pruned = total >= best
            for v in np.argsort(-prob, kind="stable").tolist():
                if pruned:
                    break
                if h_v[v] <= 0.0 and self.error_cost is None:
                    continue
                room = (best - total) / prob[v] if prob[v] > 0 else np.inf
                sub = self.value(
                    rows[v], ws[v], cand[rest], (*trail, (col, int(codes[v]))), costs,
                    float(h_v[v]), g_v[v][rest], float(mino[v]), room,
                )  # fmt: skip
                pruned = sub >= room
                total += prob[v] * sub
            if not pruned and total < best:
                q[r], best = total, total
        return q, order

    def choose(
        self,
        idx: np.ndarray,
        cand: np.ndarray,
        costs: PathCosts,
        g: np.ndarray | None = None,
        preferred: int | None = None,
        fallback: Callable[[], int | None] | None = None,
        path: tuple[tuple[int, int], ...] | None = None,
        classes: np.ndarray | None = None,
    ) -> int | None:
        """Position (into ``cand``) of the first test of the minimum expected-cost tree,
        or None where no test has I > 0; past the work bound, the lookahead's choice."""
        if g is None:
            g = gains(self.library, idx, cand)
        if not (g > GAIN_EPS).any():
            return None
        search = self.fallback_search
        if path is None or any(code < 0 for _, code in path):
            rules = idx[~search.refuted()[idx]]
        else:
            rules = search.rules(path, classes)
        h = entropy_of(self.library, rules)
        gr = np.where(g > GAIN_EPS, gains(self.library, rules, cand), 0.0)
        pick = np.flatnonzero(Lookahead.significant(gr, rules.size))
        if h <= 0.0 or not pick.size:
            return fallback() if fallback is not None else None
        self._memo, self.work = {}, 0.0
        try:
            q = self._exact_q(rules, cand, pick, costs, gr, preferred)
        except OverBudget:
            self.decisions["fallback"] = self.decisions.get("fallback", 0) + 1
            return search.choose(
                idx, cand, costs, g, preferred, fallback=fallback, path=path, classes=classes
            )
        self.decisions["exact"] = self.decisions.get("exact", 0) + 1
        best = float(q.min())
        if self.error_cost is not None:
            minority = 1.0 - np.bincount(self.library.labels[rules]).max() / rules.size
            if self._leaf_cost(float(minority)) <= best:
                return None  # misclassifying costs less than testing: a leaf
        if preferred is not None:
            hit = np.flatnonzero(pick == preferred)
            if hit.size and q[hit[0]] <= best + self.tolerance * abs(best) + 1e-9:
                return int(preferred)
        return int(pick[np.flatnonzero(q <= best + 1e-9 * max(1.0, abs(best)))[0]])

    def _exact_q(
        self,
        rules: np.ndarray,
        cand: np.ndarray,
        pick: np.ndarray,
        costs: PathCosts,
        g: np.ndarray,
        preferred: int | None,
    ) -> np.ndarray:
        """Q of the candidates at ``pick`` that can be chosen; inf for the others.

        A candidate can be chosen while its Q is within the tolerance of the least (the
        previous test, ``preferred``, is kept there) or within rounding of it (the
        first such is taken). So each is searched under the bound ``best + tolerance x
        |best|`` (plus rounding) of the best found before it: one past it could not be
        chosen even had the best been found first, and its exact Q is not needed. The
        previous test is searched first, then the others in order of I^2/C (the likely
        best early: tight bounds).
        """
        w = np.ones(rules.size)
        q = np.full(pick.size, np.inf)
        with np.errstate(divide="ignore", invalid="ignore"):
            order = np.argsort(-tan(g[pick], costs.at(())[cand][pick]), kind="stable").tolist()
        if preferred is not None and preferred in pick.tolist():
            first = pick.tolist().index(preferred)
            order = [first] + [r for r in order if r != first]
        best = np.inf
        for r in order:
            bound = best + self.tolerance * abs(best) + 2e-9 * max(1.0, abs(best))
            qr, _ = self.q_values(rules, w, cand, pick[r : r + 1], (), costs, bound)
            q[r] = qr[0]
            best = min(best, float(qr[0]))
        return q


class CSOpt(CSID3):
    """CS-OPT: CS-ID3's loop whose every test is the first of the minimum expected-cost
    tree over the library. Args: ``max_work`` the work bound per decision (cells
    counted); ``error_cost`` E (None: leaves cost nothing, the tree is the cheapest
    correct one over the rules; a number: total cost, leaves may stop early); ``c``,
    ``fallback``, ``tie_tolerance``, ``identification`` as CS-ID3's."""

    name = "cs-opt"

    def __init__(
        self,
        features: Sequence[Feature],
        max_work: float = DEFAULT_MAX_WORK,
        error_cost: float | None = None,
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
        self.max_work = number_param("max_work", max_work, 1.0, meaning="cells per decision")
        #: decisions searched exactly, and those past the bound that fell back
        self.decisions: dict[str, int] = {"exact": 0, "fallback": 0}

    @property
    def searching(self) -> bool:
        return True

    def make_search(self, library: Library) -> OptimalSearch:
        return OptimalSearch(library, self.error_cost, self.max_work, self.decisions)
