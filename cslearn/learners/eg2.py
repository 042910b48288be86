"""EG2 (Núñez 1991, "The use of background knowledge in decision tree induction",
Machine Learning 6): a cost-sensitive ID3 whose test is the one of greatest
Information Cost Function

    ICF(F) = (2^ΔI(F) − 1) / (C(F) + 1)^ω

ΔI the information gain of F at the node, C its cost now (0 once known or paid with its
group), ω in [0, 1] the strength of the cost bias: ω = 0 is ID3 with the gain read as
2^ΔI − 1; ω = 1 (the default) weighs cost fully, as Núñez's experiments did.

Everything else is CS-ID3's (Table 2): the lazy path over partial examples, the test
memory and tie tolerance that let a tree converge, discrimination with distance ``c``,
saving every example, and the optional ``error_cost``; only the selection measure
differs, so the two are compared on exactly the same loop.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..features import Feature
from ..measures import TIE_TOLERANCE
from .cs_id3 import CSID3
from .params import number_param


@dataclass(frozen=True)
class EG2Measure:
    """The ICF of EG2 with cost bias ``omega`` (a picklable measure)."""

    omega: float = 1.0

    def __call__(self, gain: np.ndarray, cost: np.ndarray) -> np.ndarray:
        g = np.asarray(gain, float)
        c = np.maximum(np.asarray(cost, float), 0.0)
        with np.errstate(over="ignore", invalid="ignore"):
            out: np.ndarray = (np.exp2(g) - 1.0) / np.power(c + 1.0, self.omega)
        return out


class EG2(CSID3):
    """EG2: CS-ID3's loop with Núñez's ICF as the measure. Args: ``omega`` the cost
    bias in [0, 1]; ``c``, ``fallback``, ``tie_tolerance``, ``identification`` and
    ``error_cost`` as CS-ID3's."""

    name = "eg2"

    def __init__(
        self,
        features: Sequence[Feature],
        omega: float = 1.0,
        c: float = 0.0,
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
        identification: str = "path",
        error_cost: float | None = None,
    ):
        super().__init__(
            features,
            measure="nunez",
            c=c,
            fallback=fallback,
            tie_tolerance=tie_tolerance,
            identification=identification,
            error_cost=error_cost,
        )
        self.omega = number_param("omega", omega, 0.0, 1.0, meaning="EG2's cost bias")
        self.measure_fn = EG2Measure(self.omega)
