"""Sweeps: executors agree, results stream to JSON lines, a killed sweep resumes."""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import subprocess
import sys
import time
import uuid
from dataclasses import dataclass, replace
from pathlib import Path

import pytest

from hero_sim.errors import CSHeroError, OutputError, ScenarioError
from hero_sim.sweep import (
    ProcessExecutor,
    RayExecutor,
    SerialExecutor,
    SweepRunError,
    jsonl_path_for,
    make_executor,
    read_stream,
    recording_paths,
    report_objects,
    run_sweep,
)
from hero_sim.sweep.progress import Progress
from hero_sim.sweep.specs import RunSpec, run_key

HERE = Path(__file__).resolve().parent  # this module, importable by spawned workers


# ---------------------------------------------------------------------- test runs
@dataclass(frozen=True)
class SlowSpec:
    """A run that sleeps ``delay`` s and leaves a marker file per call in ``calls``.

    ``after`` names a file the run waits for (up to a minute) before its delay, and
    ``finished`` one it creates when it is done: an order between runs that holds on a
    busy machine, where a bare delay races the pool's start-up.
    """

    key: str
    scenario: str
    seed: int
    delay: float = 0.0
    calls: str | None = None
    fail: str = ""
    n_objects: int | None = None
    after: str | None = None
    finished: str | None = None


def fake_run(spec) -> dict:
    """A cheap deterministic 'run': the result depends on key and seed only."""
    if spec.calls:
        Path(spec.calls, f"{spec.key}--{uuid.uuid4().hex}").touch()
    if spec.fail == "user":
        raise ScenarioError("x.toml", "seed", "must be an integer")
    if spec.fail == "bug":
        raise ZeroDivisionError("division by zero in the runner")
    if spec.fail == "crash":
        os._exit(3)  # a worker that dies (segfault, out of memory)
    deadline = time.monotonic() + 60.0
    while spec.after and not Path(spec.after).exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(spec.delay)
    if spec.finished:
        Path(spec.finished).touch()
    n = int(spec.key.split("-")[1])
    value = (n * 7919 + spec.seed * 104729) % 1000
    for _ in range(spec.n_objects or 0):
        report_objects(1)
    # A tuple and a float: the stored result is the JSON round trip, equal everywhere.
    return {"key": spec.key, "value": value, "pair": (n, spec.seed), "ratio": value / 7}


def specs(n, seed=0, **kw):
    return [SlowSpec(key=f"run-{i}", scenario="unit", seed=seed, **kw) for i in range(n)]


def calls_of(folder: Path) -> dict[str, int]:
    counts: dict[str, int] = {}
    for f in folder.iterdir():
        key = f.name.split("--")[0]
        counts[key] = counts.get(key, 0) + 1
    return counts


def result_lines(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines()[1:] if line.strip()]


@pytest.fixture(scope="module")
def serial_results():
    return run_sweep(specs(4), fake_run, SerialExecutor(), progress=False)


@pytest.fixture(scope="module")
def process_results(tmp_path_factory):
    # The first run waits for the last to finish, so completion order differs from spec
    # order however slowly the pool starts.
    folder = tmp_path_factory.mktemp("pool")
    path, last_done = folder / "pool.jsonl", str(folder / "run-3.done")
    runs = specs(4)
    runs[0] = replace(runs[0], after=last_done, delay=0.5)
    runs[3] = replace(runs[3], finished=last_done)
    results = run_sweep(runs, fake_run, ProcessExecutor(2), path, progress=False)
    return results, path


# ---------------------------------------------------------------------- executors
@pytest.mark.slow
def test_process_pool_equals_serial_in_spec_order(serial_results, process_results):
    results, path = process_results
    assert results == serial_results
    assert [r["key"] for r in results] == [f"run-{i}" for i in range(4)]
    stored = [row["key"] for row in result_lines(path)]
    assert sorted(stored) == [f"run-{i}" for i in range(4)]
    assert stored != sorted(stored), "the slow first run should have finished last"
    assert serial_results[0]["pair"] == [0, 0]  # JSON round trip, also when serial


