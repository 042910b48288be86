"""The phases of one grasp attempt, in the order they run: :func:`approach`, :func:`close`,
:func:`lift`, :func:`carry`, and the verdict on the carry (:func:`judge`).

Each phase drives a :class:`~hero_sim.grasping.attempt.GraspRun` and either returns the
attempt's :class:`~hero_sim.grasping.outcome.GraspOutcome` (the attempt ended there) or
hands what the next phase needs on. :class:`Verdicts` writes the outcome from the run's
state. The rules judged are the module docstring's of
:mod:`hero_sim.grasping.controllers`.
"""

from __future__ import annotations

import math

import numpy as np

from hero_sim.units import in_to_m
from hero_sim.world.scene import mujoco_warnings

from .attempt import CONTROL_STEPS, PUSH_DEG, PUSH_MM, T_SETTLE, GraspRun, segment, smooth
from .contacts import Look
from .outcome import GraspOutcome

LIFT = in_to_m(3.0)  # the hand rises this far
MIN_LIFT = in_to_m(2.0)  # the robot takes a hand that rose this far as lifted (perceived)
HOLD_S = 2.0  # seconds the object must stay in the hand while carried
CARRY_YAW = 0.35  # rad the shoulder swings toward the waste box while carrying
CARRY_CHECKS = 20  # checks of the object in the hand over the carry (every 0.1 s)
DRIFT_MM = 10.0  # allowed drift of the object relative to the hand over the carry
DRIFT_DEG = 10.0
JAM_MM = 12.0  # a hand this far short of its grasp pose (relative to the object), touching it
CLOSE_SPEED = 0.07  # m/s per finger: the fingers' closing speed
CLOSE_PAST = -0.01  # m: the closing command ends this far past fully closed
STALL_UPDATES = 3  # updates in a row the fingers must be stalled for the closing to end
# Phase durations (s of simulated time).
T_TRAVEL, T_APPROACH, T_SQUEEZE, T_LIFT = 0.5, 0.7, 0.15, 0.6


class Verdicts:
    """Writes the :class:`GraspOutcome` of one attempt from its run's state.

    Args:
        run: the attempt's run.
        procedure, theta_deg: what is attempted.
        grip: the commanded grip force per pad (N).
        wall_yield: the load (N) of one finger at which the object's wall gives
            (:func:`hero_sim.grasping.crush.yield_force`).
    """

    def __init__(
        self, run: GraspRun, procedure: str, theta_deg: float, grip: float, wall_yield: float
    ):
        self.run, self.procedure, self.theta_deg, self.grip = run, procedure, theta_deg, grip
        self.wall_yield = wall_yield
        self.pushed = (0.0, 0.0)  # how far (mm, deg) the object moved before the closing
        # The hand's true offset from the object's centre when the fingers close (None
        # until they do).
        self.centre_error_mm: float | None = None

    def crushed(self) -> bool:
        """A finger's sustained load on the wall has exceeded its yield force."""
        wall = self.run.wall
        return wall is not None and wall.peak > self.wall_yield

    def outcome(
        self,
        success: bool,
        cause: str | None,
        detail: str,
        held: float = 0.0,
        drift: tuple[float, float] = (0.0, 0.0),
        look: Look | None = None,
        force: tuple[float, float] = (0.0, 0.0),
        perceived: bool = False,
    ) -> GraspOutcome:
        """The outcome, with what the run measured up to now."""
        run = self.run
        seen = look if look is not None else Look()
        return GraspOutcome(
            success,
            cause,
            run.rise(),
            run.time,
            run.depth,
            procedure=self.procedure,
            theta_deg=self.theta_deg,
            held_time=held,
            drift_mm=drift[0],
            drift_deg=drift[1],
            touches=(seen.left_sensor, seen.right_sensor),
            warnings=mujoco_warnings(run.d),
            steps=run.steps,
            detail=detail,
            grip_n=self.grip,
            pad_force_n=0.5 * (force[0] + force[1]),
            pad_forces_n=(float(force[0]), float(force[1])),
            max_pad_force_n=run.max_force,
            pushed_mm=self.pushed[0],
            pushed_deg=self.pushed[1],
            fingers=(seen.left, seen.right),
            perceived=perceived,
            centre_error_mm=self.centre_error_mm,
            wall_load_n=0.0 if run.wall is None else float(run.wall.peak),
            wall_yield_n=self.wall_yield,
        )

    def crush(self, **measured) -> GraspOutcome:
        """The ``crushed`` outcome."""
        run = self.run
        load = 0.0 if run.wall is None else run.wall.peak
        detail = (
            f"a finger loaded the wall with {load:.1f} N (squeeze and friction) where it "
            f"gives at {self.wall_yield:.1f} N"
        )
        return self.outcome(False, "crushed", detail, **measured)


