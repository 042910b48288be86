"""The arm's closed-form inverse kinematics, and where the base stands to face a point.

The arm (``models/hero/robot.xml``) is a shoulder yaw followed by three pitch joints
(shoulder, elbow, wrist) in one vertical plane and a wrist roll about the tool axis.
Every tool pose whose axis lies in the arm's vertical plane therefore has a closed-form
solution: yaw aims the plane, a two-link triangle places the wrist, the wrist pitch sets
the tool's elevation. The tool is either the sonar site (beam = tool axis) or the
gripper's ``pinch_site``; both lie on the tool axis.

Pitch angles here are *downward* elevations (positive tips the link below horizontal),
because the pitch joints turn about +y.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco

ARM_JOINTS = ("shoulder_yaw", "shoulder_pitch", "elbow", "wrist_pitch", "wrist_roll")


@dataclass(frozen=True)
class ArmGeometry:
    """The arm's lengths and limits, read from the compiled model (the XML stays the one
    source).

    Attributes:
        shoulder: the shoulder pitch axis in the base frame (m).
        l1, l2: upper arm (shoulder to elbow) and forearm (elbow to wrist pitch axis).
        reach: ``l1 + l2``, the wrist's farthest distance from the shoulder.
        tool_length: wrist pitch axis to the tool point, ``{"sonar": m, "pinch": m}``.
        arm_range: each arm joint's ``(lo, hi)`` (rad), in the order of
            :data:`ARM_JOINTS`.
    """

    shoulder: tuple[float, float, float]
    l1: float
    l2: float
    reach: float
    tool_length: dict[str, float]
    arm_range: tuple[tuple[float, float], ...]

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> ArmGeometry:
        wrist = model.body("wrist")
        hand = model.body("hand")
        sonar = model.site_pos[int(model.site("sonar").id)]
        pinch = model.site_pos[int(model.site("pinch_site").id)]
        l1 = float(model.body("forearm").pos[0])
        l2 = float(wrist.pos[0])
        return cls(
            shoulder=tuple(model.body("shoulder").pos),
            l1=l1,
            l2=l2,
            reach=l1 + l2,
            tool_length={
                "sonar": float(hand.pos[0] + sonar[0]),
                "pinch": float(hand.pos[0] + pinch[0]),
            },
            arm_range=tuple(tuple(model.jnt_range[model.joint(n).id]) for n in ARM_JOINTS),
        )

    def facing(self, point, heading: float, reach: float) -> tuple[float, float, float]:
        """The base pose facing ``heading`` with its shoulder axis ``reach`` m short of
        ``point`` (horizontally, along the heading)."""
        c, s = math.cos(heading), math.sin(heading)
        sx, sy = point[0] - reach * c, point[1] - reach * s
        bx = sx - c * self.shoulder[0] + s * self.shoulder[1]
        by = sy - s * self.shoulder[0] - c * self.shoulder[1]
        return (bx, by, heading)

    def arm_ik(self, point, pitch: float, roll: float, tool: str, base) -> tuple[list, bool]:
        """Joint angles that put a tool point at ``point`` with the given pitch, the base
        at ``base`` ``(x, y, yaw)``; see :meth:`hero_sim.robot.kinematics.Robot.arm_ik`."""
        bx, by, byaw = base
        c, s = math.cos(byaw), math.sin(byaw)
        dx, dy = point[0] - bx, point[1] - by
        # The point in the base frame, relative to the shoulder.
        px = c * dx + s * dy - self.shoulder[0]
        py = -s * dx + c * dy - self.shoulder[1]
        pz = point[2] - self.shoulder[2]
        yaw = math.atan2(py, px) if px * px + py * py > 1e-12 else 0.0
        r = math.hypot(px, py)
        q, ok = self.plane_ik(r, pz, pitch, self.tool_length[tool])
        return [yaw, q[0], q[1], q[2], roll], ok and self.in_range(yaw, 0)

    def in_range(self, value: float, joint: int) -> bool:
        """Whether ``value`` (rad) is within arm joint ``joint``'s range."""
        lo, hi = self.arm_range[joint]
        return lo <= value <= hi

    def plane_ik(self, r: float, z: float, pitch: float, tool_length: float):
        """Shoulder pitch, elbow and wrist pitch for a tool point at (r, z) in the arm plane:
        ``(q, ok)``.

        ``r`` is horizontal distance from the shoulder axis, ``z`` height above the
        shoulder. Elbow-up solution; out-of-reach targets are stretched toward.
        """
        cp, sp = math.cos(pitch), math.sin(pitch)
        wr, wz = r - tool_length * cp, z + tool_length * sp  # wrist pitch axis
        l1, l2 = self.l1, self.l2
        dist2 = wr * wr + wz * wz
        cos_el = (dist2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2)
        ok = -1.0 <= cos_el <= 1.0
        cos_el = min(1.0, max(-1.0, cos_el))
        elbow = math.acos(cos_el)
        gamma = math.atan2(-wz, wr)
        beta = math.atan2(l2 * math.sin(elbow), l1 + l2 * cos_el)
        shoulder = gamma - beta
        wrist = pitch - shoulder - elbow
        q = [shoulder, elbow, wrist]
        for i in range(3):
            lo, hi = self.arm_range[i + 1]
            if not lo <= q[i] <= hi:
                ok = False
                q[i] = min(hi, max(lo, q[i]))
        return q, ok

    def sonar_ceiling(self, horizontal_reach: float = 0.0) -> float:
        """The highest the sonar can be (m above the floor) beaming straight down with
        the wrist ``horizontal_reach`` m out from the shoulder axis (0.12 m at least,
        to keep it clear of the torso)."""
        r = max(horizontal_reach, 0.12)
        wz = math.sqrt(max(0.0, (0.98 * self.reach) ** 2 - r * r))
        return self.shoulder[2] + wz - self.tool_length["sonar"]
