"""The README's Python quickstart runs as written, and the typed result's document is the
one the command line writes for the same scenario and seed."""

from __future__ import annotations

import contextlib
import io
import json
import re
from pathlib import Path

import hero_sim
from hero_sim.cli import main

README = Path(__file__).resolve().parents[1] / "README.md"


def quickstart_code() -> str:
    text = README.read_text()
    section = text.split("## Python quickstart", 1)[1]
    match = re.search(r"```python\n(.*?)```", section, flags=re.S)
    assert match, "the README's Python quickstart has no ```python block"
    return match.group(1)


def test_readme_python_quickstart_runs_and_is_short(capsys):
    code = quickstart_code()
    assert len(code.strip().splitlines()) <= 10
    namespace: dict = {}
    exec(compile(code, str(README), "exec"), namespace)
    printed = capsys.readouterr().out
    assert "CS-ID3" in printed
    assert namespace["result"].learners["cs-id3"].total_errors == 5  # section 2.1.1's trace


def test_api_document_equals_the_cli_document():
    result = hero_sim.run_scenario(hero_sim.load_scenario("simple_example"))
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        assert main(["run", "simple_example", "--no-rrd", "--json", "-"]) == 0
    assert json.loads(out.getvalue()) == json.loads(hero_sim.results.to_json_text(result.to_json()))
    assert isinstance(result.learners["ibl"], hero_sim.LearnerSummary)
    assert result.kind == "simple" and result.seed == 0 and result.cells == []


def test_an_override_of_seed_and_learners_reaches_the_run():
    result = hero_sim.run_scenario(
        hero_sim.load_scenario("simple_example"), hero_sim.RunOptions(learners=("id3",), seed=3)
    )
    assert list(result.learners) == ["id3"] and result.document["seed"] == 3
