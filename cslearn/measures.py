"""Feature-selection measures: information gain I and cost C combined into one score.

``I2/C`` is Tan's (CS-ID3), ``(2^I-1)/(C+1)`` Nunez's EG2, ``I/C`` Norton's IDX and plain
``I`` Quinlan's ID3. A feature already paid for costs 0: measures that divide by C then
score it infinite, so known features are used first (Table 6, step 3f).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .errors import UnknownNameError

Measure = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _divide(num: np.ndarray, cost: np.ndarray) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        out: np.ndarray = np.where(cost > 0, num / np.where(cost > 0, cost, 1.0), np.inf)
    return out


def tan(gain: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """I^2 / C (Tan & Schlimmer, 1989)."""
    return _divide(gain**2, cost)


def nunez(gain: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """(2^I - 1) / (C + 1) (Nunez, 1991: EG2)."""
    out: np.ndarray = (np.exp2(gain) - 1.0) / (cost + 1.0)
    return out


def norton(gain: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """I / C (Norton, 1989: IDX)."""
    return _divide(gain, cost)


def information(gain: np.ndarray, cost: np.ndarray) -> np.ndarray:
    """Plain information gain I (ID3): costs are ignored."""
    return np.asarray(gain, float)


MEASURES: dict[str, Measure] = {
    "i2/c": tan,
    "nunez": nunez,
    "i/c": norton,
    "i": information,
}


def get_measure(name: str) -> Measure:
    """The selection measure called ``name`` (one of :data:`MEASURES`)."""
    try:
        return MEASURES[name]
    except KeyError:
        raise UnknownNameError("selection measure", name, MEASURES) from None


GAIN_EPS = 1e-9  # a feature must have I > 0 (beyond rounding) to be selected


TIE_TOLERANCE = 0.1


def choose(
    gain: np.ndarray,
    cost: np.ndarray,
    measure: Measure,
    tolerance: float = TIE_TOLERANCE,
    preferred: int | None = None,
) -> int | None:
    """Position of the best feature, or None when no feature has I > 0.

    Scores within ``tolerance`` (relative) of the best are ties. A tie goes to
    ``preferred`` (the feature this node tested before) when it is among them, else to the
    feature declared first. Why: with partial examples the gains of near-equivalent
    features (B, C, D of the synthetic concept at equal costs) drift with the very
    measurements the tree makes, and a strict argmax lets the root swap between them for
    ever, so the tree never converges; a test is replaced only when another is clearly
    better. Among features of infinite score (already paid for: cost 0) the gain decides,
    with the same tolerance.
    """
    ok = gain > GAIN_EPS
    if not ok.any():
        return None
    score = np.where(ok, measure(gain, cost), -np.inf)
    top = score.max()
    if np.isinf(top):
        tied = ok & np.isinf(score)
        g = np.where(tied, gain, -np.inf)
        tied &= g >= g.max() * (1.0 - tolerance) - 1e-12
    else:
        tied = ok & (score >= top * (1.0 - tolerance) - 1e-12 * max(1.0, abs(top)))
    if preferred is not None and 0 <= preferred < tied.size and tied[preferred]:
        return int(preferred)
    return int(np.flatnonzero(tied)[0])
