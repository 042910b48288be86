"""Same commit, same numbers: hero_sim's start-up pins (hero_sim/startup.py) apply in a
fresh process, and a short sensing + grasp run there gives a stored hash, bit for bit.

The hash covers the sighting, every raw sonar ray distance, the feature values, the
grasp's outcome and the final physics state (floats by their bytes). It holds on x86-64
Linux with AVX2 and FMA (where the pins choose the same kernels on every CPU); the run
itself is in ``probe_hash``, and tools/check_reproducibility.py shows which settings
would change it.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from hero_sim import startup

ROOT = Path(__file__).resolve().parents[2]
PIN_NAMES = ("OPENBLAS_CORETYPE", "OPENBLAS_NUM_THREADS", "NPY_DISABLE_CPU_FEATURES")
#: probe_hash() on x86-64-v3 Linux. A change meant to alter physics or sensing results
#: updates it (with the regression documents, tests/data/regression/README.md).
EXPECTED = "e82465ceb971ee4f"
V3 = startup.settings().get("OPENBLAS_CORETYPE") == startup.BLAS_CORE


def probe_hash() -> str:
    """Sense a soda can at an untuned yaw (vision with pixel noise, one sweep with sonar
    noise) and grasp it once in physics; the sha256 of everything it produced."""
    from hero_sim.grasping import controllers
    from hero_sim.senses import procedures, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    h = hashlib.sha256()
    world = World(get_object("soda-can-upright"))
    world.place_object(0.01, -0.02, 23.0)
    s = vision.observe(world, rng=np.random.default_rng([3, 1]), keep_images=False)
    h.update(np.array([*s.center, s.axis_deg, *s.extent_m]).tobytes() + s.support_m.tobytes())
    r = procedures.run_procedure(
        world, "V-Sweep-5", 12, 90, sighting=s, rng=np.random.default_rng(3)
    )
    for p in r.pings:
        h.update(p.origin.tobytes() + p.distances.tobytes())
    h.update(json.dumps(r.values, sort_keys=True).encode())
    world.place_object(0.01, -0.02, 23.0)
    out = controllers.run_grasp(world, "Front-Wrap", 0, s)
    h.update(repr((out.success, out.cause, out.steps)).encode())
    h.update(np.array([out.lift_height, out.pushed_mm]).tobytes())
    h.update(world.data.qpos.tobytes() + world.data.qvel.tobytes())
    return h.hexdigest()[:16]


def fresh(code: str, **env_extra: str) -> str:
    """Run ``code`` in a fresh interpreter (no pin variables inherited); its last line."""
    env = {k: v for k, v in os.environ.items() if k not in PIN_NAMES}
    env.update(env_extra)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), env.get("PYTHONPATH", "")])
    p = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True, text=True
    )
    assert p.returncode == 0, p.stderr
    return p.stdout.strip().splitlines()[-1]


READ_PINS = (
    f"import hero_sim, json, os; print(json.dumps({{k: os.environ.get(k) for k in {PIN_NAMES!r}}}))"
)


def test_importing_hero_sim_pins_the_numerical_settings():
    seen = json.loads(fresh(READ_PINS))
    assert {k: v for k, v in seen.items() if v is not None} == startup.settings()
    assert seen["OPENBLAS_NUM_THREADS"] == "1"


def test_a_variable_the_user_set_is_kept():
    seen = json.loads(fresh(READ_PINS, OPENBLAS_NUM_THREADS="2"))
    assert seen["OPENBLAS_NUM_THREADS"] == "2"


def test_nothing_is_pinned_once_numpy_is_loaded():
    code = "import numpy, hero_sim; print(sorted(hero_sim.startup.PINNED))"
    assert fresh(code) == "[]"


@pytest.mark.physics
@pytest.mark.skipif(not V3, reason="the stored hash is for x86-64 Linux with AVX2 and FMA")
def test_a_short_physics_run_gives_the_stored_hash():
    got = fresh(f"import hero_sim\nfrom {__name__} import probe_hash\nprint(probe_hash())")
    assert got == EXPECTED, (
        f"the probe run's hash is {got}, stored {EXPECTED}: sensing or physics results "
        "changed. If meant, update EXPECTED (and re-record the regression documents); "
        "if not, python tools/check_reproducibility.py shows which setting moves them"
    )
