"""Non-myopic feature selection: a k-step search of the expected cost of classifying.

CS-ID3 chooses greedily by I^2/C, which cannot see that an expensive feature saves more
later (the synthetic concept at cost condition 4: greedy settles at 20.6 against an
optimal 16.1). With ``lookahead = k`` CS-ID3 instead chooses, at a node reached by the
path P (its (feature, value) pairs), the feature minimising an estimate of the expected
cost of classifying the object from there, computed over the library with a k-step
search:

    Q_k(S, F) = c(F) + sum_v p_v * V_{k-1}(S_v)
    V_k(S)    = 0 when S is a leaf (below), else min over the beam of Q_k(S, F)
    V_0(S)    = R(S): the expected cost of finishing S greedily, as CS-ID3 would (the
                I^2/C test, then recursively in each branch; a rollout of the paper's rule)

**The library read as rules.** S is not the set of examples that know P's values (the
tree's node) but every saved example *consistent* with P: each example, partial as
CS-ID3 saved it, is read as the rule "an object with these values has this class", and
an example lacking a feature of P is consistent with either value. Splitting S on F, an
example that knows F goes to its branch; one that lacks F goes to every branch, its
weight shared by the branch frequencies p_v (the weights, among the examples of S that
know F, of each value), as C4.5 shares a case with an unknown value; a share below
:data:`MIN_SHARE` is not spread. Why: an example knows a feature only when its path
measured it, so the examples that know F at a node are the ones the *current* tree sent
through F. Counting only them (the first version of this module) confirms the current
tree: a test put where it does not belong keeps the examples that would show it
useless from ever knowing the better test (the synthetic concept, cell 0/4, run 2:
D (37) tested before C (1) under B = A = false, because 16 examples there knew D and
not C). Read as rules, those 16 examples are in both branches of C, and C's branch
C = false is pure.

* **Refuted rules.** An example is dropped when another of a different class has every
  value it has and knows more (:meth:`Lookahead.refuted`): the early examples of a young
  tree, such as the first one (nothing known) or ``C = true -> positive``, that a later,
  fuller example contradicts.
* **Leaves.** S is a leaf when its classes other than the most common weigh at most
  :data:`NOISE` of it (rules the tree has outgrown but nothing refuted yet: they are in
  every branch of the features they lack and would keep S impure for ever), or when no
  feature has I > 0 over S.

Branch frequencies are the library's own: the search is only as good as the library (it
estimates, it does not know the concept). On complete examples of the synthetic concept
it finds the optimal tree for each cost assignment tested; on the partial examples of a
run, the tree CS-ID3 converges to (``tests/cslearn/test_lookahead.py``; docs/results.md).

* **Beam.** At every node of the search only the ``beam`` most promising features are
  expanded: half by I (so an expensive but decisive feature is looked at), the rest by
  I^2/C, and only features whose gain is *significant* over the node's examples (the G
  statistic 2 n ln2 I at least 3.84, chi-square 5 %, one degree of freedom): a cheap
  irrelevant feature's chance gain on a few partial examples would otherwise look like a
  bargain to a minimising search. A node with no significant gain is decided by I^2/C.
  The feature tested here before (the node's memory) is always evaluated; only the
  features significant at the decided node are looked at below it.
* **Hysteresis.** A node keeps the feature it tested before unless another's estimate is
  lower by more than :data:`LOOKAHEAD_TOLERANCE` (relative): estimates drift with every
  example, and a strict argmin would let the tree swap tests for ever (as
  :func:`cslearn.measures.choose` does for I^2/C). Exact ties go to the first declared.
* **k = 1** compares each test's cost plus the greedy completion of its branches: greedy
  in spirit, one test deeper; k = 2 sees two tests before handing over to the greedy
  completion.

Costs (:class:`PathCosts`). At the node being decided, costs are the probe's
``cost(feature)`` now (what the framework asks; a known feature or paid group costs 0).
Deeper in the search, after hypothetical tests T:

* a feature of a group (procedure) tested on T costs 0 -- a procedure pays once;
* when the probe offers ``cost_after(feature, tested)`` (the robot's does: the robot
  then stands at the last tested feature's sensing position), it is asked again with
  ``tested = (last of T,)``, so moving costs follow the hypothetical path;
* otherwise (the :class:`~cslearn.probe.Probe` protocol only promises ``cost`` now) the
  costs asked now are used at every depth: the approximation is that a move planned
  from where the robot stands now prices every later test.

Bounded time: the search makes one vectorised count per expanded node
(:func:`expand_wild`: every beam feature's branches and the gains within them at once),
memoised per decision, and counts at most :data:`BUDGET` (example, split, column) cells
per decision; past it, the entropy priced at the cheapest cost per bit
(``H(S) * min_F c(F) / I(F)``) stands in, as it does below ``MAX_ROLLOUT`` greedy
tests. On the synthetic domain no decision reaches the budget; at 10^3 examples x 72
features it allows about a dozen counts. ``tools/bench_learners.py`` measures it
(target: 50 ms per decision at 10^3 examples x 72 features, k = 2). CS-ID3 keeps a
node's choice until the node's examples grew by 5 % (``CSID3.REEVALUATE``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .features import Feature
from .framework import ObjectState
from .library import BoolArray, FloatArray, IntArray, Library
from .measures import GAIN_EPS, TIE_TOLERANCE, choose, tan
from .tree import Path, entropy_of, gains, xlogx

#: relative margin by which another feature's estimate must beat the memorised test
LOOKAHEAD_TOLERANCE = 0.05
DEFAULT_BEAM = 6
#: a feature is expanded only when its gain is significant: the G statistic
#: 2 n ln2 I(F) at least the 5 % point of chi-square with one degree of freedom
SIGNIFICANCE = 3.841
MAX_LOOKAHEAD = 4
MAX_ROLLOUT = 8  # tests of the greedy completion below the search's horizon
#: weight fraction of a node's minority classes taken for outgrown rules (a leaf)
NOISE = 0.10
#: a rule lacking a split goes only to the branches of at least this frequency (a
#: numeric feature's many thin branches get none: bounded work)
MIN_SHARE = 0.2
#: (example, split, column) cells counted per decision; beyond, the entropy price stands
#: in (about 40 ms of counting; ~12 expansions at 10^3 examples x 72 features, hundreds
#: on the synthetic domain)
BUDGET = 1_000_000


def fuller_example(
    state: ObjectState[Any],
    features: Sequence[Feature],
    error_cost: float | None,
    error: bool,
    useful: Sequence[Feature] | None = None,
) -> str | None:
    """Total-cost-aware discrimination: after an error, the next cheapest feature still
    unknown (among ``useful`` when given) while what this adds stays within
    ``error_cost`` (the recovery one error costs), else None. ``state`` is the
    framework's ObjectState (its notes keep the sum)."""
    if error_cost is None or not error or error_cost <= 0:
        return None
    spent = float(state.notes.fuller_spent)
    name = state.cheapest(features if useful is None else useful)
    if name is None:
        return None
    c = float(state.cost(name))
    if spent + c > error_cost + 1e-9:
        return None
    state.notes.fuller_spent = spent + c
    return name