def not_held_cause(run: GraspRun) -> str:
    """Why an object that is not in the hand got away."""
    if run.tilt() > 30.0:
        return "knock-over"
    if run.moved() > 0.03:
        return "roll-away"
    return "missed"


def approach(run: GraspRun, verdicts: Verdicts) -> GraspOutcome | None:
    """Settle, carry the hand to the grasp pose (over the object first for top grasps)
    and settle again; the attempt ends ``pushed`` or ``jam`` here, else None. Whether the
    hand touched the object is checked after every physics step."""
    plan, d, robot = run.plan, run.d, run.robot
    run.settle(plan.start, T_SETTLE)
    if plan.via is not None:
        run.move(plan.start, plan.via, T_TRAVEL)
    blocked = run.approach(plan.via if plan.via is not None else plan.start, plan.grasp, T_APPROACH)
    if not blocked and not run.pushed:
        run.settle(plan.grasp, T_SETTLE)
    seen = run.look()
    pushed = verdicts.pushed = (run.moved() * 1000.0, run.tilt())
    touched = run.contacts.touched or seen.robot
    if touched and (pushed[0] > PUSH_MM or pushed[1] > PUSH_DEG):
        return verdicts.outcome(
            False,
            "pushed",
            f"the hand pushed the object {pushed[0]:.1f} mm and tilted it {pushed[1]:.1f} deg "
            "before the fingers closed",
            look=seen,
        )
    # Judged against the object: where the grasp pose is now that the object has moved.
    short = float(np.linalg.norm(d.site_xpos[robot.pinch_site] - run.follow(plan.grasp)))
    if (blocked or seen.robot) and short > JAM_MM / 1000.0:
        what = "the object" if seen.robot else "the floor"
        return verdicts.outcome(
            False,
            "jam",
            f"the hand was blocked by {what} {short * 1000:.0f} mm short of the grasp pose",
            look=seen,
        )
    return None


def close(run: GraspRun, verdicts: Verdicts) -> tuple[GraspOutcome | None, tuple[float, float]]:
    """Close the fingers and let the squeeze settle: ``(outcome or None, pad forces)``.

    The fingers close at a finite speed to past closed; the force limit sets the
    squeeze. Like a current-limited gripper motor, the closing ends once the fingers
    stall (at the force limit, or fully closed): the command then jumps to its end, which
    keeps the servo saturated, so the squeeze is the same as if the ramp had run on. The
    attempt ends ``crushed`` or with the object not in the fingers here.
    """
    plan, d = run.plan, run.d
    verdicts.centre_error_mm = run.centre_error() * 1000.0
    run.start_closing()
    act = run.robot.gripper_actuator
    n_close = run.updates_for((plan.opening - CLOSE_PAST) / CLOSE_SPEED)
    limit = 2.0 * verdicts.grip
    still = 0
    for k in range(n_close):
        d.ctrl[act] = plan.opening + (CLOSE_PAST - plan.opening) * (k + 1) / n_close
        run.step(1, lambda _k: (plan.grasp, 0.0))
        if k % 10 == 9:
            run.look()
        still = still + 1 if run.stalled(act, limit) else 0
        if still >= STALL_UPDATES:
            d.ctrl[act] = CLOSE_PAST
            break
    run.step(run.updates_for(T_SQUEEZE), lambda k: (plan.grasp, 0.0))
    seen = run.look()
    force = run.squeeze()
    if verdicts.crushed():
        return verdicts.crush(look=seen, force=force), force
    if not (seen.left or seen.right):
        detail = "the fingers closed on nothing of the object"
        return verdicts.outcome(False, not_held_cause(run), detail, look=seen), force
    return None, force


