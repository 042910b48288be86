"""``--resume`` against a stream the scenario, flags or version no longer match, or a
stream that is not one."""

from __future__ import annotations

import json
from pathlib import Path

from hero_sim.scenarios import load_scenario
from hero_sim.scenarios.robot import robot_identity
from hero_sim.scenarios.synthetic import synthetic_identity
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
