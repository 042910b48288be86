"""What a robot run knows of its objects: states, and records of simulations that ran.

:class:`ObjectKnowledge` holds what overhead vision saw of an object at its nominal
placement, the noise-free values of every procedure run on it and every grasp outcome.
Where nothing varies (no execution noise, a fixed placement, failures reset) an object's
state is the same at every presentation, and these records are the memo; Table 8's
simulation ("complete object data were first collected", section 3.2) is exactly this
memo filled up front.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hero_sim.task.classes import APPROACHES, GRASP_PROCEDURES
from hero_sim.units import m_to_in


@dataclass(frozen=True)
class WorldState:
    """The state an object is in: placed at rest, or where physics last left it.

    Attributes:
        slug: the object.
        placement: ``(x m, y m, yaw deg)`` where it was put at the presentation.
        qpos: its free-joint pose after physics moved it (a failed attempt with
            ``failure_effects = "physical"``); None while it lies as placed.
    """

    slug: str
    placement: tuple[float, float, float]
    qpos: tuple[float, ...] | None = None


@dataclass
class GraspRecord:
    """One grasp simulation's outcome, as memoised.

    Attributes:
        success, cause: the referee's verdict (``cause`` empty on success).
        centre_error_mm: the true offset of the gripper's centre line from the object's
            when the fingers closed (:attr:`GraspOutcome.centre_error_mm
            <hero_sim.grasping.outcome.GraspOutcome.centre_error_mm>`); None when the
            attempt ended before they closed.
    """

    success: bool
    cause: str
    centre_error_mm: float | None = None


def _grasp_record(row: list) -> GraspRecord:
    """A :class:`GraspRecord` from its JSON row ``[procedure, approach, success, cause,
    centre error]`` (rows written without the centre error read it as None)."""
    error = row[4] if len(row) > 4 else None
    return GraspRecord(bool(row[2]), str(row[3]), None if error is None else float(error))


@dataclass
class ObjectKnowledge:
    """Records of real simulations of one object at its nominal placement (picklable).

    Attributes:
        slug: the object.
        center, axis_deg, support_deg, support_m: what overhead vision saw.
        sensed: noise-free values of every procedure instance run so far, by group.
        grasps: every grasp outcome, by (procedure, approach orientation) -- noise-free
            attempts from the placed state (the memo where nothing varies).
    """

    slug: str
    center: tuple[float, float]
    axis_deg: float
    support_deg: np.ndarray
    support_m: np.ndarray
    sensed: dict[str, dict] = field(default_factory=dict)
    grasps: dict[tuple[str, int], GraspRecord] = field(default_factory=dict)
    round: bool = False  # vision found the silhouette round

    @classmethod
    def from_sighting(cls, slug: str, s) -> ObjectKnowledge:
        return cls(
            slug=slug,
            center=tuple(s.center),
            axis_deg=float(s.axis_deg),
            support_deg=np.asarray(s.support_deg),
            support_m=np.asarray(s.support_m),
            round=bool(getattr(s, "round", False)),
        )

    def direction(self, theta_deg: float) -> np.ndarray:
        a = math.radians(self.axis_deg + theta_deg)
        return np.array([math.cos(a), math.sin(a)])

    def near_face(self, theta_deg: float) -> float:
        return float(
            np.interp(float(theta_deg) % 360.0, self.support_deg, self.support_m, period=360.0)
        )

    def to_json(self) -> dict:
        """A JSON-ready copy (process pools and Ray ship it as such)."""
        return {
            "slug": self.slug,
            "center": list(self.center),
            "axis_deg": self.axis_deg,
            "support_deg": self.support_deg.tolist(),
            "support_m": self.support_m.tolist(),
            "sensed": self.sensed,
            "grasps": [
                [p, t, g.success, g.cause, g.centre_error_mm] for (p, t), g in self.grasps.items()
            ],
            "round": self.round,
        }

    @classmethod
    def from_json(cls, d: dict) -> ObjectKnowledge:
        return cls(
            slug=d["slug"],
            center=tuple(d["center"]),
            axis_deg=float(d["axis_deg"]),
            support_deg=np.asarray(d["support_deg"], float),
            support_m=np.asarray(d["support_m"], float),
            sensed={k: dict(v) for k, v in d["sensed"].items()},
            grasps={(g[0], int(g[1])): _grasp_record(g) for g in d["grasps"]},
            round=bool(d.get("round", False)),
        )

    def no_grab_correct(self) -> bool | None:
        """True when no grasp works; None until every grasp has been simulated."""
        if any(g.success for g in self.grasps.values()):
            return False
        if len(self.grasps) < len(GRASP_PROCEDURES) * len(APPROACHES):
            return None
        return True


@dataclass(frozen=True)
class Executed:
    """One executed grasp: its outcome, the body frames of its motion (a recording), and
    the state the object was left in when physics moved it (physical failure effects)."""

    record: GraspRecord
    frames: list = field(default_factory=list)
    after: WorldState | None = None
    settled: bool = True


def state_json(state: WorldState) -> dict:
    """A state for a trace: placement in inches and degrees, the pose if physics moved it."""
    x, y, yaw = state.placement
    out: dict[str, Any] = {
        "x_in": round(m_to_in(x), 3),
        "y_in": round(m_to_in(y), 3),
        "yaw_deg": round(yaw, 2),
    }
    if state.qpos is not None:
        out["moved_to"] = [round(v, 5) for v in state.qpos]
    return out
