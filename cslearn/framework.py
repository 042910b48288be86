"""The CS-learning framework of Table 1: the one loop every learner goes through.

For each object, :func:`run_object` does::

    repeat: identify -> predict; if no class yet: select a feature, measure it
    verify the prediction by attempting it (probe.attempt)
    on failure (Table 6, step 4): exclude the failed class, predict again from the
        examples of the other classes (this may measure more features, which are charged);
        when the learner has nothing left to predict from, guess an untried class from
        probe.labels (in their order, or drawn from ``rng``)
    discriminate: measure what the learner asks until the new example is discriminated
    update the library with the new example and the class whose attempt succeeded

A learner implements the five functions of :class:`Learner`. Costs are asked from the
probe at selection time through :meth:`ObjectState.cost` (0 once a feature's value, or its
group, is known); one measurement reveals every feature of its group.

An object counts one error when its *first* prediction was wrong or absent.
"""

from __future__ import annotations

import inspect
from abc import ABC, abstractmethod
from collections.abc import Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Generic, TypeVar, cast, overload

import numpy as np

from .features import Feature, Value, check_features
from .library import Example, Library
from .probe import Probe


@dataclass(frozen=True)
class MeasurementRecord:
    """One measurement: the feature asked for, its value, the cost, what the group revealed."""

    feature: str
    value: Value | None
    cost: float
    revealed: dict[str, Value] = field(default_factory=dict)


@dataclass(frozen=True)
class AttemptRecord:
    """One attempt of a class on the object."""

    label: str
    success: bool
    cost: float = 0.0
    cause: str = ""
    guessed: bool = False  # a guess after the learner had nothing left to predict from


@dataclass
class ObjectRecord:
    """Everything that happened to one object.

    Attributes:
        index: 1-based position in the run.
        name: the object's name (``probe.name`` when it has one).
        predicted: the first prediction (None: no prediction).
        correct: the class whose attempt succeeded (None: no class succeeded).
        measurements: every measurement, in order.
        attempts: every attempt, in order.
        values: every feature value known at the end (measured or revealed).
        saved: whether the learner saved the example.
        library_size: library size after the update.
    """

    index: int
    name: str
    predicted: str | None = None
    correct: str | None = None
    measurements: list[MeasurementRecord] = field(default_factory=list)
    attempts: list[AttemptRecord] = field(default_factory=list)
    values: dict[str, Value] = field(default_factory=dict)
    saved: bool = False
    library_size: int = 0
    first_attempt_success: bool = False

    @property
    def error(self) -> bool:
        """The first prediction was absent or its attempt failed (2.1.1 counts no-prediction)."""
        return not self.first_attempt_success

    @property
    def measure_cost(self) -> float:
        return float(sum(m.cost for m in self.measurements))

    @property
    def attempt_cost(self) -> float:
        return float(sum(a.cost for a in self.attempts))

    @property
    def cost(self) -> float:
        """Measuring plus attempting (attempts cost 0 in the table domains)."""
        return self.measure_cost + self.attempt_cost

    @property
    def features_measured(self) -> int:
        """Features whose value became known for this object (group-mates included)."""
        return len(self.values)


@dataclass
class Notes:
    """A learner's notes on one object, made fresh for every object by
    :meth:`Learner.new_notes`. A learner that keeps more subclasses this with its own
    typed fields.

    Attributes:
        fuller_spent: what the fuller example after an error has measured so far
            (:func:`cslearn.lookahead.fuller_example`).
    """

    fuller_spent: float = 0.0


NotesT = TypeVar("NotesT", bound=Notes)
IdentT = TypeVar("IdentT")


