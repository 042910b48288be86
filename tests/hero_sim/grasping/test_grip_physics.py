"""The physics of grasping: force-limited grip, friction by material, payload, crush, and
one physics test per failure cause, mostly on small user-defined objects nobody tuned for.
"""

from __future__ import annotations

import numpy as np
import pytest

from hero_sim.grasping import phases
from hero_sim.grasping.controllers import CAUSES, run_grasp
from hero_sim.grasping.noise import GraspNoise, draw_error, perturbed_placement
from hero_sim.grasping.referee import Referee
from hero_sim.world import plausible
from hero_sim.world.catalog import MATERIALS, Material, object_from_table

pytestmark = pytest.mark.physics  # MuJoCo simulations


def user(**table):
    return object_from_table(table, "test.toml", "objects[0]")


def attempt(obj, procedure, theta=0, **kw):
    referee = Referee(user_objects=[obj])
    world = referee.world(obj)
    world.place_object()
    return run_grasp(world, procedure, theta, referee.sighting(obj), **kw)


@pytest.mark.parametrize("width_mm", (13, 30, 55, 85))
def test_the_pads_press_with_the_commanded_force_whatever_the_width(width_mm):
    # A box whose long side (3.5 in) is the approach axis, so Front-Wrap closes on width.
    box = user(name=f"slab-{width_mm}", shape="box", size=[3.5, width_mm / 25.4, 2.0], mass=0.03)
    for grip in (8.0, 4.0) if width_mm == 55 else (8.0,):
        out = attempt(box, "Front-Wrap", grip_n=grip)
        assert out.success, out.detail
        assert out.grip_n == grip
        # Each finger's normal force (mj_contactForce over its contacts with the object).
        for force in out.pad_forces_n:
            assert force == pytest.approx(grip, rel=0.15), out


def test_friction_comes_from_the_material_pair(monkeypatch):
    # The same 0.4 kg can: rubber at mu 0.2 cannot hold 3.9 N with 2 x 8 N, at 0.8 it can.
    for name, mu in (("slick", 0.2), ("grippy", 0.8)):
        monkeypatch.setitem(MATERIALS, name, Material(name, mu, 0.3, 100.0))
        monkeypatch.setitem(plausible.LIGHTEST_AREAL, name, plausible.LIGHTEST_AREAL["PET"])
    can = dict(shape="can", diameter=2.6, height=4.8, mass=0.4)
    slick = attempt(user(name="can-slick", material="slick", **can), "Front-Wrap")
    grippy = attempt(user(name="can-grippy", material="grippy", **can), "Front-Wrap")
    assert grippy.success, grippy.detail
    assert not slick.success and slick.cause == "slip", slick.detail


def test_a_load_beyond_the_arm_torque_limits_is_an_overload():
    # 1.5 kg (3.3 lb, three times the rated payload) held by a full-strength grip; a
    # 2 mm plastic wall, so that the squeeze does not crush it first.
    heavy = user(
        name="heavy-can",
        shape="can",
        diameter=2.6,
        height=4.8,
        mass=1.5,
        material="polypropylene",
        wall=0.08,
    )
    out = attempt(heavy, "Front-Wrap", grip_n=20.0)
    assert not out.success and out.cause == "overload", out.detail
    light = attempt(
        user(name="light-can", shape="can", diameter=2.6, height=4.8, mass=0.3), "Front-Wrap"
    )
    assert light.success, light.detail


def test_a_squeeze_above_the_crush_force_crushes_the_foam_cup():
    referee = Referee()
    foam = referee.resolve("coffee-cup-8oz")
    assert foam.surface.name == "polystyrene foam"
    assert referee.attempt(foam, "Front-Wrap", 0).success  # the default grip holds it
    world = referee.world(foam)
    world.place_object()
    hard = run_grasp(world, "Front-Wrap", 0, referee.sighting(foam), grip_n=16.0)
    assert not hard.success and hard.cause == "crushed", hard.detail
    assert hard.max_pad_force_n > foam.surface.crush_n


