"""What a case of the bad-input catalogue is, and the helpers that build one.

A :class:`Case` is a command line (and the files it needs, written into a scratch
folder) plus what must come of it: one clean error naming ``key`` (``expect="error"``),
the work reached (``"accept"``, a control), or a capped ``--workers`` note (``"note"``).
"""

from __future__ import annotations

import json
import math
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

from cslearn.library import Example, Library
from hero_sim.assets import scenario_file
from hero_sim.scenarios.robot import class_vocabulary
from hero_sim.senses.procedures import position_features

DELETE = object()  # a mutation that removes the key
NAN, INF = float("nan"), float("inf")


class Reached(BaseException):
    """Raised in place of the work: the input was accepted."""


# ---------------------------------------------------------------------- TOML writing
def toml_key(k: str) -> str:
    return json.dumps(str(k))


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{toml_key(k)} = {toml_value(x)}" for k, x in v.items()) + "}"
    raise TypeError(v)


def dump_toml(data: dict, prefix: tuple[str, ...] = ()) -> str:
    """A minimal TOML writer: scalars and inline lists first, then tables and arrays of
    tables."""
    lines, tables, arrays = [], [], []
    for k, v in data.items():
        if isinstance(v, dict) and not (prefix and prefix[-1] in ("values",)):
            tables.append((k, v))
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v):
            arrays.append((k, v))
        else:
            lines.append(f"{toml_key(k)} = {toml_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        path = prefix + (k,)
        out += "\n[" + ".".join(toml_key(p) for p in path) + "]\n" + dump_toml(v, path)
    for k, v in arrays:
        for item in v:
            out += "\n[[" + ".".join(toml_key(p) for p in prefix + (k,)) + "]]\n"
            out += dump_toml(item, prefix + (k,))
    return out


def bundled(name: str) -> dict:
    return tomllib.loads(scenario_file(name).read_text())


def mutate(data: dict, path: tuple, value) -> dict:
    """A deep copy of ``data`` with ``path`` set to ``value`` (DELETE removes it)."""
    data = json.loads(json.dumps(data))
    node = data
    for p in path[:-1]:
        node = node.setdefault(p, {}) if isinstance(node, dict) else node[p]
    if value is DELETE:
        node.pop(path[-1], None)
    else:
        node[path[-1]] = value
    return data


@dataclass
class Case:
    category: str
    name: str
    # (workdir) -> argv; may write files into workdir
    make: Callable[[Path], list[str]]
    key: str | None = None  # a word the error line must contain
    expect: str = "error"  # "error" | "accept" (a control) | "note" (capped, then runs)
    hold_lock: str | None = None  # an output path whose lock is held during the case
    tags: list[str] = field(default_factory=list)
    # files (relative to the scratch folder) that must be byte for byte the same after
    # the case: an input or an old output the refusal must leave alone
    keep: tuple[str, ...] = ()


def scenario_case(category, name, base, path, value, key=None, extra=(), expect="error"):
    def make(work: Path) -> list[str]:
        data = bundled(base) if isinstance(base, str) else base
        for p, v in [(path, value), *extra]:
            data = mutate(data, p, v)
        f = work / "s.toml"
        f.write_text(dump_toml(data))
        return ["run", str(f), "--no-rrd", "--json", str(work / "out.json"), "--workers", "1"]

    return Case(category, name, make, key=key if key is not None else path[-1], expect=expect)


def text_case(category, name, text: str | bytes, key=None):
    def make(work: Path) -> list[str]:
        f = work / "s.toml"
        if isinstance(text, bytes):
            f.write_bytes(text)
        else:
            f.write_text(text)
        return ["run", str(f), "--no-rrd", "--json", str(work / "out.json")]

    return Case(category, name, make, key=key)


def cli_case(category, name, argv: Callable[[Path], list[str]], key=None, expect="error"):
    return Case(category, name, argv, key=key, expect=expect)


def robot_library_doc() -> dict:
    """A valid one-example library of the robot's features, as a JSON document."""
    features = position_features()
    values = {}
    for f in features[:6]:
        values[f.name] = {"boolean": True, "nominal": "x", "numeric": 3.0}[f.kind.value]
    lib = Library(features, [Example(values, "Front-Wrap@6in,90deg", "can")])
    return lib.to_json()


def bundled_labels() -> list[str]:
    """The robot's class vocabulary (what a library's labels must be)."""
    return class_vocabulary()
