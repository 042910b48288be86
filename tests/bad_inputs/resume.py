"""``--resume`` against a stream the scenario, flags or version no longer match, or a
stream that is not one."""

from __future__ import annotations

import json
import os
from pathlib import Path

from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.robot import robot_identity
from hero_sim.scenarios.synthetic import synthetic_identity
from hero_sim.sweep.stream import header_line, line_check, run_line
from tests.bad_inputs.case import (
    Case,
    bundled,
    dump_toml,
    mutate,
    robot_library_doc,
)


def cases() -> list[Case]:
    c = "resume"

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
            stream.write_text(header_line(identity) + "\n")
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
            (w / "q.jsonl").write_text(header_line(identity) + "\n")
            data = quick
            for p, v in changes:
                data = mutate(data, p, v)
            (w / "copy.toml").write_text(dump_toml(data))
            extra = list(flags)
            if lib:
                (w / "lib.json").write_text(json.dumps(robot_library_doc()))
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
        (w / "c.jsonl").write_text(header_line({}) + '\n{oops\n{"key": 1}\n')
        return ["run", "quickstart", "--resume", "--no-rrd", "--json", str(w / "c.json")]

    def foreign(w: Path) -> list[str]:
        (w / "f.jsonl").write_text('{"hello": 1}\n')
        return ["run", "quickstart", "--resume", "--no-rrd", "--json", str(w / "f.json")]

    return [
        *_header_and_flag_cases(grid_case, robot_case, version, corrupt, foreign, c),
    ] + stream_cases(grid)


def _header_and_flag_cases(grid_case, robot_case, version, corrupt, foreign, c) -> list[Case]:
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


# ---------------------------------------------------------------------- stream content
# The grid of `cases()` streams two runs, "cell-0-1" and "cell-0-2"; each case below writes
# a stream for it, resumes it, and requires one clean error that leaves the stream as it was.
RESULT = {"objects": 3, "learners": {"cs-id3": {"total_errors": 1.0}}}


def _good_line(key: str = "cell-0-1", seconds: float = 1.5, result: object = None) -> str:
    return run_line(key, seconds, RESULT if result is None else result)


def _edited(field: str, value: object) -> str:
    """A valid line with one field replaced afterwards (its checksum no longer matches)."""
    row = json.loads(_good_line())
    row[field] = value
    return json.dumps(row)


def _edited_result(path: tuple, value: object) -> str:
    row = json.loads(_good_line())
    node = row["result"]
    for p in path[:-1]:
        node = node[p]
    node[path[-1]] = value
    return json.dumps(row)


def _rechecked(**fields: object) -> str:
    """A line whose fields are replaced and whose checksum is computed over them: the
    envelope's own type checks must refuse it."""
    row = json.loads(_good_line())
    row.update(fields)
    row["check"] = line_check(row["key"], row["seconds"], row["result"])  # type: ignore[arg-type]
    return json.dumps(row)


