"""What happens during a robot run, as plain events that observers receive.

The runner emits these; the Rerun recorder (and anything else: a progress display, a
test) observes them. Physics and learning code never call Rerun: they hand snapshots
to the runner through these records. All events are plain frozen dataclasses holding
numpy arrays and builtins, so they pickle (process pools) and are cheap to create.

Units: world poses in metres / unit quaternions (w, x, y, z, MuJoCo order); costs in
seconds; features in the paper's units (inches, degrees).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np


@dataclass(frozen=True)
class RunStarted:
    scenario: str
    learner: str
    run_index: int
    seed: int
    objects: Sequence[str]  # the object order of this run (slugs)
    body_names: Sequence[str]  # names of the bodies in BodyFrame arrays
    meshes: Mapping[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    # mesh name -> (vertices (n,3) metres in body frame, faces (m,3) int); for the 3-D view.
    # Name "<body>" or "<body>/<part>" attaches the mesh to that body of body_names; any
    # other name is static scenery in world coordinates (floor, waste box).


@dataclass(frozen=True)
class ObjectStarted:
    index: int  # position of the object in the run (0-based)
    slug: str
    sim_time: float  # the run's simulated clock (s) when it starts
    cost_so_far: float
    meshes: Mapping[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    # this object's meshes, same form as RunStarted.meshes (key "object" or "object/<part>",
    # body frame); each object of a run has its own shape, so they come with the object


@dataclass(frozen=True)
class BodyFrame:
    """Poses of every named body at one instant of simulated time."""

    sim_time: float
    xpos: np.ndarray  # (nbody, 3)
    xquat: np.ndarray  # (nbody, 4) w, x, y, z


@dataclass(frozen=True)
class VisionImage:
    sim_time: float
    image: np.ndarray  # (h, w) uint8 or float height map, row 0 = +y edge
    extent: tuple[float, float, float, float]  # x_min, x_max, y_min, y_max (m) the image covers
    center: tuple[float, float]  # detected object centre (m)
    axis_deg: float  # detected 0-deg direction, world frame


@dataclass(frozen=True)
class Moved:
    sim_time: float
    from_pose: tuple[float, float, float]  # base x, y (m), yaw (rad)
    to_pose: tuple[float, float, float]
    seconds: float
    label: str = ""  # e.g. "to 16in,90deg"


@dataclass(frozen=True)
class PingRecord:
    sim_time: float
    procedure: str  # procedure instance, e.g. "H-Sweep-1@16in,90deg"
    origin: np.ndarray  # (3,)
    directions: np.ndarray  # (nray, 3) unit vectors
    distances: np.ndarray  # (nray,) metres, -1 for a miss
    echo_range: float | None  # metres, None when no echo


@dataclass(frozen=True)
class Measured:
    sim_time: float
    feature: str
    value: Any
    cost: float  # seconds charged (0 when its group was paid)
    revealed: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class TreeSnapshot:
    """The decision tree the learner uses for this object (None when it has none)."""

    object_index: int
    text: str  # human-readable rendering, figure-12 style
    nodes: Sequence[Mapping[str, Any]] = ()  # [{"id", "label", "kind": "test"|"leaf"}]
    edges: Sequence[Mapping[str, Any]] = ()  # [{"source", "target", "label"}]


@dataclass(frozen=True)
class Predicted:
    sim_time: float
    label: str | None  # None = no prediction
    attempt_number: int  # 1 for the first prediction of the object


@dataclass(frozen=True)
class GraspAttempted:
    sim_time: float
    label: str
    success: bool
    cause: str
    cost: float
    # The true offset (mm) of the gripper's centre line from the object's when the
    # fingers closed; None for a verdict that executed nothing, or fingers that never
    # closed.
    centre_error_mm: float | None = None


@dataclass(frozen=True)
class ObjectFinished:
    index: int
    slug: str
    sim_time: float
    correct: bool  # the first prediction was right
    cost: float  # this object's cost (s)
    cumulative_errors: int
    library_size: int


@dataclass(frozen=True)
class RunFinished:
    learner: str
    run_index: int
    converged: bool
    summary: Mapping[str, Any]


Event = (
    RunStarted
    | ObjectStarted
    | BodyFrame
    | VisionImage
    | Moved
    | PingRecord
    | Measured
    | TreeSnapshot
    | Predicted
    | GraspAttempted
    | ObjectFinished
    | RunFinished
)


class Observer(Protocol):
    def __call__(self, event: Event) -> None: ...


class EventList:
    """An observer that keeps every event (tests, replays)."""

    def __init__(self) -> None:
        self.events: list[Event] = []

    def __call__(self, event: Event) -> None:
        self.events.append(event)

    def of(self, kind: type) -> list:
        return [e for e in self.events if isinstance(e, kind)]


def tee(*observers: Observer | None) -> Observer | None:
    """One observer that hands each event to every given one (None: there are none)."""
    live = [o for o in observers if o is not None]
    if not live:
        return None
    if len(live) == 1:
        return live[0]

    def every(event: Event) -> None:
        for observer in live:
            observer(event)

    return every