class ObjectState(Generic[NotesT]):
    """The new example under construction, and the probe it is measured through.

    Learners read ``values`` and ``excluded`` and keep their per-object notes in ``notes``
    (the learner's own :class:`Notes` type; plain :class:`Notes` when none is given).
    """

    @overload
    def __init__(self: ObjectState[Notes], probe: Probe, record: ObjectRecord) -> None: ...

    @overload
    def __init__(self, probe: Probe, record: ObjectRecord, notes: NotesT) -> None: ...

    def __init__(self, probe: Probe, record: ObjectRecord, notes: Any = None) -> None:
        self.probe = probe
        self.record = record
        self.values: dict[str, Value] = {}
        self.excluded: frozenset[str] = frozenset()
        self.notes: NotesT = cast(NotesT, Notes() if notes is None else notes)
        self.correct: str | None = None
        #: the classes seen to work on the object: the saved class and what the probe
        #: reported with the success (:attr:`cslearn.probe.Attempt.works`)
        self.worked: frozenset[str] = frozenset()
        self.tried: set[str] = set()  # features measured (or asked for) on this object
        self.unavailable: set[str] = set()  # measured, but cannot be measured here

    def untried(self, features: Sequence[Feature]) -> list[Feature]:
        """The features neither known nor already asked for, in declaration order."""
        return [f for f in features if f.name not in self.values and f.name not in self.tried]

    def cheapest(self, features: Sequence[Feature]) -> str | None:
        """The cheapest untried feature now (ties: declaration order), or None."""
        best, best_cost = None, None
        for f in self.untried(features):
            c = self.cost(f.name)
            if best_cost is None or c < best_cost:
                best, best_cost = f.name, c
        return best

    def next_of_all(self, features: Sequence[Feature]) -> str | None:
        """The next feature for a learner that measures every feature (ID3, IBL).

        Ordered by the state-dependent surcharge first (what the probe asks beyond the
        feature's base cost -- a robot's moving cost), then by cost: everything measurable
        where the robot stands is measured before it moves on, and the nearest position
        comes next. Without surcharges (table domains) this is simply the cheapest.
        """
        best, best_key = None, None
        for f in self.untried(features):
            c = self.cost(f.name)
            key = (round(max(0.0, c - float(f.cost)), 9), c)
            if best_key is None or key < best_key:
                best, best_key = f.name, key
        return best

    def known(self, feature: str) -> bool:
        return feature in self.values

    def cost(self, feature: str) -> float:
        """What measuring ``feature`` costs now (0 if its value is known)."""
        if feature in self.values:
            return 0.0
        return float(self.probe.cost(feature))

    def costs(self, features: Sequence[Feature]) -> np.ndarray[Any, np.dtype[np.float64]]:
        return np.array([self.cost(f.name) for f in features], float)

    def measure(self, feature: str) -> MeasurementRecord | None:
        """Measure ``feature`` through the probe (nothing happens if it is already known)."""
        if feature in self.values:
            return None
        self.tried.add(feature)
        m = self.probe.measure(feature)
        # A None value cannot be measured here: it stays unknown, and is not asked again.
        gone = {k for k, v in m.values.items() if v is None}
        self.unavailable |= gone
        self.tried |= gone
        self.values.update({k: v for k, v in m.values.items() if v is not None})
        rec = MeasurementRecord(
            feature=feature,
            value=m.values.get(feature),
            cost=float(m.cost),
            revealed={k: v for k, v in m.values.items() if k != feature and v is not None},
        )
        self.record.measurements.append(rec)
        return rec


class Learner(ABC, Generic[NotesT, IdentT]):
    """A CS-learning method: the five functions of Table 1 over an example library.

    ``Learner[N, I]``: ``N`` is the learner's per-object :class:`Notes` type (made by
    :meth:`new_notes`), ``I`` what :meth:`identify` returns and :meth:`predict` and
    :meth:`select` read. Subclasses set :attr:`name` and implement the functions.
    ``run_object`` calls them; learners never call the probe themselves, only through
    :class:`ObjectState`.

    Parameters follow scikit-learn's discipline: every constructor parameter after
    ``features`` is stored under its own name, unchanged once validated, so
    :meth:`get_params` returns what rebuilds the learner
    (``type(l)(features, **l.get_params())``), and :attr:`PARAMS` is read from the
    constructor's signature. :func:`cslearn.checks.check_learner` checks all of it.
    """

    name: str = "learner"
    #: the constructor's parameters after ``features``, from its signature
    PARAMS: ClassVar[tuple[str, ...]] = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls.PARAMS = constructor_params(cls)

    def __init__(self, features: Sequence[Feature]):
        self.features = check_features(features)
        self.library = Library(self.features)

    def get_params(self) -> dict[str, Any]:
        """The constructor parameters (after ``features``) of this learner, by name."""
        return {p: getattr(self, p) for p in self.PARAMS}

    @abstractmethod
    def new_notes(self) -> NotesT:
        """Fresh per-object notes (``run_object`` makes one for every object)."""

    def start(self, state: ObjectState[NotesT]) -> None:
        """Called once per object before the loop."""

    @abstractmethod
    def identify(self, state: ObjectState[NotesT]) -> IdentT:
        """The saved examples consistent with what is known of the new object."""

    @abstractmethod
    def predict(self, state: ObjectState[NotesT], identified: IdentT) -> str | None:
        """A class when one can be predicted from ``identified``, else None."""

    @abstractmethod
    def select(self, state: ObjectState[NotesT], identified: IdentT) -> str | None:
        """The next feature to use (may be known already: then it costs 0), or None."""

    def measured(self, state: ObjectState[NotesT], feature: str) -> None:
        """Called after the selected feature's value is known (e.g. to descend a tree)."""

    @abstractmethod
    def discriminate(self, state: ObjectState[NotesT], error: bool) -> str | None:
        """After verification: the next feature to measure to discriminate, or None."""

    @abstractmethod
    def update(self, state: ObjectState[NotesT], error: bool) -> bool:
        """Update the library with the new example (class ``state.correct``); saved?"""

    @abstractmethod
    def description(self) -> Hashable:
        """What convergence compares: a tree's signature, or the library."""

    @property
    def library_size(self) -> int:
        return len(self.library)

    def new_example(self, state: ObjectState[NotesT]) -> Example:
        """The new example: the values known for this object over the learner's features."""
        names = {f.name for f in self.features}
        values = {k: v for k, v in state.values.items() if k in names}
        label = state.correct or ""
        works = state.worked - {label}
        return Example(values=values, label=label, name=state.record.name, works=works)