@pytest.mark.parametrize("width_mm", (13, 55))
def test_the_closing_ends_at_the_stall_with_the_squeeze_the_full_ramp_gives(width_mm, monkeypatch):
    # Ending the command ramp once the fingers stall at the force limit changes nothing
    # the referee sees; it only skips the ramp's idle rest.
    box = user(name=f"slab-{width_mm}", shape="box", size=[3.5, width_mm / 25.4, 2.0], mass=0.03)
    stalled = attempt(box, "Front-Wrap")
    monkeypatch.setattr(phases, "STALL_UPDATES", 10**6)  # the ramp runs to its end
    full = attempt(box, "Front-Wrap")
    assert stalled.success and full.success
    assert stalled.steps < full.steps
    for a, b in zip(stalled.pad_forces_n, full.pad_forces_n):
        assert a == pytest.approx(b, rel=0.01)
    assert stalled.lift_height == pytest.approx(full.lift_height, abs=1e-4)
    assert stalled.drift_mm == pytest.approx(full.drift_mm, abs=0.1)


def test_a_can_wider_than_the_gripper_is_pushed_not_grasped():
    # The 4.5 in can: the gripper opens 89 mm (3.5 in).
    wide = user(name="wide-can", shape="can", diameter=4.5, height=5.0, mass=0.05)
    referee = Referee(user_objects=[wide])
    outs = [referee.attempt(wide, "Front-Wrap", t) for t in (0, 90, 180, 270)]
    assert not any(o.success for o in outs)
    assert {o.cause for o in outs} <= {"pushed", "jam"}
    assert any(o.cause == "pushed" and o.pushed_mm > 10.0 for o in outs)


def test_a_hand_that_lands_on_a_closed_top_jams():
    out = Referee().attempt("closed-box-10x10x10", "Top-Pinch", 0)
    assert out.cause == "jam" and out.pushed_mm < 10.0, out.detail


def test_fingers_closing_beside_the_object_miss_it():
    # Top-Vert-Grip over an open box lying on its back closes inside it, on nothing.
    out = Referee().attempt("open-box-lying-up", "Top-Vert-Grip", 0)
    assert out.cause == "missed" and out.fingers == (False, False), out.detail


def test_a_can_that_rolls_off_before_the_fingers_close_rolled_away():
    # A lying can already rolling (8 rad/s about its axis) when the robot reaches for it:
    # the hand never touches it, and it is gone when the fingers close.
    can = user(name="roller", shape="can", diameter=2.6, height=4.8, placement="lying", mass=0.05)
    referee = Referee(user_objects=[can])
    world = referee.world(can)
    sighting = referee.sighting(can)
    world.place_object()
    va = int(world.model.joint("object_free").dofadr[0])
    world.data.qvel[va + 3 : va + 6] = (0.0, 0.0, 8.0)  # body frame: about its own axis
    out = run_grasp(world, "Top-Hor-Grip", 0, sighting)
    assert not out.success and out.cause == "roll-away", out.detail
    assert out.fingers == (False, False)


def test_every_cause_is_named():
    assert set(CAUSES) == {
        "pushed",
        "jam",
        "crushed",
        "missed",
        "roll-away",
        "knock-over",
        "overload",
        "slip",
    }


def test_noise_draws_are_reproducible_and_memo_keys_on_them():
    noise = GraspNoise()
    a = np.random.default_rng(7)
    b = np.random.default_rng(7)
    assert perturbed_placement((0, 0, 0), noise, a) == perturbed_placement((0, 0, 0), noise, b)
    assert draw_error(noise, a) == draw_error(noise, b)
    assert draw_error(None, a).is_zero and perturbed_placement((1, 2, 3), None, a) == (1, 2, 3)
    with pytest.raises(ValueError, match="placement_yaw"):
        GraspNoise(placement_yaw="sideways")
    referee = Referee()
    first = referee.attempt(
        "soda-can-upright", "Front-Wrap", 0, noise=noise, rng=np.random.default_rng(3)
    )
    again = referee.attempt(
        "soda-can-upright", "Front-Wrap", 0, noise=noise, rng=np.random.default_rng(3)
    )
    assert again is first and referee.simulated == 1  # the same perturbed start state
    other = referee.attempt(
        "soda-can-upright", "Front-Wrap", 0, noise=noise, rng=np.random.default_rng(4)
    )
    assert referee.simulated == 2 and other is not first
    # Replaying a perturbed attempt from its drawn state ends the same way.
    placement, error = referee.draw(noise=noise, rng=np.random.default_rng(3))
    replay = referee.replay("soda-can-upright", "Front-Wrap", 0, None, placement, error)
    assert (replay.success, replay.cause) == (first.success, first.cause)
