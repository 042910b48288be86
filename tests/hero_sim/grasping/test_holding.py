"""Grasps judged as a robotics reviewer would: centring by the real wrist sonar, a referee
that judges holding, and crushing that follows the wall and the load. Mostly on user
objects nobody tuned for, at yaws and offsets nobody picked for them.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from hero_sim.grasping import attempt as attempt_module
from hero_sim.grasping import controllers
from hero_sim.grasping.controllers import run_grasp
from hero_sim.grasping.crush import WallLoad, yield_force
from hero_sim.grasping.noise import ExecutionError, GraspNoise
from hero_sim.grasping.phases import LIFT
from hero_sim.grasping.referee import Referee
from hero_sim.grasping.scans import scanner_for
from hero_sim.grasping.table5 import APPROACHES, GRASPS
from hero_sim.units import in_to_m
from hero_sim.world.catalog import get_object, object_from_table

pytestmark = pytest.mark.physics  # MuJoCo simulations


def user(**table):
    return object_from_table(table, "test.toml", "objects[0]")


def can(diameter: float, **extra):
    return user(name=f"can-{diameter}", shape="can", diameter=diameter, height=4.8, **extra)


def trials(spec, procedure: str, n: int, seed: int, noise=None):
    """``n`` perturbed attempts (random yaw, random approach) on ``spec``."""
    referee = Referee(user_objects=[spec])
    noise = noise or GraspNoise(placement_yaw="random")
    rng = np.random.default_rng(seed)
    return [
        referee.attempt(spec, procedure, float(rng.choice(APPROACHES)), noise=noise, rng=rng)
        for _ in range(n)
    ]


# ------------------------------------------------------------------ centring
def test_centring_pings_the_sonar_cone_never_an_exact_ray(monkeypatch):
    box = user(name="tray", shape="box", size=[3.0, 2.2, 1.6], mass=0.05)
    referee = Referee(user_objects=[box], placement=(0.03, -0.02, 21.0))
    sighting = referee.sighting(box)

    def no_exact_ray(*args, **kwargs):
        raise AssertionError("a pre-grasp scan cast an exact ray")

    monkeypatch.setattr(mujoco, "mj_ray", no_exact_ray)
    world = referee.world(box)
    world.place_object(*referee.placement)
    out = run_grasp(world, "Front-Wrap", 90, sighting)
    assert out.success, out.detail


@pytest.mark.parametrize("yaw", [13.0, 97.0, 271.0])
def test_centring_takes_out_most_of_the_base_error(yaw):
    """The base stands 6 mm off where it believes (and 0.8 deg turned): the sonar's
    centring leaves the hand within a few millimetres of the object's centre line."""
    box = user(name="brick", shape="box", size=[2.4, 2.0, 2.5], mass=0.1)
    referee = Referee(user_objects=[box], placement=(0.05, 0.04, yaw))
    error = ExecutionError(base=(0.0045, -0.004, 0.014))
    out = referee.attempt(box, "Front-Wrap", 0, placement=referee.placement, error=error)
    assert out.centre_error_mm < 4.0, out  # the 0.3 in scan steps bound what it resolves
    noisy = referee.attempt(
        box,
        "Front-Wrap",
        0,
        placement=referee.placement,
        error=ExecutionError(base=error.base, sonar_seed=12345),
    )
    assert noisy.centre_error_mm < 5.0, noisy


def _centring_off(_scanner, sighting, _theta, _height):
    """A stand-in for the sonar's centring that keeps vision's centre as it is."""
    return sighting, 0.0


@pytest.mark.parametrize("lateral_mm, along_mm", [(7.0, 4.0), (-5.0, -3.0), (0.0, 6.0)])
def test_centre_error_is_the_true_offset_of_the_hand(monkeypatch, lateral_mm, along_mm):
    """With the sonar's centring switched off, the base standing off where it believes by
    a known amount puts the hand that far off the object's centre line: the attempt's
    centre_error_mm is the offset across the approach (the part along it does not count),
    to within what noise-free vision and the arm's servos leave (under 1 mm)."""
    box = user(name="block", shape="box", size=[2.0, 2.6, 2.2], mass=0.1)
    referee = Referee(user_objects=[box], placement=(0.02, -0.03, 13.0))
    sighting = referee.sighting(box)
    theta = 90.0
    u = sighting.direction(theta)
    heading = np.arctan2(-u[1], -u[0])
    lateral = np.array([-np.sin(heading), np.cos(heading)])
    dx, dy = (lateral_mm * lateral + along_mm * u) / 1000.0
    error = ExecutionError(base=(float(dx), float(dy), 0.0))
    monkeypatch.setattr(controllers, "centre_on_object", _centring_off)
    out = referee.attempt(box, "Front-Wrap", theta, placement=referee.placement, error=error)
    assert out.centre_error_mm is not None, out
    assert out.centre_error_mm == pytest.approx(abs(lateral_mm), abs=1.0), out
    monkeypatch.undo()
    fresh = Referee(user_objects=[box], placement=referee.placement)  # (not the memo's)
    centred = fresh.attempt(box, "Front-Wrap", theta, placement=fresh.placement, error=error)
    # The sonar's centring takes most of a large offset out (0.3 in scan steps).
    if abs(lateral_mm) > 5.0:
        assert centred.centre_error_mm < abs(lateral_mm) - 2.0, centred


