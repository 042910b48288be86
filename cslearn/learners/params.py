"""Checks of learner parameters: each constructor validates its numbers here, so a NaN,
a negative distance or a string where a number belongs fails at once with a message
naming the parameter (``[params.LEARNER]`` in a scenario file reaches the same check).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InvalidTypeError, InvalidValueError


def number_param(
    name: str,
    value: object,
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
        raise InvalidTypeError(f"{name}{what} must be a number, not {value!r}")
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


def choice_param(name: str, value: object, choices: tuple[str, ...]) -> str:
    """``value`` when it is one of ``choices``, else :class:`InvalidValueError` naming
    ``name`` and the choices (:class:`InvalidTypeError` for a value that is not a string)."""
    listed = " or ".join(repr(c) for c in choices)
    if not isinstance(value, str):
        raise InvalidTypeError(f"{name} must be {listed}, not {value!r}")
    if value not in choices:
        raise InvalidValueError(f"{name} must be {listed}, not {value!r}")
    return value


def integer_param(name: str, value: object, minimum: int, maximum: int, meaning: str = "") -> int:
    """``value`` as an int in ``minimum..maximum`` (an integral float is accepted), else
    :class:`InvalidValueError` naming ``name`` (:class:`InvalidTypeError`: not a number)."""
    what = f"{name} ({meaning})" if meaning else name
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer)):
        raise InvalidTypeError(f"{what} must be an integer {minimum}..{maximum}, not {value!r}")
    if isinstance(value, float) and not (math.isfinite(value) and value.is_integer()):
        raise InvalidValueError(f"{what} must be an integer {minimum}..{maximum}, not {value!r}")
    if not minimum <= int(value) <= maximum:
        raise InvalidValueError(f"{what} must be an integer {minimum}..{maximum}, not {value!r}")
    return int(value)


def optional_number_param(name: str, value: object, meaning: str = "") -> float | None:
    """None, or ``value`` as a finite number >= 0 (:func:`number_param`)."""
    if value is None:
        return None
    return number_param(name, value, meaning=meaning)
