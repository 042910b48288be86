"""When a thin wall gives under the fingers: a continuous crush model.

Contact physics keeps the object rigid; whether its wall would dent, buckle or crease is
judged from the load each finger puts on it, measured at every controller update (10 ms)
from the contact forces (:meth:`~hero_sim.grasping.contacts.GraspContacts.finger_loads`).

* **The load** of a finger on the wall is its normal force (the squeeze) plus its share
  (half) of the vertical net force the fingers exert on the object, which carries the
  object's weight once it is off the floor. Whatever the object holds adds to that share,
  so more content never puts less load on the wall.
* **Sustained, not instantaneous**: a wall yields under a load it bears for a while (a
  foam or polymer wall creeps, a sheet-metal dent needs the load to travel through the
  wall), so the load is low-passed with a time constant :data:`LOAD_TAU_S` before it is
  compared; a single 2 ms contact spike is not a crush.
* **The yield force** of a wall grows with the square of its thickness: a pad bends the
  wall, and a wall's fully plastic bending moment per unit length is ``sigma_y t^2 / 4``
  (N. Jones, *Structural Impact*, 2nd ed., Cambridge University Press 2012, section 1.3;
  the same ``t^2`` gives the collapse load of a ring between plates, DeRuntz & Hodge,
  J. Appl. Mech. 30 (1963) 391-395). The constant is the material's crush force per pad
  (``Material.crush_n``, sources in ``models/hero/README.md``, "Materials"), which was
  estimated for that material's wall in the catalog: :data:`REFERENCE_WALL_IN`. So
  ``F_yield = crush_n * (wall / reference wall)^2``.
* **Scatter**: two walls of one design do not yield at the same force (sheet thickness,
  foam density and creases vary); each attempt's wall is ``F_yield`` times a lognormal
  factor drawn with the attempt's other errors
  (:attr:`~hero_sim.grasping.noise.ExecutionError.wall_strength`; a spread of
  :attr:`~hero_sim.grasping.noise.GraspNoise.wall_strength_sigma`, default 10 %, the
  order of the wall-thickness tolerance of thin containers). With it, the share of
  crushed trials rises smoothly with the grip force instead of flipping all at once.

A finger whose low-passed load exceeds the wall's yield force crushes the object (cause
``crushed``).
"""

from __future__ import annotations

import math

#: The wall (in) at which each material's ``crush_n`` was estimated: the catalog's wall of
#: that material (models/objects/catalog.toml).
REFERENCE_WALL_IN = {
    "aluminium": 0.004,
    "PET": 0.012,
    "polypropylene": 0.08,
    "polystyrene foam": 0.09,
    "cardboard": 0.118,
    "paper": 0.03,
}
#: s: time constant of the low-pass filter on a finger's load (a sustained load yields).
LOAD_TAU_S = 0.02


def yield_force(spec, strength: float = 1.0) -> float:
    """The load (N) of one finger above which the wall of ``spec`` (an ``ObjectSpec``;
    None: nothing to crush) gives, times ``strength`` (the wall's scatter factor)."""
    if spec is None:
        return math.inf
    material = spec.surface
    reference = REFERENCE_WALL_IN.get(material.name, spec.wall)
    return material.crush_n * (spec.wall / reference) ** 2 * strength


class WallLoad:
    """The low-passed load of each finger on the wall, and the largest seen.

    Args:
        dt: seconds between two samples.
        tau: the filter's time constant (s).
    """

    def __init__(self, dt: float, tau: float = LOAD_TAU_S):
        self.alpha = 1.0 - math.exp(-dt / tau)
        self.filtered = [0.0, 0.0]
        self.peak = 0.0

    def add(self, loads: tuple[float, float, float]) -> None:
        """One sample: ``(left normal, right normal, lift)`` (N,
        :meth:`~hero_sim.grasping.contacts.GraspContacts.finger_loads`)."""
        alpha, filtered = self.alpha, self.filtered
        share = 0.5 * loads[2]
        for i in (0, 1):
            filtered[i] += alpha * (loads[i] + share - filtered[i])
        self.peak = max(self.peak, filtered[0], filtered[1])
