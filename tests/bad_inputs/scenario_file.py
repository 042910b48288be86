"""Scenario files that are not TOML, or no file at all."""

from __future__ import annotations

import os
from pathlib import Path

from hero_sim.assets import scenario_file
from tests.bad_inputs.case import (
    Case,
    cli_case,
    text_case,
)


def cases() -> list[Case]:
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
        text_case(c, "UTF-16 text", text.encode("utf-16")),
        text_case(c, "a NUL byte", 'kind = "simple"\x00\n'),
        text_case(c, "a table header cut short", '[features.Depth\nkind = "numeric"\n'),
        text_case(c, "100000 nested arrays", "x = " + "[" * 100_000 + "]" * 100_000 + "\n"),
        cli_case(c, "a FIFO", lambda w: ["run", _fifo(w)]),
        cli_case(c, "/dev/zero", lambda w: ["run", "/dev/zero"]),
    ]


def _fifo(w: Path) -> str:
    os.mkfifo(w / "s.toml")
    return str(w / "s.toml")
