"""Where the hand goes in a grasp attempt: :func:`plan_grasp` turns what the sensors found
(vision's sighting, re-centred by the wrist sonar, and the sonar's height profile) into
the hand poses of one Table 5 procedure (:class:`GraspPlan`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hero_sim.robot.kinematics import GRIPPER_OPEN
from hero_sim.units import in_to_m

from .scans import Profile
from .table5 import GRASP_DISTANCE_IN, GraspProcedure

STANDOFF = in_to_m(GRASP_DISTANCE_IN)  # Table 5: every grasp starts 6 in from the near face
PINCH_EDGE_WINDOW = 0.025  # m inside the near face where a pinch looks for the edge
FRONT_MIN_Z = 0.027  # a level hand's palm (18 mm half-height) clears the floor by 9 mm


@dataclass(frozen=True)
class GraspPlan:
    """Hand poses of one attempt, all from sensing (world frame, metres)."""

    heading: float  # base yaw: facing the object along the approach line
    start: np.ndarray  # pinch site at the approach pose
    via: np.ndarray | None  # top grasps: above the grasp point
    grasp: np.ndarray  # pinch site when the fingers close
    pitch: float  # tool axis below horizontal (rad)
    roll: float
    opening: float


def plan_grasp(
    procedure: GraspProcedure, sighting, profile: Profile, theta_deg: float
) -> GraspPlan:
    """Where the hand goes for ``procedure`` from ``theta_deg``, from what was sensed."""
    center = np.asarray(sighting.center, dtype=float)
    u = sighting.direction(theta_deg)
    near = sighting.near_face(theta_deg)
    heading = math.atan2(-u[1], -u[0])
    top = profile.top

    def at(s: float, z: float) -> np.ndarray:
        return np.array([center[0] + s * u[0], center[1] + s * u[1], z])

    if procedure.name == "Front-Wrap":
        # Low on the body, where cups are narrowest, clear of the floor.
        z = min(max(0.4 * top, FRONT_MIN_Z), max(top - 0.02, FRONT_MIN_Z))
        return GraspPlan(
            heading,
            at(near + STANDOFF, z),
            None,
            at(0.0, z),
            0.0,
            procedure.roll,
            opening_of(procedure),
        )
    if procedure.name == "Front-Pinch":
        # The top wall's front edge: the highest return just inside the near face, and
        # the outermost point of the profile at that height. The pads reach 20 mm past it.
        edge_z, edge_s = profile.front_edge(near, PINCH_EDGE_WINDOW)
        z = max(edge_z - 0.002, FRONT_MIN_Z)
        return GraspPlan(
            heading,
            at(near + STANDOFF, z),
            None,
            at(edge_s - 0.02, z),
            0.0,
            procedure.roll,
            opening_of(procedure),
        )
    # Top grasps: the fingertips (0.03 m past the pinch site) pass 15 mm over the top.
    travel_z = top + 0.045
    if procedure.name == "Top-Pinch":
        # Straddle the near wall just inside the silhouette's edge, 15 mm below the rim.
        grasp = at(near - 0.0015, max(top - 0.015, 0.036))
    else:
        grasp = at(0.0, max(top - 0.04, 0.5 * top, 0.036))
    start = at(near + STANDOFF, travel_z)
    via = np.array([grasp[0], grasp[1], travel_z])
    return GraspPlan(heading, start, via, grasp, math.pi / 2, procedure.roll, opening_of(procedure))


def opening_of(procedure: GraspProcedure) -> float:
    """Per-finger opening (m) before closing: the procedure's, or fully open."""
    return GRIPPER_OPEN if procedure.opening is None else procedure.opening
