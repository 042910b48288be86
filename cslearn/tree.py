"""Decision trees over partial examples: information gain, node steps, full trees.

The information gain of feature F over the examples S of a node treats the examples
whose value of F is unknown as carrying no information (Tan 1991b: partial examples count
in the measure but are otherwise ignored)::

    I(F) = H(S) - sum_v p_v * H(S_v) - p_unknown * H(S)      (p over all of S)

so a feature known for few examples scores low, and one that does not separate the
examples that know it scores <= 0 and is never selected (Width becoming
"non-discriminatory" in section 2.1.1).

Following a measured value down the tree:

* the branch whose examples have that value (numeric: within the expected error);
* when no branch matches, the examples whose value is unknown, as a leaf predicting their
  most common class; when there are none, the node's most common class;
* option ``fallback="nearest"`` (the robot, Table 6 step 3f): a numeric value with no
  matching branch follows the branch of the nearest known value instead.

The lazy CS-ID3 path and the full tree built here use the same functions, so the tree a
learner would build from its library classifies exactly as the learner does when costs
do not depend on state -- up to a value that matches nothing with ``fallback="nearest"``:
there the lazy path re-selects from the root (:mod:`cslearn.learners.cs_id3`), which a
static tree cannot, and the full tree takes the nearest branch where it stands. CS-ID3
with ``identification="distance"`` (the robot's) does not follow a path at all: it also reads
the values revealed with the tested ones, so its full tree only approximates it.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from .features import Value
from .library import UNKNOWN, FloatArray, IntArray, Library, majority
from .measures import GAIN_EPS, TIE_TOLERANCE, Measure, choose
from .probe import Probe

CostFn = Callable[[str], float]
#: a node's (column, branch code) pairs from the root
Path = tuple[tuple[int, int], ...]
#: ``chooser(idx, candidates, gains, preferred_position)`` -> a position or None
Chooser = Callable[[IntArray, IntArray, FloatArray, "int | None"], "int | None"]
#: ``chooser_for(path, node_costs)``: the chooser of a full tree's node
ChooserFor = Callable[[Path, FloatArray], Chooser]
#: the costs of a full tree's nodes: fixed, or a function of the features tested above
NodeCosts = FloatArray | Callable[[tuple[str, ...]], FloatArray]


_XLOGX = np.zeros(1)  # n * log2(n) for integer n, grown on demand


def xlogx(c: npt.ArrayLike) -> FloatArray:
    """c * log2(c) (0 for 0); counts are integers, so a lookup table serves them."""
    global _XLOGX
    c = np.asarray(c)
    if c.dtype.kind in "iu" and c.size:
        top = int(c.max())
        if top >= _XLOGX.size:
            n = np.arange(max(top + 1, 2 * _XLOGX.size), dtype=float)
            with np.errstate(divide="ignore", invalid="ignore"):
                _XLOGX = np.where(n > 0, n * np.log2(np.maximum(n, 1)), 0.0)
        table: FloatArray = _XLOGX[c]
        return table
    c = c.astype(float)
    out = np.zeros_like(c)
    pos = c > 0
    out[pos] = c[pos] * np.log2(c[pos])
    return out


def entropy_of(library: Library, idx: np.ndarray) -> float:
    """Class entropy H(S) of the examples ``idx``."""
    if idx.size == 0:
        return 0.0
    counts = np.bincount(library.labels[idx], minlength=len(library.classes))
    n = idx.size
    return float(np.log2(n) - xlogx(counts).sum() / n)


def gains(library: Library, idx: np.ndarray, cols: np.ndarray) -> np.ndarray:
    """Information gain of each feature column in ``cols`` over the examples ``idx``.

    One ``bincount`` over (feature, branch, class) triples computes every feature at once.
    """
    cols = np.asarray(cols, dtype=np.int64)
    n = idx.size
    if n == 0 or cols.size == 0:
        return np.zeros(cols.size)
    k = len(library.classes)
    y = library.labels[idx]
    h = entropy_of(library, idx)
    if h == 0.0:
        return np.zeros(cols.size)
    sub = library.codes[idx][:, cols]  # (n, m)
    nb = library.ncodes[cols]
    offsets = np.concatenate(([0], np.cumsum(nb)[:-1]))
    total = int(nb.sum())
    known = sub >= 0
    flat = ((offsets[None, :] + sub) * k + y[:, None])[known]
    counts = np.bincount(flat, minlength=total * k).reshape(total, k)
    n_v = counts.sum(axis=1)
    per_branch = xlogx(n_v) - xlogx(counts).sum(axis=1)  # n_v * H(S_v)
    feature_of_branch = np.repeat(np.arange(cols.size), nb)
    weighted = np.bincount(feature_of_branch, weights=per_branch, minlength=cols.size)
    n_unknown = n - known.sum(axis=0)
    out: FloatArray = h - weighted / n - (n_unknown / n) * h
    return out


def count_table(library: Library, idx: np.ndarray, width: int) -> np.ndarray:
    """Counts (feature, code + 1, class) over the examples ``idx``; code + 1 = 0: unknown."""
    nf, k = len(library.features), len(library.classes)
    sub = library.codes[idx].astype(np.int64) + 1
    y = library.labels[idx].astype(np.int64)
    flat = ((np.arange(nf, dtype=np.int64) * width)[None, :] + sub) * k + y[:, None]
    return np.bincount(flat.ravel(), minlength=nf * width * k).reshape(nf, width, k)


def gains_from_counts(
    counts: np.ndarray, cols: np.ndarray, classes: np.ndarray | None
) -> np.ndarray:
    """Information gain of ``cols`` from a count table, over the classes kept (None: all)."""
    c = counts[cols]
    if classes is not None:
        c = c[:, :, classes]
    if c.shape[0] == 0:
        return np.zeros(0)
    per_class = c[0].sum(axis=0)
    n = per_class.sum()
    if n == 0:
        return np.zeros(cols.size)
    h = float(np.log2(n) - xlogx(per_class).sum() / n)
    if h == 0.0:
        return np.zeros(cols.size)
    known = c[:, 1:, :]
    n_v = known.sum(axis=2)
    weighted = (xlogx(n_v) - xlogx(known).sum(axis=2)).sum(axis=1)
    n_unknown = c[:, 0, :].sum(axis=1)
    out: FloatArray = h - weighted / n - (n_unknown / n) * h
    return out


class CountCache:
    """Count tables of the nodes on recent classification paths, kept up to date.

    The lazy CS-ID3 path visits the same few nodes object after object; recounting their
    examples each time is the learner's main cost (10^4 examples x 72 features). A table
    is counted once over every class (failed classes are masked out when reading), and
    each saved example is added to the tables of the paths it matches.
    """

    def __init__(self, library: Library, limit: int = 256):
        self.library = library
        self.limit = limit
        self.tables: dict[Path, IntArray] = {}
        self._layout = library.layout
        self._version = library.version
        self._width = 0

    def _check_layout(self) -> None:
        lib = self.library
        need = int(lib.ncodes.max(initial=0)) + 1
        # A library changed behind the cache's back (examples added without added()) or
        # renumbered: count again.
        if lib.layout != self._layout or need > self._width or lib.version != self._version:
            self.tables.clear()
            self._layout = lib.layout
            self._version = lib.version
            self._width = max(8, 2 * need)

    def get(self, path: Path, idx_all: IntArray) -> IntArray:
        """The table of the node at ``path`` whose examples (every class) are ``idx_all``."""
        self._check_layout()
        table = self.tables.get(path)
        if table is None:
            if len(self.tables) >= self.limit:
                self.tables.clear()
            table = count_table(self.library, idx_all, self._width)
            self.tables[path] = table
        return table

    def added(self) -> None:
        """Account for the example just appended to the library."""
        lib = self.library
        if (
            lib.layout != self._layout
            or int(lib.ncodes.max(initial=0)) + 1 > self._width
            or lib.version != self._version + 1
        ):
            self.tables.clear()
            self._version = lib.version
            return
        self._version = lib.version
        row = lib.codes[-1]
        y = int(lib.labels[-1])
        cols = np.arange(row.size)
        for path, table in self.tables.items():
            if all(row[c] == code for c, code in path):
                table[cols, row + 1, y] += 1


@dataclass(frozen=True)
class Step:
    """What a tree does at one node: stop with a class, or test a feature.

    Attributes:
        label: the class predicted when ``feature`` is None (None: no examples at all).
        feature: the column to test next, or None at a leaf.
    """

    label: str | None
    feature: int | None


def node_step(
    library: Library,
    idx: np.ndarray,
    candidates: np.ndarray,
    measure: Measure,
    costs: np.ndarray | Callable[[np.ndarray], np.ndarray],
    tolerance: float = TIE_TOLERANCE,
    preferred: int | None = None,
    gain_values: np.ndarray | None = None,
    chooser: Chooser | None = None,
) -> Step:
    """Leaf or test at a node (Table 2: predict when one class or no feature with I > 0).

    ``preferred`` is the column this node tested before (it wins ties, see ``choose``);
    ``gain_values`` the candidates' gains when already known (from a :class:`CountCache`).
    ``costs`` may be a function of the mask of candidates with I > 0 returning their
    costs (the others are never selected), so a probe is asked only what matters.
    ``chooser`` replaces the measure's choice among the candidates (the lookahead search
    of :mod:`cslearn.lookahead`): ``chooser(idx, candidates, gains, preferred_position)``
    returns a position into ``candidates`` or None; leaves are decided as without it.
    """
    if idx.size == 0:
        return Step(None, None)
    labels = library.labels[idx]
    if (labels == labels[0]).all() or candidates.size == 0:
        return Step(majority(library, idx), None)
    if library.multiple and library.common(idx).any():  # a class works for every example
        return Step(majority(library, idx), None)
    g = gains(library, idx, candidates) if gain_values is None else gain_values
    if chooser is not None:
        pref = None
        if preferred is not None:
            hit = np.flatnonzero(candidates == preferred)
            pref = int(hit[0]) if hit.size else None
        pos = chooser(idx, candidates, g, pref)
        if pos is None:
            return Step(majority(library, idx), None)
        return Step(None, int(candidates[pos]))
    if callable(costs):
        costs_fn, positive = costs, g > GAIN_EPS
        costs = np.full(g.size, np.inf)
        if positive.any():
            costs[positive] = costs_fn(positive)
    pref = None
    if preferred is not None:
        hit = np.flatnonzero(candidates == preferred)
        pref = int(hit[0]) if hit.size else None
    pos = choose(g, costs, measure, tolerance, pref)
    if pos is None:
        return Step(majority(library, idx), None)
    return Step(None, int(candidates[pos]))


@dataclass(frozen=True)
class Follow:
    """Where a measured value leads: a child node (``leaf`` False) or a fallback leaf."""

    idx: np.ndarray
    leaf: bool
    code: int | None = None  # the branch followed (None for a fallback leaf)
    nearest: bool = False  # the branch of the nearest value: none matched within the error


def follow(
    library: Library, idx: np.ndarray, col: int, value: Value | None, fallback: str = "unknown"
) -> Follow:
    """The examples a value of feature ``col`` leads to from the node ``idx`` (see module doc)."""
    codes = library.codes[idx, col]
    code = library.code_of(col, value)
    if code >= 0:
        child = idx[codes == code]
        if child.size:
            return Follow(child, False, int(code))
    if fallback == "nearest" and library.numeric_mask[col] and value is not None:
        known = codes >= 0
        if known.any():
            vals = library.nums[idx[known], col]
            nearest = int(np.argmin(np.abs(vals - float(value))))
            target = codes[known][nearest]
            return Follow(idx[codes == target], False, int(target), nearest=True)
    unknown = idx[codes == UNKNOWN]
    if unknown.size:
        return Follow(unknown, True)
    return Follow(idx, True)


# ---- full trees ---------------------------------------------------------------------------
@dataclass
class Node:
    """A node of a full tree.

    Attributes:
        label: the class predicted here (leaves), or the node's most common class.
        feature: the tested feature's name (None at a leaf).
        branches: branch code -> (representative value, child node). The representative is
            the value of the earliest saved example in the branch, stable as examples come.
        unknown: the leaf for values matching no branch (examples with unknown value).
        size: how many examples reached the node.
    """

    label: str | None
    feature: str | None = None
    branches: dict[int, tuple[Value, Node]] = field(default_factory=dict)
    unknown: Node | None = None
    size: int = 0

    @property
    def is_leaf(self) -> bool:
        return self.feature is None


def build_tree(
    library: Library,
    measure: Measure,
    cost_fn: CostFn | None = None,
    idx: np.ndarray | None = None,
    candidates: Sequence[str] | None = None,
    tolerance: float = TIE_TOLERANCE,
    memory: dict[Path, int] | None = None,
    path_cost_fn: Callable[[str, tuple[str, ...]], float] | None = None,
    chooser_for: ChooserFor | None = None,
) -> Node:
    """Build the whole tree from ``library`` (ID3 style, with any selection measure).

    Args:
        library: the saved (partial) examples.
        measure: a selection measure from :mod:`cslearn.measures`.
        cost_fn: feature name -> cost used by the measure (default: each feature's base cost).
        idx: the examples to use (default: all); e.g. without the classes that failed.
        candidates: the features that may be tested (default: all).
        tolerance: relative score tolerance for ties (see :func:`cslearn.measures.choose`).
        memory: path -> tested column, the tests chosen before at each node (read: they
            win ties; written: this build's tests). Paths are tuples of (column, branch
            code). None: no memory.
        path_cost_fn: ``(feature, tested) -> cost`` where ``tested`` names the features
            tested on the way to the node, in order; replaces ``cost_fn`` when given, for
            costs that depend on where a robot stands after those tests (Table 6, 3b).
        chooser_for: ``(path, node_costs) -> chooser`` giving each internal node's choice
            (see :func:`node_step`); None: the measure chooses (I^2/C).
    """
    costs: NodeCosts
    if cost_fn is None:
        costs = np.array([f.cost for f in library.features], float)
    else:
        costs = np.array([float(cost_fn(f.name)) for f in library.features], float)
    if idx is None:
        idx = np.arange(len(library))
    if candidates is None:
        cand = np.arange(len(library.features))
    else:
        cand = np.array([library.index[c] for c in candidates], dtype=np.int64)
    if path_cost_fn is not None:
        names = [f.name for f in library.features]

        def costs(tested: tuple[str, ...]) -> FloatArray:
            return np.array([float(path_cost_fn(n, tested)) for n in names])

    return _Builder(library, measure, costs, tolerance, memory, chooser_for).build(
        np.asarray(idx), cand, ()
    )


@dataclass(frozen=True)
class _Builder:
    """What every node of one :func:`build_tree` shares."""

    library: Library
    measure: Measure
    costs: NodeCosts
    tol: float
    memory: dict[Path, int] | None
    chooser_for: ChooserFor | None

    def build(self, idx: IntArray, cand: IntArray, path: Path) -> Node:
        library = self.library
        if callable(self.costs):  # path-dependent: the costs here, after the path's tests
            costs = self.costs(tuple(library.features[c].name for c, _ in path))
        else:
            costs = self.costs
        memory = self.memory
        preferred = memory.get(path) if memory is not None else None
        chooser = self.chooser_for(path, costs) if self.chooser_for is not None else None
        step = node_step(
            library, idx, cand, self.measure, costs[cand], self.tol, preferred, chooser=chooser
        )
        if step.feature is None:
            return Node(label=step.label, size=int(idx.size))
        col = step.feature
        if memory is not None:
            memory[path] = col
        name = library.features[col].name
        node = Node(label=majority(library, idx), feature=name, size=int(idx.size))
        rest = cand[cand != col]
        codes = library.codes[idx, col]
        for code in np.unique(codes[codes >= 0]):
            child = idx[codes == code]
            rep = library.examples[child.min()].values[name]
            node.branches[int(code)] = (rep, self.build(child, rest, path + ((col, int(code)),)))
        unknown = idx[codes == UNKNOWN]
        if unknown.size:
            node.unknown = Node(label=majority(library, unknown), size=int(unknown.size))
        return node


def signature(node: Node) -> Hashable:
    """A canonical description of a tree: its tests, branches and leaf classes.

    Two trees with equal signatures classify every object the same way through the same
    tests; the convergence rule compares these.
    """
    if node.is_leaf:
        return ("leaf", node.label)
    branches = tuple(
        sorted(
            ((_value_key(rep), signature(child)) for rep, child in node.branches.values()),
            key=lambda t: t[0],
        )
    )
    unknown = signature(node.unknown) if node.unknown is not None else None
    return (node.feature, branches, unknown)


def _value_key(v: Value) -> tuple[int, str]:
    if isinstance(v, bool):
        return (0, str(v))
    if isinstance(v, (int, float)):
        return (1, f"{float(v):.6g}")
    return (2, str(v))


def depth(node: Node) -> int:
    """Number of tests on the longest path."""
    if node.is_leaf:
        return 0
    kids = [c for _, c in node.branches.values()]
    return 1 + max((depth(c) for c in kids), default=0)


def count_nodes(node: Node) -> int:
    if node.is_leaf:
        return 1
    return 1 + sum(count_nodes(c) for _, c in node.branches.values()) + (node.unknown is not None)


def classify(
    node: Node, library: Library, probe: Probe, fallback: str = "unknown"
) -> tuple[str | None, float, list[str]]:
    """Classify the object in front of ``probe`` with a full tree, paying through the probe.

    Used to compare trees on the same descriptions (I^2/C against I only): the cost is what
    the probe charged for the tests on the path.

    Returns:
        (predicted class, cost paid, names of the features tested).
    """
    known: dict[str, Value | None] = {}
    cost = 0.0
    tested: list[str] = []
    while node.feature is not None:
        name = node.feature
        if name not in known:
            cost += float(probe.cost(name))
            m = probe.measure(name)
            known.update(m.values)
        tested.append(name)
        node = _child(node, library, name, known.get(name), fallback)
    return node.label, cost, tested


def _child(node: Node, library: Library, name: str, value: Value | None, fallback: str) -> Node:
    col = library.index[name]
    code = library.code_of(col, value)
    if code in node.branches:
        return node.branches[code][1]
    if fallback == "nearest" and library.numeric_mask[col] and value is not None and node.branches:
        reps = list(node.branches.values())
        best = min(reps, key=lambda rc: abs(float(rc[0]) - float(value)))
        return best[1]
    if node.unknown is not None:
        return node.unknown
    return Node(label=node.label)


def tree_cost(
    node: Node, library: Library, probes: Iterable[Probe], fallback: str = "unknown"
) -> float:
    """Mean cost the tree pays to classify each object of ``probes`` (an iterable of probes)."""
    total, n = 0.0, 0
    for p in probes:
        total += classify(node, library, p, fallback)[1]
        n += 1
    return total / n if n else 0.0
