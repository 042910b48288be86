"""The HERO robot in a compiled scene: :class:`Robot` reads and sets its joints (base,
arm, gripper) and answers where it can put its tools.

The arm's closed-form inverse kinematics is :mod:`hero_sim.robot.ik`; posing the wrist
sonar is :mod:`hero_sim.robot.sonar`, with the base placed for each pose by
:mod:`hero_sim.robot.placement`; how close the robot comes to everything else is
:mod:`hero_sim.robot.clearance`. The :class:`Robot` methods of those names call them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import mujoco
import numpy as np

from hero_sim.assets import robot_xml

from . import sonar
from .clearance import POSE_MARGIN_M, Clearance, robot_body_ids
from .ik import ARM_JOINTS, ArmGeometry
from .placement import REACHES
from .sonar import SonarPose

__all__ = [
    "ARM_JOINTS",
    "BASE_JOINTS",
    "GRIPPER_OPEN",
    "POSE_MARGIN_M",
    "Clearance",
    "Reach",
    "Robot",
    "SonarPose",
    "reach",
    "robot_body_ids",
]

BASE_JOINTS = ("base_x", "base_y", "base_yaw")
GRIPPER_OPEN = 0.0445  # metres per finger: 89 mm (3.5 in) between the pads


class Robot:
    """Kinematic access to the robot of a compiled CS-HERO scene.

    Args:
        model: the compiled scene (``models/hero/scene.xml`` plus any object).
        data: its data; poses are written into ``data.qpos`` (and the matching position
            set points into ``data.ctrl``, so a following physics step holds them).

    Attributes:
        arm: the arm's lengths and limits (:class:`~hero_sim.robot.ik.ArmGeometry`).
        base_qposadr, base_dofadr, base_actuators: the base's planar joints' addresses
            and servos, in the order of :data:`BASE_JOINTS`; ``arm_*`` the same for
            :data:`ARM_JOINTS`; ``finger_*`` the two finger joints' (left, right).
        clearance: the robot's :class:`~hero_sim.robot.clearance.Clearance`.
        margin: how close (m) a sonar pose may bring the robot to anything else.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        self.model, self.data = model, data
        joint, actuator = model.joint, model.actuator
        fingers = ("finger_left", "finger_right")
        self.base_qposadr = [int(joint(n).qposadr[0]) for n in BASE_JOINTS]
        self.arm_qposadr = [int(joint(n).qposadr[0]) for n in ARM_JOINTS]
        self.arm_dofadr = [int(joint(n).dofadr[0]) for n in ARM_JOINTS]
        self.base_dofadr = [int(joint(n).dofadr[0]) for n in BASE_JOINTS]
        self.finger_qposadr = [int(joint(n).qposadr[0]) for n in fingers]
        self.finger_dofadr = [int(joint(n).dofadr[0]) for n in fingers]
        self.base_actuators = [int(actuator(n).id) for n in BASE_JOINTS]
        self.arm_actuators = [int(actuator(n).id) for n in ARM_JOINTS]
        self.gripper_actuator = int(actuator("gripper").id)
        self.sonar_site = int(model.site("sonar").id)
        self.pinch_site = int(model.site("pinch_site").id)
        self.hand_body = int(model.body("hand").id)
        self.arm = ArmGeometry.from_model(model)
        self.tool_length = self.arm.tool_length
        self.preferred_reach = REACHES[0]  # wrist distance from the shoulder axis
        bodies = robot_body_ids(model)
        self.clearance = Clearance(model, bodies)
        self._robot_geom = np.isin(model.geom_bodyid, bodies)
        self.margin = POSE_MARGIN_M

    # ----------------------------------------------------------------- the base
    @property
    def base_pose(self) -> tuple[float, float, float]:
        """The base's ``(x, y, yaw)`` (m, rad) from its planar joints."""
        q = self.data.qpos
        return (
            float(q[self.base_qposadr[0]]),
            float(q[self.base_qposadr[1]]),
            float(q[self.base_qposadr[2]]),
        )

    def set_base_pose(self, x: float, y: float, yaw: float) -> None:
        """Move the base kinematically to ``(x, y, yaw)`` and hold it there.

        Sets the planar joints, zeroes their velocities and moves the base servos' set
        points, so physics steps afterwards keep the base where it was put. Call
        ``mj_forward`` or ``mj_kinematics`` before reading positions.
        """
        q, v, u = self.data.qpos, self.data.qvel, self.data.ctrl
        for i, val in zip(range(3), (x, y, yaw)):
            q[self.base_qposadr[i]] = val
            v[self.base_dofadr[i]] = 0.0
            u[self.base_actuators[i]] = val

    def stand_facing(self, point, heading: float, reach: float) -> tuple[float, float, float]:
        """Place the base facing ``heading`` with its shoulder axis ``reach`` m short of
        ``point`` (horizontally, along the heading); returns the base pose used."""
        base = self.arm.facing(point, heading, reach)
        self.set_base_pose(*base)
        return base

    # ------------------------------------------------------------------ the arm
    @property
    def arm_qpos(self) -> np.ndarray:
        """The five arm joint angles (rad) in the order of :data:`ARM_JOINTS`."""
        return self.data.qpos[self.arm_qposadr].copy()

    def set_arm(self, q, hold: bool = True) -> None:
        """Set the arm's joints kinematically (and, if ``hold``, their servo set points)."""
        qpos, qvel, ctrl = self.data.qpos, self.data.qvel, self.data.ctrl
        for i in range(5):
            qpos[self.arm_qposadr[i]] = q[i]
            qvel[self.arm_dofadr[i]] = 0.0
            if hold:
                ctrl[self.arm_actuators[i]] = q[i]

    def command_arm(self, q) -> None:
        """Send the five arm joint set points to the position servos."""
        ctrl = self.data.ctrl
        for i in range(5):
            ctrl[self.arm_actuators[i]] = q[i]

    def set_gripper(self, opening: float, kinematic: bool = False) -> None:
        """Command the per-finger opening (m, 0 to :data:`GRIPPER_OPEN`).

        With ``kinematic`` the fingers are also put there at once (no physics).
        """
        opening = min(max(opening, 0.0), GRIPPER_OPEN)
        self.data.ctrl[self.gripper_actuator] = opening
        if kinematic:
            for qa, va in zip(self.finger_qposadr, self.finger_dofadr):
                self.data.qpos[qa] = opening
                self.data.qvel[va] = 0.0

    @property
    def gripper_opening(self) -> float:
        """The mean finger opening (m per finger)."""
        q = self.data.qpos
        return 0.5 * float(q[self.finger_qposadr[0]] + q[self.finger_qposadr[1]])

    def arm_ik(
        self,
        point,
        pitch: float,
        roll: float = 0.0,
        tool: str = "pinch",
        base: tuple[float, float, float] | None = None,
    ):
        """Joint angles that put a tool point at ``point`` with the given pitch.

        The tool axis is taken in the vertical plane through the shoulder axis and the
        point, ``pitch`` radians below horizontal (``pi/2`` points straight down).

        Args:
            point: world position (m) of the tool point.
            pitch: downward elevation of the tool axis (rad).
            roll: wrist roll (rad); 0 keeps the fingers closing horizontally across
                the arm plane.
            tool: ``"pinch"`` or ``"sonar"``.
            base: base pose to solve for; the current one by default.

        Returns:
            ``(q, ok)``: five joint angles, clamped to the joint ranges, and whether the
            pose was reachable without clamping.
        """
        base = self.base_pose if base is None else base
        return self.arm.arm_ik(point, pitch, roll, tool, base)

    # ---------------------------------------------------------------- the sonar
    def pose_sonar(
        self,
        origin,
        direction,
        heading: float | None = None,
        check: bool = True,
        reach: float | None = None,
    ) -> SonarPose:
        """Place base and arm so the sonar site sits at ``origin`` beaming along
        ``direction``: :func:`hero_sim.robot.sonar.pose_sonar`."""
        return sonar.pose_sonar(self, origin, direction, heading, check, reach)

    def sonar_down_line(self, points, heading: float):
        """The poses of a wrist-sonar line scan, beam straight down:
        :func:`hero_sim.robot.sonar.sonar_down_line`."""
        return sonar.sonar_down_line(self, points, heading)

    def sonar_poses(
        self, origins, directions, heading: float | None = None, targets=None, scene=None
    ):
        """Many sonar poses at once, as a sensing procedure takes them:
        :func:`hero_sim.robot.sonar.sonar_poses`."""
        return sonar.sonar_poses(self, origins, directions, heading, targets, scene)

    def contact_depth(self) -> float:
        """The deepest contact (m, 0 when none) between the robot and the object or the
        world in the current kinematics, by MuJoCo's collision pass (``mj_collision``):
        an independent check of the planner's :meth:`Clearance.distance`."""
        mujoco.mj_collision(self.model, self.data)
        n = self.data.ncon
        if not n:
            return 0.0
        con = self.data.contact
        g1, g2, dist = con.geom1[:n], con.geom2[:n], con.dist[:n]
        mine = self._robot_geom[g1] ^ self._robot_geom[g2]
        deep = -dist[mine]
        return float(max(0.0, deep.max())) if deep.size else 0.0

    def check_pose(self) -> float:
        """The robot's clearance (m, capped at the margin) in its current kinematics."""
        return self.clearance.distance(self.data, self.margin)

    def sonar_ceiling(self, horizontal_reach: float = 0.0) -> float:
        """The highest the sonar can be (m above the floor) beaming straight down with
        the wrist ``horizontal_reach`` m out from the shoulder axis (0.12 m at least,
        to keep it clear of the torso)."""
        return self.arm.sonar_ceiling(horizontal_reach)

    def site_pose(self, site: int) -> tuple[np.ndarray, np.ndarray]:
        """World position and rotation matrix (3x3) of a site after the last kinematics."""
        return self.data.site_xpos[site].copy(), self.data.site_xmat[site].reshape(3, 3).copy()