def constructor_params(cls: type) -> tuple[str, ...]:
    """The names of ``cls``'s constructor parameters after ``self`` and ``features``
    (a learner's :attr:`Learner.PARAMS`); ``*args``/``**kwargs`` are not parameters."""
    sig = inspect.signature(cls)
    names = []
    for p in list(sig.parameters.values())[1:]:
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        names.append(p.name)
    return tuple(names)


AnyLearner = Learner[Any, Any]


def _predict(learner: AnyLearner, state: ObjectState[Any], limit: int) -> str | None:
    """Steps 2(a)-(d): identify, predict, else select and measure; None = no prediction."""
    for _ in range(limit):
        identified = learner.identify(state)
        label = learner.predict(state, identified)
        if label is not None:
            return None if label in state.excluded else label
        feature = learner.select(state, identified)
        if feature is None:
            return None
        state.measure(feature)
        learner.measured(state, feature)
    raise RuntimeError(f"{learner.name}: prediction did not settle in {limit} steps")


def run_object(
    learner: AnyLearner,
    probe: Probe,
    index: int = 1,
    rng: np.random.Generator | None = None,
) -> ObjectRecord:
    """Run one object through the Table 1 loop and return what happened.

    Args:
        learner: the learner (its library is updated).
        probe: the object.
        index: the object's 1-based position in its run (for the record).
        rng: when given, classes are guessed at random among the untried ones; otherwise
            in the order of ``probe.labels``.
    """
    record = ObjectRecord(index=index, name=str(getattr(probe, "name", "") or ""))
    state = ObjectState(probe, record, learner.new_notes())
    learner.start(state)
    limit = 4 * (len(learner.features) + 2)
    label = _predict(learner, state, limit)
    record.predicted = label
    guessed = False
    while True:
        if label is None:
            untried = [c for c in probe.labels if c not in state.excluded]
            if not untried:
                break  # no class works for this object
            label = untried[int(rng.integers(len(untried)))] if rng is not None else untried[0]
            guessed = True
        att = probe.attempt(label)
        record.attempts.append(
            AttemptRecord(
                label=label,
                success=bool(att.success),
                cost=float(att.cost),
                cause=str(att.cause),
                guessed=guessed,
            )
        )
        if att.success:
            # The probe may name the class canonically (the robot's "Front-Wrap@6in,*"
            # for an attempt from 90 deg); the example is saved under that name.
            state.correct = att.label or label
            state.worked = frozenset({state.correct} | set(att.works))
            record.first_attempt_success = (
                len(record.attempts) == 1 and record.predicted is not None
            )
            break
        state.excluded = state.excluded | {label}
        guessed = False
        label = _predict(learner, state, limit)
    record.correct = state.correct
    error = record.error
    if state.correct is not None:
        for _ in range(len(learner.features) + 1):
            feature = learner.discriminate(state, error)
            if feature is None or state.known(feature) or feature in state.tried:
                break
            state.measure(feature)
        record.saved = bool(learner.update(state, error))
    record.values = dict(state.values)
    record.library_size = learner.library_size
    return record
