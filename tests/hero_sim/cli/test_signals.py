"""Ctrl-C or SIGTERM, sent to ``cshero`` alone or to its whole process group, ends `run`,
`grasp-matrix` and `sense` within 5 s with exit status 130, one line on stderr, and no
worker process left."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

MAIN = "import sys; from hero_sim.cli import main; sys.exit(main(sys.argv[1:]))"
STARTED_SECONDS = 240  # how long the command may take to reach its work on a busy machine


def live_members(group: int) -> list[str]:
    """The processes of a process group that are alive (a zombie has exited already)."""
    out = []
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[2] == str(group) and fields[0] != "Z":
            out.append(pid)
    return out


def started(pid: int, marker: str) -> bool:
    """Whether the process has loaded ``marker`` (a shared library of its work)."""
    try:
        return marker in Path(f"/proc/{pid}/maps").read_text()
    except OSError:
        return False


def default_sigint() -> None:
    """In the child before it runs: Ctrl-C's default disposition. A shell without job
    control starts background commands with SIGINT ignored, which their children inherit
    (Python then installs no KeyboardInterrupt handler); the tests are about what cshero
    does when the signal arrives, whoever started pytest."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def interrupt(
    argv: list[str], sig: int, group: bool, marker: str, cwd: Path, settle: float = 1.0
) -> tuple:
    """Run cshero, send ``sig`` ``settle`` s after it loads ``marker``, and report."""
    proc = subprocess.Popen(
        [sys.executable, "-c", MAIN, *argv],
        cwd=cwd,
        start_new_session=True,
        preexec_fn=default_sigint,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + STARTED_SECONDS
        while not started(proc.pid, marker) and proc.poll() is None:
            assert time.monotonic() < deadline, "the command never reached its work"
            time.sleep(0.02)
        time.sleep(settle)  # into the work
        assert proc.poll() is None, proc.stderr.read()
        sent = time.monotonic()
        (os.killpg if group else os.kill)(proc.pid, sig)
        code = proc.wait(timeout=30)
        seconds = time.monotonic() - sent
        gone = time.monotonic() + 5
        while live_members(proc.pid) and time.monotonic() < gone:
            time.sleep(0.1)
        return code, seconds, live_members(proc.pid), proc.stderr.read()
    finally:
        if proc.poll() is None or live_members(proc.pid):
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def check(result, worded: str) -> None:
    code, seconds, left, err = result
    lines = [ln for ln in err.splitlines() if ln.strip() and not ln.startswith(("sweep ", "["))]
    assert code == 130 and seconds <= 5, (code, seconds, err)
    assert not left, f"processes left: {left}"
    assert "Traceback" not in err and lines[-1].startswith("cshero: interrupted"), err
    assert worded in lines[-1], lines[-1]


WAYS = [
    pytest.param(signal.SIGINT, False, id="SIGINT-parent"),
    pytest.param(signal.SIGINT, True, id="SIGINT-group"),
    pytest.param(signal.SIGTERM, False, id="SIGTERM-parent"),
    pytest.param(signal.SIGTERM, True, id="SIGTERM-group"),
]


@pytest.mark.slow
@pytest.mark.parametrize("sig, group", WAYS)
def test_a_sweep_in_a_process_pool_stops_and_keeps_its_stream(tmp_path, sig, group):
    argv = ["run", "synthetic", "--no-rrd", "--workers", "2", "--json", "g.json"]
    check(interrupt(argv, sig, group, "_multiprocessing", tmp_path), "--resume")
    assert (tmp_path / "g.jsonl").read_text().startswith('{"format": "cshero-sweep/')


@pytest.mark.physics
@pytest.mark.parametrize("sig, group", WAYS[1::2])
def test_the_grasp_matrix_stops_its_pool(tmp_path, sig, group):
    argv = ["grasp-matrix", "--objects", "all", "--workers", "2", "--json", "m.json"]
    result = interrupt(argv, sig, group, "mujoco", tmp_path)
    check(result, "interrupted")
    assert "finished runs" not in result[3] and not (tmp_path / "m.json").exists()


@pytest.mark.physics
@pytest.mark.parametrize("sig, group", WAYS[:2])
def test_sensing_stops(tmp_path, sig, group):
    # Sensing one object takes about 1.4 s after MuJoCo loads on an idle machine. The
    # signal goes 0.6 s after: past the imports (a library that imports its optional parts
    # under `except BaseException` would swallow it), before the sensing ends.
    argv = ["sense", "tumbler-16oz-upright"]
    result = interrupt(argv, sig, group, "mujoco", tmp_path, settle=0.6)
    check(result, "interrupted")
