"""Table 5's grasp procedures as scripted controllers, judged by contact physics.

Every procedure runs the same script with different hand poses:

1. **sense** -- the object's centre, major axis and near faces come from overhead vision
   (a :class:`~hero_sim.senses.vision.Sighting`). The wrist sonar, looking down from
   above -- the beam, noise and arm jitter of the Table 4 procedures, from where the
   arm really puts it (:mod:`hero_sim.grasping.scans`) -- then re-finds the object
   relative to the robot, a scan across the approach line and one along it
   (:func:`centre_on_object`), which takes out most of the base's localisation error,
   and reads its height profile along the line. No catalog dimension is read.
2. **approach pose** -- the base stands on the approach line (object-frame angle
   ``theta``) facing the object, with the pinch site 6 in from the near face, and is
   held there by its servos; the gripper opens.
3. **approach** -- front grasps slide the hand along the line into the grasp pose; top
   grasps carry it over the object and lower it. The hand stops when it presses on
   something harder than :data:`BLOCK_N` (HERO's touch sensor).
4. **close** -- the fingers close at :data:`CLOSE_SPEED`; the gripper servo's force limit
   is the procedure's grip force (twice it on the tendon), so once the pads touch they
   press with that force per pad whatever the object's width. Like a current-limited
   gripper motor, the closing ends when the fingers stall (at the force limit, or fully
   closed on nothing); the command then jumps to its end, which keeps the saturated servo
   pressing with the same force, and the squeeze settles for :data:`T_SQUEEZE`.
5. **lift** and **hold while carrying** -- the hand rises 3 in, then the arm swings
   toward the waste box for 2 s. The arm's joint torques are limited (payload), so a
   load it cannot hold sags instead of rising.

Judging is the referee's, on the physical state (causes in the order they are checked):

* ``pushed`` -- before the fingers close, the hand touched the object (checked after
  every physics step) and it moved more than 10 mm or tilted more than 5 deg from where
  it lay (the approach ends as soon as that happens);
* ``jam`` -- the hand stopped more than :data:`JAM_MM` short of its grasp pose measured
  against the object (the target moves with the object), touching it;
* ``crushed`` -- a finger's sustained load on the wall (squeeze plus friction) exceeded
  the wall's yield force, from its material and thickness (a rule on top of rigid
  contact, :mod:`hero_sim.grasping.crush`);
* ``missed``, ``roll-away``, ``knock-over`` -- after closing, no finger touches the object
  (it stayed, rolled more than 30 mm, or tipped more than 30 deg);
* ``overload`` -- the object is in the fingers but still on the floor, and the hand could
  not rise 2 in: the arm's torque limits cannot lift it;
* ``slip`` -- otherwise not held. Success is holding: for the 2 s of carrying the object
  is off the floor (touches nothing but the robot), touched by both fingers (anywhere on
  a finger) and moves with the hand (drift under 10 mm and 10 deg relative to it). How
  high it rose and how it tilts do not matter: heavy loads sag, rims hang.

A settle (before the approach, after it) ends early once every joint, the object's
too, moves slower than :data:`STILL_SPEED`. The carry is always the full :data:`HOLD_S`.

Nothing but contact forces moves the object. The robot's own view -- its finger touch
sensors both reading contact at the end, with the hand up -- is reported beside the
referee's verdict (:attr:`GraspOutcome.perceived`).

The procedures differ in hand pose (see :data:`PROCEDURES`):

* ``Front-Pinch`` -- hand level, fingers closing vertically on the thin top wall at the
  near face (an open box's edge, a lying tumbler's rim);
* ``Front-Wrap`` -- hand level, fingers closing sideways round the body, low down;
* ``Top-Pinch`` -- hand pointing down, fingers straddling the near wall's rim, closing
  along the approach;
* ``Top-Vert-Grip`` -- hand pointing down over the centre, fingers closing along the
  approach direction ("vertical" in the robot's view from above);
* ``Top-Hor-Grip`` -- the same with the fingers closing across the approach;
* ``No-Grab`` -- does nothing and takes no time.

Where it lives: the scans in :mod:`~hero_sim.grasping.scans` (:func:`centre_on_object`),
the hand poses in :mod:`~hero_sim.grasping.plan`, the stepping and watching in
:mod:`~hero_sim.grasping.attempt` (:data:`BLOCK_N`, :data:`STILL_SPEED`), the phases and
their limits in :mod:`~hero_sim.grasping.phases` (:data:`CLOSE_SPEED`, :data:`T_SQUEEZE`,
:data:`JAM_MM`, :data:`HOLD_S`), and :func:`run_grasp` here runs them in order.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from cslearn.errors import UnknownNameError

from .attempt import GraspRun
from .crush import yield_force
from .noise import ExecutionError, GraspNoise, draw_error
from .outcome import CAUSES, GraspOutcome
from .phases import Verdicts, approach, carry, close, judge, lift
from .plan import STANDOFF, GraspPlan, plan_grasp
from .scans import centre_on_object, look_height, scanner_for, sonar_profile
from .table5 import GRIP_MAX_N, PROCEDURES, GraspProcedure

__all__ = ["CAUSES", "GraspOutcome", "get_procedure", "run_grasp"]

# Where the arm stands, as reach of the pinch site from the shoulder axis at the
# approach pose (m): close to the body so the grasp pose further out stays in reach.
FRONT_START_REACH, TOP_START_REACH = 0.30, 0.22


def get_procedure(name: str) -> GraspProcedure:
    """The procedure called ``name``; :class:`UnknownNameError` lists the valid ones."""
    try:
        return PROCEDURES[name]
    except KeyError:
        raise UnknownNameError("grasp procedure", name, PROCEDURES) from None


def _real_base(believed, error: ExecutionError) -> tuple[float, float, float]:
    """The base pose the robot really has when it believes it has ``believed``."""
    bx, by, byaw = believed
    dx, dy, dyaw = error.base
    return (bx + dx, by + dy, byaw + dyaw)


def prepare(
    world, proc: GraspProcedure, theta_deg: float, sighting, err: ExecutionError, grip: float
) -> tuple[GraspPlan, tuple[float, float, float]]:
    """Sense and pose for an attempt: ``(plan, believed base pose)``.

    The shoulder stands on the approach line, the pinch site 6 in out -- where the robot
    believes it stands; it really stands off that by the localisation error. The wrist
    sonar re-finds the object (in the believed frame) and scans its top; the plan is made
    from what it found, and the robot is put (kinematically) at the plan's start with the
    gripper open and its motor's current limit set: twice the grip per pad on the tendon.
    """
    m, d, robot = world.model, world.data, world.robot
    reach = FRONT_START_REACH if proc.approach == "front" else TOP_START_REACH
    u = sighting.direction(theta_deg)
    start_xy = np.asarray(sighting.center) + (sighting.near_face(theta_deg) + STANDOFF) * u
    pivot = robot.stand_facing(start_xy, math.atan2(-u[1], -u[0]), reach)[:2]
    scanner = scanner_for(world, sighting, theta_deg, err, pivot)
    height = look_height(scanner, sighting, theta_deg)
    view, _ = centre_on_object(scanner, sighting, theta_deg, height)
    profile = sonar_profile(scanner, view, theta_deg, height)
    plan = plan_grasp(proc, view, profile, theta_deg)
    believed = robot.stand_facing(plan.start, plan.heading, reach)
    robot.set_base_pose(*_real_base(believed, err))
    q0, _ = robot.arm_ik(plan.start, plan.pitch, plan.roll, base=believed)
    robot.set_arm(np.asarray(q0) + np.asarray(err.joints))
    robot.set_gripper(plan.opening, kinematic=True)
    act = robot.gripper_actuator
    m.actuator_forcerange[act] = (-2.0 * grip, 2.0 * grip)
    mujoco.mj_forward(m, d)
    return plan, believed


def run_grasp(
    world,
    procedure: str,
    theta_deg: float,
    sighting,
    on_frame=None,
    *,
    noise: GraspNoise | None = None,
    rng: np.random.Generator | None = None,
    error: ExecutionError | None = None,
    grip_n: float | None = None,
) -> GraspOutcome:
    """Execute one grasp procedure in physics and judge it.

    The object must already be placed at rest (``world.place_object``); the robot's base
    is placed kinematically at the approach pose, everything after that is simulated.

    Args:
        world: a :class:`~hero_sim.world.scene.World` with an object.
        procedure: a name in :data:`PROCEDURES`.
        theta_deg: approach orientation in the object frame (degrees).
        sighting: overhead vision of the object as placed
            (:func:`hero_sim.senses.vision.observe`).
        on_frame: optional ``on_frame(data)``, called every ``FRAME_UPDATES`` controller
            updates (a recording's view of the motion; it must not change ``data``).
        noise, rng: execution noise (:class:`~hero_sim.grasping.noise.GraspNoise`) and
            the generator its draws come from: the base stands off its believed pose by
            a localisation error and the arm's set points carry tracking offsets. The
            robot plans in the pose it believes it has. Placement noise is the caller's
            (the object is already placed: see
            :func:`~hero_sim.grasping.noise.perturbed_placement`).
        error: an already drawn :class:`~hero_sim.grasping.noise.ExecutionError`
            (a replay of a perturbed attempt); it overrides ``noise`` and ``rng``.
        grip_n: grip force per pad (N); default the procedure's
            (:attr:`~hero_sim.grasping.table5.GraspProcedure.grip_n`).

    Returns:
        The :class:`GraspOutcome`; No-Grab returns a failure with cause ``None`` and
        zero time (it grasps nothing).
    """
    proc = get_procedure(procedure)
    if proc.approach is None:
        return GraspOutcome(
            False,
            None,
            0.0,
            0.0,
            0.0,
            procedure=proc.name,
            theta_deg=theta_deg,
            detail="No-Grab does nothing",
        )
    grip = float(proc.grip_n if grip_n is None else grip_n)
    if not (0.0 < grip <= GRIP_MAX_N):
        raise ValueError(f"grip force {grip} N per pad is outside (0, {GRIP_MAX_N}]")
    err = error if error is not None else draw_error(noise, rng)
    plan, believed = prepare(world, proc, theta_deg, sighting, err, grip)
    run = GraspRun(world, plan, on_frame, believed=believed, offsets=err.joints)
    wall_yield = yield_force(getattr(world, "obj", None), err.wall_strength)
    verdicts = Verdicts(run, proc.name, theta_deg, grip, wall_yield)
    ended = approach(run, verdicts)
    if ended is not None:
        return ended
    ended, force = close(run, verdicts)
    if ended is not None:
        return ended
    ended, top = lift(run, verdicts, force)
    if ended is not None:
        return ended
    return judge(run, verdicts, carry(run, top), force)
