"""The one registry of scenario kinds (the pattern of dm_control's ``suite``).

A kind is anything that follows :class:`ScenarioKind`: usually a module that defines
``KIND`` (its name), ``parse(table, name)`` (a validated, frozen scenario) and
``run(scenario, learners, options)`` (a :class:`~hero_sim.results.ScenarioResult`).
The bundled kinds' modules are imported when a scenario of that kind is first loaded, so a
table-driven scenario never pays for importing MuJoCo.
"""

from __future__ import annotations

import dataclasses
import importlib
from collections.abc import Sequence
from typing import Protocol, cast, runtime_checkable

from cslearn.errors import UnknownNameError
from cslearn.learners import LEARNERS
from hero_sim.errors import ScenarioError
from hero_sim.results import ScenarioResult

from .base import Common, RunOptions, Table, locate, read_toml


@runtime_checkable
class ScenarioKind(Protocol):
    """What a kind of scenario provides: its name, its parser and its runner."""

    KIND: str

    def parse(self, t: Table, name: str) -> Common:
        """Validate a scenario table of this kind (``name``: the file's stem)."""
        ...

    def run(self, scenario: Common, learners: Sequence[str], options: RunOptions) -> ScenarioResult:
        """Run a scenario this kind parsed."""
        ...


#: kind -> the module that parses and runs it (imported on first use).
SUITE: dict[str, str] = {
    "simple": "hero_sim.scenarios.simple",
    "synthetic": "hero_sim.scenarios.synthetic",
    "robot": "hero_sim.scenarios.robot",
    "benchmark": "hero_sim.scenarios.benchmark",
}
# Kinds registered at run time as objects (tests, plug-ins): kind -> its parser and runner.
_REGISTERED: dict[str, ScenarioKind] = {}


def register_kind(kind: str, module_or_kind: str | ScenarioKind) -> None:
    """Add (or replace) a kind: the name of its module, or an object (a module, a class
    instance) with ``parse`` and ``run`` (:class:`ScenarioKind`).

    Raises:
        ScenarioError: ``module_or_kind`` is neither (a bare parser cannot run).
    """
    if not isinstance(kind, str) or not kind.strip() or not kind.isprintable():
        raise ScenarioError("register_kind", "kind", f"must be a printable name, not {kind!r}")
    if isinstance(module_or_kind, str):
        SUITE[kind] = module_or_kind
        _REGISTERED.pop(kind, None)
        return
    missing = [a for a in ("parse", "run") if not callable(getattr(module_or_kind, a, None))]
    if missing:
        raise ScenarioError(
            f"register_kind({kind!r}, ...)",
            "module_or_kind",
            f"needs {' and '.join(missing)}: a scenario kind parses and runs "
            f"(hero_sim.scenarios.registry.ScenarioKind)",
        )
    SUITE.pop(kind, None)
    _REGISTERED[kind] = module_or_kind


def kinds() -> list[str]:
    """Every known kind, sorted."""
    return sorted(set(SUITE) | set(_REGISTERED))


def kind_module(kind: str) -> ScenarioKind:
    """The parser and runner of ``kind`` (a bundled kind's module is imported on first use)."""
    if kind in _REGISTERED:
        return _REGISTERED[kind]
    if kind not in SUITE:
        raise UnknownNameError("scenario kind", kind, kinds())
    return cast(ScenarioKind, importlib.import_module(SUITE[kind]))


def load_scenario(name_or_path: str) -> Common:
    """Locate, parse and validate a scenario: a bundled name (``"quickstart"``) or a path to
    a ``.toml`` file. The top-level key ``kind`` picks the parser.

    Raises:
        ScenarioError: naming the file, the key and, where there is a closed set, the
            valid choices.
    """
    path = locate(name_or_path)
    data = read_toml(path)
    t = Table(data, str(path))
    if "kind" not in data:
        raise t.error("kind", f"is required; valid choices: {', '.join(kinds())}")
    kind = t.get("kind", str)
    if kind not in SUITE and kind not in _REGISTERED:
        raise t.error(
            "kind", f"unknown or unavailable kind {kind!r}; valid choices: {', '.join(kinds())}"
        )
    return kind_module(kind).parse(t, path.stem)


def run_scenario(scenario: Common, options: RunOptions | None = None) -> ScenarioResult:
    """Run a loaded scenario and return its typed result.

    ``run_scenario(load_scenario("simple_example")).to_json()`` is the document that
    ``cshero run simple_example --no-rrd --json -`` prints (apart from timing fields).

    Args:
        scenario: from :func:`load_scenario`.
        options: learners, seed and execution options; the default runs in-process,
            records nothing and streams nothing.
    """
    options = options or RunOptions()
    learners = tuple(scenario.learners)
    if options.learners:
        for name in options.learners:
            if name not in LEARNERS:
                raise UnknownNameError("learner", name, LEARNERS, where="--learner")
        learners = tuple(dict.fromkeys(options.learners))
    seed = scenario.seed if options.seed is None else options.seed
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise UnknownNameError("seed", str(seed), ["an integer >= 0"], where="--seed")
    scenario = dataclasses.replace(scenario, seed=seed)
    return kind_module(scenario.kind).run(scenario, learners, options)