def test_an_attempt_that_never_closes_has_no_centre_error():
    """A box wider than the opening is pushed before the fingers close: no centring error
    is reported for it (there was no closing to measure it at)."""
    wide = user(name="wide-box", shape="box", size=[5.0, 5.0, 3.0], mass=0.3)
    out = Referee(user_objects=[wide]).attempt(wide, "Front-Wrap", 0.0)
    assert not out.success and out.cause in ("pushed", "jam"), out
    assert out.centre_error_mm is None


def test_the_scans_carry_the_sonar_noise_of_their_seed():
    """Seeded scans repeat exactly; another seed reads differently; no seed is the
    ideal beam, which reads the same every time."""
    box = user(name="crate", shape="box", size=[3.0, 3.0, 2.0], mass=0.1)
    referee = Referee(user_objects=[box], placement=(0.01, 0.02, 13.0))
    sighting = referee.sighting(box)
    world = referee.world(box)
    world.place_object(*referee.placement)
    xy = np.c_[np.linspace(-0.08, 0.08, 40), np.zeros(40)] + np.asarray(sighting.center)

    def read(seed):
        error = ExecutionError(base=(0.003, 0.002, 0.01), sonar_seed=seed)
        return scanner_for(world, sighting, 0.0, error).line(xy, 0.25)

    a, b, c = read(1), read(1), read(2)
    assert np.array_equal(a[0], b[0], equal_nan=True)
    assert not np.array_equal(a[0], c[0], equal_nan=True)
    ideal = [read(None)[0] for _ in range(2)]
    assert np.array_equal(*ideal, equal_nan=True)
    seen = ideal[0][np.isfinite(ideal[0])]
    assert seen.max() == pytest.approx(in_to_m(2.0), abs=0.004)  # the box's top


def test_success_falls_as_clearance_runs_out():
    """The gripper opens 3.5 in. A can wider than that is never held; one with under
    1 mm of clearance per side fails often, where one as wide as a soda can rarely does
    (the figures over more trials: docs/results.md)."""
    wide = trials(can(3.6), "Front-Wrap", 10, seed=3)
    assert not any(o.success for o in wide)
    tight = trials(can(3.43), "Front-Wrap", 20, seed=4)
    soda = trials(can(2.6), "Front-Wrap", 20, seed=5)
    assert sum(o.success for o in soda) >= 18
    assert sum(o.success for o in tight) <= 15
    assert all(o.centre_error_mm < 8.0 for o in soda if o.centre_error_mm is not None)


# ------------------------------------------------------------------ holding
def test_a_bowl_hanging_by_its_rim_is_held():
    """Pinched at its rim a wide bowl swings down: its base rises well under the hand's
    3 in. It is held, and the robot's touch sensors say so too."""
    bowl = user(
        name="bowl", shape="cup", top_diameter=6.0, bottom_diameter=3.0, height=3.5, mass=0.15
    )
    referee = Referee(user_objects=[bowl], placement=(0.02, -0.03, 13.0))
    outs = [referee.attempt(bowl, "Top-Pinch", t) for t in (0, 90)]
    assert all(o.success for o in outs), [o.detail for o in outs]
    assert all(o.lift_height < LIFT - in_to_m(0.5) for o in outs)
    assert all(o.perceived for o in outs)


def test_a_heavy_can_that_sags_is_held():
    """0.7 kg, half again the arm's rated payload, in a stiff-walled can gripped at full
    strength: the arm sags under it, so the can rises less than a light one, and it is
    still held."""
    heavy = can(2.6, mass=0.7, material="polypropylene", wall=0.08)
    light = can(2.61, mass=0.1, material="polypropylene", wall=0.08)
    referee = Referee(user_objects=[heavy, light], placement=(0.0, 0.0, 33.0))
    outs = []
    for spec in (heavy, light):
        world = referee.world(spec)
        world.place_object(*referee.placement)
        outs.append(run_grasp(world, "Front-Wrap", 0, referee.sighting(spec), grip_n=20.0))
    assert outs[0].success, outs[0].detail
    assert outs[0].lift_height < outs[1].lift_height - in_to_m(0.25)  # it sagged


