"""A conformance check for learners, in the manner of scikit-learn's ``check_estimator``
and Gymnasium's ``check_env``: what every learner must do to run in the framework.

:func:`check_learner` builds the learner class on a small domain of its own and checks:

* parameters -- :attr:`~cslearn.framework.Learner.PARAMS` is the constructor's
  signature after ``features``, every parameter has a default, :meth:`get_params`
  returns the values given (the defaults, and each default passed back in), and
  ``type(l)(features, **l.get_params())`` rebuilds an equal learner;
* validation -- every parameter refuses a value of no sensible type with
  :class:`~cslearn.errors.InvalidValueError`, and bad features with the library's own
  errors;
* the Table 1 loop -- on every object the record is consistent with itself (cost paid is
  the sum of what was charged, every measured feature is a known value, the prediction
  and the saved class are classes of the domain, the library grew by the one example
  saved) and notes are fresh per object;
* determinism and learning -- two fresh learners given the same objects make the same
  records, and the learner converges on a small noise-free concept.

It raises :class:`LearnerCheckError` naming the first broken rule. The test suite runs it
over every learner of :data:`cslearn.learners.LEARNERS`.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Iterator
from typing import Any

from .errors import CSLearnError, InvalidValueError
from .features import Feature, Kind
from .framework import AnyLearner, Learner, Notes, ObjectRecord, run_object
from .probe import TableProbe
from .runs import run_sequence

__all__ = ["LearnerCheckError", "check_learner", "check_record"]

#: the check domain: class "yes" exactly when A and (B or Colour == "red"); B and Size
#: are one procedure (measuring either reveals both)
CHECK_FEATURES = [
    Feature("A", Kind.BOOLEAN, cost=1.0),
    Feature("B", Kind.BOOLEAN, cost=4.0, group="scan"),
    Feature("Size", Kind.NUMERIC, cost=4.0, group="scan", error=0.5, high=10.0),
    Feature("Colour", Kind.NOMINAL, cost=2.0),
]
CHECK_LABELS = ["no", "yes"]


class LearnerCheckError(AssertionError):
    """A learner broke one of the framework's rules (the message says which)."""


def _check_objects() -> list[TableProbe]:
    """The 16 objects of the check domain, in a fixed order that mixes the classes."""
    probes = []
    for k in range(16):
        a, b, red, big = bool(k & 1), bool(k & 2), bool(k & 4), bool(k & 8)
        values = {"A": a, "B": b, "Size": 8.0 if big else 2.0, "Colour": "red" if red else "blue"}
        label = "yes" if a and (b or red) else "no"
        probes.append(TableProbe(CHECK_FEATURES, values, label, CHECK_LABELS, name=f"o{k}"))
    order = [5, 0, 3, 10, 7, 12, 1, 14, 6, 9, 15, 2, 11, 4, 13, 8]
    return [probes[i] for i in order]


def _stream() -> Iterator[TableProbe]:
    while True:
        yield from _check_objects()


def _fail(cls: type, rule: str) -> LearnerCheckError:
    return LearnerCheckError(f"{getattr(cls, 'name', cls.__name__)}: {rule}")


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


def check_params(cls: type[AnyLearner]) -> None:
    """PARAMS from the signature, defaults for all, values stored verbatim, rebuild."""
    sig = inspect.signature(cls.__init__)
    listed = list(sig.parameters.values())
    if [p.name for p in listed[:2]] != ["self", "features"]:
        raise _fail(cls, "the constructor must start (self, features, ...)")
    params = [p for p in listed[2:] if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)]
    if tuple(p.name for p in params) != cls.PARAMS:
        raise _fail(cls, f"PARAMS {cls.PARAMS} is not the signature's {[p.name for p in params]}")
    if len(params) != len(listed) - 2:
        raise _fail(cls, "*args/**kwargs hide parameters from PARAMS; list them")
    for p in params:
        if p.default is p.empty:
            raise _fail(cls, f"parameter {p.name!r} needs a default")
    learner = cls(CHECK_FEATURES)
    try:
        got = learner.get_params()
    except AttributeError as exc:
        raise _fail(cls, f"a parameter is not stored under its own name ({exc})") from None
    for p in params:
        if p.name not in got or not _same(got[p.name], p.default):
            raise _fail(
                cls,
                f"parameter {p.name!r} is not stored under its own name, unchanged "
                f"(default {p.default!r}, get_params gives {got.get(p.name, '(missing)')!r})",
            )
    again = cls(CHECK_FEATURES, **got).get_params()
    if set(again) != set(got) or not all(_same(again[k], got[k]) for k in got):
        raise _fail(cls, f"rebuilt from get_params() it has other parameters: {again}")


