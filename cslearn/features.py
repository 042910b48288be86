"""Features: what can be measured about an object, at what cost, and how values compare.

A feature has a kind (boolean, nominal, numeric), a base cost, and a group. Features
produced by one procedure share a group: measuring any of them reveals all of them and
the procedure is paid once. Numeric features carry an expected error; two numeric
values whose difference is within it are the same value for branching and matching
(Tan, section 3: value merging).
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable
from dataclasses import dataclass
from enum import Enum

import numpy as np

from .errors import InvalidTypeError, InvalidValueError

Value = bool | str | float


class Kind(str, Enum):
    """The value type of a feature."""

    BOOLEAN = "boolean"
    NOMINAL = "nominal"
    NUMERIC = "numeric"


@dataclass(frozen=True)
class Feature:
    """One measurable feature.

    Attributes:
        name: unique name, e.g. ``"Depth"`` or ``"Top-Hole?@6in,90deg"``.
        kind: boolean, nominal or numeric.
        cost: the base measurement cost (seconds in the robot domain). A probe may add a
            state-dependent part (moving cost); ask the probe, not this field, what a
            measurement costs now.
        group: the procedure that produces this feature; ``None`` means a group of its own.
        error: expected error of a numeric feature (same units as its values).
        low, high: the value range used to normalise numeric differences to [0, 1].
    """

    name: str
    kind: Kind = Kind.BOOLEAN
    cost: float = 1.0
    group: str | None = None
    error: float = 0.0
    low: float = 0.0
    high: float = 1.0

    def __post_init__(self) -> None:
        if not isinstance(self.name, str):
            raise InvalidTypeError(f"Feature name must be a string, not {self.name!r}")
        if not self.name.strip() or not self.name.isprintable():
            raise InvalidValueError(
                f"Feature name must be a non-blank name of printable characters, not {self.name!r}"
            )
        if not isinstance(self.kind, Kind):
            hint = ""
            if isinstance(self.kind, str) and self.kind in {k.value for k in Kind}:
                hint = f" (Kind({self.kind!r}))"
            raise InvalidTypeError(
                f"Feature {self.name!r}: kind must be a Kind{hint}, one of "
                f"{', '.join('Kind.' + k.name for k in Kind)}; not {self.kind!r}"
            )
        if self.group is not None and not isinstance(self.group, str):
            raise InvalidTypeError(
                f"Feature {self.name!r}: group must be a string or None, not {self.group!r}"
            )
        for key in ("cost", "error", "low", "high"):
            _check_number(self.name, key, getattr(self, key), minimum=key in ("cost", "error"))
        if self.low > self.high:
            raise InvalidValueError(
                f"Feature {self.name!r}: low ({self.low!r}) must be <= high ({self.high!r})"
            )

    @property
    def group_key(self) -> str:
        """The name of the group this feature is paid with (itself when ungrouped)."""
        return self.group if self.group is not None else self.name

    def same(self, a: Value, b: Value) -> bool:
        """Whether two values of this feature match (numeric: within the expected error)."""
        if self.kind is Kind.NUMERIC:
            return abs(float(a) - float(b)) <= self.error + 1e-9
        return a == b

    def difference(self, a: Value | None, b: Value | None) -> float:
        """Per-feature distance term of Tan's section 2 (unknown on either side: 0.5)."""
        if a is None or b is None:
            return 0.5
        if self.kind is Kind.NUMERIC:
            if self.same(a, b):
                return 0.0
            span = self.high - self.low
            d = abs(float(a) - float(b)) / span if span > 0 else 1.0
            return min(1.0, d)
        return 0.0 if a == b else 1.0


def _check_number(feature: str, key: str, value: object, minimum: bool) -> None:
    """A feature's number: real, finite, and >= 0 when ``minimum``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidTypeError(f"Feature {feature!r}: {key} must be a number, not {value!r}")
    try:
        x = float(value)
    except OverflowError:
        x = math.inf
    if not math.isfinite(x):
        raise InvalidValueError(f"Feature {feature!r}: {key} must be finite, not {value!r}")
    if minimum and x < 0:
        raise InvalidValueError(f"Feature {feature!r}: {key} must be >= 0, not {value!r}")


def check_features(features: object) -> list[Feature]:
    """``features`` as a list of :class:`Feature` with distinct names, else
    :class:`~cslearn.errors.InvalidTypeError` / :class:`~cslearn.errors.InvalidValueError`."""
    if isinstance(features, (str, bytes)) or not isinstance(features, Iterable):
        raise InvalidTypeError(f"features must be a sequence of Feature, not {features!r}")
    out = list(features)
    for f in out:
        if not isinstance(f, Feature):
            raise InvalidTypeError(f"features must hold Feature objects, not {f!r}")
    names = [f.name for f in out]
    if len(set(names)) != len(names):
        twice = sorted({n for n in names if names.count(n) > 1})
        raise InvalidValueError(f"feature names must be unique; given twice: {', '.join(twice)}")
    return out


def value_problem(feature: Feature, value: object) -> str | None:
    """What a value of ``feature`` must be when ``value`` is not one, else None: true or
    false (boolean), a string (nominal), a finite number (numeric)."""
    if feature.kind is Kind.BOOLEAN:
        ok = isinstance(value, (bool, np.bool_))
        want = "true or false"
    elif feature.kind is Kind.NOMINAL:
        ok = isinstance(value, str)
        want = "a string"
    else:
        ok = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
        if ok:
            try:
                ok = math.isfinite(float(value))  # type: ignore[arg-type]
            except OverflowError:
                ok = False
        want = "a finite number"
    return None if ok else want
