"""A sweep whose stream is on a disk that fills up, for real: a 256 KiB tmpfs with one
free page. The run stops with one error line and exit 2, the stream keeps what it holds,
and once there is room `--resume` completes the sweep. Needs root (to mount a tmpfs);
skipped elsewhere -- the simulated ENOSPC of test_sweep.py covers the same path."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow  # a synthetic grid in a process pool, twice

GRID = """kind = "synthetic"
concept = "(A and B) or (C and D)"
irrelevant = [0, 2]
cost_conditions = [1, 2, 3, 4]
runs = 1
window = 20
max_objects = 200
learners = ["cs-id3", "id3"]
"""
MAIN = "import sys; from hero_sim.cli import main; sys.exit(main(sys.argv[1:]))"


@pytest.fixture
def small_disk(tmp_path):
    disk = tmp_path / "disk"
    disk.mkdir()
    if os.geteuid() != 0:
        pytest.skip("mounting a tmpfs needs root")
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=256k", "tmpfs", str(disk)], capture_output=True
    )
    if mounted.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {mounted.stderr.decode().strip()}")
    try:
        yield disk
    finally:
        subprocess.run(["umount", str(disk)], check=False)


def fill_but_one_page(disk: Path) -> Path:
    filler = disk / "filler"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT)
    try:
        while os.write(fd, b"\0" * 4096):
            pass
    except OSError:  # the disk is full
        pass
    finally:
        os.close(fd)
    os.truncate(filler, filler.stat().st_size - 4096)
    return filler


def cshero(*argv: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-c", MAIN, *argv], cwd=cwd, capture_output=True, text=True
    )


def test_a_full_disk_is_one_error_and_resume_completes_the_sweep(small_disk, tmp_path):
    scenario = tmp_path / "grid.toml"
    scenario.write_text(GRID)
    filler = fill_but_one_page(small_disk)
    doc = small_disk / "g.json"
    flags = ["--no-rrd", "--workers", "2", "--quiet", "--json", str(doc)]
    full = cshero("run", str(scenario), *flags, cwd=tmp_path)
    lines = [ln for ln in full.stderr.splitlines() if ln.strip()]
    assert full.returncode == 2 and len(lines) == 1, full.stderr
    assert "No space left on device" in lines[0] and "--resume" in lines[0]
    stream = small_disk / "g.jsonl"
    kept = stream.read_text().splitlines()
    assert kept and json.loads(kept[0])["format"] == "cshero-sweep/2"
    assert not doc.exists()
    filler.unlink()
    resumed = cshero("run", str(scenario), *flags, "--resume", cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert len(json.loads(doc.read_text())["cells"]) == 8
    assert len(stream.read_text().splitlines()) == 1 + 8