def useful_features(library: Library) -> list[Feature]:
    """The features whose information gain over the whole library is significant (see
    :data:`SIGNIFICANCE`), or every feature while none is: what a fuller example should
    hold (a feature that tells nothing about the class over every example is noise)."""
    n = len(library)
    if not n:
        return list(library.features)
    g = gains(library, np.arange(n), np.arange(len(library.features)))
    ok = Lookahead.significant(g, n)
    if not ok.any():
        return list(library.features)
    return [f for f, keep in zip(library.features, ok) if keep]


class PathCosts:
    """Costs at the nodes of a hypothetical path (see the module doc).

    Args:
        features: the learner's features (their groups).
        now: cost of every feature now (inf: not a candidate).
        after: the probe's ``cost_after(feature, tested)`` when it has one, else None.
    """

    def __init__(
        self,
        features: Sequence[Feature],
        now: np.ndarray,
        after: Callable[[str, tuple[str, ...]], float] | None = None,
        rows: dict[int, np.ndarray] | None = None,
    ):
        self.features = list(features)
        self.names = [f.name for f in self.features]
        self.mates = group_mates(self.features)
        self.now = np.asarray(now, float)
        self.after = after
        # last tested column -> cost_after of every feature from there; valid for one
        # object (pass the same dict for every decision on it)
        self.rows: dict[int, np.ndarray] = {} if rows is None else rows
        self._at: dict[tuple[int, ...], FloatArray] = {}

    def at(self, path: tuple[int, ...]) -> np.ndarray:
        """The cost of every feature after the hypothetical tests ``path`` (columns)."""
        if not path:
            return self.now
        hit = self._at.get(path)
        if hit is not None:
            return hit
        row = self.now
        if self.after is not None:
            last = path[-1]
            raw = self.rows.get(last)
            if raw is None:
                tested = (self.names[last],)
                raw = self.rows[last] = np.array([self.after(n, tested) for n in self.names])
            row = np.where(np.isfinite(self.now), np.where(self.now == 0.0, 0.0, raw), np.inf)
        paid = self.mates[list(path)].any(axis=0)
        out = self._at[path] = np.where(paid, 0.0, row)
        return out


