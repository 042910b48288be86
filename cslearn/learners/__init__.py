"""The four learners of the paper, by name: ``cs-id3``, ``id3``, ``cs-ibl``, ``ibl``; and
``cs-id3-la``, CS-ID3 with a lookahead selection (:mod:`cslearn.lookahead`); and the
classic test-cost trees on the same loop: ``eg2`` (Núñez 1991), ``idx`` (Norton 1989),
``icet`` (Turney 1995), ``mincost`` (Ling et al. 2004) and ``cs-opt`` (the minimum
expected-cost tree over the library)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from ..errors import UnknownNameError
from ..features import Feature
from ..framework import AnyLearner
from .cs_ibl import CSIBL
from .cs_id3 import CSID3, CSID3Lookahead
from .cs_opt import CSOpt
from .eg2 import EG2
from .ibl import IBL
from .icet import ICET
from .id3 import ID3
from .idx import IDX
from .mincost import MinCost

LEARNERS: dict[str, type[AnyLearner]] = {
    "cs-id3": CSID3,
    "id3": ID3,
    "cs-ibl": CSIBL,
    "ibl": IBL,
    "cs-id3-la": CSID3Lookahead,
    "eg2": EG2,
    "idx": IDX,
    "icet": ICET,
    "mincost": MinCost,
    "cs-opt": CSOpt,
}


def make_learner(name: str, features: Sequence[Feature], **params: Any) -> AnyLearner:
    """A new learner called ``name`` over ``features``.

    Raises:
        UnknownNameError: an unknown learner or parameter name.
    """
    try:
        cls = LEARNERS[name] if isinstance(name, str) else None
        if cls is None:
            raise KeyError(name)
    except KeyError:
        raise UnknownNameError("learner", str(name), LEARNERS) from None
    for key in params:
        if key not in cls.PARAMS:
            raise UnknownNameError(f"parameter of learner '{name}'", key, cls.PARAMS or ["(none)"])
    return cls(features, **params)


__all__ = [
    "LEARNERS",
    "make_learner",
    "CSID3",
    "CSID3Lookahead",
    "ID3",
    "CSIBL",
    "IBL",
    "EG2",
    "IDX",
    "ICET",
    "MinCost",
    "CSOpt",
]
