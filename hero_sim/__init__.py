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

Every name here loads on first use (the simulator classes ``World``, ``Referee``,
``RobotEnvironment`` and ``RobotProbe`` import MuJoCo), so ``import hero_sim`` stays light.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from . import startup  # noqa: F401  (first: pins numpy's and OpenBLAS's kernels before numpy loads)

if TYPE_CHECKING:  # what the names below resolve to, for type checkers
    from .errors import CSHeroError, OutputError, ScenarioError, SimulationError
    from .grasping.referee import Referee
    from .results import LearnerSummary, ScenarioResult
    from .scenarios import RunOptions, load_scenario, run_scenario
    from .sweep import SweepOptions
    from .task.environment import RobotEnvironment
    from .task.probe import RobotProbe
    from .task.runner import ROBOT_LEARNER_PARAMS
    from .version import __version__
    from .world.catalog import get_object
    from .world.scene import World

# name -> module: every public name is imported on first use, so `import hero_sim` (and
# `cshero --help`, which imports hero_sim.cli) loads only this file and the numerical
# settings of `startup`; the simulator's
# classes pull in MuJoCo, the scenarios numpy and scipy.
_LAZY = {
    "__version__": "hero_sim.version",
    "load_scenario": "hero_sim.scenarios",
    "run_scenario": "hero_sim.scenarios",
    "RunOptions": "hero_sim.scenarios",
    "SweepOptions": "hero_sim.sweep",
    "ScenarioResult": "hero_sim.results",
    "LearnerSummary": "hero_sim.results",
    "CSHeroError": "hero_sim.errors",
    "ScenarioError": "hero_sim.errors",
    "SimulationError": "hero_sim.errors",
    "OutputError": "hero_sim.errors",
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
    "World",
    "get_object",
    "Referee",
    "RobotEnvironment",
    "RobotProbe",
    "ROBOT_LEARNER_PARAMS",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'hero_sim' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