@pytest.mark.slow
def test_ray_sweep_equals_process_pool(tmp_path, process_results):
    pytest.importorskip("ray", reason='Ray is not installed: pip install -e ".[cluster]"')
    results = run_sweep(
        specs(4),
        fake_run,
        RayExecutor("local", workers=2),
        tmp_path / "ray.jsonl",
        progress=False,
    )
    assert results == process_results[0]
    assert len(result_lines(tmp_path / "ray.jsonl")) == 4


def test_executor_choices_and_missing_ray(monkeypatch):
    assert isinstance(make_executor("process", workers=1), SerialExecutor)
    assert isinstance(make_executor("process", workers=3), ProcessExecutor)
    assert make_executor("process").workers == os.cpu_count()
    with pytest.raises(CSHeroError, match="valid choices: process, ray, serial"):
        make_executor("dask")
    with pytest.raises(CSHeroError, match="at least 1"):
        ProcessExecutor(0)
    monkeypatch.setitem(sys.modules, "ray", None)  # makes `import ray` fail
    with pytest.raises(CSHeroError, match=r'pip install -e "\.\[cluster\]"'):
        make_executor("ray", address="auto")


def test_failed_runs_raise_with_the_run_key(tmp_path):
    runs = specs(3)
    with pytest.raises(CSHeroError, match="run run-1: .*must be an integer"):
        run_sweep(
            [runs[0], replace(runs[1], fail="user"), runs[2]],
            fake_run,
            SerialExecutor(),
            tmp_path / "a.jsonl",
            progress=False,
        )
    # The run before the failure was stored and survives for --resume.
    assert [r["key"] for r in result_lines(tmp_path / "a.jsonl")] == ["run-0"]
    with pytest.raises(SweepRunError, match="(?s)ZeroDivisionError.*worker traceback"):
        run_sweep([replace(runs[0], fail="bug")], fake_run, SerialExecutor(), progress=False)


@pytest.mark.slow
def test_a_dying_worker_stops_the_sweep_with_a_resume_hint(tmp_path):
    runs = [replace(s, delay=0.2) for s in specs(3)]
    runs[1] = replace(runs[1], fail="crash")
    with pytest.raises(SweepRunError, match="worker process died.*--resume"):
        run_sweep(runs, fake_run, ProcessExecutor(2), tmp_path / "c.jsonl", progress=False)


# ---------------------------------------------------------------------- resume
SWEEP_SCRIPT = """
import sys
from test_sweep import SlowSpec, fake_run
from hero_sim.sweep import ProcessExecutor, run_sweep
if __name__ == "__main__":  # spawned workers import this file too
    runs = [SlowSpec(key=f"run-{i}", scenario="unit", seed=0, delay=0.4, calls=sys.argv[2])
            for i in range(8)]
    run_sweep(runs, fake_run, ProcessExecutor(2), sys.argv[1], progress=False)
"""


@pytest.mark.slow
def test_killed_sweep_resumes_without_redoing_finished_runs(tmp_path, serial_results):
    jsonl, calls = tmp_path / "sweep.jsonl", tmp_path / "calls"
    calls.mkdir()
    script = tmp_path / "sweep_script.py"
    script.write_text(SWEEP_SCRIPT)
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(HERE), str(HERE.parents[2])]))
    # Own session: the kill takes the pool's workers too, like a closed terminal.
    proc = subprocess.Popen(
        [sys.executable, str(script), str(jsonl), str(calls)],
        env=env,
        start_new_session=True,
        stderr=subprocess.PIPE,
    )
    deadline = time.monotonic() + 30
    while time.monotonic() < deadline and proc.poll() is None:
        if jsonl.exists() and len(result_lines_safe(jsonl)) >= 2:
            break
        time.sleep(0.02)
    assert proc.poll() is None, proc.stderr.read().decode()
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()

    finished = {row["key"] for row in result_lines_safe(jsonl)}
    assert 2 <= len(finished) < 8, "the kill should land mid-sweep"
    before = calls_of(calls)
    assert all(before[k] == 1 for k in finished)

    runs = specs(8, calls=str(calls), delay=0.0)
    resumed = run_sweep(runs, fake_run, SerialExecutor(), jsonl, resume=True, progress=False)
    after = calls_of(calls)
    assert all(after[k] == 1 for k in finished), "a finished run was redone"
    assert set(after) == {s.key for s in runs}
    uninterrupted = run_sweep(specs(8), fake_run, SerialExecutor(), progress=False)
    assert resumed == uninterrupted
    assert resumed[:4] == serial_results
    assert sorted(r["key"] for r in result_lines(jsonl)) == sorted(s.key for s in runs)


