"""What a robot run needs of its scenario: the task layer's spec.

:class:`RobotTask` is defined here, in the layer that reads it, and built by the layer
above from a parsed scenario (:meth:`hero_sim.scenarios.robot.RobotScenario.task`), so no
module of the task layer imports a type of the scenarios layer.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from hero_sim.task.variation import Variation
from hero_sim.world.catalog import ObjectSpec


@dataclass(frozen=True)
class RobotTask:
    """The settings every run of a robot scenario shares (picklable).

    Attributes:
        name: the scenario's name (recordings and reports carry it).
        objects: every object the runs may meet, by name.
        training: the objects presented, repeatedly, until convergence.
        test: the objects presented once each per test pass after convergence.
        params: learner name -> constructor parameters the scenario sets.
        window, max_objects: the convergence rule of :func:`cslearn.runs.run_sequence`.
        orders: how many random object orders.
        start_poses: every (distance in, orientation deg) start.
        noise: sonar noise on.
        grasp_costs: ``"table5"`` or ``"ignore"``.
        variation: how the world varies between presentations and attempts.
        compare_trees: compare I^2/C trees with I trees after training.
        test_passes: how many times the test objects are presented.
        description: the scenario's description (reports).
    """

    name: str
    objects: Mapping[str, ObjectSpec]
    training: tuple[str, ...]
    test: tuple[str, ...] = ()
    params: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    window: int = 32
    max_objects: int = 1000
    orders: int = 1
    start_poses: tuple[tuple[float, float], ...] = ((35.0, 0.0),)
    noise: bool = True
    grasp_costs: str = "table5"
    variation: Variation = Variation()
    compare_trees: bool = False
    test_passes: int = 1
    description: str = ""
