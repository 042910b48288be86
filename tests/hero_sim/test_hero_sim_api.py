"""hero_sim's public names resolve; the heavy ones load on first use; the package's assets
are found through importlib.resources."""

from __future__ import annotations

import subprocess
import sys

import pytest

import hero_sim
from hero_sim import assets


def test_every_public_name_resolves():
    for name in hero_sim.__all__:
        assert getattr(hero_sim, name) is not None, name
    assert hero_sim.ROBOT_LEARNER_PARAMS["cs-id3"]["identification"] == "distance"
    assert isinstance(hero_sim.__version__, str) and hero_sim.__version__


def test_importing_the_package_does_not_import_mujoco():
    code = "import sys, hero_sim; print('mujoco' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_unknown_attribute_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'Wrold'"):
        hero_sim.Wrold  # noqa: B018


def test_assets_are_package_data():
    assert assets.scene_xml().is_file() and assets.robot_xml().is_file()
    assert assets.scene_xml().parent.parent.parent == assets.ASSETS_DIR
    assert {"quickstart", "simple_example", "table8", "expanded"} <= set(assets.bundled_scenarios())
    assert (assets.PAPER_DIR / "table7.toml").is_file()


def test_model_path_command_prints_the_scene(capsys):
    from hero_sim.cli import main

    assert main(["model-path"]) == 0
    assert capsys.readouterr().out.strip() == str(assets.scene_xml())
    assert main(["model-path", "--robot"]) == 0
    assert capsys.readouterr().out.strip().endswith("robot.xml")
