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
