"""The synthetic domain of section 2.3: a Boolean concept over random Boolean features.

Every feature value of every object is drawn at random (fair coin) from the run's
generator; the class is ``"positive"`` when the concept holds, else ``"negative"``.
Features outside the concept are irrelevant.

Cost conditions (40 units over each group of four features, in a random order per run;
irrelevant features take costs the same way, a group of fewer than four taking the first
costs of its shuffled list):

1. 10, 10, 10, 10   (sigma 0)
2. 1, 13, 13, 13    (sigma 5.6)
3. 1, 1, 19, 19     (sigma 9.6)
4. 1, 1, 1, 37      (sigma 16.7)
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from ..errors import InvalidValueError
from ..features import Feature, Kind
from ..probe import TableProbe

POSITIVE, NEGATIVE = "positive", "negative"
LABELS = (NEGATIVE, POSITIVE)
COST_CONDITIONS: dict[int, tuple[float, ...]] = {
    1: (10, 10, 10, 10),
    2: (1, 13, 13, 13),
    3: (1, 1, 19, 19),
    4: (1, 1, 1, 37),
}
PAPER_CONCEPT = "(A and B) or (C and D)"


# ---- concepts -----------------------------------------------------------------------------
#: a parsed concept: ("var", name), ("not", t), ("and", t, u) or ("or", t, u)
ConceptTree = tuple[Any, ...]


class ConceptSyntaxError(InvalidValueError):
    """A concept that does not parse (the scenario layer names the file and key)."""


@dataclass(frozen=True)
class Concept:
    """A parsed Boolean concept: ``and``, ``or``, ``not``, parentheses, feature names."""

    text: str
    tree: ConceptTree

    @property
    def names(self) -> list[str]:
        """Feature names in order of first appearance."""
        out: list[str] = []

        def walk(t: ConceptTree) -> None:
            if t[0] == "var":
                if t[1] not in out:
                    out.append(t[1])
            else:
                for s in t[1:]:
                    walk(s)

        walk(self.tree)
        return out

    def evaluate(self, values: Mapping[str, Any]) -> Any:
        """The concept's value; works on bools or on numpy Boolean arrays."""
        return _eval(self.tree, values)


def _eval(t: ConceptTree, values: Mapping[str, Any]) -> Any:
    op = t[0]
    if op == "var":
        return values[t[1]]
    if op == "not":
        return np.logical_not(_eval(t[1], values))
    combine = np.logical_and if op == "and" else np.logical_or
    return combine(_eval(t[1], values), _eval(t[2], values))


_TOKEN = re.compile(r"\s*(\(|\)|[A-Za-z_][A-Za-z0-9_?\-@.,]*)")
_KEYWORDS = {"and", "or", "not"}


def parse_concept(text: str) -> Concept:
    """Parse ``text`` (``not`` binds tightest, then ``and``, then ``or``).

    Raises:
        ConceptSyntaxError: with the position of the problem.
    """
    tokens: list[tuple[str, int]] = []
    pos = 0
    text_s = text.rstrip()
    while pos < len(text_s):
        m = _TOKEN.match(text_s, pos)
        if not m:
            raise ConceptSyntaxError(f"unexpected character {text_s[pos:].strip()[:1]!r} at {pos}")
        tokens.append((m.group(1), m.start(1)))
        pos = m.end()
    k = 0

    def peek() -> str | None:
        return tokens[k][0] if k < len(tokens) else None

    def take(expected: str | None = None) -> tuple[str, int]:
        nonlocal k
        if k >= len(tokens):
            raise ConceptSyntaxError(
                f"unexpected end of concept, expected {expected or 'a feature'}"
            )
        tok = tokens[k]
        if expected and tok[0] != expected:
            raise ConceptSyntaxError(f"expected {expected!r} at {tok[1]}, found {tok[0]!r}")
        k += 1
        return tok

    def expr() -> ConceptTree:
        t = term()
        while peek() == "or":
            take()
            t = ("or", t, term())
        return t

    def term() -> ConceptTree:
        t = factor()
        while peek() == "and":
            take()
            t = ("and", t, factor())
        return t

    def factor() -> ConceptTree:
        tok, at = take()
        if tok == "not":
            return ("not", factor())
        if tok == "(":
            t = expr()
            take(")")
            return t
        if tok in _KEYWORDS or tok == ")":
            raise ConceptSyntaxError(f"expected a feature name at {at}, found {tok!r}")
        return ("var", tok)

    if not tokens:
        raise ConceptSyntaxError("empty concept")
    tree = expr()
    if k != len(tokens):
        raise ConceptSyntaxError(f"unexpected {tokens[k][0]!r} at {tokens[k][1]}")
    return Concept(text=text, tree=tree)


