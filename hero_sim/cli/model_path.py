"""``cshero model-path [--robot]``: print the MJCF file of the scene (or the robot alone),
so that ``python -m mujoco.viewer --mjcf "$(cshero model-path)"`` opens it from any
installation."""

from __future__ import annotations

import argparse

from hero_sim import assets


def main(args: argparse.Namespace) -> int:
    print(assets.robot_xml() if args.robot else assets.scene_xml())
    return 0
