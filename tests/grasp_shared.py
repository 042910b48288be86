"""One referee for the physics-grasp test modules, so each grasp is simulated once.

Physics is deterministic and the referee memoises real simulations, so sharing it
between ``test_grasping.py`` and ``test_referee.py`` keeps the suite within its time
budget without changing what is tested.
"""

from __future__ import annotations

import functools

from hero_sim.hands.referee import Referee


@functools.lru_cache(maxsize=1)
def shared_referee() -> Referee:
    return Referee()
