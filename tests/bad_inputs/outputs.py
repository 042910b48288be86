"""Output paths (``--json``, ``--rrd``, ``--save-library``) and concurrent runs."""

from __future__ import annotations

import os
from pathlib import Path

from tests.bad_inputs.case import (
    Case,
    cli_case,
)


def cases() -> list[Case]:
    c = "output"

    def under_file(w: Path) -> Path:
        f = w / "a-file"
        f.write_text("x")
        return f / "x.json"

    def run(*extra):
        return ["run", "simple_example", *extra]

    robot = ["run", "quickstart", "--no-rrd"]
    return more_cases() + [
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
        cli_case(
            c,
            "--json /dev/null (a device: written as a stream)",
            lambda w: run("--no-rrd", "--json", "/dev/null"),
            expect="accept",
        ),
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


# ---------------------------------------------------------------------- paths in detail
def _fifo(w: Path, name: str = "pipe") -> str:
    os.mkfifo(w / name)
    return str(w / name)


def _link(w: Path, to: Path, name: str = "link.json") -> str:
    (w / name).symlink_to(to)
    return str(w / name)


def _file(w: Path, name: str, text: str = "keep me\n") -> str:
    (w / name).write_text(text)
    return str(w / name)


def more_cases() -> list[Case]:
    c = "output"
    simple = ["run", "simple_example"]
    robot = ["run", "quickstart", "--no-rrd"]
    grid = ["run", "synthetic", "--no-rrd", "--workers", "2"]
    long_name = "x" * 245 + ".json"

    def case(name, argv, key=None, expect="error", keep=()):
        return Case(c, name, argv, key=key, expect=expect, keep=keep)

    return [
        case(
            "--json ends in /",
            lambda w: [*simple, "--no-rrd", "--json", str(w / "out.json") + "/"],
            "--json",
        ),
        case(
            "--json ends in / (new folder)",
            lambda w: [*simple, "--no-rrd", "--json", str(w / "new") + "/"],
            "--json",
        ),
        case("--rrd ends in /", lambda w: [*simple, "--rrd", str(w / "x.rrd") + "/"], "--rrd"),
        case(
            "--save-library ends in /",
            lambda w: [*robot, "--save-library", str(w / "l") + "/", "--json", str(w / "o.json")],
            "--save-library",
        ),
        case(
            "--json name too long for its temporary",
            lambda w: [*simple, "--no-rrd", "--json", str(w / long_name)],
            "too long",
        ),
        case(
            "--rrd name too long for its temporary",
            lambda w: [*simple, "--rrd", str(w / ("r" * 245 + ".rrd"))],
            "too long",
        ),
        case(
            "--json a FIFO nobody reads",
            lambda w: [*simple, "--no-rrd", "--json", _fifo(w)],
            "nobody reads",
        ),
        case("--rrd /dev/null", lambda w: [*simple, "--rrd", "/dev/null"], "--rrd"),
        case("--rrd a FIFO", lambda w: [*simple, "--rrd", _fifo(w)], "--rrd"),
        case(
            "--save-library /dev/null",
            lambda w: [*robot, "--save-library", "/dev/null", "--json", str(w / "o.json")],
            "--save-library",
        ),
        case(
            "--json /dev/full (a device: written as a stream)",
            lambda w: [*simple, "--no-rrd", "--json", "/dev/full"],
            expect="accept",
        ),
        case(
            "--json a symlink to a file (control)",
            lambda w: [*simple, "--no-rrd", "--json", _link(w, Path(_file(w, "real.json")))],
            expect="accept",
        ),
        case(
            "--json a symlink to a folder",
            lambda w: [*simple, "--no-rrd", "--json", _link(w, w)],
            "--json",
        ),
        case(
            "--json a symlink loop",
            lambda w: [*simple, "--no-rrd", "--json", _link(w, w / "link.json")],
            "--json",
        ),
        case(
            "--json a symlink into a file",
            lambda w: [*simple, "--no-rrd", "--json", _link(w, Path(_file(w, "f")) / "x.json")],
            "--json",
        ),
        case(
            "--json the same as --library",
            lambda w: [*robot, "--library", _file(w, "lib.json"), "--json", str(w / "lib.json")],
            "same file",
            keep=("lib.json",),
        ),
        case(
            "--save-library the same as --library",
            lambda w: [
                *robot,
                "--library",
                _file(w, "lib.json"),
                "--save-library",
                str(w / "lib.json"),
                "--json",
                str(w / "o.json"),
            ],
            "same file",
            keep=("lib.json",),
        ),
        case(
            "--save-library the same as --json",
            lambda w: [*robot, "--save-library", str(w / "o.json"), "--json", str(w / "o.json")],
            "same file",
        ),
        case(
            "--json through a symlink the same as --library",
            lambda w: [
                *robot,
                "--library",
                _file(w, "lib.json"),
                "--json",
                _link(w, w / "lib.json"),
            ],
            "same file",
            keep=("lib.json",),
        ),
        case(
            "--json the recording's .partial",
            lambda w: [*simple, "--rrd", str(w / "x.rrd"), "--json", str(w / "x.rrd.partial")],
            "same file",
        ),
        case(
            "--json a lock file",
            lambda w: [*simple, "--rrd", str(w / "q.rrd"), "--json", str(w / ".q.lock")],
            "same file",
        ),
        case(
            "--json its own stream's name (grid)",
            lambda w: [*grid, "--json", str(w / "g.jsonl")],
            "same file",
        ),
        case(
            "--json whose .jsonl is an unrelated file (grid)",
            lambda w: (
                [*grid, "--json", str(w / "g.json")] if _file(w, "g.jsonl", "my notes\n") else []
            ),
            ".jsonl",
            keep=("g.jsonl",),
        ),
        case(
            "--json whose .jsonl is an unrelated file (robot)",
            lambda w: (
                [*robot, "--json", str(w / "q.json")]
                if _file(w, "q.jsonl", '{"hello": 1}\n')
                else []
            ),
            ".jsonl",
            keep=("q.jsonl",),
        ),
        case(
            "--json whose .jsonl is a folder (robot)",
            lambda w: (
                [*robot, "--json", str(w / "q.json")] if (w / "q.jsonl").mkdir() is None else []
            ),
            "--json",
        ),
        case(
            "--json whose .jsonl is a FIFO (robot)",
            lambda w: [*robot, "--json", str(w / "q.json")] if _fifo(w, "q.jsonl") else [],
            ".jsonl",
        ),
        case(
            "--json whose .jsonl is a symlink to a folder (grid)",
            lambda w: [*grid, "--json", str(w / "g.json")] if _link(w, w, "g.jsonl") else [],
            "--json",
        ),
        case(
            "--json whose .jsonl is an old stream (control)",
            lambda w: (
                [*grid, "--json", str(w / "g.json")]
                if _file(w, "g.jsonl", '{"format": "cshero-sweep/1", "sweep": {}}\n')
                else []
            ),
            expect="accept",
        ),
        case(
            "--rrd under a file",
            lambda w: [*simple, "--rrd", str(Path(_file(w, "f")) / "x.rrd")],
            "--rrd",
        ),
        case("--rrd a directory", lambda w: [*simple, "--rrd", str(w)], "--rrd"),
        case(
            "--save-library name too long",
            lambda w: [
                *robot,
                "--save-library",
                str(w / ("l" * 245 + ".json")),
                "--json",
                str(w / "o.json"),
            ],
            "too long",
        ),
        case(
            "sense --json ends in /",
            lambda w: ["sense", "soda-can-upright", "--json", str(w / "s.json") + "/"],
            "--json",
        ),
        case(
            "sense --json a FIFO nobody reads",
            lambda w: ["sense", "soda-can-upright", "--json", _fifo(w)],
            "nobody reads",
        ),
        case(
            "sense --json name too long",
            lambda w: ["sense", "soda-can-upright", "--json", str(w / long_name)],
            "too long",
        ),
        case(
            "grasp-matrix --json ends in /",
            lambda w: [
                "grasp-matrix",
                "--objects",
                "soda-can-upright",
                "--json",
                str(w / "m.json") + "/",
            ],
            "--json",
        ),
        case(
            "grasp-matrix --json a FIFO nobody reads",
            lambda w: ["grasp-matrix", "--objects", "soda-can-upright", "--json", _fifo(w)],
            "nobody reads",
        ),
        case(
            "grasp-matrix --json name too long",
            lambda w: [
                "grasp-matrix",
                "--objects",
                "soda-can-upright",
                "--json",
                str(w / long_name),
            ],
            "too long",
        ),
        case(
            "grasp-matrix --json /dev/null (control)",
            lambda w: ["grasp-matrix", "--objects", "soda-can-upright", "--json", "/dev/null"],
            expect="accept",
        ),
        case(
            "plot --out a file",
            lambda w: [
                "plot",
                _file(
                    w,
                    "doc.json",
                    '{"learners": {"a": {"trace": [{"index": 1, "cost": 1, "error": false}]}}}',
                ),
                "--out",
                _file(w, "f"),
            ],
            "--out",
        ),
    ]