def stream_cases(grid: dict) -> list[Case]:
    c = "resume"

    def case(name: str, body, key: str, kind: str = "file") -> Case:
        def make(w: Path) -> list[str]:
            (w / "grid.toml").write_text(dump_toml(grid))
            s = load_scenario(str(w / "grid.toml"))
            identity = synthetic_identity(s, s.learners, s.seed)
            stream = w / "g.jsonl"
            if kind == "fifo":
                os.mkfifo(stream)
            elif kind == "dir":
                stream.mkdir()
            else:
                text = body(header_line(identity))
                stream.write_bytes(text if isinstance(text, bytes) else text.encode())
            return [
                "run",
                str(w / "grid.toml"),
                "--resume",
                "--workers",
                "2",
                "--no-rrd",
                "--json",
                str(w / "g.json"),
            ]

        return Case(
            c, f"stream: {name}", make, key=key, keep=("g.jsonl",) if kind == "file" else ()
        )

    head = lambda h: h + "\n"  # noqa: E731
    out = [
        case("zero bytes", lambda h: b"", "is empty"),
        case("only blank lines", lambda h: "\n\n  \n", "is empty"),
        case("header cut short", lambda h: h[:20], "line 1"),
        case("header cut short, newline", lambda h: h[:20] + "\n", "line 1"),
        case("header not JSON", lambda h: "format = 1\n", "line 1"),
        case("header a JSON list", lambda h: "[1, 2]\n", "line 1"),
        case("header a string", lambda h: '"cshero-sweep/2"\n', "line 1"),
        case("header without format", lambda h: '{"sweep": {}}\n', "not a cshero sweep"),
        case(
            "header format a number", lambda h: '{"format": 2, "sweep": {}}\n', "not a cshero sweep"
        ),
        case(
            "header of another kind",
            lambda h: '{"format": "other/2", "sweep": {}}\n',
            "not a cshero sweep",
        ),
        case(
            "header of version 1",
            lambda h: h.replace("cshero-sweep/2", "cshero-sweep/1") + "\n",
            "cshero-sweep/1",
        ),
        case(
            "header of version 99",
            lambda h: h.replace("cshero-sweep/2", "cshero-sweep/99") + "\n",
            "cshero-sweep/99",
        ),
        case(
            "header sweep a list",
            lambda h: '{"format": "cshero-sweep/2", "sweep": [1]}\n',
            "header",
        ),
        case(
            "header sweep a string",
            lambda h: '{"format": "cshero-sweep/2", "sweep": "x"}\n',
            "header",
        ),
        case(
            "header sweep null", lambda h: '{"format": "cshero-sweep/2", "sweep": null}\n', "header"
        ),
        case("header without sweep", lambda h: '{"format": "cshero-sweep/2"}\n', "header"),
        case("header with an extra key", lambda h: h[:-1] + ', "extra": 1}\n', "header"),
        case(
            "header of another sweep",
            lambda h: '{"format": "cshero-sweep/2", "sweep": {"seed": 9}}\n',
            "another sweep",
        ),
        case("header with NaN", lambda h: h.replace('"seed": 0', '"seed": NaN') + "\n", "line 1"),
        case("header twice", lambda h: head(h) + head(h), "line 2"),
        case("binary garbage", lambda h: b"\x00\xff\xfe\x01" * 64, "line 1"),
        case("an unrelated text file", lambda h: "hello, world\nsecond line\n", "line 1"),
        case(
            "an unrelated JSON file",
            lambda h: '{"name": "x", "version": 1}\n',
            "not a cshero sweep",
        ),
        case(
            "a result document",
            lambda h: json.dumps({"scenario": "synthetic", "cells": []}) + "\n",
            "not a cshero sweep",
        ),
        case("deeply nested header", lambda h: "[" * 100_000 + "]" * 100_000 + "\n", "line 1"),
        case(
            "line not JSON", lambda h: head(h) + "{oops\n" + _good_line("cell-0-2") + "\n", "line 2"
        ),
        case("line a list", lambda h: head(h) + "[1]\n", "line 2"),
        case("line a number", lambda h: head(h) + "3\n", "line 2"),
        case(
            "line without check",
            lambda h: head(h) + json.dumps({"key": "cell-0-1", "seconds": 1, "result": {}}) + "\n",
            "line 2",
        ),
        case(
            "line with an extra key",
            lambda h: head(h) + _good_line()[:-1] + ', "x": 1}\n',
            "line 2",
        ),
        case("line key a number", lambda h: head(h) + _rechecked(key=3) + "\n", "line 2"),
        case("line key empty", lambda h: head(h) + _rechecked(key="") + "\n", "line 2"),
        case(
            "line seconds a string", lambda h: head(h) + _rechecked(seconds="1.5") + "\n", "seconds"
        ),
        case("line seconds true", lambda h: head(h) + _rechecked(seconds=True) + "\n", "seconds"),
        case("line seconds negative", lambda h: head(h) + _rechecked(seconds=-1) + "\n", "seconds"),
        case("line seconds null", lambda h: head(h) + _rechecked(seconds=None) + "\n", "seconds"),
        case(
            "line seconds NaN",
            lambda h: head(h) + _good_line().replace('"seconds": 1.5', '"seconds": NaN') + "\n",
            "line 2",
        ),
        case(
            "line seconds Infinity",
            lambda h: (
                head(h) + _good_line().replace('"seconds": 1.5', '"seconds": Infinity') + "\n"
            ),
            "line 2",
        ),
        case("line result a string", lambda h: head(h) + _rechecked(result="ok") + "\n", "result"),
        case("line result a list", lambda h: head(h) + _rechecked(result=[1]) + "\n", "result"),
        case("line result null", lambda h: head(h) + _rechecked(result=None) + "\n", "result"),
        case(
            "line edited: seconds", lambda h: head(h) + _edited("seconds", 2.5) + "\n", "checksum"
        ),
        case("line edited: key", lambda h: head(h) + _edited("key", "cell-0-2") + "\n", "checksum"),
        case(
            "line edited: a number as a string",
            lambda h: head(h) + _edited_result(("objects",), "3") + "\n",
            "checksum",
        ),
        case(
            "line edited: a number as NaN text",
            lambda h: (
                head(h) + _edited_result(("learners", "cs-id3", "total_errors"), "NaN") + "\n"
            ),
            "checksum",
        ),
        case(
            "line edited: a value removed",
            lambda h: head(h) + _edited_result(("learners", "cs-id3"), {}) + "\n",
            "checksum",
        ),
        case(
            "line check forged", lambda h: head(h) + _edited("check", "0" * 16) + "\n", "checksum"
        ),
        case("line check a number", lambda h: head(h) + _edited("check", 5) + "\n", "checksum"),
        case(
            "line of another run",
            lambda h: head(h) + _good_line("cell-9-9") + "\n",
            "not a run of this sweep",
        ),
        case(
            "line repeated",
            lambda h: head(h) + _good_line() + "\n" + _good_line() + "\n",
            "repeats",
        ),
        case(
            "line deeply nested",
            lambda h: (
                head(h) + "[" * 100_000 + "]" * 100_000 + "\n" + _good_line("cell-0-2") + "\n"
            ),
            "line 2",
        ),
        case(
            "line in the middle cut short",
            lambda h: head(h) + _good_line()[:30] + "\n" + _good_line("cell-0-2") + "\n",
            "line 2",
        ),
        case("a FIFO at the stream's path", None, "not a regular file", kind="fifo"),
        case("a directory at the stream's path", None, "g.jsonl", kind="dir"),
    ]
    return out
