"""ICET (Turney 1995, "Cost-sensitive classification: empirical evaluation of a hybrid
genetic decision tree induction algorithm", JAIR 2): a genetic search over the cost
biases of EG2, minimising test cost plus error cost.

An individual is a vector of biases b_F (one per feature, in [1/16, 16], searched in log
space) and EG2's ω in [0, 1]. Its tree is EG2's tree grown with the *biased* costs
b_F x C(F) in Núñez's ICF, (2^ΔI − 1) / (b_F C(F) + 1)^ω; biases let the search make a
test look cheaper or dearer than it is, which is what lets ICET find trees a greedy
measure cannot. Fitness, as Turney's, is the average total cost on examples the tree
was not grown on::

    fitness = mean over validation examples of (test cost paid + E x [misclassified])

with the true costs (a procedure paid once) and E the ``error_cost``. The library is
split at random in halves; a tree is grown on one and scored on the other.

The search: ``population`` individuals, the first one plain EG2 (every b_F = 1, ω = 1)
and the others drawn at random; each of ``generations`` generations keeps the best
(elitism), and fills the rest by tournament selection of two, uniform crossover and a
Gaussian mutation in log space. Every draw comes from
``default_rng([seed, library size])``: the same seed and library give the same biases.
The search is run again whenever the library has doubled since the last one (from
:data:`MIN_EXAMPLES` examples on); between runs the best biases found choose every test
on CS-ID3's loop, as EG2 does with its measure.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..errors import InvalidValueError
from ..features import Feature
from ..library import Example, Library
from ..lookahead import PathCosts
from ..measures import TIE_TOLERANCE, choose
from ..tree import Node, build_tree, gains
from .cs_id3 import CSID3
from .eg2 import EG2Measure
from .params import integer_param

MIN_EXAMPLES = 8
BIAS_RANGE = 4.0  # log2 of the largest bias: biases in [1/16, 16]
MUTATION = 0.5  # standard deviation of a mutation, in log2 units
MUTATION_RATE = 0.2
DEFAULT_ERROR_COST = 1000.0


def walk(node: Node, library: Library, example: Example) -> tuple[str | None, float]:
    """(class, test cost) of classifying ``example`` with ``node`` (base costs, a group
    paid once); a feature the example lacks leads to the node's unknown leaf."""
    by_name = {f.name: f for f in library.features}
    paid: set[str] = set()
    cost = 0.0
    while not node.is_leaf:
        f = by_name[str(node.feature)]
        if f.group_key not in paid:
            paid.add(f.group_key)
            cost += float(f.cost)
        value = example.values.get(f.name)
        code = library.code_of(f.name, value) if value is not None else None
        if code is not None and code in node.branches:
            node = node.branches[code][1]
        else:
            node = node.unknown if node.unknown is not None else Node(label=node.label)
    return node.label, cost


class GeneticSearch:
    """The biases found for one library, and the choice they make (see the module doc)."""

    def __init__(self, library: Library, learner: ICET):
        self.library = library
        self.learner = learner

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
        """EG2's choice with the biased costs now (None: no test has I > 0)."""
        bias, omega = self.learner.current_biases(self.library)
        if g is None:
            g = gains(self.library, idx, cand)
        biased = bias[cand] * costs.at(())[cand]
        return choose(g, biased, EG2Measure(omega), self.learner.tie_tolerance, preferred)


class ICET(CSID3):
    """ICET. Args: ``population`` and ``generations`` of the genetic search, ``seed`` of
    its draws, ``error_cost`` E of its fitness (default 1000; it also drives the fuller
    example after an error and the reported total cost); ``c``, ``fallback``,
    ``tie_tolerance``, ``identification`` as CS-ID3's."""

    name = "icet"

    def __init__(
        self,
        features: Sequence[Feature],
        population: int = 20,
        generations: int = 10,
        seed: int = 0,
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
        self.population = integer_param("population", population, 2, 1000)
        self.generations = integer_param("generations", generations, 0, 1000)
        self.seed = integer_param("seed", seed, 0, 2**63 - 1)
        if self.error_cost is None:
            raise InvalidValueError("error_cost of icet must be a finite number >= 0, not None")
        self.fitness_error_cost: float = self.error_cost
        self.biases = np.ones(len(self.features))
        self.omega = 1.0
        self.fitted_at = 0  # library size of the last search (0: none yet)
        self.best_fitness: float | None = None

    @property
    def searching(self) -> bool:
        return True

    def make_search(self, library: Library) -> GeneticSearch:
        return GeneticSearch(library, self)

    def current_biases(self, library: Library) -> tuple[np.ndarray, float]:
        """The biases and ω to choose with, searched again when ``library`` has doubled."""
        n = len(library)
        if n >= MIN_EXAMPLES and n >= 2 * self.fitted_at:
            self.fitted_at = n
            self.biases, self.omega, self.best_fitness = self.evolve(library)
        return self.biases, self.omega

    def evolve(self, library: Library) -> tuple[np.ndarray, float, float]:
        """The genetic search over ``library`` (see the module doc): best biases, ω,
        fitness."""
        rng = np.random.default_rng([self.seed, len(library)])
        order = rng.permutation(len(library))
        half = len(library) // 2
        grow = Library(library.features, [library.examples[i] for i in order[:half]])
        score = [library.examples[i] for i in order[half:]]
        nf = len(self.features)
        genes = rng.uniform(-BIAS_RANGE, BIAS_RANGE, (self.population, nf + 1))
        genes[:, nf] = rng.uniform(0.0, 1.0, self.population)
        genes[0] = 0.0
        genes[0, nf] = 1.0  # plain EG2
        fit = np.array([self.fitness(x, grow, score) for x in genes])
        for _ in range(self.generations):
            children = [genes[int(np.argmin(fit))].copy()]
            while len(children) < self.population:
                a, b = (self._tournament(fit, rng) for _ in range(2))
                mix = rng.random(nf + 1) < 0.5
                child = np.where(mix, genes[a], genes[b])
                hit = rng.random(nf + 1) < MUTATION_RATE
                child = child + hit * rng.normal(0.0, MUTATION, nf + 1)
                child[:nf] = np.clip(child[:nf], -BIAS_RANGE, BIAS_RANGE)
                child[nf] = np.clip(child[nf], 0.0, 1.0)
                children.append(child)
            genes = np.array(children)
            fit = np.array([self.fitness(x, grow, score) for x in genes])
        best = int(np.argmin(fit))
        return np.exp2(genes[best, :nf]), float(genes[best, nf]), float(fit[best])

    @staticmethod
    def _tournament(fit: np.ndarray, rng: np.random.Generator) -> int:
        a, b = rng.integers(0, fit.size, 2)
        return int(a if fit[a] <= fit[b] else b)

    def fitness(self, genes: np.ndarray, grow: Library, score: list[Example]) -> float:
        """Mean test cost plus error cost on ``score`` of the tree ``genes`` grow."""
        nf = len(self.features)
        bias = np.exp2(genes[:nf])
        by_name = {f.name: float(f.cost) * float(b) for f, b in zip(self.features, bias)}
        tree = build_tree(
            grow, EG2Measure(float(genes[nf])), cost_fn=by_name.__getitem__, tolerance=0.0
        )
        total = 0.0
        for e in score:
            label, cost = walk(tree, grow, e)
            total += cost + (self.fitness_error_cost if label != e.label else 0.0)
        return total / max(1, len(score))
