"""hero_sim's exceptions: one base class, :class:`CSHeroError`, for every mistake a user of
the simulator can fix (a malformed scenario, an unknown object, an unwritable output, an
unstable simulation).

:class:`CSHeroError` derives from :class:`cslearn.errors.CSLearnError`, so the command line
catches both packages' errors with one ``except``; it prints the message without a
traceback and exits 2. Unknown names raise :class:`cslearn.errors.UnknownNameError`
(re-exported here), whose message lists the valid choices.
"""

from __future__ import annotations

from cslearn.errors import CSLearnError, LibraryFileError, UnknownNameError

__all__ = [
    "CSHeroError",
    "ScenarioError",
    "SimulationError",
    "OutputError",
    "InvalidArgumentError",
    "CSLearnError",
    "UnknownNameError",
    "LibraryFileError",
]


class CSHeroError(CSLearnError):
    """Base class of the simulator's user-fixable errors."""


class ScenarioError(CSHeroError):
    """A scenario file that does not parse or holds an invalid value.

    Args:
        source: the file (or other origin) of the scenario.
        key: the offending key, dotted for nested tables (``"objects[2].shape"``).
        problem: what is wrong and, where there is a closed set, the valid choices.
    """

    def __init__(self, source: str, key: str | None, problem: str):
        self.source, self.key, self.problem = source, key, problem
        where = f"{shown(source)}: key '{shown(key)}'" if key else shown(source)
        super().__init__(f"{where}: {problem}")


def shown(text: object) -> str:
    """``text`` for a one-line message: a newline, a tab, a terminal escape or another
    character that is not printable is written as its escape (``\\n``, ``\\x1b``), so
    nothing a file holds can break the line or move the terminal's cursor."""
    s = str(text)
    if s.isprintable():
        return s
    return "".join(c if c.isprintable() else c.encode("unicode_escape").decode() for c in s)


class SimulationError(CSHeroError):
    """The physics went unstable (MuJoCo warning, NaN state, runaway penetration)."""


class OutputError(CSHeroError):
    """An output path (result document, library, recording) that cannot be written."""


class InvalidArgumentError(CSHeroError, ValueError):
    """An argument of a public function or constructor that is of the wrong type or out of
    range (a NaN angle, a start inside the object); the message names the argument.

    Args:
        where: the function or class (``"RobotProbe"``).
        argument: the argument's name.
        problem: what is wrong with it and what is allowed.
    """

    def __init__(self, where: str, argument: str, problem: str):
        self.where, self.argument, self.problem = where, argument, problem
        super().__init__(f"{where}: argument '{argument}': {problem}")
