"""Robot kinematics: base placement, analytic arm IK, posing the wrist sonar; World."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from hero_sim.world.scene import World

pytestmark = pytest.mark.physics  # MuJoCo simulations


@pytest.fixture(scope="module")
def world():
    return World(None)


def test_set_base_pose_moves_the_base_and_holds_it(world):
    robot, m, d = world.robot, world.model, world.data
    world.place_object()
    robot.set_base_pose(0.4, -0.3, 0.7)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.body("base").xpos[:2], (0.4, -0.3), atol=1e-9)
    for _ in range(500):
        mujoco.mj_step(m, d)
    assert robot.base_pose == pytest.approx((0.4, -0.3, 0.7), abs=1e-3)


@pytest.mark.parametrize("seed", range(3))
def test_pose_sonar_reaches_sensing_poses(world, seed):
    """Random sensing poses across the range the procedures use land exactly."""
    rng = np.random.default_rng(seed)
    robot = world.robot
    for _ in range(60):
        origin = np.array([rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(0.02, 0.5)])
        azimuth = rng.uniform(-math.pi, math.pi)
        elevation = rng.uniform(-math.radians(80), math.radians(45))
        direction = np.array(
            [
                math.cos(elevation) * math.cos(azimuth),
                math.cos(elevation) * math.sin(azimuth),
                math.sin(elevation),
            ]
        )
        pose = robot.pose_sonar(origin, direction, check=False)
        assert pose.ok
        np.testing.assert_allclose(pose.origin, origin, atol=1e-6)
        np.testing.assert_allclose(pose.direction, direction, atol=1e-6)
        # The base faces the beam's horizontal direction.
        assert math.cos(pose.base[2] - azimuth) > 0.999


def test_pose_sonar_straight_down_over_the_tallest_box(world):
    robot = world.robot
    robot.set_base_pose(-1.0, 0.0, 0.0)
    # 6 in above the 12 in box's top, looking down, the base keeping its bearing.
    origin = (0.0, 0.0, 0.0254 * 18)
    pose = robot.pose_sonar(origin, (0, 0, -1))
    assert pose.ok
    np.testing.assert_allclose(pose.origin, origin, atol=1e-6)
    np.testing.assert_allclose(pose.direction, (0, 0, -1), atol=1e-6)
    assert abs(pose.base[2]) < 1e-9 and pose.base[0] < -0.3


def test_pose_sonar_reports_out_of_reach(world):
    pose = world.robot.pose_sonar((0.0, 0.0, 1.6), (1, 0, 0))
    assert not pose.ok
    assert pose.origin[2] < 1.3  # it says where the sonar really is


def test_arm_ik_round_trip_for_the_pinch_site(world):
    robot, m, d = world.robot, world.model, world.data
    robot.set_base_pose(-0.5, 0.1, 0.2)
    target = np.array([0.0, 0.05, 0.04])
    q, ok = robot.arm_ik(target, pitch=math.pi / 2, roll=0.3)
    assert ok
    robot.set_arm(q)
    mujoco.mj_kinematics(m, d)
    np.testing.assert_allclose(d.site("pinch_site").xpos, target, atol=1e-6)
    # Pointing straight down: the pinch site's x axis (tool axis) is -z.
    np.testing.assert_allclose(d.site("pinch_site").xmat.reshape(3, 3)[:, 0], (0, 0, -1), atol=1e-6)


def test_arm_reaches_floor_and_above_the_tallest_object(world):
    robot = world.robot
    robot.set_base_pose(0.0, 0.0, 0.0)
    floor = robot.arm_ik((0.55, 0.0, 0.01), pitch=0.0)
    above = robot.arm_ik((0.5, 0.0, 0.0254 * 20), pitch=math.pi / 2)
    assert floor[1] and above[1]


def test_place_object_resets_robot_home(world):
    robot = world.robot
    robot.set_base_pose(1.0, 1.0, 1.0)
    world.place_object()
    assert robot.base_pose == pytest.approx(tuple(world.model.key("home").qpos[:3]))


@pytest.fixture(scope="module")
def box_world():
    from hero_sim.world.catalog import get_object

    return World(get_object("closed-box-11x9x12"))


def test_clearance_is_the_brute_force_distance(box_world):
    """The bounding-box prefilter loses no pair: the distance equals mj_geomDistance
    over every robot / scene pair, on poses near the box and the floor."""
    robot, m, d = box_world.robot, box_world.model, box_world.data
    box_world.place_object()
    rng = np.random.default_rng(3)
    cap = 0.05
    seen_close = 0
    for _ in range(40):
        origin = np.array([rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.02, 0.5)])
        robot.pose_sonar(origin, (0, 0, -1), heading=rng.uniform(-3, 3), check=False)
        brute = min(
            mujoco.mj_geomDistance(m, d, int(a), int(b), cap, None)
            for a, b in robot.clearance.pairs
        )
        assert robot.clearance.distance(d, cap) == pytest.approx(min(brute, cap), abs=1e-9)
        seen_close += brute < 0.0
    assert seen_close > 5  # the poses did reach into the box: the test could fail


@pytest.mark.parametrize("seed", range(3))
def test_slid_poses_get_the_measured_distance(box_world, seed):
    """Clearance.distance with a shape (a sonar line sliding the base, the arm fixed)
    answers most poses from the last measurement: the answer is still exactly what a
    fresh measurement gives, along lines that pass within the margin of the box, after
    the box was moved, and when the fingers moved."""
    from hero_sim.robot.kinematics import POSE_MARGIN_M, Clearance, robot_body_ids

    robot, m, d = box_world.robot, box_world.model, box_world.data
    box_world.place_object()
    fresh = Clearance(m, robot_body_ids(m))
    rng = np.random.default_rng(seed)
    answers, skipped = [], 0
    for line in range(6):
        if line == 3:  # the box moves: nothing measured before may be reused
            box_world.place_object(0.02 * seed, -0.01, 7.0)
        if line == 4:
            robot.set_gripper(0.01, kinematic=True)
        heading = rng.uniform(-math.pi, math.pi)
        u = np.array([math.cos(heading), math.sin(heading)])
        height = rng.uniform(0.2, 0.6)
        for s in np.arange(-0.5, 0.5, 0.0025):
            point = (s * u[0] + 1e-6, s * u[1], height)
            pose = robot.pose_sonar(point, (0, 0, -1), heading, check=False, reach=0.30)
            base = pose.base
            shape = (
                base[2],
                *robot.arm_qpos[1:4],
                *(float(x) for x in d.qpos[robot.finger_qposadr]),
            )
            known = robot.clearance.has_measured(shape)
            got = robot.clearance.distance(d, POSE_MARGIN_M, shape, base)
            skipped += known
            want = fresh.distance(d, POSE_MARGIN_M)
            assert got == want, (line, s)
            answers.append(want)
    answers = np.array(answers)
    # The lines passed both clear of the box and within the margin of it, and most
    # poses were answered from an earlier measurement: the test could fail.
    assert (answers < POSE_MARGIN_M).sum() > 10 and (answers == POSE_MARGIN_M).sum() > 100
    assert skipped > 0.8 * len(answers)


@pytest.mark.parametrize("height", [0.25, 0.45, 0.62])
def test_sonar_down_line_is_pose_sonar_point_by_point(box_world, height):
    """A wrist-sonar line scan over the box (the chassis comes close, other wrist reaches
    are needed, some heights are out of reach) gives pose_sonar's poses exactly."""
    robot = box_world.robot
    box_world.place_object()
    heading = 2.1
    u = np.array([math.cos(heading), math.sin(heading)])
    points = [(s * u[0] + 1.1e-6, s * u[1] + 0.7e-6, height) for s in np.arange(-0.4, 0.4, 0.0025)]
    origins, directions, ok = robot.sonar_down_line(points, heading)
    reaches = set()
    for i, p in enumerate(points):
        pose = robot.pose_sonar(p, (0.0, 0.0, -1.0), heading=heading)
        assert ok[i] == pose.ok
        assert np.array_equal(origins[i], pose.origin)
        assert np.array_equal(directions[i], pose.direction)
        reaches.add(pose.reach)
    assert len(reaches) > 1  # the line needed more than the first wrist reach