_MATES: dict[tuple[str, ...], BoolArray] = {}


def group_mates(features: Sequence[Feature]) -> BoolArray:
    """``mates[i, j]``: features i and j are produced by one procedure (same group)."""
    key = tuple(f.group_key for f in features)
    hit = _MATES.get(key)
    if hit is None:
        g = np.array([hash(k) for k in key], dtype=np.int64)
        hit = g[:, None] == g[None, :]
        if len(_MATES) > 64:
            _MATES.clear()
        _MATES[key] = hit
    return hit


#: per split: (codes, p, rows, weights, h, gains, minority); see :func:`expand_wild`
Children = tuple[
    IntArray, FloatArray, list[IntArray], list[FloatArray], FloatArray, FloatArray, FloatArray
]


def _branches(
    col: IntArray, w: FloatArray
) -> tuple[IntArray, FloatArray, list[IntArray], list[FloatArray]]:
    """One split's branches (:func:`expand_wild`): the codes present, their frequencies,
    and each branch's rows and weights, the rows lacking the split shared among them."""
    known = col >= 0
    present = np.unique(col[known])
    wk = np.array([w[col == v].sum() for v in present.tolist()], float)
    p = wk / wk.sum() if wk.size else wk
    unknown = np.flatnonzero(~known)
    rows_s, ws = [], []
    for b, v in enumerate(present.tolist()):
        member = np.flatnonzero(col == v)
        wm = w[member]
        if unknown.size and p[b] >= MIN_SHARE:  # not over many thin branches
            member = np.concatenate((member, unknown))
            wm = np.concatenate((wm, w[unknown] * p[b]))
        rows_s.append(member)
        ws.append(wm)
    return present, p, rows_s, ws


