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
        *more_flags(),
    ]


def more_flags() -> list[Case]:
    c = "flag"
    simple = ["run", "simple_example", "--no-rrd", "--json", "-"]
    gm = ["grasp-matrix", "--objects", "soda-can-upright"]
    sense = ["sense", "soda-can-upright"]

    def a(*extra, base=simple):
        return lambda w: [*base, *extra]

    cases = [
        ("--seed 2**63", a("--seed", str(2**63)), "--seed"),
        ("--seed ''", a("--seed", ""), "--seed"),
        ("--seed 0x10", a("--seed", "0x10"), "--seed"),
        ("--seed 1e3", a("--seed", "1e3"), "--seed"),
        ("--workers 1.5", a("--workers", "1.5"), "--workers"),
        ("--workers ''", a("--workers", ""), "--workers"),
        ("--record-first -2", a("--record-first", "-2"), "--record-first"),
        ("--record-first x", a("--record-first", "x"), "--record-first"),
        ("--executor ''", a("--executor", ""), "--executor"),
        ("--learner twice, one unknown", a("--learner", "id3", "--learner", "c5"), "c5"),
        ("--json without a value", a("--json"), "--json"),
        ("--rrd without a value", lambda w: ["run", "simple_example", "--rrd"], "--rrd"),
        ("two scenarios", lambda w: ["run", "simple_example", "quickstart"], "unrecognized"),
        ("run --help-me", a("--help-me"), "--help-me"),
        ("grasp-matrix --seed -1", a("--seed", "-1", base=gm), "--seed"),
        ("grasp-matrix --seed abc", a("--seed", "abc", base=gm), "--seed"),
        ("grasp-matrix --seed 2**64", a("--seed", str(2**64), base=gm), "--seed"),
        ("grasp-matrix --trials -1", a("--trials", "-1", base=gm), "--trials"),
        ("grasp-matrix --trials 2.5", a("--trials", "2.5", base=gm), "--trials"),
        ("grasp-matrix --workers 0", a("--workers", "0", base=gm), "--workers"),
        ("grasp-matrix --workers -2", a("--workers", "-2", base=gm), "--workers"),
        ("grasp-matrix --objects ''", lambda w: ["grasp-matrix", "--objects", ""], "--objects"),
        (
            "grasp-matrix --objects trainn",
            lambda w: ["grasp-matrix", "--objects", "trainn"],
            "trainn",
        ),
        ("grasp-matrix unknown flag", a("--colour", "red", base=gm), "--colour"),
        ("sense --yaw nan", a("--yaw", "nan", base=sense), "--yaw"),
        ("sense --yaw inf", a("--yaw", "inf", base=sense), "--yaw"),
        ("sense --yaw -inf", a("--yaw", "-inf", base=sense), "--yaw"),
        ("sense --yaw abc", a("--yaw", "abc", base=sense), "--yaw"),
        ("sense --seed 2**63", a("--seed", str(2**63), base=sense), "--seed"),
        ("sense --seed 1.5", a("--seed", "1.5", base=sense), "--seed"),
        ("sense --position 6", a("--position", "6", base=sense), "--position"),
        ("sense --position 6,90,1", a("--position", "6,90,1", base=sense), "--position"),
        ("sense --position ''", a("--position", "", base=sense), "--position"),
        ("sense without an object", lambda w: ["sense"], "OBJECT"),
        ("plot without a document", lambda w: ["plot"], "RESULT.json"),
        ("plot two documents", lambda w: ["plot", "a.json", "b.json"], "unrecognized"),
        ("model-path --scene", lambda w: ["model-path", "--scene"], "--scene"),
        ("--version with a value", lambda w: ["--version=2"], "--version"),
    ]
    return [cli_case(c, name, argv, key) for name, argv, key in cases]