def test_touches_are_checked_after_every_physics_step_until_the_closing(monkeypatch):
    box = user(name="block", shape="box", size=[2.0, 2.0, 2.0], mass=0.1)
    referee = Referee(user_objects=[box])
    world = referee.world(box)
    sighting = referee.sighting(box)
    world.place_object()
    calls = []
    steps_at_close = []
    note = attempt_module.GraspRun.start_closing

    def closing(self):
        steps_at_close.append(self.steps)
        note(self)

    monkeypatch.setattr(attempt_module.GraspRun, "start_closing", closing)
    contacts = attempt_module.contacts_for(world)
    real = contacts.note_touch
    monkeypatch.setattr(contacts, "note_touch", lambda d: calls.append(1) or real(d))
    out = run_grasp(world, "Top-Hor-Grip", 0, sighting)
    assert out.success, out.detail
    assert steps_at_close and len(calls) == steps_at_close[0]


# ------------------------------------------------------------------- crushing
def test_a_wall_yields_at_a_force_growing_with_its_thickness_squared():
    cup = get_object("coffee-cup-8oz")
    assert yield_force(cup) == pytest.approx(cup.surface.crush_n)  # its reference wall
    thin = user(
        name="thin-cup",
        shape="cup",
        top_diameter=3.5,
        bottom_diameter=2.1,
        height=3.1,
        material="polystyrene foam",
        wall=0.045,
    )
    assert yield_force(thin) == pytest.approx(cup.surface.crush_n / 4)
    assert yield_force(thin, 1.1) == pytest.approx(1.1 * yield_force(thin))


def test_a_one_step_spike_is_not_a_sustained_load():
    load = WallLoad(dt=0.01)
    load.add((30.0, 0.0, 0.0))  # one 10 ms sample at 30 N
    for _ in range(30):
        load.add((8.0, 8.0, 0.0))
    assert load.peak < 0.5 * 30.0
    steady = WallLoad(dt=0.01)
    for _ in range(30):
        steady.add((8.0, 8.0, 4.0))
    assert steady.peak == pytest.approx(10.0, rel=0.01)  # squeeze + half the weight


def test_more_content_never_crushes_less():
    """One foam cup design holding more and more (up to what it can hold): trial by
    trial (the same placement, errors and wall strength), a cup crushed with some content
    is crushed with more."""
    crushed = []
    for mass in (0.05, 0.25, 0.45, 0.65):
        cup = user(
            name=f"foam-{mass}",
            shape="cup",
            top_diameter=3.4,
            bottom_diameter=2.6,
            height=6.0,
            material="polystyrene foam",
            wall=0.09,
            mass=mass,
        )
        outs = trials(cup, "Front-Wrap", 12, seed=7)
        crushed.append([o.cause == "crushed" for o in outs])
    for less, more in zip(crushed, crushed[1:]):
        assert all(b for a, b in zip(less, more) if a), crushed
    assert not any(crushed[0]) and any(crushed[-1]), crushed


def test_crushing_rises_smoothly_with_grip_force():
    """No cliff: between two grip forces 5 % apart, never do (almost) all trials flip."""
    cup = get_object("coffee-cup-8oz")
    referee = Referee()
    share = []
    noise = GraspNoise(placement_yaw="random")
    for grip in (11.0, 11.55, 12.1, 12.7, 13.35, 14.0):
        rng = np.random.default_rng(11)
        n = 0
        for _ in range(10):
            placement, error = referee.draw(noise=noise, rng=rng)
            world = referee.world(cup)
            world.place_object(*placement)
            out = run_grasp(
                world, "Front-Wrap", 0, referee.sighting(cup, placement), error=error, grip_n=grip
            )
            n += out.cause == "crushed"
        share.append(n / 10)
    assert share[0] <= 0.2 and share[-1] >= 0.8, share
    assert all(b - a <= 0.8 for a, b in zip(share, share[1:])), share


# ------------------------------------------------- the robot's view agrees
def test_touch_sensors_agree_with_the_referee_on_unseen_objects():
    objects = [
        user(name="mug", shape="cup", top_diameter=3.2, bottom_diameter=2.8, height=3.8),
        user(name="jar", shape="can", diameter=2.9, height=4.0, material="PET", wall=0.03),
        user(name="rod", shape="box", size=[8.0, 1.0, 1.0], placement="lying", mass=0.08),
        user(name="tray", shape="open-box", size=[6.0, 4.0, 1.5], mass=0.1),
        user(name="tin", shape="can", diameter=3.1, height=2.0, placement="lying"),
    ]
    referee = Referee(user_objects=objects, placement=(0.03, -0.04, 21.0))
    outs = [referee.attempt(o, p, t) for o in objects for p in GRASPS for t in (0, 90)]
    agree = sum(o.perceived == o.success for o in outs)
    assert agree >= len(outs) - 1, [
        (o.procedure, o.theta_deg, o.success, o.detail) for o in outs if o.perceived != o.success
    ]
    assert any(o.success for o in outs) and not all(o.success for o in outs)
