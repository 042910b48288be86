"""cslearn's exceptions: one base class for every mistake a user of the library can fix.

Each message says what to fix and, where there is a closed set, lists the valid names
(mink's ``exceptions.py`` is the model). Programming errors stay ordinary Python
exceptions. The simulator's own errors (:mod:`hero_sim.errors`) derive from
:class:`CSLearnError` too, so one ``except CSLearnError`` catches every user error of the
project; the ``cshero`` command line prints them without a traceback and exits 2.
"""

from __future__ import annotations

from collections.abc import Iterable

__all__ = [
    "CSLearnError",
    "UnknownNameError",
    "LibraryFileError",
    "InvalidValueError",
    "InvalidTypeError",
]


class CSLearnError(Exception):
    """Base class: a user-fixable problem with a message that says what to fix."""


class UnknownNameError(CSLearnError):
    """A name (learner, object, feature, procedure, ...) that is not one of the valid ones.

    Args:
        what: the kind of name ("learner", "object", ...).
        name: the name given.
        valid: the valid names (listed in the message, sorted).
        where: where the name came from (a flag, a file and key), for the message.
    """

    def __init__(self, what: str, name: str, valid: Iterable[str], where: str | None = None):
        self.what, self.name, self.valid = what, name, sorted(valid)
        prefix = f"{where}: " if where else ""
        super().__init__(f"{prefix}unknown {what} '{name}'; valid choices: {', '.join(self.valid)}")


class LibraryFileError(CSLearnError):
    """An example-library file that is missing, corrupt, or of another version or domain."""


class InvalidValueError(CSLearnError, ValueError):
    """A parameter value out of its range or not one of its choices (a negative cost, a
    NaN tolerance, an ``identification`` that is neither ``"path"`` nor ``"distance"``)."""


class InvalidTypeError(InvalidValueError, TypeError):
    """An argument of the wrong type (a string where a number belongs, a name that is not
    a string, a plain string where a :class:`~cslearn.features.Kind` belongs, ...). It is
    an :class:`InvalidValueError` too, so one ``except`` catches every bad argument."""
