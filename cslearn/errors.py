"""The one exception family for mistakes a user can fix.

Everything a user can cause -- a malformed scenario, an unknown object or learner,
an unreadable library file, a simulation that went unstable -- raises a subclass of
:class:`CSHeroError`. Its message says what to fix; the ``cshero`` command line prints
it without a traceback and exits with status 2. Programming errors stay ordinary
Python exceptions.
"""

from __future__ import annotations

from collections.abc import Iterable


class CSHeroError(Exception):
    """Base class: a user-fixable problem with a message that says what to fix."""


class ScenarioError(CSHeroError):
    """A scenario file that does not parse or holds an invalid value.

    Args:
        source: the file (or other origin) of the scenario.
        key: the offending key, dotted for nested tables (``"objects[2].shape"``).
        problem: what is wrong and, where there is a closed set, the valid choices.
    """

    def __init__(self, source: str, key: str | None, problem: str):
        self.source, self.key, self.problem = source, key, problem
        where = f"{source}: key '{key}'" if key else str(source)
        super().__init__(f"{where}: {problem}")


class UnknownNameError(CSHeroError):
    """A name (learner, object, feature, procedure, ...) that is not one of the valid ones."""

    def __init__(self, what: str, name: str, valid: Iterable[str], where: str | None = None):
        self.what, self.name, self.valid = what, name, sorted(valid)
        prefix = f"{where}: " if where else ""
        super().__init__(
            f"{prefix}unknown {what} '{name}'; valid choices: {', '.join(self.valid)}"
        )


class LibraryFileError(CSHeroError):
    """An example-library file that is missing, corrupt, or of another version or domain."""


class SimulationError(CSHeroError):
    """The physics went unstable (MuJoCo warning, NaN state, runaway penetration)."""