@dataclass(frozen=True)
class Reach:
    """How far the arm carries the wrist sonar, read from the compiled robot model.

    All lengths in metres. The sonar looking straight down has its wrist pitch axis
    ``tool_length`` above it; the wrist reaches at most ``arm_length`` from the shoulder
    (98 % of the two links, as :meth:`Robot.pose_sonar` uses).

    Attributes:
        shoulder_height: the shoulder pitch axis above the floor.
        shoulder_ahead: the shoulder ahead of the base centre.
        chassis_front: the chassis' front face ahead of the base centre.
        arm_length: the longest wrist distance from the shoulder used.
        tool_length: wrist pitch axis to the sonar.
        preferred: the wrist reach :meth:`Robot.pose_sonar` tries first.
    """

    shoulder_height: float
    shoulder_ahead: float
    chassis_front: float
    arm_length: float
    tool_length: float
    preferred: float

    def wrist_out(self, sonar_z: float) -> float:
        """How far out (m, horizontally from the shoulder) the arm holds the sonar
        looking straight down at height ``sonar_z``; 0 when it cannot lift it so high."""
        wz = sonar_z + self.tool_length - self.shoulder_height
        return math.sqrt(max(0.0, self.arm_length**2 - wz * wz))

    def ceiling(self, wrist_out: float) -> float:
        """The highest the sonar looks straight down from (m) with the wrist that far out."""
        wz = math.sqrt(max(0.0, self.arm_length**2 - wrist_out**2))
        return self.shoulder_height + wz - self.tool_length

    def over_reach(self, sonar_z: float) -> float:
        """How far past the chassis' front (m) the sonar can look down from ``sonar_z``,
        the chassis ``POSE_MARGIN_M`` short of what lies below."""
        front = self.chassis_front - self.shoulder_ahead + POSE_MARGIN_M
        return max(0.0, self.wrist_out(sonar_z) - front)


@functools.lru_cache(maxsize=1)
def reach() -> Reach:
    """The :class:`Reach` of the HERO model (``models/hero/robot.xml``), computed once."""
    model = mujoco.MjModel.from_xml_path(str(robot_xml()))
    data = mujoco.MjData(model)
    robot = Robot(model, data)
    chassis = model.geom("chassis_col")
    return Reach(
        shoulder_height=float(robot.arm.shoulder[2]),
        shoulder_ahead=float(robot.arm.shoulder[0]),
        chassis_front=float(chassis.pos[0] + chassis.size[0]),
        arm_length=0.98 * robot.arm.reach,
        tool_length=robot.tool_length["sonar"],
        preferred=robot.preferred_reach,
    )
