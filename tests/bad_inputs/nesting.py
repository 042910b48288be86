"""Deep nesting and files that are not regular files: refused before any parser recurses
or any read blocks (hero_sim.readers.read_text_file and check_nesting)."""

from __future__ import annotations

import os
from pathlib import Path

from tests.bad_inputs.case import Case, cli_case, text_case

ROBOT = 'kind = "robot"\ntraining = ["soda-can-upright"]\n'


def _run(path) -> list[str]:
    return ["run", str(path), "--no-rrd", "--json", str(Path(path).parent / "out.json")]


def cases() -> list[Case]:
    c = "nesting"
    out = [
        text_case(c, "array 2000 deep (unknown key)", ROBOT + "x = " + "[" * 2000 + "]" * 2000),
        text_case(
            c, "array 2000 deep (training)", 'kind = "robot"\ntraining = ' + "[" * 2000 + "]" * 2000
        ),
        text_case(c, "inline table 2000 deep", ROBOT + "x = " + "{a = " * 2000 + "1" + "}" * 2000),
        text_case(
            c,
            "arrays and tables mixed 1000 deep",
            ROBOT + "x = " + "[{a = " * 1000 + "1" + "}]" * 1000,
        ),
        text_case(c, "array 33 deep", ROBOT + "x = " + "[" * 33 + "]" * 33),
        text_case(c, "unclosed array 5000 deep", ROBOT + "x = " + "[" * 5000),
        text_case(
            c,
            "params nested 500 deep",
            ROBOT + "[params.cs-id3]\nc = " + "[" * 500 + "1" + "]" * 500,
        ),
        text_case(
            c,
            "simple value 3000 deep",
            'kind = "simple"\n[features.A]\ncost = ' + "[" * 3000 + "1" + "]" * 3000,
        ),
        text_case(
            c,
            "concept in a 100-deep array",
            'kind = "synthetic"\nconcept = ' + "[" * 100 + '"A"' + "]" * 100,
        ),
    ]

    def fifo(work: Path) -> list[str]:
        p = work / "fifo.toml"
        os.mkfifo(p)
        return _run(p)

    def big(work: Path) -> list[str]:
        p = work / "big.toml"
        p.write_text(ROBOT + "# " + "x" * (5 * 1024 * 1024) + "\n")
        return _run(p)

    def dir_toml(work: Path) -> list[str]:
        p = work / "dir.toml"
        p.mkdir()
        return _run(p)

    out += [
        cli_case(c, "a FIFO with no writer", fifo, key="fifo.toml"),
        cli_case(c, "/dev/zero", lambda w: ["run", "/dev/zero", "--no-rrd"], key="/dev/zero"),
        cli_case(c, "/dev/null", lambda w: ["run", "/dev/null", "--no-rrd"], key="/dev/null"),
        cli_case(c, "a 5 MB scenario", big, key="big.toml"),
        cli_case(c, "a directory named .toml", dir_toml, key="dir.toml"),
    ]
    return out
