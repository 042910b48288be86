"""Same seed, same result whatever ran before in the process.

With one worker a sweep runs everything in the parent process, after whatever it did
before; with more, the runs go to freshly spawned processes. Every in-process cache (the
camera's background ranges, the scenery's ray casters, the objects' cached geometry, the
grasp preparation) must therefore give what a fresh process computes: the same scenario
gives the same result document in a fresh process and in one that has already run other
work (other scenarios, another seed, other objects).
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from hero_sim.cli import main

pytestmark = pytest.mark.physics  # MuJoCo simulations

# The world varies as in the expanded experiment: random yaws and offsets, execution noise,
# sonar noise; a test phase after training.
VARIED = """
kind = "robot"
description = "two objects, the world varies; one test object"
seed = 7
learners = ["cs-id3"]
training = ["tumbler-32oz-lying", "open-box-lying-down"]
start_distances = [35]
start_orientations = [250]
noise = true
placement_yaw = "random"
execution_noise = true
grasp_costs = "table5"
window = 1
max_objects = 2
test = ["soda-bottle-lying"]
"""

# Other work for the process to do first: other objects, nominal placements, no noise.
OTHER = """
kind = "robot"
description = "other objects, nothing varies"
seed = 1
learners = ["cs-id3"]
training = ["soda-can-upright"]
start_distances = [35]
start_orientations = [0]
noise = false
grasp_costs = "table5"
window = 1
max_objects = 1
"""

ARGS = ["--no-rrd", "--quiet", "--workers", "1"]


def _stable(path: Path) -> dict:
    """The result document without its wall-clock figures."""
    doc = json.loads(path.read_text())
    doc.pop("wall_seconds", None)
    return doc


def test_a_run_gives_the_same_document_in_a_fresh_process_and_after_other_work(tmp_path):
    varied, other = tmp_path / "varied.toml", tmp_path / "other.toml"
    varied.write_text(VARIED)
    other.write_text(OTHER)
    fresh, after, reseeded = (tmp_path / f"{n}.json" for n in ("fresh", "after", "reseeded"))
    code = "import sys; from hero_sim.cli import main; sys.exit(main(sys.argv[1:]))"
    subprocess.run(
        [sys.executable, "-c", code, "run", str(varied), "--json", str(fresh), *ARGS],
        check=True,
        capture_output=True,
    )
    # This process first runs other work: other objects, then the scenario at another seed.
    assert main(["run", str(other), "--json", str(tmp_path / "o.json"), *ARGS]) == 0
    assert main(["run", str(varied), "--seed", "8", "--json", str(reseeded), *ARGS]) == 0
    assert main(["run", str(varied), "--json", str(after), *ARGS]) == 0
    assert _stable(after) == _stable(fresh)
    # The comparison can fail: another seed draws other placements, so other learner blocks.
    assert _stable(reseeded)["learners"] != _stable(after)["learners"]