def expand_wild(
    library: Library, idx: IntArray, w: FloatArray, splits: IntArray, cols: IntArray
) -> list[Children]:
    """The children of every feature of ``splits`` over the examples ``idx`` (weights
    ``w``) read as rules (see the module doc): an example lacking the split goes to every
    branch, its weight shared in proportion to the branch frequencies.

    Returns, per split, ``(codes, p, rows, weights, h, gains, minority)``: the branch codes
    some example of ``idx`` has, their frequencies among the examples knowing the split,
    the examples of each child and their weights, each child's class entropy, the
    information gain of every column of ``cols`` within each child (``gains[v, m]``) and
    the weight fraction of each child's classes other than its most common. One weighted
    ``bincount`` over (split, branch, column code, class) for all splits at once.
    """
    k = len(library.classes)
    splits = np.asarray(splits, dtype=np.int64)
    cols = np.asarray(cols, dtype=np.int64)
    codes_all = library.codes[idx].astype(np.int64)
    y_all = library.labels[idx].astype(np.int64)
    pair_row, pair_branch, pair_w, out_meta = [], [], [], []
    nbt = 0
    for s in splits.tolist():
        present, p, rows_s, ws = _branches(codes_all[:, s], w)
        for b, (member, wm) in enumerate(zip(rows_s, ws)):
            pair_row.append(member)
            pair_w.append(wm)
            pair_branch.append(np.full(member.size, nbt + b, dtype=np.int64))
        out_meta.append((present, p, rows_s, ws, nbt))
        nbt += present.size
    if not nbt:
        return [
            (m[0], m[1], [], [], np.zeros(0), np.zeros((0, cols.size)), np.zeros(0))
            for m in out_meta
        ]
    r = np.concatenate(pair_row)
    br = np.concatenate(pair_branch)
    pw = np.concatenate(pair_w)
    y = y_all[r]
    cls = np.bincount(br * k + y, weights=pw, minlength=nbt * k).reshape(nbt, k)
    n_b = cls.sum(axis=1)
    nb1 = np.where(n_b > 0, n_b, 1.0)
    h_b = np.log2(nb1) - xlogx(cls).sum(axis=1) / nb1
    h_b = np.where(h_b > 1e-9, h_b, 0.0)
    minority = np.where(n_b > 0, 1.0 - cls.max(axis=1) / nb1, 0.0)
    if library.multiple:  # a child whose rules share a working class is a leaf
        rows = [idx[r] for _, _, rows_s, _, _ in out_meta for r in rows_s]
        agree = np.array([library.common(r).any() for r in rows], bool)
        h_b = np.where(agree, 0.0, h_b)
        minority = np.where(agree, 0.0, minority)
    m = cols.size
    if m:
        nc1 = np.maximum(library.ncodes[cols].astype(np.int64), 1)
        off = np.concatenate(([0], np.cumsum(nc1)[:-1]))
        total = int(nc1.sum())
        sub = codes_all[r][:, cols]  # (pairs, m)
        ok = sub >= 0
        flat = ((br[:, None] * total + off[None, :] + sub) * k + y[:, None])[ok]
        wts = np.broadcast_to(pw[:, None], sub.shape)[ok]
        counts = np.bincount(flat, weights=wts, minlength=nbt * total * k).reshape(nbt, total, k)
        n_code = counts.sum(axis=2)
        per_code = xlogx(n_code) - xlogx(counts).sum(axis=2)
        weighted = np.add.reduceat(per_code, off, axis=1)
        n_known_m = np.add.reduceat(n_code, off, axis=1)
        hb = h_b[:, None]
        g = hb - weighted / nb1[:, None] - ((n_b[:, None] - n_known_m) / nb1[:, None]) * hb
        g = np.where(hb > 0, g, 0.0)
    else:
        g = np.zeros((nbt, 0))
    out = []
    for present, p, rows_s, ws, first in out_meta:
        sl = slice(first, first + present.size)
        out.append((present, p, [idx[rows] for rows in rows_s], ws, h_b[sl], g[sl], minority[sl]))
    return out


