"""Run a catalogue of bad inputs through the ``cshero`` command line and count the outcomes.

Usage::

    python tools/check_bad_inputs.py            # the counts, and every case that is not clean
    python tools/check_bad_inputs.py --verbose  # every case with its message

Each case is a scenario file, an example library, a command-line flag, an output path, a
resumed sweep or a concurrent run (issue 13's categories). It runs in this process through
``hero_sim.cli.main``; the work itself (the physics, the learners' runs) is replaced by a
sentinel, so a case that is not refused before the work counts as a *silent accept*
instead of running for hours. A case is *clean* when the exit status is 2 and stderr
holds one ``cshero: error:`` line (argparse's own usage errors count too) that names the
offending key where the case has one, and no traceback.

A few cases are *controls* (valid inputs that must reach the work) or *notes* (``--workers``
beyond the runs or cores: capped with a note, then run), so the checker cannot pass by
refusing everything.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import math
import os
import sys
import tempfile
import time
import tomllib
import traceback
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from hero_sim.assets import scenario_file  # noqa: E402

DELETE = object()  # a mutation that removes the key


class Reached(BaseException):
    """Raised in place of the work: the input was accepted."""


# ---------------------------------------------------------------------- TOML writing
def _key(k: str) -> str:
    return json.dumps(str(k))


def _value(v) -> str:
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
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + "}"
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
            lines.append(f"{_key(k)} = {_value(v)}")
    out = "\n".join(lines) + ("\n" if lines else "")
    for k, v in tables:
        path = prefix + (k,)
        out += "\n[" + ".".join(_key(p) for p in path) + "]\n" + dump_toml(v, path)
    for k, v in arrays:
        for item in v:
            out += "\n[[" + ".".join(_key(p) for p in prefix + (k,)) + "]]\n"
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


# ---------------------------------------------------------------------- cases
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


NAN, INF = float("nan"), float("inf")


def simple_cases() -> list[Case]:
    c, b = "scenario:simple", "simple_example"
    out = []
    bad_numbers = [INF, NAN, -1, 1e308, "100", True, [1]]
    for v in bad_numbers:
        out.append(scenario_case(c, f"cost={v!r}", b, ("features", "Depth", "cost"), v, "cost"))
    for v in (-0.5, NAN, INF, 1e300):
        out.append(scenario_case(c, f"error={v!r}", b, ("features", "Depth", "error"), v))
    out += [
        scenario_case(c, "low>high", b, ("features", "Depth", "low"), 20),
        scenario_case(c, "low=nan", b, ("features", "Depth", "low"), NAN),
        scenario_case(c, "high=-inf", b, ("features", "Depth", "high"), -INF),
        scenario_case(c, "feature kind", b, ("features", "Depth", "kind"), "integer", "kind"),
        scenario_case(c, "feature unknown key", b, ("features", "Depth", "colour"), 1),
        scenario_case(c, "feature not a table", b, ("features", "Depth"), 5, "Depth"),
        scenario_case(c, "features empty", b, ("features",), {}, "features"),
        scenario_case(c, "features not a table", b, ("features",), 3),
        scenario_case(c, "group=3", b, ("features", "Depth", "group"), 3),
    ]
    obj = ("objects", "tennis-can")
    for v in (NAN, INF, -INF, "tall", True, 1e300):
        out.append(scenario_case(c, f"value={v!r}", b, (*obj, "values", "Depth"), v, "Depth"))
    out += [
        scenario_case(c, "boolean value=1", b, (*obj, "values", "Front-Hole?"), 1, "Front-Hole?"),
        scenario_case(c, "boolean value='no'", b, (*obj, "values", "Front-Hole?"), "no"),
        scenario_case(c, "class=3", b, (*obj, "class"), 3, "class"),
        scenario_case(c, "value unknown feature", b, (*obj, "values", "Weight"), 3),
        scenario_case(c, "value missing", b, (*obj, "values", "Depth"), DELETE, "Depth"),
        scenario_case(c, "objects not a table", b, ("objects",), 3),
        scenario_case(
            c, "order empty and cycle empty", b, ("order",), [], "order", [(("cycle",), [])]
        ),
        scenario_case(c, "order unknown object", b, ("order",), ["ghost"], "order[0]"),
        scenario_case(c, "order=[1]", b, ("order",), [1], "order[0]"),
        scenario_case(c, "cycle a string", b, ("cycle",), "tennis-can", "cycle"),
        scenario_case(c, "no objects", b, ("objects",), {}, "objects", [(("order",), DELETE)]),
    ]
    return out


def common_cases() -> list[Case]:
    c, b = "scenario:common", "simple_example"
    out = []
    for v in (0, -1, 10**6, 1.5, "6", NAN):
        out.append(scenario_case(c, f"window={v!r}", b, ("window",), v))
    out.append(scenario_case(c, "window>max_objects", b, ("window",), 100))
    for v in (0, 10**7, NAN, -5):
        out.append(scenario_case(c, f"max_objects={v!r}", b, ("max_objects",), v))
    for v in (-1, 1.5, "0", True, 2**63):
        out.append(scenario_case(c, f"seed={v!r}", b, ("seed",), v))
    for v in ([], ["c4.5"], "cs-id3", ["cs-id3", "cs-id3"], [1]):
        out.append(scenario_case(c, f"learners={v!r}", b, ("learners",), v, "learners"))
    p = ("params",)
    for ln, k, v in [
        ("cs-ibl", "d", -1),
        ("cs-ibl", "d", NAN),
        ("cs-ibl", "d", INF),
        ("cs-ibl", "d", "far"),
        ("cs-ibl", "d", True),
        ("cs-ibl", "c", -1),
        ("cs-ibl", "c", NAN),
        ("cs-id3", "c", -1),
        ("cs-id3", "c", NAN),
        ("cs-id3", "tie_tolerance", -5),
        ("cs-id3", "tie_tolerance", NAN),
        ("cs-id3", "tie_tolerance", 2),
        ("cs-id3", "measure", "gini"),
        ("cs-id3", "fallback", "x"),
        ("cs-id3", "identify", 1),
        ("ibl", "k", 3),
        ("id3", "c", 1),
    ]:
        out.append(scenario_case(c, f"params.{ln}.{k}={v!r}", b, (*p, ln, k), v, k))
    out += [
        scenario_case(c, "params unknown learner", b, (*p, "c45"), {}, "c45"),
        scenario_case(c, "params not a table", b, p, 3, "params"),
        scenario_case(c, "description=3", b, ("description",), 3),
        scenario_case(c, "kind unknown", b, ("kind",), "robotic", "kind"),
        scenario_case(c, "kind=3", b, ("kind",), 3, "kind"),
        scenario_case(c, "kind missing", b, ("kind",), DELETE, "kind"),
        scenario_case(c, "unknown top-level key", b, ("colour",), "red", "colour"),
    ]
    return out


def synthetic_cases() -> list[Case]:
    c, b, g = "scenario:synthetic", "synthetic_costs", "synthetic"
    out = []
    for v in (INF, NAN, 1e308, -1, "1", True, -INF):
        out.append(scenario_case(c, f"costs.A={v!r}", b, ("costs", "A"), v, "A"))
    out += [
        scenario_case(c, "costs empty", b, ("costs",), {}, "costs"),
        scenario_case(c, "costs not a table", b, ("costs",), 3, "costs"),
        scenario_case(c, "concept empty", b, ("concept",), "", "concept"),
        scenario_case(c, "concept 'A and'", b, ("concept",), "A and", "concept"),
        scenario_case(c, "concept 'A & B'", b, ("concept",), "A & B", "concept"),
        scenario_case(c, "concept=3", b, ("concept",), 3, "concept"),
        scenario_case(c, "concept nested 2000", b, ("concept",), "(" * 900 + "A" + ")" * 900),
        scenario_case(c, "concept 5000 chars", b, ("concept",), " or ".join(["A"] * 1250)),
        scenario_case(c, "concept undefined feature", b, ("concept",), "A and F", "concept"),
        scenario_case(c, "concept missing", b, ("concept",), DELETE, "concept"),
    ]
    for v in (0, -1, 10**12, 1.5, "5", 100_001):
        out.append(scenario_case(c, f"runs={v!r}", b, ("runs",), v, "runs"))
    out.append(
        scenario_case(
            c, "runs work estimate", b, ("runs",), 100_000, "runs", [(("max_objects",), 10_000)]
        )
    )
    for v in ([-1], [65], [0, 0], [], "0", [1.5], [True]):
        out.append(scenario_case(c, f"irrelevant={v!r}", g, ("irrelevant",), v, "irrelevant"))
    for v in ([5], [0], [1, 1], [], [True]):
        out.append(
            scenario_case(
                c, f"cost_conditions={v!r}", g, ("cost_conditions",), v, "cost_conditions"
            )
        )
    out += [
        scenario_case(c, "grid and costs", g, ("costs",), {"A": 1, "B": 1, "C": 1, "D": 1}),
        scenario_case(c, "neither grid nor costs", g, ("irrelevant",), DELETE, "cost_conditions"),
        scenario_case(
            c, "grid work estimate", g, ("runs",), 50_000, "runs", [(("max_objects",), 100_000)]
        ),
    ]
    return out


def robot_cases() -> list[Case]:
    c, b = "scenario:robot", "quickstart"
    out = []
    for v in (0, 10**12, 1.5, "1", -3):
        out.append(scenario_case(c, f"orders={v!r}", b, ("orders",), v, "orders"))
    out.append(
        scenario_case(
            c,
            "orders work estimate",
            b,
            ("orders",),
            5000,
            "orders",
            [(("max_objects",), 100_000), (("window",), 8)],
        )
    )
    for v in (INF, NAN, 1e300, "0", 400, True):
        out.append(scenario_case(c, f"placement_yaw={v!r}", b, ("placement_yaw",), v))
    for v in ([], [NAN], [INF], [-5], [1000], "35", [3], [35] * 65, [True]):
        out.append(
            scenario_case(
                c, f"start_distances={str(v)[:20]}", b, ("start_distances",), v, "start_distances"
            )
        )
    for v in ([NAN], [720], [-INF], ["north"]):
        out.append(
            scenario_case(
                c, f"start_orientations={v!r}", b, ("start_orientations",), v, "start_orientations"
            )
        )
    out += [
        scenario_case(c, "noise='yes'", b, ("noise",), "yes"),
        scenario_case(c, "noise=1", b, ("noise",), 1),
        scenario_case(c, "grasp_costs='free'", b, ("grasp_costs",), "free"),
        scenario_case(c, "training=[]", b, ("training",), [], "training"),
        scenario_case(c, "training set unknown", b, ("training",), "everything", "training"),
        scenario_case(c, "training unknown slug", b, ("training",), ["ghost"], "training[0]"),
        scenario_case(c, "training=[1]", b, ("training",), [1], "training[0]"),
        scenario_case(c, "training=3", b, ("training",), 3, "training"),
        scenario_case(
            c, "training 1001 items", b, ("training",), ["soda-can-upright"] * 1001, "training"
        ),
        scenario_case(c, "training missing", b, ("training",), DELETE, "training"),
        scenario_case(c, "test set unknown", b, ("test",), "nope", "test"),
        scenario_case(c, "test_passes=0", b, ("test_passes",), 0),
        scenario_case(c, "test_passes=101", b, ("test_passes",), 101, extra=[(("test",), "test")]),
        scenario_case(c, "test_passes=2 without test", b, ("test_passes",), 2),
        scenario_case(c, "test_passes=1.5", b, ("test_passes",), 1.5),
        scenario_case(c, "compare_trees='yes'", b, ("compare_trees",), "yes"),
        scenario_case(c, "window=0", b, ("window",), 0),
        scenario_case(c, "max_objects=0", b, ("max_objects",), 0),
        scenario_case(c, "params.cs-id3.c=nan", b, ("params", "cs-id3", "c"), NAN, "c"),
        scenario_case(c, "unknown key", b, ("colour",), 1, "colour"),
    ]
    good = {"name": "squat", "shape": "can", "diameter": 2.5, "height": 5.0}
    for name, changes, key in [
        ("shape sphere", {"shape": "sphere"}, "shape"),
        ("diameter nan", {"diameter": NAN}, "diameter"),
        ("height inf", {"height": INF}, "height"),
        ("height 1e300", {"height": 1e300}, "height"),
        ("name missing", {"name": DELETE}, "name"),
        ("name clashes", {"name": "soda-can-upright"}, "name"),
        ("mass -1", {"mass": -1}, "mass"),
        ("unknown key", {"colour": "red"}, "colour"),
        ("facing nan", {"facing": NAN}, "facing"),
        ("placement", {"placement": "floating"}, "placement"),
    ]:
        obj = dict(good)
        for k, v in changes.items():
            if v is DELETE:
                obj.pop(k)
            else:
                obj[k] = v
        out.append(scenario_case(c, f"[[objects]] {name}", b, ("objects",), [obj], key))
    out.append(scenario_case(c, "objects not an array", b, ("objects",), 3, "objects"))
    return out


def toml_cases() -> list[Case]:
    c = "scenario:file"
    text = scenario_file("simple_example").read_text()
    return [
        text_case(c, "truncated file", text[: len(text) // 2]),
        text_case(c, "truncated mid-string", 'kind = "sim'),
        text_case(c, "invalid TOML", "kind = \n"),
        text_case(c, "binary bytes", b"\xff\xfe\x00kind"),
        text_case(c, "empty file", "", key="kind"),
        text_case(c, "duplicate key", 'kind = "simple"\nkind = "simple"\n'),
        cli_case(c, "missing file", lambda w: ["run", str(w / "nope.toml")]),
        cli_case(c, "a directory", lambda w: ["run", str(w) + "/"]),
        cli_case(c, "unknown bundled name", lambda w: ["run", "tabel8"]),
    ]


# ---------------------------------------------------------------------- libraries
def _robot_library_doc() -> dict:
    from cslearn.library import Example, Library
    from hero_sim.senses.procedures import position_features

    features = position_features()
    values = {}
    for f in features[:6]:
        values[f.name] = {"boolean": True, "nominal": "x", "numeric": 3.0}[f.kind.value]
    lib = Library(features, [Example(values, "Front-Wrap@6in,90deg", "can")])
    return lib.to_json()


def bundled_labels() -> list[str]:
    """The robot's class vocabulary (what a library's labels must be)."""
    from hero_sim.scenarios.robot import class_vocabulary

    return class_vocabulary()


def library_cases() -> list[Case]:
    c = "library"
    base = _robot_library_doc()
    first = base["examples"][0]
    numeric = next(n for n, v in first["values"].items() if isinstance(v, float))
    boolean = next((n for n, v in first["values"].items() if isinstance(v, bool)), None)

    def lib_case(name, doc_or_text, key=None, expect="error"):
        def make(work: Path) -> list[str]:
            f = work / "lib.json"
            if isinstance(doc_or_text, (str, bytes)):
                f.write_bytes(
                    doc_or_text if isinstance(doc_or_text, bytes) else doc_or_text.encode()
                )
            else:
                f.write_text(json.dumps(doc_or_text))
            return [
                "run",
                "quickstart",
                "--library",
                str(f),
                "--no-rrd",
                "--json",
                str(work / "out.json"),
            ]

        return Case(c, name, make, key=key or "lib.json", expect=expect)

    def ex(**changes):
        doc = json.loads(json.dumps(base))
        e = doc["examples"][0]
        for k, v in changes.items():
            if k == "value":
                name, val = v
                e["values"][name] = val
            elif v is DELETE:
                e.pop(k)
            else:
                e[k] = v
        return doc

    text = json.dumps(base)
    out = [
        lib_case("valid library (control)", base, expect="accept"),
        lib_case("value null", ex(value=(numeric, None)), numeric),
        lib_case("value 'tall'", ex(value=(numeric, "tall")), numeric),
        lib_case(
            "value NaN", json.dumps(ex(value=(numeric, "NAN"))).replace('"NAN"', "NaN"), numeric
        ),
        lib_case(
            "value Infinity",
            json.dumps(ex(value=(numeric, "INF"))).replace('"INF"', "Infinity"),
            numeric,
        ),
        lib_case("value a list", ex(value=(numeric, [1])), numeric),
        lib_case("value true for numeric", ex(value=(numeric, True)), numeric),
        lib_case("unknown feature", ex(value=("Colour", 1)), "Colour"),
        lib_case("unknown class", ex(label="Tall-Grasp"), "Tall-Grasp"),
        lib_case("label null", ex(label=None), "label"),
        lib_case("label missing", ex(label=DELETE), "label"),
        lib_case("label 3", ex(label=3), "label"),
        lib_case("values a list", ex(values=[1, 2]), "values"),
        lib_case("example a string", {**base, "examples": ["x"]}, "example 0"),
        lib_case(
            "examples missing", {k: v for k, v in base.items() if k != "examples"}, "examples"
        ),
        lib_case(
            "features missing", {k: v for k, v in base.items() if k != "features"}, "features"
        ),
        lib_case("other features", {**base, "features": base["features"][:3]}, "features"),
        lib_case(
            "feature cost NaN",
            text.replace('"cost": ' + json.dumps(base["features"][0]["cost"]), '"cost": NaN', 1),
            "feature 0",
        ),
        lib_case("version 2", {**base, "version": 2}, "version"),
        lib_case("format other", {**base, "format": "x"}, "format"),
        lib_case("not JSON", "{not json", "JSON"),
        lib_case("truncated", text[: len(text) // 2], "JSON"),
        lib_case("empty file", "", "JSON"),
        lib_case("a JSON list", "[1, 2]", "format"),
        lib_case("binary", b"\xff\xfe\x00", "lib.json"),
        lib_case("deeply nested", "[" * 100_000 + "]" * 100_000, "lib.json"),
    ]
    if boolean:
        out.append(lib_case("boolean value 'yes'", ex(value=(boolean, "yes")), boolean))
    out.append(
        cli_case(
            c,
            "library missing file",
            lambda w: [
                "run",
                "quickstart",
                "--library",
                str(w / "no.json"),
                "--no-rrd",
                "--json",
                str(w / "o.json"),
            ],
            key="--library",
        )
    )
    out.append(
        cli_case(
            c,
            "library a directory",
            lambda w: [
                "run",
                "quickstart",
                "--library",
                str(w),
                "--no-rrd",
                "--json",
                str(w / "o.json"),
            ],
            key="--library",
        )
    )
    return out


# ---------------------------------------------------------------------- CLI flags
def flag_cases() -> list[Case]:
    c = "flag"
    simple = ["run", "simple_example", "--no-rrd", "--json", "-"]

    def a(*extra, base=simple):
        return lambda w: [*base, *extra]

    syn = ["run", "synthetic_costs", "--no-rrd", "--json", "-"]
    grid = ["run", "synthetic", "--no-rrd", "--json", "-"]
    robot = ["run", "quickstart", "--no-rrd", "--json", "-"]
    return [
        cli_case(c, "--seed -1", a("--seed", "-1"), "--seed"),
        cli_case(c, "--seed 2**64", a("--seed", str(2**64)), "--seed"),
        cli_case(c, "--seed abc", a("--seed", "abc"), "--seed"),
        cli_case(c, "--seed 1.5", a("--seed", "1.5"), "--seed"),
        cli_case(c, "--workers 0 synthetic_costs", a("--workers", "0", base=syn), "--workers"),
        cli_case(c, "--workers -3 grid", a("--workers", "-3", base=grid), "--workers"),
        cli_case(c, "--workers abc", a("--workers", "abc"), "--workers"),
        cli_case(c, "--workers 1000 grid", a("--workers", "1000", base=grid), expect="note"),
        cli_case(c, "--workers 1000 robot", a("--workers", "1000", base=robot), expect="note"),
        cli_case(
            c,
            "--workers 1000 --learner c4.5 (one line)",
            a("--workers", "1000", "--learner", "c4.5", base=grid),
            "c4.5",
        ),
        cli_case(c, "--record-first -5", a("--record-first", "-5"), "--record-first"),
        cli_case(c, "--learner c4.5", a("--learner", "c4.5"), "c4.5"),
        cli_case(c, "--learner ''", a("--learner", ""), "learner"),
        cli_case(c, "--executor xyz", a("--executor", "xyz"), "--executor"),
        cli_case(c, "--address without ray", a("--address", "host:1"), "--address"),
        cli_case(c, "--rrd with --no-rrd", a("--rrd", "x.rrd"), "--rrd"),
        cli_case(c, "--library on simple", a("--library", "x.json"), "--library"),
        cli_case(
            c,
            "--save-library on synthetic",
            a("--save-library", "x.json", base=syn),
            "--save-library",
        ),
        cli_case(c, "--no-noise on simple", a("--no-noise"), "--no-noise"),
        cli_case(c, "--resume on simple", a("--resume"), "--resume"),
        cli_case(
            c, "--resume grid --workers 1", a("--resume", "--workers", "1", base=grid), "--resume"
        ),
        cli_case(c, "unknown flag", a("--colour", "red"), "--colour"),
        cli_case(
            c, "sense --seed -1", lambda w: ["sense", "soda-can-upright", "--seed", "-1"], "--seed"
        ),
        cli_case(c, "sense unknown object", lambda w: ["sense", "ghost"], "ghost"),
        cli_case(
            c,
            "sense --position 7,45",
            lambda w: ["sense", "soda-can-upright", "--position", "7,45"],
            "--position",
        ),
        cli_case(
            c,
            "sense --position abc",
            lambda w: ["sense", "soda-can-upright", "--position", "abc"],
            "--position",
        ),
        cli_case(
            c,
            "sense --position nan,0",
            lambda w: ["sense", "soda-can-upright", "--position", "nan,0"],
            "--position",
        ),
        cli_case(
            c,
            "sense --scenario missing",
            lambda w: ["sense", "soda-can-upright", "--scenario", str(w / "x.toml")],
        ),
        cli_case(
            c,
            "grasp-matrix --objects ghost",
            lambda w: ["grasp-matrix", "--objects", "ghost"],
            "ghost",
        ),
        cli_case(
            c,
            "grasp-matrix --objects ,,",
            lambda w: ["grasp-matrix", "--objects", ",,"],
            "--objects",
        ),
        cli_case(
            c,
            "grasp-matrix --scenario missing",
            lambda w: ["grasp-matrix", "--scenario", str(w / "x.toml")],
        ),
        cli_case(c, "no command", lambda w: ["frobnicate"]),
    ]


# ---------------------------------------------------------------------- output paths
def output_cases() -> list[Case]:
    c = "output"

    def under_file(w: Path) -> Path:
        f = w / "a-file"
        f.write_text("x")
        return f / "x.json"

    def run(*extra):
        return ["run", "simple_example", *extra]

    robot = ["run", "quickstart", "--no-rrd"]
    return [
        cli_case(c, "--json existing dir", lambda w: run("--no-rrd", "--json", str(w)), "--json"),
        cli_case(
            c,
            "--json under a file",
            lambda w: run("--no-rrd", "--json", str(under_file(w))),
            "--json",
        ),
        cli_case(
            c, "--json read-only fs", lambda w: run("--no-rrd", "--json", "/proc/x.json"), "--json"
        ),
        cli_case(c, "--json /dev/null", lambda w: run("--no-rrd", "--json", "/dev/null"), "--json"),
        cli_case(c, "--json ''", lambda w: run("--no-rrd", "--json", ""), "--json"),
        cli_case(
            c,
            "--json name too long",
            lambda w: run("--no-rrd", "--json", str(w / ("x" * 300 + ".json"))),
            "--json",
        ),
        cli_case(
            c,
            "--json missing folder (created)",
            lambda w: run("--no-rrd", "--json", str(w / "new" / "x.json")),
            expect="accept",
        ),
        cli_case(c, "--rrd existing dir", lambda w: run("--rrd", str(w)), "--rrd"),
        cli_case(c, "--rrd under a file", lambda w: run("--rrd", str(under_file(w))), "--rrd"),
        cli_case(
            c,
            "--rrd equals --json",
            lambda w: run("--rrd", str(w / "x.json"), "--json", str(w / "x.json")),
            "same file",
        ),
        cli_case(
            c,
            "robot --json x.jsonl (its own stream)",
            lambda w: [*robot, "--json", str(w / "x.jsonl")],
            "same file",
        ),
        cli_case(
            c,
            "--save-library existing dir",
            lambda w: [*robot, "--save-library", str(w), "--json", str(w / "o.json")],
            "--save-library",
        ),
        cli_case(
            c,
            "--save-library under a file",
            lambda w: [*robot, "--save-library", str(under_file(w)), "--json", str(w / "o.json")],
            "--save-library",
        ),
        cli_case(
            c,
            "sense --json dir",
            lambda w: ["sense", "soda-can-upright", "--json", str(w)],
            "--json",
        ),
        cli_case(
            c,
            "sense --json under a file",
            lambda w: ["sense", "soda-can-upright", "--json", str(under_file(w))],
            "--json",
        ),
        cli_case(
            c,
            "grasp-matrix --json dir",
            lambda w: ["grasp-matrix", "--objects", "soda-can-upright", "--json", str(w)],
            "--json",
        ),
        cli_case(
            c,
            "grasp-matrix --json under a file",
            lambda w: [
                "grasp-matrix",
                "--objects",
                "soda-can-upright",
                "--json",
                str(under_file(w)),
            ],
            "--json",
        ),
        Case(
            c,
            "second run on the same outputs",
            lambda w: run("--no-rrd", "--json", str(w / "busy.json")),
            key=f"pid {os.getpid()}",
            hold_lock="busy.json",
        ),
        Case(
            c,
            "second robot run on the same outputs",
            lambda w: [*robot, "--json", str(w / "busy.json")],
            key=f"pid {os.getpid()}",
            hold_lock="busy.jsonl",
        ),
    ]


# ---------------------------------------------------------------------- resume
def resume_cases() -> list[Case]:
    c = "resume"
    from hero_sim.scenarios import load_scenario
    from hero_sim.scenarios.robot import robot_identity
    from hero_sim.scenarios.synthetic import synthetic_identity

    grid = mutate(bundled("synthetic"), ("irrelevant",), [0])
    grid = mutate(grid, ("cost_conditions",), [1, 2])
    grid = mutate(grid, ("runs",), 1)

    def grid_case(name, changes=(), flags=(), key=None, header_edit=None, expect="error"):
        def make(w: Path) -> list[str]:
            orig = w / "grid.toml"
            orig.write_text(dump_toml(grid))
            s = load_scenario(str(orig))
            identity = synthetic_identity(s, s.learners, s.seed)
            if header_edit:
                header_edit(identity)
            stream = w / "g.jsonl"
            stream.write_text(json.dumps({"format": "cshero-sweep/1", "sweep": identity}) + "\n")
            data = grid
            for p, v in changes:
                data = mutate(data, p, v)
            (w / "copy.toml").write_text(dump_toml(data))
            return [
                "run",
                str(w / "copy.toml"),
                "--resume",
                "--workers",
                "2",
                "--no-rrd",
                "--json",
                str(w / "g.json"),
                *flags,
            ]

        return Case(c, name, make, key=key, expect=expect)

    def version(identity):
        identity["settings"]["version"] = "0.0.1"

    quick = bundled("quickstart")

    def robot_case(name, changes=(), flags=(), key=None, expect="error", lib=False):
        def make(w: Path) -> list[str]:
            orig = w / "quick.toml"
            orig.write_text(dump_toml(quick))
            s = load_scenario(str(orig))
            identity = robot_identity(s, s.learners, s.seed, None)
            (w / "q.jsonl").write_text(
                json.dumps({"format": "cshero-sweep/1", "sweep": identity}) + "\n"
            )
            data = quick
            for p, v in changes:
                data = mutate(data, p, v)
            (w / "copy.toml").write_text(dump_toml(data))
            extra = list(flags)
            if lib:
                (w / "lib.json").write_text(json.dumps(_robot_library_doc()))
                extra += ["--library", str(w / "lib.json")]
            return [
                "run",
                str(w / "copy.toml"),
                "--resume",
                "--no-rrd",
                "--json",
                str(w / "q.json"),
                *extra,
            ]

        return Case(c, name, make, key=key, expect=expect)

    def corrupt(w: Path) -> list[str]:
        (w / "c.jsonl").write_text('{"format": "cshero-sweep/1", "sweep": {}}\n{oops\n{"key": 1}\n')
        return ["run", "quickstart", "--resume", "--no-rrd", "--json", str(w / "c.json")]

    def foreign(w: Path) -> list[str]:
        (w / "f.jsonl").write_text('{"hello": 1}\n')
        return ["run", "quickstart", "--resume", "--no-rrd", "--json", str(w / "f.json")]

    return [
        grid_case("grid unchanged (control)", expect="accept"),
        grid_case(
            "grid concept changed", [(("concept",), "(A or B) and (C or D)")], key="'concept'"
        ),
        grid_case("grid runs changed", [(("runs",), 2)], key="'runs'"),
        grid_case("grid window changed", [(("window",), 50)], key="'window'"),
        grid_case("grid max_objects changed", [(("max_objects",), 2000)], key="'max_objects'"),
        grid_case("grid irrelevant changed", [(("irrelevant",), [2])], key="'irrelevant'"),
        grid_case("grid params changed", [(("params",), {"cs-ibl": {"d": 0.5}})], key="'params'"),
        grid_case("grid --seed changed", flags=["--seed", "4"], key="seed"),
        grid_case("grid --learner changed", flags=["--learner", "id3"], key="learners"),
        grid_case("grid other version", header_edit=version, key="version"),
        robot_case("robot unchanged (control)", expect="accept"),
        robot_case("robot --library added", lib=True, key="--library"),
        robot_case("robot orders changed", [(("orders",), 2)], key="'orders'"),
        robot_case("robot max_objects changed", [(("max_objects",), 50)], key="'max_objects'"),
        robot_case("robot noise changed", [(("noise",), True)], key="'noise'"),
        robot_case(
            "robot placement_yaw changed", [(("placement_yaw",), 30)], key="'placement_yaw'"
        ),
        robot_case("robot --seed changed", flags=["--seed", "3"], key="seed"),
        Case(c, "corrupt stream", corrupt, key="line 2"),
        Case(c, "not a sweep file", foreign, key="not a cshero sweep file"),
    ]


def controls() -> list[Case]:
    c = "control"
    return [
        scenario_case(c, "simple_example copy", "simple_example", ("seed",), 1, expect="accept"),
        scenario_case(c, "synthetic_costs copy", "synthetic_costs", ("seed",), 1, expect="accept"),
        scenario_case(c, "quickstart copy", "quickstart", ("seed",), 1, expect="accept"),
        scenario_case(
            c, "cs-id3 c = inf", "simple_example", ("params", "cs-id3", "c"), INF, expect="accept"
        ),
    ]


def all_cases() -> list[Case]:
    return (
        simple_cases()
        + common_cases()
        + synthetic_cases()
        + robot_cases()
        + toml_cases()
        + library_cases()
        + flag_cases()
        + output_cases()
        + resume_cases()
        + controls()
    )


# ---------------------------------------------------------------------- running
@contextlib.contextmanager
def work_replaced():
    """Replace the work of every command by raising :class:`Reached`."""
    import hero_sim.cli.grasp_matrix as gm
    import hero_sim.scenarios.robot as robot
    import hero_sim.scenarios.simple as simple
    import hero_sim.scenarios.synthetic as synthetic
    import hero_sim.senses.survey as survey
    import hero_sim.sweep.executors as sweep

    def reached(*args, **kwargs):
        raise Reached()

    saved = [
        (robot, "prepare_knowledge"),  # the robot's physics starts here
        (sweep.SerialExecutor, "run"),  # any sweep's runs (synthetic grid cells, ...)
        (sweep.ProcessExecutor, "run"),
        (simple, "run_runs"),
        (synthetic, "_synthetic_runs"),
        (survey, "World"),  # cshero sense, after the object was looked up
        (gm, "Referee"),  # cshero grasp-matrix, after the objects were looked up
    ]
    old = [(m, n, getattr(m, n)) for m, n in saved]
    for m, n in saved:
        setattr(m, n, reached)
    try:
        yield
    finally:
        for m, n, v in old:
            setattr(m, n, v)


@dataclass
class Outcome:
    case: Case
    status: str  # clean | traceback | silent | unclear | ok | bad
    code: object
    message: str


def run_case(case: Case) -> Outcome:
    from hero_sim.cli import main
    from hero_sim.cli.outputs import lock_outputs

    with tempfile.TemporaryDirectory() as tmp, work_replaced():
        work = Path(tmp)
        cwd = os.getcwd()
        os.chdir(work)  # default outputs (runs/) land in the scratch folder
        err, out = io.StringIO(), io.StringIO()
        code: object = None
        crashed = None
        try:
            argv = case.make(work)
            lock = (
                lock_outputs([work / case.hold_lock])
                if case.hold_lock
                else contextlib.nullcontext()
            )
            with lock, contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
                try:
                    code = main(argv)
                except SystemExit as exc:
                    code = exc.code
                except Reached:
                    code = "reached"
        except Exception:  # noqa: BLE001  (what the checker counts)
            crashed = traceback.format_exc()
        finally:
            os.chdir(cwd)
    text = err.getvalue()
    if crashed or "Traceback" in text:
        return Outcome(case, "traceback", code, (crashed or text).strip().splitlines()[-1])
    lines = [ln for ln in text.splitlines() if ln.strip()]
    errors = [ln for ln in lines if ": error:" in ln]
    notes = [ln for ln in lines if ln.startswith("cshero: note:")]
    message = errors[-1] if errors else (notes[-1] if notes else "")
    if case.expect == "accept":
        return Outcome(case, "ok" if code in ("reached", 0) else "bad", code, message)
    if case.expect == "note":
        good = code in ("reached", 0) and any("--workers" in n for n in notes)
        return Outcome(case, "ok" if good else "bad", code, message)
    if code in ("reached", 0):
        return Outcome(case, "silent", code, message or "(accepted)")
    if code != 2 or len(errors) != 1:
        return Outcome(case, "unclear", code, message or text.strip()[:200])
    # argparse's own errors print its usage first (the line "usage: ..." and its
    # continuation lines), then one "cshero ...: error:" line
    argparse_error = not errors[0].startswith("cshero: error:") or lines[0].startswith("usage:")
    if not argparse_error and [ln for ln in lines if not ln.startswith("cshero: error:")]:
        return Outcome(case, "unclear", code, "more than one line: " + " | ".join(lines))
    if case.key and case.key not in errors[0]:
        return Outcome(case, "unclear", code, f"does not name {case.key!r}: {errors[0]}")
    return Outcome(case, "clean", code, errors[0])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--verbose", action="store_true", help="print every case")
    parser.add_argument("--only", default=None, help="only cases whose category starts so")
    args = parser.parse_args(argv)
    start = time.perf_counter()
    cases = [c for c in all_cases() if args.only is None or c.category.startswith(args.only)]
    outcomes = [run_case(c) for c in cases]
    counts: dict[str, int] = {}
    for o in outcomes:
        counts[o.status] = counts.get(o.status, 0) + 1
        if args.verbose or o.status not in ("clean", "ok"):
            print(f"[{o.status:9}] {o.case.category:18} {o.case.name}: {o.message}")
    bad = [o for o in outcomes if o.case.expect == "error"]
    print(
        f"\n{len(bad)} bad inputs: {counts.get('clean', 0)} clean errors, "
        f"{counts.get('traceback', 0)} tracebacks, {counts.get('silent', 0)} silent accepts, "
        f"{counts.get('unclear', 0)} unclear errors; "
        f"{len(outcomes) - len(bad)} controls and notes: {counts.get('ok', 0)} as expected, "
        f"{counts.get('bad', 0)} not ({time.perf_counter() - start:.1f} s)"
    )
    by_cat: dict[str, list[int]] = {}
    for o in bad:
        row = by_cat.setdefault(o.case.category, [0, 0])
        row[0] += 1
        row[1] += o.status == "clean"
    print("by category: " + ", ".join(f"{k} {v[1]}/{v[0]}" for k, v in by_cat.items()))
    failed = len(bad) - counts.get("clean", 0) + counts.get("bad", 0)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
