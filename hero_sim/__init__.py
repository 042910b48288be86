"""hero_sim: the MuJoCo world of CS-HERO and the robot that lives in it.

Layers, bottom up (each imports only those below it; an import-linter contract checks):

* ``robot/``     -- kinematics of the base, arm and gripper; motion and moving costs;
* ``world/``     -- scene assembly, the object catalog and its meshes, placing objects;
* ``senses/``    -- wrist sonar (ray casting), the Table 4 sensing procedures, overhead vision;
* ``grasping/``  -- Table 5 as data, the scripted grasp controllers, the physics referee;
* ``task/``      -- Table 6: the probe a cslearn learner acts through, one robot run;
* ``sweep/``, ``recording/``, ``reports/`` -- executors and resume; the Rerun observer; tables;
* ``scenarios/`` -- one parse-and-run module per kind, one registry;
* ``cli/``       -- the ``cshero`` command.

Below them all: ``assets`` (package data), ``units``, ``errors``, ``version``, ``events``,
``results``.

Quick start::

    import hero_sim
    result = hero_sim.run_scenario(hero_sim.load_scenario("simple_example"))
    print(result.learners["cs-id3"].avg_cost)

The simulator classes (``World``, ``Referee``, ``RobotEnvironment``, ``RobotProbe``) import
MuJoCo; they load on first use, so ``import hero_sim`` stays light.
"""

from __future__ import annotations

import importlib
from typing import Any

from . import startup  # noqa: F401  (first: pins numpy's and OpenBLAS's kernels before numpy loads)
from .errors import CSHeroError, OutputError, ScenarioError, SimulationError
from .results import LearnerSummary, ScenarioResult
from .scenarios import RunOptions, load_scenario, run_scenario
from .sweep import SweepOptions
from .version import __version__

# name -> module of the simulator's public classes, imported on first use (they pull in MuJoCo).
_LAZY = {
    "World": "hero_sim.world.scene",
    "get_object": "hero_sim.world.catalog",
    "Referee": "hero_sim.grasping.referee",
    "RobotEnvironment": "hero_sim.task.environment",
    "RobotProbe": "hero_sim.task.probe",
    "ROBOT_LEARNER_PARAMS": "hero_sim.task.runner",
}

__all__ = [
    "__version__",
    "load_scenario",
    "run_scenario",
    "RunOptions",
    "SweepOptions",
    "ScenarioResult",
    "LearnerSummary",
    "CSHeroError",
    "ScenarioError",
    "SimulationError",
    "OutputError",
    *_LAZY,
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hero_sim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
