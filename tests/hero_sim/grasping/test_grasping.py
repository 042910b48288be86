"""Physics-grasp tests: Table 7's grasps succeed, the paper's failures fail, stably.

Table 7 is test data here: the tests compare what physics does against it.
"""

from __future__ import annotations

import mujoco
import pytest

from cslearn.errors import UnknownNameError
from hero_sim.grasping.controllers import get_procedure, run_grasp
from hero_sim.grasping.phases import MIN_LIFT
from hero_sim.grasping.table5 import APPROACHES, GRASPS, PROCEDURES
from hero_sim.world.catalog import CATALOG
from tests.paper_data import TABLE7

pytestmark = pytest.mark.physics  # MuJoCo simulations

NO_GRAB_OBJECTS = ("closed-box-11x9x12", "closed-box-10x10x10", "open-box-lying-down")
LISTED = [(slug, proc) for slug, procs in TABLE7.items() for proc in procs if proc != "No-Grab"]
MAX_PENETRATION = 0.003  # m: "under a few millimetres"


@pytest.fixture(scope="module")
def referee(shared_referee):
    return shared_referee


def first_success(referee, slug, procedure):
    """The first approach orientation from which ``procedure`` lifts ``slug``, or None."""
    for theta in APPROACHES:
        if referee.attempt(slug, procedure, theta).success:
            return theta
    return None


def test_table7_covers_every_catalog_object():
    assert set(TABLE7) == set(CATALOG)


@pytest.mark.parametrize("slug,procedure", LISTED, ids=[f"{s}:{p}" for s, p in LISTED])
def test_every_table7_grasp_succeeds_in_physics(referee, slug, procedure):
    theta = first_success(referee, slug, procedure)
    assert theta is not None, {t: referee.attempt(slug, procedure, t).detail for t in APPROACHES}
    outcome = referee.attempt(slug, procedure, theta)
    # Success is the physical state the issue defines, not a flag.
    assert outcome.fingers == (True, True) and outcome.touches == (True, True)
    assert outcome.perceived  # the robot's own touch sensors agree
    assert outcome.lift_height >= MIN_LIFT
    assert outcome.held_time >= 2.0
    assert outcome.drift_mm <= 10.0 and outcome.drift_deg <= 10.0


@pytest.mark.parametrize("slug", NO_GRAB_OBJECTS)
def test_nothing_picks_up_the_no_grab_objects(referee, slug):
    sets = referee.success_set(slug)
    assert sets == {theta: [] for theta in APPROACHES}
    assert referee.verify_no_grab(slug)
    causes = {o.cause for res in referee.outcomes(slug).values() for o in res.values()}
    assert causes <= {"pushed", "jam", "missed", "slip", "knock-over", "roll-away"}


def test_front_wrap_across_a_lying_can_fails(referee):
    # At 90 deg the robot faces the can's 4.8 in side: too long for a 3.5 in grip.
    for theta in (90, 270):
        outcome = referee.attempt("soda-can-lying", "Front-Wrap", theta)
        assert not outcome.success
        assert outcome.cause in ("pushed", "roll-away", "knock-over", "jam", "missed")


def test_upside_down_tumbler_top_pinch_jams_but_top_vert_grip_works(referee):
    for theta in APPROACHES:
        outcome = referee.attempt("tumbler-20oz-upside-down", "Top-Pinch", theta)
        assert not outcome.success and outcome.cause == "jam", outcome.detail
    assert first_success(referee, "tumbler-20oz-upside-down", "Top-Vert-Grip") is not None


@pytest.mark.parametrize("slug", ("closed-box-2x2x2", "closed-box-10x10x10", "closed-box-11x9x12"))
def test_top_pinch_fails_on_closed_boxes(referee, slug):
    for theta in APPROACHES:
        assert not referee.attempt(slug, "Top-Pinch", theta).success