def result_lines_safe(path: Path) -> list[dict]:
    """Result lines of a file that may end in a line being written."""
    rows = []
    for line in path.read_text().splitlines()[1:]:
        with contextlib.suppress(ValueError):  # the line being written
            rows.append(json.loads(line))
    return rows


def test_truncated_last_line_is_redone_and_cleaned(tmp_path, serial_results):
    path = tmp_path / "s.jsonl"
    run_sweep(specs(4), fake_run, SerialExecutor(), path, progress=False)
    text = path.read_text()
    cut = text.rstrip("\n").rfind("\n") + 1
    path.write_text(text[: cut + 25])  # half of the last run's line, no newline
    calls = tmp_path / "calls"
    calls.mkdir()
    results = run_sweep(
        specs(4, calls=str(calls)), fake_run, SerialExecutor(), path, resume=True, progress=False
    )
    assert calls_of(calls) == {"run-3": 1}
    assert results == serial_results
    lines = path.read_text().splitlines()
    assert [json.loads(x)["key"] for x in lines[1:]] == ["run-0", "run-1", "run-2", "run-3"]


def test_complete_last_line_without_newline_is_kept(tmp_path, serial_results):
    path = tmp_path / "s.jsonl"
    run_sweep(specs(2), fake_run, SerialExecutor(), path, progress=False)
    path.write_text(path.read_text().rstrip("\n"))  # killed between the JSON and "\n"
    calls = tmp_path / "calls"
    calls.mkdir()
    results = run_sweep(
        specs(4, calls=str(calls)), fake_run, SerialExecutor(), path, resume=True, progress=False
    )
    assert calls_of(calls) == {"run-2": 1, "run-3": 1}
    assert results == serial_results
    assert len(result_lines(path)) == 4


def test_a_header_cut_short_is_refused_and_left_alone(tmp_path):
    path = tmp_path / "s.jsonl"
    path.write_text('{"format": "cshero-sw')
    with pytest.raises(CSHeroError, match="line 1 is not the sweep header"):
        run_sweep(specs(4), fake_run, SerialExecutor(), path, resume=True, progress=False)
    assert path.read_text() == '{"format": "cshero-sw'


def test_another_sweeps_file_is_refused_and_left_alone(tmp_path):
    path = tmp_path / "s.jsonl"
    run_sweep(specs(2, seed=0), fake_run, SerialExecutor(), path, progress=False)
    before = path.read_bytes()
    with pytest.raises(CSHeroError, match="belongs to another sweep.*seed: file 0 vs now 1"):
        run_sweep(specs(2, seed=1), fake_run, SerialExecutor(), path, resume=True, progress=False)
    assert path.read_bytes() == before
    other = tmp_path / "other.jsonl"
    other.write_text('{"key": "run-0", "result": {}}\n')
    with pytest.raises(CSHeroError, match="not a cshero sweep file"):
        run_sweep(specs(1), fake_run, SerialExecutor(), other, resume=True, progress=False)


def test_corrupt_middle_line_is_refused(tmp_path):
    path = tmp_path / "s.jsonl"
    run_sweep(specs(3), fake_run, SerialExecutor(), path, progress=False)
    lines = path.read_text().splitlines()
    lines[1] = lines[1][:10]
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(CSHeroError, match="line 2 is not valid JSON"):
        run_sweep(specs(3), fake_run, SerialExecutor(), path, resume=True, progress=False)


def test_without_resume_the_file_starts_over(tmp_path):
    path = tmp_path / "s.jsonl"
    run_sweep(specs(3), fake_run, SerialExecutor(), path, progress=False)
    run_sweep(specs(1, seed=5), fake_run, SerialExecutor(), path, progress=False)
    assert [r["key"] for r in result_lines(path)] == ["run-0"]
    assert read_stream(path)[0] == {"scenario": "unit", "seed": 5}


