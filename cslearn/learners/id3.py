"""Brute-force incremental ID3 as an instance of the framework (section 2.3).

Plain information gain (costs ignored) and discrimination with c = infinity: after
classifying an object it measures every remaining feature, and it saves every example.
Its tree is rebuilt from all saved examples after each object; classifying by walking that
tree is the same as CS-ID3's lazy path with the measure ``"i"``, because the path does not
depend on costs -- so the class reuses CS-ID3's functions.
"""

from __future__ import annotations

from collections.abc import Sequence

from ..features import Feature
from ..measures import TIE_TOLERANCE
from .cs_id3 import CSID3


class ID3(CSID3):
    """ID3: ``measure="i"``, ``c=inf``; the same options as CS-ID3 otherwise."""

    name = "id3"

    def __init__(
        self,
        features: Sequence[Feature],
        fallback: str = "unknown",
        tie_tolerance: float = TIE_TOLERANCE,
    ):
        super().__init__(
            features, measure="i", c=float("inf"), fallback=fallback, tie_tolerance=tie_tolerance
        )