def test_every_simulation_so_far_stayed_stable(referee):
    # Runs after the tests above (file order), over every attempt they simulated.
    outcomes = list(referee._memo.values())
    assert len(outcomes) > 100
    for outcome in outcomes:
        assert outcome.warnings == {}, outcome
        assert outcome.max_penetration < MAX_PENETRATION, outcome


@pytest.mark.parametrize("slug", sorted(CATALOG))
def test_objects_rest_still_on_the_floor(referee, slug):
    """Placed at rest at odd yaws, an object stays put: no hop, no sinking."""
    world = referee.world(slug)
    m, d = world.model, world.data
    for yaw in (7.0, 67.0, 137.0, 251.0):
        world.place_object(0.02, -0.01, yaw)
        rest = world.object_qpos
        deepest = 0.0
        for _ in range(50):
            mujoco.mj_step(m, d, nstep=10)
            if d.ncon:
                deepest = max(deepest, -float(d.contact.dist[: d.ncon].min()))
        assert abs(world.object_qpos[2] - rest[2]) < 0.002, yaw
        assert deepest < 0.001, yaw


def test_the_object_is_held_by_contact_alone(referee):
    model = referee.world("soda-can-upright").model
    obj = model.body("object").id
    # The only equality constraint couples the two finger joints.
    assert model.neq == 1
    assert model.eq_type[0] == mujoco.mjtEq.mjEQ_JOINT
    finger_joints = {model.joint("finger_left").id, model.joint("finger_right").id}
    assert {int(model.eq_obj1id[0]), int(model.eq_obj2id[0])} == finger_joints
    assert model.body_jntnum[obj] == 1 and model.nmocap == 0


def test_a_grasp_is_deterministic_and_the_memo_is_a_real_run(referee):
    memo = referee.attempt("soda-can-upright", "Front-Wrap", 0)
    world = referee.world("soda-can-upright")
    world.place_object()
    again = run_grasp(world, "Front-Wrap", 0, referee.sighting("soda-can-upright"))
    assert again == memo
    assert memo.steps > 1000 and memo.sim_time == pytest.approx(memo.steps * 0.002)


def test_no_grab_does_nothing(referee):
    world = referee.world("soda-can-upright")
    world.place_object()
    outcome = run_grasp(world, "No-Grab", 0, referee.sighting("soda-can-upright"))
    assert not outcome.success and outcome.sim_time == 0.0 and outcome.steps == 0


def test_procedures_are_table5():
    assert GRASPS == ("Front-Pinch", "Front-Wrap", "Top-Pinch", "Top-Vert-Grip", "Top-Hor-Grip")
    assert {n: p.seconds for n, p in PROCEDURES.items()} == {
        "Front-Pinch": 45,
        "Front-Wrap": 60,
        "Top-Pinch": 63,
        "Top-Vert-Grip": 80,
        "Top-Hor-Grip": 80,
        "No-Grab": 0,
    }
    # Top-Vert-Grip and Top-Hor-Grip differ only in how the fingers are turned.
    vert, hor = PROCEDURES["Top-Vert-Grip"], PROCEDURES["Top-Hor-Grip"]
    assert vert.approach == hor.approach == "top" and vert.roll != hor.roll
    with pytest.raises(UnknownNameError, match="Front-Wrap"):
        get_procedure("Side-Grab")


def test_arm_offsets_of_the_wrong_length_are_refused(referee):
    """Five arm joints, five tracking offsets: a shorter tuple is a clear error, not a
    silent broadcast or an index error deep in the controller."""
    from hero_sim.grasping.noise import ExecutionError

    world = referee.world("soda-can-upright")
    world.place_object()
    error = ExecutionError(base=(0.0, 0.0, 0.0), joints=(0.002,))
    with pytest.raises(ValueError, match="5 joint values"):
        run_grasp(world, "Front-Wrap", 0, referee.sighting("soda-can-upright"), error=error)
    world.place_object()