def lift(
    run: GraspRun, verdicts: Verdicts, force: tuple[float, float]
) -> tuple[GraspOutcome | None, np.ndarray]:
    """Lift the hand straight up :data:`LIFT`: ``(outcome or None, the hand's goal at
    the top)``. The attempt ends ``overload`` here when the object is in the fingers but
    still on the floor and the hand could not rise :data:`MIN_LIFT` (the arm's torque
    limits cannot raise the load), or ``crushed``."""
    plan, d = run.plan, run.d
    top = plan.grasp + np.array([0.0, 0.0, LIFT])
    n_lift = run.updates_for(T_LIFT)
    rising = segment(plan.grasp, top)
    seen = Look()
    for chunk in range(3):
        run.step(
            n_lift // 3,
            lambda k, c0=chunk: (rising(smooth((c0 * (n_lift // 3) + k) / n_lift)), 0.0),
        )
        seen = run.look()
    run.squeeze()
    if verdicts.crushed():
        return verdicts.crush(look=seen, force=force), top
    hand_rise = float(d.site_xpos[run.robot.pinch_site][2] - plan.grasp[2])
    if (seen.left or seen.right) and seen.grounded and hand_rise < MIN_LIFT:
        return (
            verdicts.outcome(
                False,
                "overload",
                f"the hand rose only {hand_rise / 0.0254:.1f} in with the object in its "
                "fingers and on the floor: the arm's torque limits cannot lift it",
                look=seen,
                force=force,
            ),
            top,
        )
    return None, top


def carry(run: GraspRun, top: np.ndarray) -> tuple[float, tuple[float, float], Look]:
    """Hold while carrying toward the waste box: swing the shoulder for :data:`HOLD_S`,
    checking the object in the hand :data:`CARRY_CHECKS` times. Returns ``(seconds held,
    (worst drift mm, deg), the last look)``; the carry stops at the first check that
    finds the object not held.

    Held means: off the floor (no contact with anything but the robot), touched by both
    fingers, and moving with the hand (drift under :data:`DRIFT_MM` and
    :data:`DRIFT_DEG` relative to the hand since the carry began). How high the object
    is, and how it is tilted, do not matter: a heavy load sags, a bowl hangs by its rim.
    """
    m, d, robot = run.m, run.d, run.robot
    waste = d.site("waste_drop").xpos
    bx, by, byaw = robot.base_pose
    bearing = math.atan2(waste[1] - by, waste[0] - bx) - byaw
    swing = math.copysign(CARRY_YAW, math.sin(bearing))
    ref_p, ref_r = run.in_hand()
    n_hold = run.updates_for(HOLD_S)
    held = 0.0
    upd = m.opt.timestep * CONTROL_STEPS
    worst_mm = worst_deg = 0.0
    seen = Look()
    for i in range(CARRY_CHECKS):
        k0 = i * n_hold // CARRY_CHECKS
        k1 = (i + 1) * n_hold // CARRY_CHECKS
        run.step(k1 - k0, lambda k, k0=k0: (top, swing * smooth((k0 + k) / n_hold)))
        seen = run.look()
        run.squeeze()
        rel_p, rel_r = run.in_hand()
        worst_mm = max(worst_mm, float(np.linalg.norm(rel_p - ref_p)) * 1000.0)
        cos_a = (np.trace(ref_r.T @ rel_r) - 1.0) / 2.0
        worst_deg = max(worst_deg, math.degrees(math.acos(min(1.0, max(-1.0, cos_a)))))
        in_hand = (
            seen.left
            and seen.right
            and not seen.grounded
            and worst_mm <= DRIFT_MM
            and worst_deg <= DRIFT_DEG
        )
        if not in_hand:
            break
        held = k1 * upd
    return held, (worst_mm, worst_deg), seen


def judge(
    run: GraspRun,
    verdicts: Verdicts,
    carried: tuple[float, tuple[float, float], Look],
    force: tuple[float, float],
) -> GraspOutcome:
    """The verdict after the carry (``carried``: :func:`carry`'s answer): success when the
    object stayed in the hand for the whole carry, else why not.

    The robot's own view (``perceived``) is its touch sensors both reading contact at the
    end with the hand up (its joints say it rose :data:`MIN_LIFT`).
    """
    held, drift, seen = carried
    hand_rise = float(run.d.site_xpos[run.robot.pinch_site][2] - run.plan.grasp[2])
    perceived = bool(seen.left_sensor and seen.right_sensor and hand_rise >= MIN_LIFT)
    if verdicts.crushed():
        return verdicts.crush(held=held, drift=drift, look=seen, force=force, perceived=perceived)
    if held >= HOLD_S - 1e-9:
        detail = (
            f"lifted {run.rise() / 0.0254:.1f} in and carried {HOLD_S:.0f} s, "
            f"drift {drift[0]:.1f} mm / {drift[1]:.1f} deg"
        )
        return verdicts.outcome(True, None, detail, held, drift, seen, force, perceived)
    if not (seen.left or seen.right) and seen.grounded:
        cause = not_held_cause(run)
        if cause == "missed":
            cause = "slip"
    elif seen.grounded and hand_rise < MIN_LIFT:
        cause = "overload"  # in the fingers, back on the floor: the arm sagged under it
    else:
        cause = "slip"
    detail = (
        f"held {held:.2f} s; rise {run.rise() / 0.0254:.1f} in, "
        f"drift {drift[0]:.0f} mm / {drift[1]:.0f} deg, fingers {(seen.left, seen.right)}, "
        f"{'on' if seen.grounded else 'off'} the floor"
    )
    return verdicts.outcome(False, cause, detail, held, drift, seen, force, perceived)