class Lookahead:
    """The k-step search over one library (see the module doc)."""

    def __init__(self, library: Library, depth: int, beam: int = DEFAULT_BEAM):
        self.library = library
        self.depth = int(depth)
        self.beam = int(beam)
        self.evaluations = 0  # (node, feature) pairs expanded, for benchmarks
        self.rollouts = 0  # greedy completion nodes counted, for benchmarks
        self.expansions = 0  # vectorised counts (expand_wild calls), for benchmarks
        self.work = 0  # (example, split, column) cells counted: bounded per decision
        self._memo: dict[tuple[Any, ...], float] = {}
        self._refuted: tuple[int, int, np.ndarray] | None = None  # (layout, n, mask)
        self._budget = BUDGET  # the work count at which this decision's search stops

    # ---- the library read as rules --------------------------------------------------------
    def refuted(self) -> np.ndarray:
        """Mask of the examples another example refutes: one of another class that has
        every value this one has and knows more (see the module doc). Kept up to date as
        examples are added; counted again when the library's codes are renumbered."""
        lib = self.library
        n = len(lib)
        codes, labels = lib.codes, lib.labels
        hit = self._refuted
        if hit is not None and hit[0] == lib.layout and hit[1] == n:
            return hit[2]  # nothing added since
        if hit is not None and hit[0] == lib.layout and hit[1] <= n:
            mask, start = np.concatenate((hit[2], np.zeros(n - hit[1], bool))), hit[1]
        else:
            mask, start = np.zeros(n, bool), 0
        known = codes >= 0
        nknown = known.sum(axis=1)
        block = 64
        for lo in range(start, n, block):
            hi = min(n, lo + block)
            cb, kb = codes[lo:hi], known[lo:hi]
            other: BoolArray  # (b, n): of another class (no class seen to work on both)
            if lib.multiple:
                works = lib.works
                other = np.asarray(~(works[lo:hi, None, :] & works[None, :, :]).any(axis=2))
            else:
                other = np.asarray(labels[None, :] != labels[lo:hi, None])
            # rows of the block refuted by any example (one that has all their values)
            has_all = ((codes[None, :, :] == cb[:, None, :]) | ~kb[:, None, :]).all(axis=2)
            more = nknown[None, :] > nknown[lo:hi, None]
            mask[lo:hi] |= (has_all & other & more).any(axis=1)
            if start:  # the new rows may refute older ones
                older = np.arange(lo)
                sub = (
                    (codes[older][None, :, :] == cb[:, None, :]) | ~known[older][None, :, :]
                ).all(axis=2)
                sub &= other[:, :lo] & (nknown[None, :lo] < nknown[lo:hi, None])
                mask[:lo] |= sub.any(axis=0)
        self._refuted = (lib.layout, n, mask)
        return mask

    def rules(self, trail: Path, classes: BoolArray | None = None) -> IntArray:
        """The examples (not refuted; of ``classes`` when given) consistent with the
        (column, code) pairs of ``trail``: each knows the value or lacks the feature."""
        lib = self.library
        ok = ~self.refuted()
        codes = lib.codes
        for col, code in trail:
            c = codes[:, col]
            ok &= (c == code) | (c < 0)
        if classes is not None:
            ok &= classes[lib.labels]
        return np.flatnonzero(ok)

    # ---- the estimator ---------------------------------------------------------------------
    @staticmethod
    def horizon(h: float, g: np.ndarray, c: np.ndarray) -> float:
        """The entropy left priced at the cheapest cost per bit among informative."""
        if h <= 0.0:
            return 0.0
        pos = g > GAIN_EPS
        if not pos.any():
            return 0.0
        return float(h * np.min(c[pos] / g[pos]))

    @staticmethod
    def significant(g: FloatArray, n: float) -> BoolArray:
        """Mask of the gains unlikely to be noise over ``n`` examples (see SIGNIFICANCE)."""
        out: BoolArray = (g > GAIN_EPS) & (2.0 * n * np.log(2.0) * g >= SIGNIFICANCE)
        return out

    def _beam(self, g: FloatArray, c: FloatArray, n: float, extra: int | None = None) -> IntArray:
        """Positions (into g) of the significant features worth expanding."""
        pos = np.flatnonzero(self.significant(g, n))
        chosen: list[int]
        if pos.size <= self.beam:
            chosen = pos.tolist()
        else:
            by_gain = pos[np.argsort(-g[pos], kind="stable")]
            with np.errstate(divide="ignore"):
                score = np.where(c[pos] > 0, g[pos] ** 2 / np.where(c[pos] > 0, c[pos], 1), np.inf)
            by_score = pos[np.argsort(-score, kind="stable")]
            half = (self.beam + 1) // 2
            chosen = list(dict.fromkeys([*by_gain[:half].tolist(), *by_score.tolist()]))
            chosen = chosen[: self.beam]
        if extra is not None and extra not in chosen and g[extra] > GAIN_EPS:
            chosen.append(extra)
        return np.array(sorted(chosen), dtype=np.int64)

    def _key(self, trail: Path, costs: PathCosts) -> Path | frozenset[tuple[int, int]]:
        # Without cost_after the costs do not depend on the order of the tests.
        return trail if costs.after is not None else frozenset(trail)

    def q_values(
        self,
        idx: IntArray,
        w: FloatArray,
        cand: IntArray,
        pick: IntArray,
        depth: int,
        trail: Path,
        costs: PathCosts,
    ) -> FloatArray:
        """Q_depth(S, F) for the candidates at positions ``pick`` of ``cand``, S = the rules
        ``idx`` (weights ``w``) at the end of ``trail`` (the hypothetical path from the
        node decided, (column, code) pairs)."""
        path = tuple(c for c, _ in trail)
        c_here = costs.at(path)[cand]
        out = np.empty(pick.size)
        self.evaluations += int(pick.size)
        self.expansions += 1
        self.work += (idx.size + 256) * pick.size * cand.size
        children = expand_wild(self.library, idx, w, cand[pick], cand)
        for r, p in enumerate(pick.tolist()):
            col = int(cand[p])
            codes, prob, rows, ws, h_v, g_v, mino = children[r]
            rest = cand != col  # a tested feature is no candidate below (the rules lacking
            # it are in every branch, so its gain there is not 0)
            val = 0.0
            for v in np.flatnonzero(h_v > 0.0).tolist():
                child = trail + ((col, int(codes[v])),)
                args = (rows[v], ws[v], cand[rest], child, costs, h_v[v], g_v[v][rest], mino[v])
                sub = self.rollout(*args) if depth <= 1 else self.value(*args, depth=depth - 1)
                val += prob[v] * sub
            out[r] = float(c_here[p]) + val
        return out

    def rollout(
        self,
        idx: IntArray,
        w: FloatArray,
        cand: IntArray,
        trail: Path,
        costs: PathCosts,
        h: float,
        g: FloatArray,
        minority: float,
        depth: int = 0,
    ) -> float:
        """The horizon: the expected cost of finishing S with the greedy measure (I^2/C),
        as CS-ID3 would, over the rules; memoised per decision. Beyond ``MAX_ROLLOUT``
        tests the entropy priced at the cheapest cost per bit stands in."""
        if h <= 0.0 or minority <= NOISE or not (g > GAIN_EPS).any():
            return 0.0
        key = ("r", self._key(trail, costs))
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        path = tuple(c for c, _ in trail)
        c = costs.at(path)[cand]
        if depth >= MAX_ROLLOUT or self.work >= self._budget:
            out = self._memo[key] = self.horizon(h, g, c)
            return out
        pos = choose(g, c, tan, TIE_TOLERANCE)
        if pos is None:
            self._memo[key] = 0.0
            return 0.0
        col = int(cand[pos])
        codes, prob, rows, ws, h_v, g_v, mino = expand_wild(
            self.library, idx, w, np.array([col]), cand
        )[0]
        self.rollouts += 1
        self.expansions += 1
        self.work += (idx.size + 256) * cand.size
        out = float(c[pos])
        rest = cand != col
        for v in np.flatnonzero(h_v > 0.0).tolist():
            child = trail + ((col, int(codes[v])),)
            sub = self.rollout(
                rows[v], ws[v], cand[rest], child, costs, h_v[v], g_v[v][rest], mino[v], depth + 1
            )
            out += prob[v] * sub
        self._memo[key] = out
        return out

    def value(
        self,
        idx: IntArray,
        w: FloatArray,
        cand: IntArray,
        trail: Path,
        costs: PathCosts,
        h: float,
        g: FloatArray,
        minority: float,
        depth: int = 1,
    ) -> float:
        """V_depth(S): 0 at a leaf, else the best Q over the beam."""
        if h <= 0.0 or minority <= NOISE or not (g > GAIN_EPS).any():
            return 0.0
        if depth <= 0 or self.work >= self._budget:
            return self.rollout(idx, w, cand, trail, costs, h, g, minority)
        key = ("v", depth, self._key(trail, costs))
        hit = self._memo.get(key)
        if hit is not None:
            return hit
        c = costs.at(tuple(col for col, _ in trail))[cand]
        pick = self._beam(g, c, float(w.sum()))
        if not pick.size:  # nothing significant to expand: the greedy completion
            out = self.rollout(idx, w, cand, trail, costs, h, g, minority)
        else:
            out = float(self.q_values(idx, w, cand, pick, depth, trail, costs).min())
        self._memo[key] = out
        return out

    # ---- the decision ------------------------------------------------------------------------
    def choose(
        self,
        idx: np.ndarray,
        cand: np.ndarray,
        costs: PathCosts,
        g: np.ndarray | None = None,
        preferred: int | None = None,
        tolerance: float = LOOKAHEAD_TOLERANCE,
        fallback: Callable[[], int | None] | None = None,
        path: tuple[tuple[int, int], ...] | None = None,
        classes: np.ndarray | None = None,
    ) -> int | None:
        """Position (into ``cand``) of the feature to test at the node ``idx``, or None when
        no candidate has I > 0 there. ``preferred`` is a position (the memorised test).
        ``path`` is the node's (column, code) pairs: the search runs over the rules
        consistent with it (of the ``classes`` mask over the library's classes when
        given); None: over the rules among ``idx``. Where no gain among the rules is
        significant (thin data) ``fallback()`` decides (CS-ID3: I^2/C)."""
        if g is None:
            g = gains(self.library, idx, cand)
        if not (g > GAIN_EPS).any():
            return None
        if path is None or any(code < 0 for _, code in path):
            rules = idx[~self.refuted()[idx]]
        else:
            rules = self.rules(path, classes)
        h = entropy_of(self.library, rules)
        gr = gains(self.library, rules, cand)
        c = costs.at(())[cand]
        significant = self.significant(gr, rules.size)
        informative = g > GAIN_EPS
        ok = significant & informative
        if h <= 0.0 or not ok.any():
            return fallback() if fallback is not None else None
        pick = self._beam(np.where(informative, gr, 0.0), c, rules.size, preferred)
        if not pick.size:  # only with a beam of 0 (CSID3 refuses one)
            return fallback() if fallback is not None else None
        self._memo = {}
        self._budget = self.work + BUDGET
        # The search looks only at the features informative here (significant over the
        # rules, or expanded): bounded work; a feature that tells nothing at the node but
        # would below it (a parity) is not seen.
        sub = np.union1d(np.flatnonzero(significant), pick)
        at = np.searchsorted(sub, pick)
        q = self.q_values(rules, np.ones(rules.size), cand[sub], at, self.depth, (), costs)
        best = float(q.min())
        if preferred is not None:
            hit = np.flatnonzero(pick == preferred)
            if hit.size and q[hit[0]] <= best + tolerance * abs(best) + 1e-9:
                return int(preferred)
        tied = pick[q <= best + 1e-9 * max(1.0, abs(best))]
        return int(tied.min())
