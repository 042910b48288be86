"""Random DNF concepts: a fixed, documented family of Boolean test-cost problems with
exact optima.

Concept ``s`` (the benchmark uses s = 1000 .. 1019) is drawn from
``numpy.random.default_rng(s)``, in this order:

1. the number of features n, uniform in 6 .. 10 (``integers(6, 11)``); their names are
   A, B, C, ...;
2. their costs, integers uniform in 1 .. 30 (``integers(1, 31, n)``), in name order;
3. the number of terms t, uniform in 2 .. 4; then for each term its length, uniform in
   2 .. 3, its features (``choice(n, length, replace=False)``, written in name order)
   and, per literal, a negation with probability 1/2 (``random() < 0.5``);
4. a concept true on fewer than 10 % or more than 90 % of the 2^n objects, or one that
   does not use at least half of the features, is drawn again from step 3 with the same
   generator (step 1 and 2 are kept), until one passes.

Features no term uses are irrelevant: a good tree never tests them. Objects are uniform
over the 2^n value vectors (each feature a fair coin), as in the paper's synthetic domain;
the class is ``"positive"`` when the concept holds.

:func:`exact_optimum` is the minimum expected test cost of a tree that decides the
concept (every leaf pure), under that uniform distribution: a dynamic program over the
sets of objects consistent with the tests made so far (bitmasks over the 2^n objects),
memoised, exact. Only relevant features can help, so it runs over those.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cache

import numpy as np

from ..features import Feature, Kind
from .synthetic import Concept, SyntheticDomain, parse_concept

SEEDS = tuple(range(1000, 1020))
MIN_FEATURES, MAX_FEATURES = 6, 10
MIN_COST, MAX_COST = 1, 30
MIN_TERMS, MAX_TERMS = 2, 4
MIN_LITERALS, MAX_LITERALS = 2, 3
MIN_POSITIVE = 0.10


@dataclass(frozen=True)
class DNFConcept:
    """One drawn concept: its seed, its text, its features' costs (name order)."""

    seed: int
    text: str
    costs: tuple[float, ...]

    @property
    def names(self) -> list[str]:
        return [chr(65 + i) for i in range(len(self.costs))]

    def concept(self) -> Concept:
        return parse_concept(self.text)

    def features(self) -> list[Feature]:
        return [Feature(n, Kind.BOOLEAN, cost=c) for n, c in zip(self.names, self.costs)]

    def domain(self) -> SyntheticDomain:
        return SyntheticDomain(self.concept(), self.features())

    def optimum(self) -> float:
        """The exact minimum expected test cost (see :func:`exact_optimum`)."""
        return exact_optimum(self.concept(), dict(zip(self.names, self.costs)))


def draw_concept(seed: int) -> DNFConcept:
    """Concept ``seed`` by the module's procedure."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(MIN_FEATURES, MAX_FEATURES + 1))
    costs = tuple(float(c) for c in rng.integers(MIN_COST, MAX_COST + 1, n))
    names = [chr(65 + i) for i in range(n)]
    while True:
        terms = []
        for _ in range(int(rng.integers(MIN_TERMS, MAX_TERMS + 1))):
            size = int(rng.integers(MIN_LITERALS, MAX_LITERALS + 1))
            cols = sorted(int(c) for c in rng.choice(n, size, replace=False))
            lits = [f"not {names[c]}" if rng.random() < 0.5 else names[c] for c in cols]
            terms.append("(" + " and ".join(lits) + ")")
        text = " or ".join(terms)
        concept = parse_concept(text)
        share = positive_share(concept, names)
        if MIN_POSITIVE <= share <= 1.0 - MIN_POSITIVE and 2 * len(concept.names) >= n:
            return DNFConcept(seed=seed, text=text, costs=costs)


def concepts(seeds: tuple[int, ...] = SEEDS) -> list[DNFConcept]:
    """The benchmark's concepts (default: the 20 of seeds 1000 .. 1019)."""
    return [draw_concept(s) for s in seeds]


def positive_share(concept: Concept, names: list[str]) -> float:
    """The fraction of the 2^len(names) objects on which ``concept`` holds."""
    grid = np.array(list(itertools.product([False, True], repeat=len(names)))).T
    truth = concept.evaluate({nm: grid[i] for i, nm in enumerate(names)})
    return float(np.mean(truth))


def exact_optimum(concept: Concept, costs: Mapping[str, float]) -> float:
    """Minimum expected test cost of a tree deciding ``concept`` (values uniform).

    A state is the set of objects (over the concept's features) consistent with the tests
    so far, as a bitmask; V(S) = 0 when S is pure, else min over features F not yet
    tested of C(F) + (V(S_F=false) + V(S_F=true)) / 2 (each value has probability 1/2
    given S, as features are independent fair coins).
    """
    names = concept.names
    n = len(names)
    points = list(itertools.product([False, True], repeat=n))
    truth = 0
    has = [[0, 0] for _ in range(n)]  # feature i, value v -> bitmask of the objects
    for k, bits in enumerate(points):
        if concept.evaluate(dict(zip(names, bits))):
            truth |= 1 << k
        for i, b in enumerate(bits):
            has[i][int(b)] |= 1 << k
    cost = [float(costs[nm]) for nm in names]

    @cache
    def best(state: int, tested: int) -> float:
        pos = state & truth
        if pos == 0 or pos == state:
            return 0.0
        out = np.inf
        for i in range(n):
            if not tested >> i & 1:
                t2 = tested | 1 << i
                out = min(
                    out,
                    cost[i] + 0.5 * (best(state & has[i][0], t2) + best(state & has[i][1], t2)),
                )
        return float(out)

    return best((1 << len(points)) - 1, 0)