def check_validation(cls: type[AnyLearner]) -> None:
    """Every parameter refuses a value of no sensible type; bad features are refused."""
    junk = object()
    for name in cls.PARAMS:
        try:
            cls(CHECK_FEATURES, **{name: junk})
        except InvalidValueError as exc:
            if name not in str(exc):
                raise _fail(cls, f"the error for a bad {name!r} does not name it: {exc}") from None
        except Exception as exc:
            raise _fail(cls, f"a bad {name!r} raised {type(exc).__name__}: {exc}") from None
        else:
            raise _fail(cls, f"parameter {name!r} accepted {junk!r}")
    for features in (5, ["A"], [CHECK_FEATURES[0], CHECK_FEATURES[0]]):
        try:
            cls(features)  # type: ignore[arg-type]
        except CSLearnError:
            continue
        except Exception as exc:
            raise _fail(cls, f"features={features!r} raised {type(exc).__name__}") from None
        raise _fail(cls, f"features={features!r} was accepted")


def check_record(
    learner: Learner[Any, Any], probe: TableProbe, rec: ObjectRecord, size_before: int
) -> None:
    """The invariants of one object's record (see the module doc)."""
    cls = type(learner)
    names = {f.name for f in learner.features}
    if rec.cost < 0 or not math.isclose(
        rec.cost, sum(m.cost for m in rec.measurements) + sum(a.cost for a in rec.attempts)
    ):
        raise _fail(cls, f"object {rec.name}: cost {rec.cost} is not what was charged")
    if any(m.cost < 0 for m in rec.measurements):
        raise _fail(cls, f"object {rec.name}: a negative measurement cost")
    for m in rec.measurements:
        if m.feature not in names or (m.value is not None and m.feature not in rec.values):
            raise _fail(cls, f"object {rec.name}: measured {m.feature!r} but its value is unknown")
    if len({m.feature for m in rec.measurements}) != len(rec.measurements):
        raise _fail(cls, f"object {rec.name}: a feature measured twice")
    if rec.predicted is not None and rec.predicted not in probe.labels:
        raise _fail(cls, f"object {rec.name}: predicted {rec.predicted!r}, not a class")
    if rec.correct is None or rec.correct not in probe.labels:
        raise _fail(cls, f"object {rec.name}: no class succeeded (got {rec.correct!r})")
    if [a.success for a in rec.attempts].count(True) != 1 or not rec.attempts[-1].success:
        raise _fail(cls, f"object {rec.name}: attempts must end at the one success")
    if rec.error != (rec.predicted != rec.correct or len(rec.attempts) > 1):
        raise _fail(cls, f"object {rec.name}: error is not 'first prediction absent or wrong'")
    if len(learner.library) != size_before + int(rec.saved) or rec.library_size != len(
        learner.library
    ):
        raise _fail(cls, f"object {rec.name}: the library did not grow by the example saved")
    if rec.saved:
        saved = learner.library.examples[-1]
        if saved.label != rec.correct or any(
            rec.values.get(k) != v for k, v in saved.values.items()
        ):
            raise _fail(cls, f"object {rec.name}: the saved example is not what was measured")


def check_loop(cls: type[AnyLearner]) -> None:
    """Records consistent, notes fresh, same objects same records, convergence."""
    first, second = cls(CHECK_FEATURES), cls(CHECK_FEATURES)
    notes = first.new_notes()
    if not isinstance(notes, Notes) or notes is first.new_notes():
        raise _fail(cls, "new_notes() must return a fresh Notes object on every call")
    records = []
    for k, probe in enumerate(_check_objects() * 2, start=1):
        size = len(first.library)
        rec = run_object(first, probe, index=k)
        check_record(first, probe, rec, size)
        records.append(rec)
        try:
            hash(first.description())
        except TypeError:
            raise _fail(cls, "description() must be hashable") from None
    for k, probe in enumerate(_check_objects() * 2, start=1):
        if run_object(second, probe, index=k) != records[k - 1]:
            raise _fail(cls, f"object {k}: a fresh learner made another record (not determined)")
    result = run_sequence(cls(CHECK_FEATURES), _stream(), window=32, max_objects=800)
    if not result.converged:
        raise _fail(cls, "did not converge on the 4-feature check concept in 800 objects")


def check_learner(cls: type[AnyLearner]) -> None:
    """Run every check on the learner class ``cls`` (see the module doc).

    Raises:
        LearnerCheckError: the first rule ``cls`` breaks.
    """
    if not (isinstance(cls, type) and issubclass(cls, Learner)):
        raise LearnerCheckError(f"{cls!r} is not a Learner class")
    if not isinstance(cls.name, str) or not cls.name or cls.name == Learner.name:
        raise _fail(cls, "the class needs a name of its own (the LEARNERS key)")
    check_params(cls)
    check_validation(cls)
    check_loop(cls)
