"""The files hero_sim ships as package data: the MJCF robot and scene, the object meshes,
the scenarios and the paper's tables (test and report data only).

The robot and meshes live in the repository's ``models/``, the scenarios in
``scenarios/`` (bundled ones at the top, the docs' experiments in ``experiments/``);
``models`` and ``scenarios`` here are symlinks to them, and the wheel holds copies.
Everything is read through :mod:`importlib.resources`, so an installed wheel works exactly
as a checkout does. MuJoCo needs real file names, so the package must be installed
unzipped (pip's default).

Example::

    python -m mujoco.viewer --mjcf "$(cshero model-path)"
    python -c "import hero_sim.assets as a; print(a.scene_xml())"
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

__all__ = ["ASSETS_DIR", "MODELS_DIR", "HERO_DIR", "OBJECTS_DIR", "SCENARIOS_DIR",
           "EXPERIMENTS_DIR", "PAPER_DIR",
           "scene_xml", "robot_xml", "scenario_file", "bundled_scenarios"]


def _root() -> Path:
    root = resources.files(__name__)
    if not isinstance(root, Path):  # a zipped install: MuJoCo could not open the files
        raise ImportError("hero_sim's assets must be installed as files (pip install, not a "
                          "zip import)")
    return root


ASSETS_DIR = _root()
MODELS_DIR = ASSETS_DIR / "models"
HERO_DIR = MODELS_DIR / "hero"
OBJECTS_DIR = MODELS_DIR / "objects"
SCENARIOS_DIR = ASSETS_DIR / "scenarios"
EXPERIMENTS_DIR = SCENARIOS_DIR / "experiments"
PAPER_DIR = ASSETS_DIR / "paper"


def scene_xml() -> Path:
    """The MJCF scene (floor, light, waste box, the robot): open it with
    ``python -m mujoco.viewer --mjcf PATH``."""
    return HERO_DIR / "scene.xml"


def robot_xml() -> Path:
    """The MJCF of the robot alone (Menagerie's ``robot.xml`` convention)."""
    return HERO_DIR / "robot.xml"


def bundled_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package."""
    return sorted(p.stem for p in SCENARIOS_DIR.glob("*.toml"))


def scenario_file(name: str) -> Path:
    """The file of a bundled scenario (it may not exist; callers check)."""
    return SCENARIOS_DIR / f"{name}.toml"