# ---------------------------------------------------------------------- progress
def test_progress_counts_runs_and_reported_objects():
    out = io.StringIO()
    run_sweep(specs(3, n_objects=4), fake_run, SerialExecutor(), progress_stream=out)
    last = out.getvalue().strip().splitlines()[-1]
    assert "runs 3/3" in last and "objects 12/12" in last and "0:00 left" in last
    quiet = io.StringIO()
    run_sweep(specs(2), fake_run, SerialExecutor(), progress=False, progress_stream=quiet)
    assert quiet.getvalue() == ""


def test_progress_ignores_reports_after_a_run_finished():
    bar = Progress(2, objects_total=6, stream=io.StringIO())
    bar.objects("a", 2)
    bar.run_done("a", objects=3)
    bar.objects("a", 3)  # arrived late from the worker
    assert bar.objects_done == 3
    assert "estimating" not in bar.line() and "objects 3/6" in bar.line()


# ---------------------------------------------------------------------- recording policy
def test_recording_paths_policy():
    keys = [f"cs-id3/{i}" for i in range(5)]
    assert recording_paths(keys, "quickstart", 0) == [Path("runs/quickstart-0.rrd")] + [None] * 4
    three = recording_paths(keys, "scenarios/table8.toml", 2, record_first=3)
    assert three[:3] == [Path(f"runs/table8-2-cs-id3-{i}.rrd") for i in range(3)]
    assert three[3:] == [None, None]
    assert recording_paths(keys, "q", 0, record=False) == [None] * 5
    assert recording_paths(keys, "q", 0, record_first=0) == [None] * 5
    assert all(recording_paths(keys, "q", 0, record_first=-1))
    assert recording_paths(keys[:1], "q", 0, rrd="out/x.rrd", record_first=5) == [Path("out/x.rrd")]
    assert recording_paths(keys[:2], "q", 0, rrd="out/x.rrd", record_first=None) == [
        Path("out/x-cs-id3-0.rrd"),
        Path("out/x-cs-id3-1.rrd"),
    ]
    assert jsonl_path_for("runs/q-0.json") == Path("runs/q-0.jsonl")


def test_run_spec_pickles_and_keys_must_be_unique():
    import pickle

    spec = RunSpec(key=run_key("cs-id3", 2), scenario="q", seed=0, options={"a": 1})
    assert pickle.loads(pickle.dumps(spec)) == spec and spec.key == "cs-id3/2"
    with pytest.raises(ValueError, match="unique"):
        run_sweep(specs(2) + specs(1), fake_run, SerialExecutor(), progress=False)


def test_a_full_disk_stops_the_sweep_and_resume_completes_it(tmp_path, serial_results, monkeypatch):
    """ENOSPC while appending the third run: one OutputError, the two stored runs (and
    the header) stay whole, and --resume later runs only what is missing."""
    path = tmp_path / "s.jsonl"
    real_fsync, calls = os.fsync, []

    def fsync(fd):
        calls.append(fd)
        if len(calls) == 4:  # the header, two runs, then the disk is full
            raise OSError(28, "No space left on device")
        real_fsync(fd)

    monkeypatch.setattr(os, "fsync", fsync)
    with pytest.raises(OutputError, match="No space left on device.*--resume"):
        run_sweep(specs(4), fake_run, SerialExecutor(), path, progress=False)
    monkeypatch.setattr(os, "fsync", real_fsync)
    _, stored, _ = read_stream(path, {"scenario": "unit", "seed": 0})
    assert sorted(stored) == ["run-0", "run-1"] or sorted(stored) == ["run-0", "run-1", "run-2"]
    done = tmp_path / "calls"
    done.mkdir()
    results = run_sweep(
        specs(4, calls=str(done)), fake_run, SerialExecutor(), path, resume=True, progress=False
    )
    assert results == serial_results
    assert set(calls_of(done)) == {f"run-{i}" for i in range(4)} - set(stored)
