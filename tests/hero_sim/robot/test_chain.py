"""The numpy forward kinematics (hero_sim.robot.chain) against MuJoCo's own mj_kinematics."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from hero_sim.assets import robot_xml
from hero_sim.errors import InvalidArgumentError
from hero_sim.robot.chain import Chain
from hero_sim.robot.clearance import robot_body_ids
from hero_sim.robot.kinematics import Robot

TOL = 1e-12


def _chain(model, robot):
    """The robot's chain with all its geoms and two sites."""
    bodies = robot_body_ids(model)
    geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] in bodies]
    sites = [robot.sonar_site, robot.pinch_site]
    return Chain(model, bodies, geoms, sites), geoms, sites


def _random_rows(model, robot, rng, n):
    """``n`` qpos rows: the base anywhere at any yaw, every arm joint and finger anywhere
    in its range."""
    q = np.tile(model.qpos0, (n, 1))
    q[:, robot.base_qposadr[0]] = rng.uniform(-2, 2, n)
    q[:, robot.base_qposadr[1]] = rng.uniform(-2, 2, n)
    q[:, robot.base_qposadr[2]] = rng.uniform(-math.pi, math.pi, n)
    for name, adr in zip(
        ("shoulder_yaw", "shoulder_pitch", "elbow", "wrist_pitch", "wrist_roll"), robot.arm_qposadr
    ):
        lo, hi = model.jnt_range[model.joint(name).id]
        q[:, adr] = rng.uniform(lo, hi, n)
    for adr in robot.finger_qposadr:
        q[:, adr] = rng.uniform(0.0, 0.0445, n)
    return q


def _assert_mujoco(model, data, chain, geoms, sites, rows):
    gpos, gmat, spos, smat = chain.poses(rows)
    worst = 0.0
    for i, row in enumerate(rows):
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        for got, want in (
            (gpos[i], data.geom_xpos[geoms]),
            (gmat[i], data.geom_xmat[geoms]),
            (spos[i], data.site_xpos[sites]),
            (smat[i], data.site_xmat[sites]),
        ):
            worst = max(worst, float(np.abs(got - want).max()))
    assert worst < TOL, worst
    return worst


@pytest.mark.parametrize("seed", range(3))
def test_chain_is_mujoco_kinematics_at_random_configurations(seed):
    model = mujoco.MjModel.from_xml_path(str(robot_xml()))
    data = mujoco.MjData(model)
    robot = Robot(model, data)
    chain, geoms, sites = _chain(model, robot)
    rows = _random_rows(model, robot, np.random.default_rng(seed), 200)
    _assert_mujoco(model, data, chain, geoms, sites, rows)


@pytest.mark.physics
def test_chain_is_mujoco_kinematics_at_sonar_poses_with_the_arms_error():
    """Sonar poses as a procedure plans them around an object at a random yaw, then as
    the arm takes them with its positioning error: the sonar site where MuJoCo puts it."""
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    world = World(get_object("soda-can-lying"))
    rng = np.random.default_rng(4)
    world.place_object(0.01, -0.02, float(rng.uniform(0, 360)))
    robot, model, data = world.robot, world.model, world.data
    chain, geoms, sites = _chain(model, robot)
    rows = []
    for _ in range(60):
        a, e = rng.uniform(-math.pi, math.pi), rng.uniform(-1.2, 0.8)
        beam = np.array([math.cos(a) * math.cos(e), math.sin(a) * math.cos(e), math.sin(e)])
        origin = np.array([0.0, 0.0, rng.uniform(0.05, 0.5)]) - 0.15 * beam
        planned = robot.pose_sonar(origin, beam, check=False)
        rows.append(data.qpos.copy())
        error = rng.normal(0.0, 0.0013, 3)
        robot.pose_sonar(origin + error, beam, check=False, reach=planned.reach)
        rows.append(data.qpos.copy())
    _assert_mujoco(model, data, chain, geoms, sites, np.array(rows))


def test_chain_follows_the_model_file():
    """Other link lengths, a joint anchor off the body origin, a tilted axis, a rotated
    body: the chain reads them from the compiled model, as MuJoCo does."""
    model = mujoco.MjModel.from_xml_path(str(robot_xml()))
    data = mujoco.MjData(model)
    robot = Robot(model, data)
    model.body_pos[model.body("forearm").id] = (0.41, 0.02, -0.03)
    quat = np.array([0.9, 0.1, -0.3, 0.2])
    model.body_quat[model.body("wrist").id] = quat / np.linalg.norm(quat)
    elbow = model.joint("elbow").id
    model.jnt_pos[elbow] = (0.05, -0.01, 0.02)
    axis = np.array([0.2, 1.0, 0.1])
    model.jnt_axis[elbow] = axis / np.linalg.norm(axis)
    chain, geoms, sites = _chain(model, robot)
    rows = _random_rows(model, robot, np.random.default_rng(9), 100)
    _assert_mujoco(model, data, chain, geoms, sites, rows)
    # The unmodified chain does not fit this model: the test could fail.
    fresh = mujoco.MjModel.from_xml_path(str(robot_xml()))
    stale, _, _ = _chain(fresh, Robot(fresh, mujoco.MjData(fresh)))
    with pytest.raises(AssertionError):
        _assert_mujoco(model, data, stale, geoms, sites, rows)


def test_chain_refuses_a_tree_it_cannot_follow():
    model = mujoco.MjModel.from_xml_path(str(robot_xml()))
    hand = model.body("hand").id
    with pytest.raises(InvalidArgumentError, match="not in the tree"):
        Chain(model, [hand])
    with pytest.raises(InvalidArgumentError, match="not on the tree"):
        Chain(model, [model.body("base").id], geoms=[model.body_geomadr[hand]])
