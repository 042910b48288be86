"""What every kind of scenario shares: typed reads from a TOML table, the common keys,
locating and reading scenario files, and the options of one run.

Every mistake raises :class:`hero_sim.errors.ScenarioError` naming the file, the key and,
where there is a closed set, the valid choices. Parsers read their table through
:class:`Table`, which also rejects keys nobody read.

Keys every kind shares: ``kind``, ``description``, ``seed`` (0), ``learners`` (all four),
``window`` (objects without error or description change that confirm convergence),
``max_objects``, and ``[params.LEARNER]`` (learner parameters, e.g. ``d``/``c`` of cs-ibl).
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cslearn.errors import CSLearnError
from cslearn.learners import LEARNERS
from hero_sim.assets import bundled_scenarios, scenario_file
from hero_sim.defaults import MAX_SEED
from hero_sim.errors import ScenarioError
from hero_sim.readers import check_nesting, read_integer, read_number, read_text_file
from hero_sim.sweep import SweepOptions

_MISSING = object()


class Table:
    """Typed reads from one TOML table that remember which keys were read.

    Args:
        data: the table.
        source: the scenario file (for messages).
        prefix: the dotted path of this table ("" at the top level).
    """

    def __init__(self, data: Mapping[str, Any], source: str, prefix: str = ""):
        self.data, self.source, self.prefix = dict(data), source, prefix
        self.read: set[str] = set()

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def error(self, name: str | None, problem: str) -> ScenarioError:
        return ScenarioError(
            self.source, self.key(name) if name else (self.prefix or None), problem
        )

    def has(self, name: str) -> bool:
        return name in self.data

    def get(
        self,
        name: str,
        types: type | tuple[type, ...],
        default: Any = _MISSING,
        what: str | None = None,
    ) -> Any:
        """The value of ``name``, checked against ``types`` (bool is never an int here)."""
        self.read.add(name)
        if name not in self.data:
            if default is _MISSING:
                raise self.error(name, "is required")
            return default
        value = self.data[name]
        types_t = types if isinstance(types, tuple) else (types,)
        is_bool = isinstance(value, bool)
        ok = isinstance(value, types_t) and (bool in types_t or not is_bool)
        if not ok:
            raise self.error(name, f"must be {what or _type_names(types_t)}, not {value!r}")
        return value

    def integer(
        self,
        name: str,
        default: Any = _MISSING,
        minimum: int | None = None,
        maximum: int | None = None,
    ) -> int:
        """An integer in ``[minimum, maximum]`` (either bound may be None: unbounded)."""
        v = self.get(name, int, default, "an integer")
        return read_integer(v, self.source, self.key(name), minimum, maximum)

    def number(
        self,
        name: str,
        default: Any = _MISSING,
        minimum: float | None = None,
        maximum: float | None = None,
        what: str = "a number",
    ) -> float:
        """A finite number (int or float) in ``[minimum, maximum]``, as a float."""
        v = self.get(name, (int, float), default, what)
        return read_number(v, self.source, self.key(name), minimum, maximum, what=what)

    def choice(self, name: str, choices, default: Any = _MISSING) -> str:
        v = self.get(name, str, default, "a string")
        if v not in choices:
            raise self.error(
                name, f"unknown value {v!r}; valid choices: {', '.join(sorted(choices))}"
            )
        return v

    def table(self, name: str) -> Table:
        """The required sub-table ``name``."""
        return Table(self.get(name, dict, what="a table"), self.source, self.key(name))

    def optional_table(self, name: str) -> Table | None:
        """The sub-table ``name``, or None when the key is absent."""
        v = self.get(name, dict, None, "a table")
        return None if v is None else Table(v, self.source, self.key(name))

    def finish(self) -> None:
        """Reject keys that no parser read."""
        extra = [k for k in self.data if k not in self.read]
        if extra:
            raise self.error(
                extra[0], f"unknown key; valid keys here: {', '.join(sorted(self.read))}"
            )


def finite_number(t: Table, name: str, v, minimum=None, maximum=None, what="a number") -> float:
    """``v`` (the value of ``t``'s key ``name``) through the one numeric reader,
    :func:`hero_sim.readers.read_number`: a finite int or float (never a bool) that a
    float holds, within the bounds."""
    return read_number(v, t.source, t.key(name), minimum, maximum, what=what)


def unique_list(t: Table, name: str, items: list, max_items: int) -> None:
    """Refuse a list longer than ``max_items`` or one that repeats an item."""
    if len(items) > max_items:
        raise t.error(name, f"has {len(items)} items; at most {max_items} are allowed")
    seen = set()
    for i, item in enumerate(items):
        marker = (type(item).__name__, item) if not isinstance(item, (dict, list)) else None
        if marker is not None and marker in seen:
            raise t.error(f"{name}[{i}]", f"repeats {item!r}; list each item once")
        if marker is not None:
            seen.add(marker)


def require_names(t: Table, name: str, items: list) -> None:
    """Refuse an item that is not a string, by its index: a list or table inside a list
    of names is unhashable, so a look-up in a registry would fail without saying where."""
    for i, item in enumerate(items):
        if not isinstance(item, str):
            raise t.error(f"{name}[{i}]", f"must be a name (a string), not {item!r}")


def _type_names(types) -> str:
    names = {
        int: "an integer",
        float: "a number",
        str: "a string",
        bool: "true or false",
        list: "a list",
        dict: "a table",
    }
    return " or ".join(names.get(t, t.__name__) for t in types)


# ---- bounds ----------------------------------------------------------------------------------
# Every bound is documented in docs/scenarios.md ("Bounds"); a value outside is refused
# before anything runs.
MAX_WINDOW = 100_000
MAX_OBJECTS = 1_000_000  # max_objects: objects presented in one run, at most
MAX_LIST = 1_000  # items of a list key (learners, objects, features, ...)
MAX_COST = 1e9  # a feature's cost (seconds, or the domain's units)
MAX_ABS_VALUE = 1e12  # |numeric value| of a feature, its error, low and high
# A scenario whose worst-case work (runs x max_objects x seconds per object, on one
# core) exceeds this is refused with its estimate: a month of work is a typo, not a plan.
WORK_LIMIT_SECONDS = 30 * 24 * 3600.0


def check_work(
    t: Table,
    key: str,
    runs: int,
    max_objects: int,
    seconds_per_object: float,
    fixed: tuple[int, float, str] | None = None,
) -> float:
    """Refuse a scenario whose worst-case work exceeds :data:`WORK_LIMIT_SECONDS`.

    Args:
        t: the scenario table (for the message's file).
        key: the size key named in the message (``runs``, ``orders``).
        runs: learner runs the scenario expands into.
        max_objects: objects per run, at most.
        seconds_per_object: measured time of one object on one core (an upper estimate).
        fixed: work that does not scale with the objects, ``(count, seconds each, what)``
            (a synthetic run's exact optimum).

    Returns:
        The estimate (seconds on one core).
    """
    estimate = float(runs) * float(max_objects) * seconds_per_object
    parts = f"{runs:,} runs x up to {max_objects:,} objects x ~{seconds_per_object:g} s"
    if fixed is not None and fixed[1] > 0:
        estimate += fixed[0] * fixed[1]
        parts += f", plus {fixed[0]:,} {fixed[2]} x ~{fixed[1]:.3g} s"
    if estimate > WORK_LIMIT_SECONDS:
        raise t.error(
            key,
            f"the scenario would take up to {_duration(estimate)} of computing on one core "
            f"({parts}); the limit is {_duration(WORK_LIMIT_SECONDS)}: lower '{key}' or "
            f"'max_objects'",
        )
    return estimate


def _duration(seconds: float) -> str:
    if seconds >= 365 * 86400:
        return f"{seconds / (365 * 86400):.3g} years"
    if seconds >= 86400:
        return f"{seconds / 86400:.3g} days"
    return f"{seconds / 3600:.3g} hours"


# ---- common keys ---------------------------------------------------------------------------
@dataclass(frozen=True)
class Common:
    """Keys shared by every kind of scenario."""

    name: str
    source: str
    kind: str
    description: str = ""
    seed: int = 0
    learners: tuple[str, ...] = ("cs-id3", "id3", "cs-ibl", "ibl")
    params: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    window: int = 100
    max_objects: int = 3000

    def __post_init__(self) -> None:
        # Checked again here, not only by the parser, so dataclasses.replace is safe.
        src = self.source
        if not isinstance(self.name, str) or not isinstance(src, str) or not isinstance(
            self.description, str
        ):
            raise ScenarioError(
                str(src), "name", "a scenario's name, source and description are strings"
            )
        read_integer(self.seed, src, "seed", 0, MAX_SEED)
        read_integer(self.window, src, "window", 1, MAX_WINDOW)
        read_integer(self.max_objects, src, "max_objects", 1, MAX_OBJECTS)
        if self.window > self.max_objects:
            raise ScenarioError(
                src,
                "window",
                f"{self.window} is more than max_objects ({self.max_objects}): no run could "
                "ever converge; lower 'window' or raise 'max_objects'",
            )
        if not isinstance(self.learners, tuple) or not self.learners:
            raise ScenarioError(src, "learners", "must be a non-empty tuple of learner names")
        for i, ln in enumerate(self.learners):
            if ln not in LEARNERS:
                raise ScenarioError(
                    src,
                    f"learners[{i}]",
                    f"unknown learner {ln!r}; valid choices: {', '.join(sorted(LEARNERS))}",
                )
        if len(set(self.learners)) != len(self.learners):
            raise ScenarioError(src, "learners", "repeats a learner; list each once")
        if not isinstance(self.params, Mapping) or not all(
            isinstance(v, Mapping) for v in self.params.values()
        ):
            raise ScenarioError(src, "params", "must map learner names to parameter tables")
        for ln in self.params:
            if ln not in self.learners:
                raise ScenarioError(
                    src, f"params.{ln}", f"learner {ln!r} is not in this scenario's learners"
                )


def read_common(t: Table, name: str, kind: str, window: int, max_objects: int) -> dict:
    """Read the shared keys (robot parsers call this too)."""
    learners = t.get("learners", list, list(Common.learners), "a list of learner names")
    require_names(t, "learners", learners)
    for i, ln in enumerate(learners):
        if ln not in LEARNERS:
            raise t.error(
                f"learners[{i}]",
                f"unknown learner {ln!r}; valid choices: {', '.join(sorted(LEARNERS))}",
            )
    if not learners:
        raise t.error("learners", f"needs at least one of {', '.join(sorted(LEARNERS))}")
    unique_list(t, "learners", learners, len(LEARNERS))
    params: dict[str, dict] = {}
    pt = t.optional_table("params")
    if pt is not None:
        for ln in list(pt.data):
            if ln not in LEARNERS:
                raise pt.error(ln, f"unknown learner; valid choices: {', '.join(sorted(LEARNERS))}")
            if ln not in learners:  # a typo or a leftover would be silently ignored
                raise pt.error(
                    ln,
                    f"learner {ln!r} is not in this scenario's learners "
                    f"({', '.join(learners)}); add it to 'learners' or remove [params.{ln}]",
                )
            lt = pt.table(ln)
            allowed = LEARNERS[ln].PARAMS
            for key in lt.data:
                if key not in allowed:
                    raise lt.error(
                        key, f"unknown parameter of {ln}; valid: {', '.join(allowed) or '(none)'}"
                    )
                lt.get(key, (int, float, str))
                try:  # the learner checks its own values; no features are needed for that
                    LEARNERS[ln]([], **{key: lt.data[key]})
                except (TypeError, ValueError, OverflowError, CSLearnError) as e:
                    raise lt.error(key, str(e)) from None
            try:  # the parameters together (a learner may check how they combine)
                LEARNERS[ln]([], **lt.data)
            except (TypeError, ValueError, OverflowError, CSLearnError) as e:
                raise lt.error(None, str(e)) from None
            params[ln] = dict(lt.data)
        pt.finish()
    common: dict[str, Any] = dict(
        name=name,
        source=t.source,
        kind=kind,
        description=_description(t),
        seed=t.integer("seed", 0, minimum=0, maximum=MAX_SEED),
        learners=tuple(learners),
        params=params,
        window=t.integer("window", window, minimum=1, maximum=MAX_WINDOW),
        max_objects=t.integer("max_objects", max_objects, minimum=1, maximum=MAX_OBJECTS),
    )
    if common["window"] > common["max_objects"]:
        raise t.error(
            "window",
            f"{common['window']} is more than max_objects ({common['max_objects']}): no run "
            "could ever converge; lower 'window' or raise 'max_objects'",
        )
    return common


def _description(t: Table) -> str:
    """The scenario's one-line description: printable characters only (it heads the
    report on a terminal)."""
    text = t.get("description", str, "")
    if not text.isprintable():
        bad = next(c for c in text if not c.isprintable())
        raise t.error("description", f"must be one line of printable characters; it holds {bad!r}")
    return text


def locate(name_or_path: str) -> Path:
    """The file of a scenario: a bare name is a bundled scenario, anything with a path
    separator or a ``.toml`` suffix a file."""
    text = name_or_path if isinstance(name_or_path, str) else None
    if text is None or not text.strip():
        raise ScenarioError(
            repr(name_or_path),
            None,
            f"a scenario is a bundled name ({', '.join(bundled_scenarios())}) or a path to "
            f"a .toml file, not {name_or_path!r}",
        )
    if "/" in text or "\\" in text or text.endswith(".toml"):
        path = Path(text)
        if not path.exists():
            raise ScenarioError(text, None, "no such scenario file")
        return path  # (read_toml refuses what is not a regular file)
    path = scenario_file(text)
    if not path.is_file():
        raise ScenarioError(
            text,
            None,
            f"no such scenario; valid choices: "
            f"{', '.join(bundled_scenarios())} (or a path to a .toml file)",
        )
    return path


def read_toml(path: str | Path) -> dict:
    """The parsed TOML of a scenario file; a missing or unreadable file, one that is not a
    regular file, one too large or nested too deeply, or bad TOML, is a
    :class:`ScenarioError` naming the file."""
    source = str(path)
    text = read_text_file(path)  # a regular file of bounded size, before any parsing
    check_nesting(text, source)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(source, None, f"not valid TOML: {exc}") from None
    except RecursionError:  # (check_nesting should have refused it first)
        raise ScenarioError(source, None, "nests too deeply to parse") from None


# ---- the options of one run -------------------------------------------------------------------
@dataclass(frozen=True)
class RunOptions:
    """How to run a scenario, besides what its file says. The command line builds one from
    its flags; library code never sees argparse.

    Attributes:
        learners: run only these learners (None: the scenario's).
        seed: override the scenario's seed (None: the scenario's).
        noise: robot scenarios: False switches the sonar noise off (None: the scenario's).
        library_in: robot scenarios: every run starts from this example library file.
        library_out: robot scenarios: the first run of each learner saves its library here.
        stream: the JSON-lines file finished runs are streamed to (resume reads it);
            None streams nothing.
        sweep: executor, workers, resume, progress and recording policy
            (default: in-process, no recording, no progress display).
    """

    learners: tuple[str, ...] | None = None
    seed: int | None = None
    noise: bool | None = None
    library_in: str | None = None
    library_out: str | None = None
    stream: str | None = None
    sweep: SweepOptions = field(
        default_factory=lambda: SweepOptions(record=False, workers=1, quiet=True)
    )
