"""Sweep safety: pool workers (and multiprocessing's resource tracker) exit within 5 s of
the main process's death; a stream header records every result-changing setting and a
refusal names the first that differs."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from hero_sim.errors import CSHeroError
from hero_sim.sweep import first_difference, read_stream, sweep_identity_of
from hero_sim.sweep.stream import header_line

HELPER = """
import os, time
from dataclasses import dataclass

@dataclass(frozen=True)
class Spec:
    key: str
    folder: str

def nap(spec):
    open(os.path.join(spec.folder, f"{os.getpid()}.pid"), "w").close()
    time.sleep(120)
    return {}
"""

MAIN = """
import sys
sys.path.insert(0, sys.argv[1])
from helper import Spec, nap
from hero_sim.sweep import ProcessExecutor, run_sweep
specs = [Spec(f"r{i}", sys.argv[1]) for i in range(4)]
run_sweep(specs, nap, ProcessExecutor(2), None, progress=False)
"""


def _children(pid: int) -> list[int]:
    out = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            if int(fields[1]) == pid:
                out.append(int(entry.name))
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"  # a zombie has exited; only its exit status is left


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc").is_dir(), reason="reads /proc")
def test_workers_exit_within_5_s_of_the_main_process_being_killed(tmp_path):
    (tmp_path / "helper.py").write_text(HELPER)
    main = subprocess.Popen([sys.executable, "-c", MAIN, str(tmp_path)])
    children: list[int] = []
    try:
        deadline = time.monotonic() + 120
        while len(list(tmp_path.glob("*.pid"))) < 2:
            assert main.poll() is None, "the sweep ended early"
            assert time.monotonic() < deadline, "the workers never started"
            time.sleep(0.2)
        children = _children(main.pid)
        workers = [int(p.stem) for p in tmp_path.glob("*.pid")]
        assert set(workers) <= set(children) and len(children) >= 2
        os.kill(main.pid, signal.SIGKILL)
        main.wait()
        killed = time.monotonic()
        while any(_alive(p) for p in children) and time.monotonic() - killed < 5.0:
            time.sleep(0.1)
        left = [p for p in children if _alive(p)]
        assert not left, f"still alive 5 s after the main process died: {left}"
    finally:
        if main.poll() is None:
            main.kill()
        for p in children:  # only the processes this test started
            if _alive(p):
                os.kill(p, signal.SIGKILL)


def test_identity_digest_changes_with_any_setting_and_names_it():
    base = {"scenario": {"concept": "A and B", "runs": 5}, "seed": 0, "library": None}
    a = sweep_identity_of(base)
    assert a == sweep_identity_of(json.loads(json.dumps(base)))
    for key, value in (("seed", 1), ("library", "abc"), ("scenario", {"concept": "A", "runs": 5})):
        b = sweep_identity_of({**base, key: value})
        assert b["digest"] != a["digest"]
    words = first_difference(a["settings"], sweep_identity_of({**base, "seed": 3})["settings"])
    assert words.startswith("the seed") and "0" in words and "3" in words
    changed = {**base, "scenario": {"concept": "A and B", "runs": 6}}
    words = first_difference(a["settings"], sweep_identity_of(changed)["settings"])
    assert words == "the scenario key 'runs' was 5 and is now 6"


def test_resume_refusal_names_the_key(tmp_path):
    path = tmp_path / "s.jsonl"
    old = sweep_identity_of({"scenario": {"orders": 8}, "seed": 0})
    path.write_text(header_line(old) + "\n")
    read_stream(path, old)  # the same settings resume
    new = sweep_identity_of({"scenario": {"orders": 4}, "seed": 0})
    with pytest.raises(CSHeroError, match="the scenario key 'orders' was 8 and is now 4"):
        read_stream(path, new)


def test_watchdog_is_installed_in_pool_workers():
    """The pool's initializer gets this process's pid (what the watchdog compares)."""
    import inspect

    from hero_sim.sweep import executors

    source = textwrap.dedent(inspect.getsource(executors.ProcessExecutor.run))
    assert "os.getpid()" in source and executors.WATCHDOG_SECONDS <= 1.0


def test_a_second_sweep_on_one_stream_is_refused_and_the_file_kept(tmp_path):
    from dataclasses import dataclass

    from hero_sim.sweep import SerialExecutor, run_sweep
    from hero_sim.sweep.stream import StreamWriter

    @dataclass(frozen=True)
    class Spec:
        key: str

    path = tmp_path / "s.jsonl"
    first = StreamWriter(path, {"who": "first"}, None)
    first.append("a", 1.0, {"x": 1})
    try:
        with pytest.raises(CSHeroError, match="being written by another sweep"):
            run_sweep([Spec("b")], lambda s: {}, SerialExecutor(), path, progress=False)
    finally:
        first.close()
    _, done, _ = read_stream(path, {"who": "first"})
    assert list(done) == ["a"]  # untouched by the refused sweep
    out = run_sweep([Spec("b")], lambda s: {"y": 2}, SerialExecutor(), path, progress=False)
    assert out == [{"y": 2}]  # the lock went with the first writer
