"""Checks of learner parameters: each constructor validates its numbers here, so a NaN,
a negative distance or a string where a number belongs fails at once with a message
naming the parameter (``[params.LEARNER]`` in a scenario file reaches the same check).
"""

from __future__ import annotations

import math

from ..errors import InvalidValueError


def number_param(
    name: str,
    value,
    minimum: float = 0.0,
    maximum: float = math.inf,
    allow_inf: bool = False,
    meaning: str = "",
) -> float:
    """``value`` as a float, or :class:`InvalidValueError` naming ``name``.

    Args:
        name: the parameter (for the message).
        value: an int or float (a bool or string is refused).
        minimum, maximum: the closed range.
        allow_inf: whether ``inf`` (when ``maximum`` is ``inf``) is meaningful.
        meaning: what the parameter is, for the message.
    """
    what = f" ({meaning})" if meaning else ""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InvalidValueError(f"{name}{what} must be a number, not {value!r}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if math.isnan(x) or (math.isinf(x) and not (allow_inf and x > 0)):
        allowed = " (inf is allowed)" if allow_inf else ""
        raise InvalidValueError(f"{name}{what} must be a finite number{allowed}, not {value!r}")
    if not minimum <= x <= maximum:
        high = "" if math.isinf(maximum) else f" and <= {maximum:g}"
        raise InvalidValueError(f"{name}{what} must be >= {minimum:g}{high}, not {value!r}")
    return x


def integer_param(name: str, value: object, minimum: int, maximum: int, meaning: str = "") -> int:
    """``value`` as an int in ``[minimum, maximum]``, or :class:`InvalidValueError`
    naming ``name`` (a float with a fraction, a bool or a string is refused)."""
    x = number_param(name, value, minimum, maximum, meaning=meaning)
    if int(x) != x:
        what = f" ({meaning})" if meaning else ""
        raise InvalidValueError(
            f"{name}{what} must be an integer {minimum}..{maximum}, not {value!r}"
        )
    return int(x)
