"""The keys of a robot scenario: their validation and documented bounds (and the values
of a ``--library`` file the runs start from).

See :mod:`hero_sim.scenarios.robot` for what each key means; ``docs/scenarios.md``
("Bounds") lists the bounds.
"""

from __future__ import annotations

import math

from cslearn.errors import LibraryFileError
from cslearn.features import Kind
from cslearn.library import Library
from hero_sim.units import m_to_in
from hero_sim.world.catalog import TABLE8_EXTRA, TEST, TRAINING, ObjectSpec
from hero_sim.world.objects import placed_bounds

from .base import MAX_LIST, Table, check_work, finite_number

OBJECT_SETS: dict[str, tuple[str, ...]] = {
    "train": TRAINING,
    "train+table8": TRAINING + TABLE8_EXTRA,
    "test": TEST,
    "all": TRAINING + TABLE8_EXTRA + TEST,
}
GRASP_COST_POLICIES = ("table5", "ignore")
MAX_OFFSET_IN = 6.0

# ------------------------------------------------------------------ bounds of the existing keys
MAX_ORDERS = 10_000
MAX_STARTS = 64  # entries of start_distances and of start_orientations
MAX_TEST_PASSES = 100
# One object of one robot run on one core, upper estimates. Grasp outcomes (and, with
# noise off, every measurement) are simulated once per object before the runs; with noise
# on each measurement casts its rays afresh: quickstart with noise on took 6.8 s for 13
# objects (0.52 s each) on the shared 2-core machine, with noise off 0.1 s for 20.
SECONDS_PER_OBJECT = {True: 0.6, False: 0.05}  # by `noise`


def check_robot_work(
    t: Table, common: dict, orders: int, distances, orientations, noise: bool = True
) -> None:
    """Refuse a robot scenario whose worst-case work is absurd (see ``check_work``)."""
    runs = len(common["learners"]) * orders * len(distances) * len(orientations)
    check_work(t, "orders", runs, common["max_objects"], SECONDS_PER_OBJECT[bool(noise)])


def object_list(t: Table, key: str, names: set[str], required: bool) -> tuple[str, ...]:
    if not t.has(key):
        if required:
            raise t.error(
                key, f"is required: a list of object names or one of {', '.join(OBJECT_SETS)}"
            )
        t.read.add(key)
        return ()
    value = t.get(key, (str, list), what="a list of object names or a set name")
    if isinstance(value, str):
        if value not in OBJECT_SETS:
            raise t.error(
                key,
                f"unknown object set {value!r}; valid choices: "
                f"{', '.join(OBJECT_SETS)} (or a list of object names)",
            )
        return OBJECT_SETS[value]
    if not value:
        raise t.error(key, "must name at least one object")
    if len(value) > MAX_LIST:
        raise t.error(key, f"has {len(value)} items; at most {MAX_LIST} are allowed")
    for i, item in enumerate(value):
        if not isinstance(item, str) or item not in names:
            raise t.error(
                f"{key}[{i}]", f"unknown object {item!r}; valid choices: {', '.join(sorted(names))}"
            )
    return tuple(value)


def numbers(t: Table, key: str, default: list[float], low: float, high: float) -> tuple[float, ...]:
    values = t.get(key, list, default, "a list of numbers")
    if not values:
        raise t.error(key, "must not be empty")
    if len(values) > MAX_STARTS:
        raise t.error(key, f"has {len(values)} items; at most {MAX_STARTS} are allowed")
    out = []
    for i, v in enumerate(values):
        out.append(finite_number(t, f"{key}[{i}]", v, low, high))
    return tuple(out)


def finite(t: Table, key: str, v, low: float, high: float) -> float:
    return finite_number(t, key, v, low, high)


def placement_yaw(t: Table) -> float | str | tuple[float, ...]:
    """``placement_yaw``: a number of degrees, a list of them, or "random"."""
    key = "placement_yaw"
    what = 'a number of degrees, a list of numbers, or "random"'
    v = t.get(key, (int, float, str, list), 0.0, what)
    if isinstance(v, str):
        if v != "random":
            raise t.error(key, f"unknown value {v!r}; valid: {what}")
        return v
    if isinstance(v, list):
        if not v:
            raise t.error(key, "must not be empty")
        return tuple(finite(t, f"{key}[{i}]", x, -360.0, 360.0) for i, x in enumerate(v))
    return finite(t, key, v, -360.0, 360.0)


def footprint_radius_in(obj: ObjectSpec) -> float:
    """How far (inches) the object's footprint reaches from its centre."""
    lo, hi = placed_bounds(obj)
    return m_to_in(math.hypot(max(-lo[0], hi[0]), max(-lo[1], hi[1])))


#: A library value may lie this many ranges beyond its feature's nominal range (a user
#: object can be larger than the paper's); farther is a corrupt file, not a measurement.
LIBRARY_RANGE_SLACK = 10.0


def check_library_values(library: Library, path: str) -> None:
    """Refuse a library whose numeric values lie far outside their features' ranges
    (1e308 for a height in inches), naming the file, the example and the feature."""
    for i, example in enumerate(library.examples):
        for feature in library.features:
            v = example.values.get(feature.name)
            if feature.kind is not Kind.NUMERIC or v is None or isinstance(v, bool):
                continue
            slack = LIBRARY_RANGE_SLACK * (feature.high - feature.low)
            low, high = feature.low - slack, feature.high + slack
            if not low <= float(v) <= high:
                raise LibraryFileError(
                    f"{path}: examples[{i}].values.{feature.name}: {v!r} is far outside the "
                    f"feature's range [{feature.low:g}, {feature.high:g}] (at most "
                    f"[{low:g}, {high:g}] is read)"
                )
