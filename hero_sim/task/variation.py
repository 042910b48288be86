"""How the world of a robot run varies between presentations and grasp attempts.

Each presentation puts the object at a placement drawn from the run's seeded stream (an
offset and a yaw); with execution noise every grasp attempt draws the base's localisation
error and the arm's tracking offsets (:class:`hero_sim.grasping.noise.GraspNoise`); with
``failure_effects = "physical"`` a failed attempt leaves the object where physics put it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hero_sim.grasping.noise import GraspNoise
from hero_sim.units import in_to_m

#: Localisation error of the base (per axis, inches) and its heading error (degrees)
#: when execution noise is on; the arm's tracking noise is GraspNoise's default.
BASE_SIGMA_IN, BASE_YAW_SIGMA_DEG = 0.25, 1.0
#: Default placement offset (inches, per axis) when execution noise is on.
DEFAULT_OFFSET_IN = 0.5
FAILURE_EFFECTS = ("reset", "physical")
NO_GRAB_MODES = ("attempts", "teacher")


@dataclass(frozen=True)
class Variation:
    """How the world varies between presentations and attempts (the scenario's keys).

    Attributes:
        yaw: the objects' yaw on the floor: a number (deg), a tuple of numbers (one drawn
            per presentation) or ``"random"`` (uniform over 360 deg per presentation).
        offset_sigma_in: standard deviation (in, per axis) of each presentation's offset.
        execution_noise: grasps carry base localisation error and arm tracking noise.
        failure_effects: ``"reset"`` (the object is put back after a failed attempt,
            Table 6's assumption) or ``"physical"`` (it stays where physics put it).
        no_grab: ``"attempts"`` or ``"teacher"`` (see the module doc).
    """

    yaw: float | str | tuple[float, ...] = 0.0
    offset_sigma_in: float = 0.0
    execution_noise: bool = False
    failure_effects: str = "reset"
    no_grab: str = "attempts"

    @property
    def fixed_placement(self) -> bool:
        """Every presentation puts the object at the same placement."""
        yaw_fixed = not isinstance(self.yaw, str) and (
            not isinstance(self.yaw, tuple) or len(set(self.yaw)) == 1
        )
        return yaw_fixed and self.offset_sigma_in == 0.0

    @property
    def nominal(self) -> tuple[float, float, float]:
        """The placement without variation: the centre, at the first (or only) yaw."""
        if isinstance(self.yaw, str):
            return (0.0, 0.0, 0.0)
        yaw = self.yaw[0] if isinstance(self.yaw, tuple) else self.yaw
        return (0.0, 0.0, float(yaw))

    @property
    def memo_ok(self) -> bool:
        """Nothing varies: an object's every presentation starts from the same state."""
        return self.fixed_placement and not self.execution_noise and self.failure_effects == "reset"

    @property
    def grasp_noise(self) -> GraspNoise | None:
        """The spreads of one attempt's execution error (placement is drawn per
        presentation, not per attempt)."""
        if not self.execution_noise:
            return None
        return GraspNoise(
            base_xy_sigma_m=in_to_m(BASE_SIGMA_IN),
            base_yaw_sigma_deg=BASE_YAW_SIGMA_DEG,
            placement_xy_sigma_m=0.0,
            placement_yaw=0.0,
        )

    def draw_placement(self, rng: np.random.Generator | None) -> tuple[float, float, float]:
        """One presentation's placement ``(x m, y m, yaw deg)``: offset x, y, then the yaw
        (a fixed placement draws nothing)."""
        if rng is None or self.fixed_placement:
            return self.nominal
        x = y = 0.0
        if self.offset_sigma_in > 0.0:
            dx, dy = rng.normal(0.0, in_to_m(self.offset_sigma_in), 2)
            x, y = float(dx), float(dy)
        if self.yaw == "random":
            yaw = float(rng.uniform(0.0, 360.0))
        elif isinstance(self.yaw, tuple):
            yaw = float(self.yaw[int(rng.integers(len(self.yaw)))])
        else:
            yaw = float(self.yaw)
        return (x, y, yaw)
