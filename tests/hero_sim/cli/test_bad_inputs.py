"""The catalogue of bad inputs (tests/bad_inputs/): every scenario file,
library, flag, output path, resumed sweep and concurrent run in it is one clean error
before any work; the controls still run. Plus atomic writes and the output lock across
processes."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
import time

import pytest

from cslearn.errors import LibraryFileError
from cslearn.features import Feature, Kind
from cslearn.library import Example, Library
from hero_sim.cli import main
from hero_sim.errors import OutputError
from hero_sim.results import write_atomic
from tests import bad_inputs

CASES = bad_inputs.all_cases()


def test_the_catalogue_covers_every_category_of_the_issue():
    categories = {c.category for c in CASES}
    assert {"library", "flag", "output", "resume", "plot"} <= categories
    assert {c for c in categories if c.startswith("scenario:")} >= {
        "scenario:simple",
        "scenario:synthetic",
        "scenario:robot",
        "scenario:common",
        "scenario:file",
    }
    assert sum(c.expect == "error" for c in CASES) >= 450


@pytest.mark.parametrize("case", CASES, ids=[f"{c.category}:{c.name}" for c in CASES])
def test_bad_input_is_one_clean_error_before_any_work(case):
    outcome = bad_inputs.run_case(case)
    expected = "clean" if case.expect == "error" else "ok"
    assert outcome.status == expected, f"{outcome.status}: {outcome.message}"


def test_tool_prints_the_counts(capsys):
    assert bad_inputs.main(["--only", "flag"]) == 0
    out = capsys.readouterr().out
    assert "0 tracebacks, 0 silent accepts" in out


# ---------------------------------------------------------------------- atomic writes
def _disk_full(*args, **kwargs):
    raise OSError(errno.ENOSPC, "No space left on device")


def test_a_full_disk_leaves_the_old_document_whole(tmp_path, monkeypatch):
    target = tmp_path / "doc.json"
    write_atomic(target, '{"old": true}\n')
    monkeypatch.setattr(os, "fsync", _disk_full)
    with pytest.raises(OutputError, match="No space left"):
        write_atomic(target, '{"new": true}\n')
    assert json.loads(target.read_text()) == {"old": True}
    assert [p.name for p in tmp_path.iterdir()] == ["doc.json"]  # no temporary file left


def test_library_save_is_atomic(tmp_path, monkeypatch):
    features = [Feature("A", Kind.NUMERIC, 1.0, error=0.1, high=10.0)]
    path = tmp_path / "lib.json"
    Library(features, [Example({"A": 1.0}, "x")]).save(path)
    before = path.read_text()
    monkeypatch.setattr(os, "fsync", _disk_full)
    with pytest.raises(LibraryFileError, match="No space left"):
        Library(features, [Example({"A": 2.0}, "y")]).save(path)
    assert path.read_text() == before and len(list(tmp_path.iterdir())) == 1


def test_library_load_checks_values_and_classes_naming_file_and_example(tmp_path):
    features = [Feature("A", Kind.NUMERIC, 1.0), Feature("B", Kind.BOOLEAN, 1.0)]
    path = tmp_path / "lib.json"
    Library(features, [Example({"A": 1.0, "B": True}, "x", "can")]).save(path)
    assert len(Library.load(path, features, classes={"x"})) == 1
    with pytest.raises(LibraryFileError, match=r"lib.json: example 0 \(can\): unknown class 'x'"):
        Library.load(path, features, classes={"y"})
    doc = json.loads(path.read_text())
    for value in (None, "tall", float("nan"), True):
        doc["examples"][0]["values"]["A"] = value
        path.write_text(json.dumps(doc))
        with pytest.raises(LibraryFileError, match=r"lib.json: example 0 \(can\): feature 'A'"):
            Library.load(path, features)


# ---------------------------------------------------------------------- the output lock
HOLDER = """
import sys, time
from hero_sim.cli.outputs import lock_outputs
with lock_outputs([sys.argv[1]]):
    print("locked", flush=True)
    time.sleep(60)
"""


def test_a_second_run_on_the_same_outputs_exits_2_naming_the_other_pid(tmp_path, capsys):
    target = tmp_path / "busy.json"
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLDER, str(target)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert holder.stdout.readline().strip() == "locked"
        code = main(["run", "simple_example", "--no-rrd", "--json", str(target)])
        err = capsys.readouterr().err
        assert code == 2 and f"pid {holder.pid}" in err and not target.exists()
    finally:
        holder.kill()
        holder.wait()
    time.sleep(0.1)
    assert main(["run", "simple_example", "--no-rrd", "--json", str(target)]) == 0  # released
    assert json.loads(target.read_text())["scenario"] == "simple_example"


def test_workers_beyond_the_runs_are_capped_with_a_note(tmp_path, capsys):
    path = tmp_path / "grid.toml"
    path.write_text(
        'kind = "synthetic"\nconcept = "A and B"\nirrelevant = [0]\ncost_conditions = [1]\n'
        "runs = 1\nwindow = 5\nmax_objects = 30\n"
    )
    assert main(["run", str(path), "--workers", "64", "--no-rrd", "--json", "-"]) == 0
    assert "note: --workers 64 capped at 1 (1 run)" in capsys.readouterr().err
