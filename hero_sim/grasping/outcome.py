"""What one grasp attempt physically did: :class:`GraspOutcome` and the failure causes
(:data:`CAUSES`, judged as :mod:`hero_sim.grasping.controllers` describes)."""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class GraspOutcome:
    """The physical result of one grasp attempt.

    Attributes:
        success: the referee's verdict: the object was lifted and carried in the hand
            (see module docstring).
        cause: ``None`` on success, else one of :data:`CAUSES`.
        lift_height: the object's rise above its rest height at the end (m).
        sim_time: simulated seconds the attempt took.
        max_penetration: deepest contact involving the object seen during the attempt (m).
        procedure, theta_deg: what was attempted.
        held_time: simulated seconds the object stayed in the hand while carried.
        drift_mm, drift_deg: the object's largest motion relative to the hand during
            the carry.
        touches: the robot's finger touch sensors at the end, ``(left, right)``.
        warnings: MuJoCo warnings raised (empty when the simulation stayed stable).
        steps: physics steps taken.
        detail: a sentence saying what happened.
        grip_n: the commanded grip force per pad (N).
        pad_force_n: the measured normal force per finger on the object once the
            squeeze settled (mean of the two fingers; 0 when they closed on nothing).
        pad_forces_n: the same for each finger, ``(left, right)``.
        max_pad_force_n: the largest single finger's normal force seen at the checks.
        pushed_mm, pushed_deg: how far the object moved and tilted before the fingers
            closed.
        fingers: contact anywhere on each finger with the object at the end (the
            referee's view), ``(left, right)``.
        perceived: what the robot's own senses say: both touch sensors read contact at
            the end and the hand rose (its joints); compare with ``success``.
        centre_error_mm: the true horizontal offset, across the approach, of the pinch
            site (the gripper's centre line) from the object's centre when the fingers
            start to close: what the wrist sonar's centring left (None when the attempt
            ended before the fingers closed: ``pushed``, ``jam``).
        wall_load_n: the largest sustained load of one finger on the object's wall
            (normal plus friction force, low-passed; :mod:`hero_sim.grasping.crush`).
        wall_yield_n: the load at which this attempt's wall gives.
    """

    success: bool
    cause: str | None
    lift_height: float
    sim_time: float
    max_penetration: float
    procedure: str = ""
    theta_deg: float = 0.0
    held_time: float = 0.0
    drift_mm: float = 0.0
    drift_deg: float = 0.0
    touches: tuple[bool, bool] = (False, False)
    warnings: dict = field(default_factory=dict)
    steps: int = 0
    detail: str = ""
    grip_n: float = 0.0
    pad_force_n: float = 0.0
    pad_forces_n: tuple[float, float] = (0.0, 0.0)
    max_pad_force_n: float = 0.0
    pushed_mm: float = 0.0
    pushed_deg: float = 0.0
    fingers: tuple[bool, bool] = (False, False)
    perceived: bool = False
    centre_error_mm: float | None = None
    wall_load_n: float = 0.0
    wall_yield_n: float = 0.0


#: Every failure cause a grasp can report.
CAUSES = ("pushed", "jam", "crushed", "missed", "roll-away", "knock-over", "overload", "slip")
