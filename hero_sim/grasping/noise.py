"""Execution noise of a grasp attempt: where the object really is, where the base really
stands, and how well the arm tracks its set points.

:class:`GraspNoise` holds the spreads (standard deviations); :func:`draw_error` draws one
attempt's concrete :class:`ExecutionError` from a ``numpy.random.Generator`` (the scenario
seed's), and :func:`perturbed_placement` draws where an object presented at a nominal
placement really lies. Both are pure: the same generator state gives the same draw, so the
same seed gives the same result, and a memo may key on the drawn values (the full
perturbed starting state).

Draw order (fixed, so results do not change when a caller adds draws of its own after):
placement x, y, yaw (only in :func:`perturbed_placement`); base x, y, yaw; one tracking
offset per arm joint; the wall's strength factor; the seed of the wrist sonar's noise in
the pre-grasp scans (only in :func:`draw_error`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hero_sim.units import in_to_m

#: Arm joints that carry a tracking offset (shoulder yaw and pitch, elbow, wrist pitch, roll).
N_ARM_JOINTS = 5


@dataclass(frozen=True)
class GraspNoise:
    """Spreads of what varies between two executions of the same grasp.

    Attributes:
        base_xy_sigma_m: localisation error of the base, per axis (m); default 0.25 in.
        base_yaw_sigma_deg: heading error of the base (degrees); default 1 deg.
        joint_sigma_rad: arm tracking error, a constant offset per joint over one
            attempt (rad); default 0.002 rad (about 1.5 mm at the pinch site at full
            reach per joint).
        placement_xy_sigma_m: offset of the object from where it was meant to be put,
            per axis (m); default 0.5 in.
        placement_yaw: how its yaw varies: a number is the standard deviation (degrees)
            of a normal offset from the nominal yaw; ``"random"`` is uniform over 360 deg.
        wall_strength_sigma: spread (the sigma of its logarithm) of the object's wall
            strength between attempts (:mod:`hero_sim.grasping.crush`); default 0.1.
        sonar: the pre-grasp wrist-sonar scans carry the sonar's noise (the beam model's
            edge jitter, range error, dropouts and the arm's positioning jitter,
            :class:`hero_sim.senses.sonar.BeamModel`).
    """

    base_xy_sigma_m: float = in_to_m(0.25)
    base_yaw_sigma_deg: float = 1.0
    joint_sigma_rad: float = 0.002
    placement_xy_sigma_m: float = in_to_m(0.5)
    placement_yaw: float | str = 5.0
    wall_strength_sigma: float = 0.1
    sonar: bool = True

    def __post_init__(self):
        for name in (
            "base_xy_sigma_m",
            "base_yaw_sigma_deg",
            "joint_sigma_rad",
            "placement_xy_sigma_m",
            "wall_strength_sigma",
        ):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                raise ValueError(f"GraspNoise.{name} must be a number >= 0, got {value!r}")
        yaw = self.placement_yaw
        if isinstance(yaw, str):
            if yaw != "random":
                raise ValueError(
                    f"GraspNoise.placement_yaw must be a number (deg) or 'random', got {yaw!r}"
                )
        elif not (math.isfinite(yaw) and yaw >= 0):
            raise ValueError(f"GraspNoise.placement_yaw must be >= 0 degrees, got {yaw!r}")


#: No noise at all (an unperturbed attempt).
NO_NOISE = GraspNoise(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False)


@dataclass(frozen=True)
class ExecutionError:
    """One attempt's drawn errors (hashable: a memo may key on it).

    Attributes:
        base: ``(dx, dy, dyaw)`` of the real base pose from the believed one (m, m, rad),
            in the world frame.
        joints: tracking offsets of the five arm joints (rad), added to every set point.
        wall_strength: the factor on the object's wall yield force in this attempt.
        sonar_seed: the seed of the pre-grasp scans' sonar noise; None: the ideal beam
            (nominal cone, exact ranges, the arm exactly where commanded).
    """

    base: tuple[float, float, float] = (0.0, 0.0, 0.0)
    joints: tuple[float, ...] = (0.0,) * N_ARM_JOINTS
    wall_strength: float = 1.0
    sonar_seed: int | None = None

    @property
    def is_zero(self) -> bool:
        return not any(self.base) and not any(self.joints)


def draw_error(noise: GraspNoise | None, rng: np.random.Generator | None) -> ExecutionError:
    """One attempt's base and arm errors; zero without noise or without a generator."""
    if noise is None or rng is None:
        return ExecutionError()
    xy = rng.normal(0.0, 1.0, 2) * noise.base_xy_sigma_m
    yaw = math.radians(float(rng.normal(0.0, 1.0)) * noise.base_yaw_sigma_deg)
    joints = rng.normal(0.0, 1.0, N_ARM_JOINTS) * noise.joint_sigma_rad
    strength = math.exp(float(rng.normal(0.0, 1.0)) * noise.wall_strength_sigma)
    seed = int(rng.integers(0, 2**63)) if noise.sonar else None
    return ExecutionError(
        base=(float(xy[0]), float(xy[1]), float(yaw)),
        joints=tuple(float(v) for v in joints),
        wall_strength=strength,
        sonar_seed=seed,
    )


def perturbed_placement(
    placement: tuple[float, float, float],
    noise: GraspNoise | None,
    rng: np.random.Generator | None,
) -> tuple[float, float, float]:
    """Where an object meant for ``placement`` ``(x, y, yaw_deg)`` really lies."""
    x, y, yaw = (float(v) for v in placement)
    if noise is None or rng is None:
        return (x, y, yaw)
    dxy = rng.normal(0.0, 1.0, 2) * noise.placement_xy_sigma_m
    if noise.placement_yaw == "random":
        new_yaw = float(rng.uniform(0.0, 360.0))
    else:
        new_yaw = yaw + float(rng.normal(0.0, 1.0)) * float(noise.placement_yaw)
    return (x + float(dxy[0]), y + float(dxy[1]), new_yaw % 360.0)