def _one_at_a_time(robot, origins, directions, heading, targets):
    """What Robot.sonar_poses must equal: pose_sonar per pose, then the pose taken at the
    target from the planned reach, then MuJoCo's collision pass on it."""
    out = []
    for i in range(len(origins)):
        pose = robot.pose_sonar(origins[i], directions[i], heading)
        ok = pose.ok
        if ok and targets is not None:
            pose = robot.pose_sonar(targets[i], directions[i], heading, False, pose.reach)
        out.append((ok, pose.origin, pose.direction, robot.contact_depth() if ok else 0.0))
    return out


@pytest.mark.parametrize("seed", range(4))
def test_sonar_poses_are_the_one_at_a_time_poses(box_world, seed):
    """The batched planner (bounding boxes of all poses at once, the exact search only
    where they come close) gives exactly pose_sonar's answers, refusals and the
    collision pass's depths included, on poses in, around and over the box."""
    robot = box_world.robot
    box_world.place_object()
    rng = np.random.default_rng(seed)
    k = 40
    origins = np.c_[rng.uniform(-0.5, 0.5, (k, 2)), rng.uniform(0.02, 0.6, k)]
    if seed % 2:  # straight down, as D-Scans and surveys look
        directions, heading = np.tile((0.0, 0.0, -1.0), (k, 1)), float(rng.uniform(-3, 3))
    else:
        a, e = rng.uniform(-math.pi, math.pi, k), rng.uniform(-1.2, 0.8, k)
        directions, heading = np.c_[np.cos(a) * np.cos(e), np.sin(a) * np.cos(e), np.sin(e)], None
    targets = None if seed == 0 else origins + rng.normal(0, 0.004, origins.shape)
    ok, origin, direction, depth = robot.sonar_poses(origins, directions, heading, targets)
    want = _one_at_a_time(robot, origins, directions, heading, targets)
    assert ok.tolist() == [w[0] for w in want]
    assert 0 < ok.sum() < k  # some poses refused, some taken: both paths ran
    for i in np.flatnonzero(ok):
        assert np.array_equal(origin[i], want[i][1]) and np.array_equal(direction[i], want[i][2])
        assert depth[i] == want[i][3]