# ---- domains ------------------------------------------------------------------------------
class SyntheticDomain:
    """Boolean features (with costs) and a concept; objects drawn from a generator."""

    def __init__(self, concept: Concept, features: Sequence[Feature]):
        self.concept = concept
        self.features = list(features)
        self.relevant = [f for f in self.features if f.name in concept.names]
        self.irrelevant = [f for f in self.features if f.name not in concept.names]

    def probe(self, rng: np.random.Generator, name: str = "") -> TableProbe:
        bits = rng.integers(0, 2, size=len(self.features)).astype(bool)
        values = {f.name: bool(b) for f, b in zip(self.features, bits)}
        label = POSITIVE if bool(self.concept.evaluate(values)) else NEGATIVE
        return TableProbe(self.features, values, label, LABELS, name=name)

    def optimal_cost(self) -> float | None:
        """Cheapest expected cost of a correct tree (values uniform), over relevant features.

        Exhaustive search over test orders (dynamic programming on partial assignments);
        None when the concept has more than 12 features.
        """
        return optimal_tree_cost(self.concept, {f.name: f.cost for f in self.relevant})


def irrelevant_names(concept: Concept, n: int) -> list[str]:
    """Names for ``n`` irrelevant features: the letters after the concept's, skipping used."""
    used = set(concept.names)
    names: list[str] = []
    for i in range(26 * 27):
        name = chr(65 + i % 26) if i < 26 else chr(64 + i // 26) + chr(65 + i % 26)
        if name not in used:
            names.append(name)
        if len(names) == n:
            break
    return names


def grid_domain(
    concept: Concept, n_irrelevant: int, condition: int, rng: np.random.Generator
) -> SyntheticDomain:
    """The paper's domain for one cell: costs of condition ``condition`` shuffled per group."""
    costs = COST_CONDITIONS[condition]
    names = concept.names + irrelevant_names(concept, n_irrelevant)
    relevant = concept.names
    features: list[Feature] = []
    groups = [relevant[i : i + 4] for i in range(0, len(relevant), 4)]
    irr = names[len(relevant) :]
    groups += [irr[i : i + 4] for i in range(0, len(irr), 4)]
    for group in groups:
        order = rng.permutation(len(costs))
        for name, k in zip(group, order):
            features.append(Feature(name=name, kind=Kind.BOOLEAN, cost=float(costs[k])))
    return SyntheticDomain(concept, features)


def optimal_tree_cost(concept: Concept, costs: Mapping[str, float]) -> float | None:
    """Minimum expected test cost of a decision tree deciding ``concept`` (uniform values)."""
    names = concept.names
    n = len(names)
    if n > 12:
        return None
    grid = np.array(np.meshgrid(*[[False, True]] * n, indexing="ij")).reshape(n, -1)
    truth = np.asarray(concept.evaluate({nm: grid[i] for i, nm in enumerate(names)}), bool)
    cost = [float(costs[nm]) for nm in names]

    @cache
    def best(mask: int, bits: int) -> float:
        sel = np.ones(truth.size, bool)
        for i in range(n):
            if mask >> i & 1:
                sel &= grid[i] == bool(bits >> i & 1)
        t = truth[sel]
        if t.all() or not t.any():
            return 0.0
        out = np.inf
        for i in range(n):
            if not mask >> i & 1:
                m2 = mask | 1 << i
                out = min(out, cost[i] + 0.5 * (best(m2, bits) + best(m2, bits | 1 << i)))
        return out

    return float(best(0, 0))
