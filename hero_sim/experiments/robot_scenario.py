"""The ``robot`` kind of scenario: CS-HERO's approach-recognize task in MuJoCo.

Keys (besides the shared ones of :mod:`hero_sim.experiments.scenario`: ``kind``,
``description``, ``seed``, ``learners``, ``window``, ``max_objects``, ``[params.LEARNER]``):

``training``
    The objects presented, repeatedly, until convergence: a list of names (catalog slugs
    or ``[[objects]]`` names) or one set name: ``train`` (Table 7's 14 training objects),
    ``train+table8`` (those plus the open box facing two more directions, section 3.2),
    ``test`` or ``all``.
``test``
    Optional test phase: objects presented once each after convergence (same forms).
``test_passes``
    How many times the test objects are presented, one after another (default 1). The
    learner goes on learning, so a later pass shows what the failures taught it (section
    3.1: "Indeed, it succeeded in the next run").
``[[objects]]``
    User-defined objects (see ``hero_sim.world.catalog.object_from_table``).
``orders``
    Number of random object orders (each a permutation of ``training`` drawn from the
    seed, repeated until convergence). Default 1.
``start_distances``, ``start_orientations``
    Where the robot starts for each object: inches from the object's centre and degrees
    in the object frame. Every combination is one run (per order, per learner).
``noise``
    Sonar noise on (true) or off (false). The command line's ``--no-noise`` turns it off.
``grasp_costs``
    ``table5``: a grasp attempt costs its Table 5 duration plus the move to its approach
    position; ``ignore``: grasping is free (Table 8's simulation).
``placement_yaw``
    The objects' yaw on the floor, degrees (default 0).
``compare_trees``
    After training, compare trees built with I^2/C against trees built with I on the same
    descriptions (the expanded experiment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from hero_sim.world.catalog import CATALOG, TABLE8_EXTRA, TEST, TRAINING, ObjectSpec, object_from_table

from .scenario import Common, Table, read_common, register_kind

OBJECT_SETS: dict[str, tuple[str, ...]] = {
    "train": TRAINING,
    "train+table8": TRAINING + TABLE8_EXTRA,
    "test": TEST,
    "all": TRAINING + TABLE8_EXTRA + TEST,
}
GRASP_COST_POLICIES = ("table5", "ignore")


@dataclass(frozen=True)
class RobotScenario(Common):
    """A validated robot scenario (see the module doc for the keys)."""

    training: tuple[str, ...] = ()
    test: tuple[str, ...] = ()
    user_objects: tuple[ObjectSpec, ...] = ()
    orders: int = 1
    start_distances: tuple[float, ...] = (35.0,)
    start_orientations: tuple[float, ...] = (0.0,)
    noise: bool = True
    grasp_costs: str = "table5"
    placement_yaw: float = 0.0
    compare_trees: bool = False
    test_passes: int = 1

    @property
    def start_poses(self) -> tuple[tuple[float, float], ...]:
        """Every (distance in, orientation deg) start, distances outermost."""
        return tuple((d, o) for d in self.start_distances for o in self.start_orientations)

    def objects(self) -> dict[str, ObjectSpec]:
        """Every object the scenario names, by name."""
        from hero_sim.world.catalog import get_object

        return {n: get_object(n, self.user_objects) for n in dict.fromkeys(self.training + self.test)}


def _object_list(t: Table, key: str, names: set[str], required: bool) -> tuple[str, ...]:
    if not t.has(key):
        if required:
            raise t.error(key, f"is required: a list of object names or one of "
                               f"{', '.join(OBJECT_SETS)}")
        t.read.add(key)
        return ()
    value = t.get(key, (str, list), what="a list of object names or a set name")
    if isinstance(value, str):
        if value not in OBJECT_SETS:
            raise t.error(key, f"unknown object set {value!r}; valid choices: "
                               f"{', '.join(OBJECT_SETS)} (or a list of object names)")
        return OBJECT_SETS[value]
    if not value:
        raise t.error(key, "must name at least one object")
    for i, item in enumerate(value):
        if not isinstance(item, str) or item not in names:
            raise t.error(f"{key}[{i}]", f"unknown object {item!r}; valid choices: "
                                         f"{', '.join(sorted(names))}")
    return tuple(value)


def _numbers(t: Table, key: str, default: list[float], low: float, high: float) -> tuple[float, ...]:
    values = t.get(key, list, default, "a list of numbers")
    if not values:
        raise t.error(key, "must not be empty")
    out = []
    for i, v in enumerate(values):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise t.error(f"{key}[{i}]", f"must be a number, not {v!r}")
        if not low <= v <= high:
            raise t.error(f"{key}[{i}]", f"{v} is outside [{low}, {high}]")
        out.append(float(v))
    return tuple(out)


def _footprint_radius_in(obj: ObjectSpec) -> float:
    """How far (inches) the object's footprint reaches from its centre."""
    from hero_sim.units import m_to_in
    from hero_sim.world.objects import placed_bounds

    lo, hi = placed_bounds(obj)
    return m_to_in(math.hypot(max(-lo[0], hi[0]), max(-lo[1], hi[1])))


def parse_robot(t: Table, name: str) -> RobotScenario:
    """Validate a robot scenario table (see the module doc)."""
    common = read_common(t, name, "robot", window=32, max_objects=1000)
    user: list[ObjectSpec] = []
    raw_objects = t.get("objects", list, [], "an array of [[objects]] tables")
    for i, table in enumerate(raw_objects):
        obj = object_from_table(table, t.source, f"objects[{i}]")
        if obj.slug in {u.slug for u in user}:
            raise t.error(f"objects[{i}].name", f"{obj.slug!r} is defined twice")
        user.append(obj)
    names = set(CATALOG) | {u.slug for u in user}
    training = _object_list(t, "training", names, required=True)
    test = _object_list(t, "test", names, required=False)
    orders = t.integer("orders", 1, minimum=1)
    distances = _numbers(t, "start_distances", [35.0], 0.0, 240.0)
    orientations = _numbers(t, "start_orientations", [0.0], -360.0, 360.0)
    noise = t.get("noise", bool, True)
    grasp_costs = t.choice("grasp_costs", GRASP_COST_POLICIES, "table5")
    yaw = t.get("placement_yaw", (int, float), 0.0, "a number of degrees")
    compare = t.get("compare_trees", bool, False)
    passes = t.integer("test_passes", 1, minimum=1)
    if passes > 1 and not test:
        raise t.error("test_passes", "needs test objects: add a 'test' list (or set name)")
    t.finish()

    scenario = RobotScenario(
        **common, training=training, test=test, user_objects=tuple(user), orders=orders,
        start_distances=distances, start_orientations=orientations, noise=noise,
        grasp_costs=grasp_costs, placement_yaw=float(yaw), compare_trees=compare,
        test_passes=passes,
    )
    # A start must lie outside every object (the robot's sonar starts there).
    reaches = {slug: _footprint_radius_in(obj) for slug, obj in scenario.objects().items()}
    for slug, reach in sorted(reaches.items(), key=lambda kv: -kv[1]):  # the largest first
        for i, d in enumerate(distances):
            if d <= reach + 1.0:
                raise t.error(
                    f"start_distances[{i}]",
                    f"{d:g} in from the centre is inside or touching object {slug!r} (its "
                    f"footprint reaches {reach:.1f} in); use distances above {reach + 1.0:.1f} in",
                )
    return scenario


register_kind("robot", parse_robot)