def test_sonar_poses_of_vertical_beams_without_a_heading_follow_the_base(box_world):
    """Straight down with no heading, the base keeps facing where it stands: the poses
    depend on each other, and the batch takes them in order, as one at a time."""
    robot = box_world.robot
    box_world.place_object()
    origins = np.c_[np.linspace(0.45, 0.25, 6), np.linspace(-0.2, 0.2, 6), np.full(6, 0.5)]
    down = np.tile((0.0, 0.0, -1.0), (6, 1))
    robot.set_base_pose(1.0, 0.0, 0.0)
    ok, origin, direction, depth = robot.sonar_poses(origins, down)
    robot.set_base_pose(1.0, 0.0, 0.0)
    want = _one_at_a_time(robot, origins, down, None, None)
    assert ok.tolist() == [w[0] for w in want]
    for i in range(6):
        assert np.array_equal(origin[i], want[i][1]) and depth[i] == want[i][3]


def test_sonar_poses_check_contact_of_the_pose_taken(box_world):
    """A pose planned clear of the box but taken with a large arm error inside it: the
    batch's collision pass finds the contact, as the one-at-a-time check does."""
    robot = box_world.robot
    box_world.place_object()
    origins = np.array([[0.28, 0.0, 0.05], [0.5, 0.0, 0.05]])
    directions = np.array([[-1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    targets = origins - np.array([[0.12, 0.0, 0.0], [0.0, 0.0, 0.0]])
    ok, _, _, depth = robot.sonar_poses(origins, directions, None, targets)
    want = _one_at_a_time(robot, origins, directions, None, targets)
    assert ok.all() and depth[0] > 0.0 and depth[1] == 0.0
    assert depth.tolist() == [w[3] for w in want]


def test_pose_sonar_keeps_the_robot_clear_of_the_object(box_world):
    """A D-Scan pose past the far face: kinematics alone puts the chassis into the box;
    the checked pose stands the base back, and MuJoCo's collision pass finds no contact."""
    robot = box_world.robot
    box_world.place_object()
    far = (-0.20, 0.0, 0.0254 * 18)  # 2 in past the far face of the 11 in side, from +x
    naive = robot.pose_sonar(far, (0, 0, -1), heading=math.pi, check=False)
    assert robot.contact_depth() > 0.05 and robot.check_pose() < 0
    pose = robot.pose_sonar(far, (0, 0, -1), heading=math.pi)
    assert pose.ok and pose.clearance >= robot.margin and robot.contact_depth() == 0.0
    np.testing.assert_allclose(pose.origin, far, atol=1e-6)
    assert pose.base[0] > naive.base[0]  # stood farther back


def test_impossible_poses_are_refused(box_world):
    robot = box_world.robot
    box_world.place_object()
    inside = robot.pose_sonar((0.0, 0.0, 0.15), (1, 0, 0))  # in the middle of the box
    assert not inside.ok and inside.reachable and inside.clearance < robot.margin
    # Tilting the beam up from 1 in over the floor puts the hand into the floor.
    low = robot.pose_sonar((1.0, 1.0, 0.0254), (-math.cos(0.5), 0, math.sin(0.5)))
    assert not low.ok


def test_the_v_sweep_height_clears_the_floor_at_every_tilt(world):
    from hero_sim.senses.procedures import MAX_SWEEP_DEG, V_SWEEP_HEIGHT_IN

    world.place_object()
    for a in range(-60, int(MAX_SWEEP_DEG) + 1):
        e = math.radians(a)
        pose = world.robot.pose_sonar(
            (0.5, 0.0, 0.0254 * V_SWEEP_HEIGHT_IN), (-math.cos(e), 0.0, math.sin(e))
        )
        assert pose.ok, a
    low = world.robot.pose_sonar((0.5, 0.0, 0.0254 * (V_SWEEP_HEIGHT_IN - 1.5)), (-0.3, 0, 0.95))
    assert not low.ok  # 1.5 in lower, the steep tilts are impossible


def test_reach_is_the_arm_of_the_model(world):
    from hero_sim.robot.kinematics import reach

    r = reach()
    world.place_object()
    top = r.ceiling(r.preferred)
    assert top == pytest.approx(world.robot.sonar_ceiling(r.preferred))
    ok = world.robot.pose_sonar((0.0, 0.0, top - 0.002), (0, 0, -1), heading=0.0)
    assert ok.ok
    high = world.robot.pose_sonar((0.0, 0.0, top + 0.08), (0, 0, -1), heading=0.0)
    assert not high.reachable


def test_sonar_down_line_refuses_a_line_it_cannot_plan_as_pose_sonar_would(box_world):
    """Without a heading, or with points at different heights, the poses would depend on
    each other: the line scan refuses instead of answering otherwise than pose_sonar."""
    robot = box_world.robot
    with pytest.raises(ValueError, match="heading"):
        robot.sonar_down_line([(0.1, 0.0, 0.4)], None)
    with pytest.raises(ValueError, match="one height"):
        robot.sonar_down_line([(0.1, 0.0, 0.4), (0.2, 0.0, 0.5)], 0.0)
