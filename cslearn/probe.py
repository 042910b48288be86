"""The seam between learning and the world: one object in front of the learner.

``cslearn`` owns this protocol. A table-driven probe (the simple and synthetic domains,
unit tests) and the MuJoCo probe of ``hero_sim`` both implement it, so every learner
runs unchanged against both.

Two facts the protocol carries:

* costs may depend on state -- :meth:`Probe.cost` is asked each time (a robot's moving
  cost depends on where it stands), and a feature already known costs nothing;
* one measurement may reveal several features -- :meth:`Probe.measure` returns every
  value its procedure produced (one D-Scan gives Height, Depth and Top-Hole?);
* a feature may be *unavailable* -- a value of ``None`` means "cannot be measured here"
  (a robot that cannot take the poses its procedure needs). The learner treats it as
  unknown: it is not part of the example, and it is not asked for again on that object.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

from .errors import UnknownNameError
from .features import Feature, Value


@dataclass(frozen=True)
class Measurement:
    """The outcome of measuring one feature: every value revealed, and what it cost.

    A value of ``None`` says the feature cannot be measured here (it stays unknown).
    """

    values: Mapping[str, Value | None]
    cost: float
    details: Mapping[str, object] = field(default_factory=dict)


@dataclass(frozen=True)
class Attempt:
    """The outcome of executing a class (a grasp): truthy exactly when it succeeded."""

    label: str
    success: bool
    cost: float = 0.0
    cause: str = ""
    details: Mapping[str, object] = field(default_factory=dict)
    #: a success: the other classes the probe knows to work on the object (a robot's
    #: ``*`` class covers every approach; what its own matching successes showed). The
    #: example saved keeps them (:attr:`cslearn.library.Example.works`).
    works: frozenset[str] = frozenset()

    def __bool__(self) -> bool:
        return self.success


@runtime_checkable
class Probe(Protocol):
    """One object in front of the learner."""

    @property
    def features(self) -> Sequence[Feature]:
        """Every feature that could be measured on this object."""
        ...

    @property
    def labels(self) -> Sequence[str]:
        """Every class that could be executed (used to guess when nothing is left)."""
        ...

    def cost(self, feature: str) -> float:
        """What measuring ``feature`` would cost now (0 when its value is already known)."""
        ...

    def measure(self, feature: str) -> Measurement:
        """Measure ``feature``; the cost is charged and every value of its group returned
        (``None`` for a feature that cannot be measured here)."""
        ...

    def attempt(self, label: str) -> Attempt:
        """Execute class ``label`` (e.g. a grasp); the attempt says whether it succeeded."""
        ...


class TableProbe:
    """A probe over a table of known feature values and a true class.

    Used by the simple and synthetic domains and by unit tests. Costs are the features'
    base costs; a group is paid once per object; attempts succeed exactly for the true class.
    A value of ``None`` in the table is a feature that cannot be measured on this object.
    """

    def __init__(
        self,
        features: Sequence[Feature],
        values: Mapping[str, Value | None],
        label: str,
        labels: Sequence[str],
        name: str = "",
    ):
        self._features = list(features)
        self._by_name = {f.name: f for f in self._features}
        self._values = dict(values)
        self._label = label
        self._labels = list(labels)
        self.name = name
        self._paid_groups: set[str] = set()

    @property
    def features(self) -> Sequence[Feature]:
        return self._features

    @property
    def labels(self) -> Sequence[str]:
        return self._labels

    def _feature(self, name: str) -> Feature:
        try:
            return self._by_name[name]
        except KeyError:
            raise UnknownNameError("feature", name, self._by_name) from None

    def cost(self, feature: str) -> float:
        f = self._feature(feature)
        return 0.0 if f.group_key in self._paid_groups else float(f.cost)

    def measure(self, feature: str) -> Measurement:
        f = self._feature(feature)
        cost = self.cost(feature)
        self._paid_groups.add(f.group_key)
        revealed = {
            g.name: self._values[g.name]
            for g in self._features
            if g.group_key == f.group_key and g.name in self._values
        }
        return Measurement(values=revealed, cost=cost)

    def attempt(self, label: str) -> Attempt:
        ok = label == self._label
        return Attempt(label=label, success=ok, cause="" if ok else "wrong class")
