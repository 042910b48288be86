"""Command-line flags of every sub-command."""

from __future__ import annotations

from tests.bad_inputs.case import (
    Case,
    cli_case,
)


def cases() -> list[Case]:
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
