"""The probe in physics: live grasps on the state they start from, what the robot saves,
No-Grab paid for in attempts, and physical failure effects (issue 11, items 5-7)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hero_sim.grasping.referee import Referee
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.probe import RobotProbe
from hero_sim.task.variation import Variation
from hero_sim.units import m_to_in
from hero_sim.world.catalog import get_object

pytestmark = pytest.mark.physics  # MuJoCo simulations

START = (35.0, 250.0)


def env_for(slugs, **variation) -> RobotEnvironment:
    return RobotEnvironment(
        {s: get_object(s) for s in slugs},
        noise=False,
        grasp_costs="table5",
        variation=Variation(**variation),
    )


def probe(env, slug, i=0) -> RobotProbe:
    return RobotProbe(env, slug, START, np.random.default_rng(i), stream=(0, 0, 0, 0, i))


def test_with_noise_every_attempt_is_simulated_live_on_its_own_state():
    env = env_for(["soda-can-upright"], yaw="random", offset_sigma_in=0.5, execution_noise=True)
    a, b = probe(env, "soda-can-upright", 0), probe(env, "soda-can-upright", 1)
    assert a.state.placement != b.state.placement  # each presentation its own placement
    for p in (a, b):
        p.attempt("Front-Wrap@6in,*")
    assert env.grasps_simulated == 2
    starts = [p.grasp_log[0]["start"] for p in (a, b)]
    assert starts[0] != starts[1]
    # Vision found each where it was put (within a pixel or two).
    for p in (a, b):
        x, y, _ = p.state.placement
        assert math.hypot(p.k.center[0] - x, p.k.center[1] - y) < 0.003
    # The same presentation again (same seed): the same placement and the same outcome.
    again = probe(
        env_for(["soda-can-upright"], yaw="random", offset_sigma_in=0.5, execution_noise=True),
        "soda-can-upright",
        1,
    )
    assert again.state == b.state
    assert again.attempt("Front-Wrap@6in,*").success == b.grasp_log[0]["success"]


def test_where_nothing_varies_each_grasp_is_simulated_once():
    env = env_for(["soda-can-upright"])
    for i in range(3):
        probe(env, "soda-can-upright", i).attempt("Front-Wrap@6in,0deg")
    assert env.grasps_simulated == 1


def test_the_grasp_log_carries_the_centring_error_of_each_attempt():
    """Each executed attempt's log entry carries the true offset of the gripper's centre
    line from the object's where the fingers closed: the referee's figure for the same
    attempt, to 0.01 mm."""
    env = env_for(["soda-can-upright"])
    p = probe(env, "soda-can-upright")
    p.attempt("Front-Wrap@6in,90deg")
    entry = p.grasp_log[0]
    same = Referee(placement=env.placement).attempt("soda-can-upright", "Front-Wrap", 90)
    assert same.centre_error_mm is not None
    assert entry["centre_error_mm"] == pytest.approx(round(same.centre_error_mm, 2), abs=0.011)
    # With execution noise each attempt is live, and the entry carries its own figure.
    noisy = env_for(["soda-can-upright"], execution_noise=True)
    q = probe(noisy, "soda-can-upright", 3)
    q.attempt("Front-Wrap@6in,0deg")
    figure = q.grasp_log[0]["centre_error_mm"]
    assert figure is None or 0.0 <= figure < 10.0
    # A verdict that executed nothing has no such figure.
    told = probe(env_for(["soda-can-upright"], no_grab="teacher"), "soda-can-upright")
    told.attempt("No-Grab")
    assert "centre_error_mm" not in told.grasp_log[-1]


def test_the_saved_class_is_the_approach_used_or_star_for_a_round_footprint():
    env = env_for(["soda-can-upright", "soda-can-lying"])
    can = probe(env, "soda-can-upright")
    assert can.round_seen
    assert can.attempt("Front-Wrap@6in,90deg").label == "Front-Wrap@6in,*"
    lying = probe(env, "soda-can-lying")
    assert not lying.round_seen
    ok = [lying.attempt(f"Top-Hor-Grip@6in,{t}deg") for t in (180, 0)]
    winners = [a for a in ok if a.success]
    assert winners, [a.cause for a in ok]  # a lying can is lifted across its axis
    # The approach it used, never the referee's "lowest working orientation".
    assert winners[0].label.endswith(f"{lying.grasp_log[ok.index(winners[0])]['approach']}deg")


def test_no_grab_is_paid_for_in_attempts_and_a_teacher_costs_nothing():
    env = env_for(["closed-box-11x9x12", "soda-can-upright"])
    box = probe(env, "closed-box-11x9x12")
    verdict = box.attempt("No-Grab")
    tried = [g for g in box.grasp_log if g.get("verifying")]
    assert verdict.success and len(tried) == 20 and not any(g["success"] for g in tried)
    assert verdict.cost == pytest.approx(sum(g["seconds"] for g in tried))
    assert verdict.cost > 20 * 45.0  # every Table 5 duration, and the moves between
    # A wrong No-Grab prediction: the verification picks the can up; that class is kept.
    can = probe(env, "soda-can-upright", 1)
    wrong = can.attempt("No-Grab")
    assert not wrong.success and can.holding is not None
    held = can.holding[2]
    assert can.labels[0] == held
    assert can.attempt(held).success and can.attempt(held).cost == 0.0
    teacher = env_for(["closed-box-11x9x12"], no_grab="teacher")
    told = probe(teacher, "closed-box-11x9x12")
    assert told.attempt("No-Grab").success and told.grasp_log[-1]["seconds"] == 0.0
    assert teacher.labels[0] == "No-Grab" and env.labels[-1] == "No-Grab"


def test_a_failed_grasp_leaves_the_object_where_physics_put_it():
    """Front-Wrap across a lying can (longer than the gripper opens) fails; the can stays
    where it ended up, vision finds it there, and the next attempt starts from it."""
    env = env_for(["soda-can-lying"], failure_effects="physical")
    p = probe(env, "soda-can-lying")
    stand = p.pose
    first = p.attempt("Front-Wrap@6in,90deg")
    assert not first.success
    entry = p.grasp_log[0]
    assert p.relocations == 1 and p.state.qpos is not None and "left_at" in entry
    world = env.world_at(p.state)
    x, y = world.data.xipos[world.object_body][:2]
    # Vision sees the can where physics left it (its silhouette centre is the centre of
    # its body), and the robot goes on from where it stood.
    assert math.hypot(p.k.center[0] - x, p.k.center[1] - y) < 0.004
    assert p.pose != stand and p.position.endswith("(grasp)")
    moved_in = m_to_in(math.hypot(x - p.state.placement[0], y - p.state.placement[1]))
    second = p.attempt("Top-Hor-Grip@6in,0deg")
    assert p.grasp_log[1]["start"].get("moved_to") == entry["left_at"]["moved_to"]
    assert second.success or second.cause, (moved_in, second)
