"""The HERO robot in a compiled scene: base placement, analytic arm IK, posing the sonar.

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

import collections
import functools
import math
import struct
from dataclasses import dataclass

import mujoco
import numpy as np

#: How close (m) a sonar pose may bring any robot collision geom to the object or the
#: world: closer, and the pose is refused (docs/how-it-works.md, "Where the sonar can go").
POSE_MARGIN_M = 0.005
#: Wrist reaches (m, from the shoulder axis) tried in turn when placing the base for a
#: sonar pose; the first pose that is reachable and clear of the margin is taken.
_REACHES = (0.30, 0.36, 0.42, 0.48, 0.54, 0.60, 0.24, 0.18, 0.12)
#: Bounding boxes within this much (m) of a limit are taken as across it: the batched
#: box test (:meth:`Clearance.close`) rounds differently from the one-pose test.
_SLACK_M = 1e-9
#: A clearance measurement of a pose that may be slid (Clearance.distance) looks this
#: much (m) beyond the distance asked about, so that the next poses need not be measured.
_CERTIFY_M = 0.05
#: Kept in hand against the distance routine's tolerance when proving a pose clear (m).
_CERTIFY_TOLERANCE_M = 1e-4
#: mj_geomDistance may read this much (m) under the gap between two geoms' bounding boxes
#: at most (its tolerance is MuJoCo's ccd_tolerance, 1e-6; 2.5e-10 was seen): a pair that
#: reads farther than this inside ``within`` has boxes within ``within`` of each other.
_BOX_SLACK_M = 1e-5
#: How many robot shapes' last measurements Clearance.distance keeps.
_SHAPES_KEPT = 16

ARM_JOINTS = ("shoulder_yaw", "shoulder_pitch", "elbow", "wrist_pitch", "wrist_roll")
BASE_JOINTS = ("base_x", "base_y", "base_yaw")
GRIPPER_OPEN = 0.0445  # metres per finger: 89 mm (3.5 in) between the pads
_DOWN = (0.0, 0.0, -1.0)
#: A sonar aim's five numbers as bytes, to compare exactly (signed zeros too).
_AIM = struct.Struct("5d")


def robot_body_ids(model: mujoco.MjModel) -> list[int]:
    """Bodies of the robot, in model order: the tree of the top body carrying ``base_x``.

    Empty when the model has no robot.
    """
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "base_x")
    if jid < 0:
        return []
    root = int(model.body_rootid[int(model.jnt_bodyid[jid])])
    return [b for b in range(1, model.nbody) if model.body_rootid[b] == root]


@dataclass(frozen=True)
class SonarPose:
    """Where :meth:`Robot.pose_sonar` really put the sonar.

    Attributes:
        origin: the sonar site's world position (m), read back after kinematics.
        direction: the beam axis (the site's +z), a unit vector in the world frame.
        ok: False when the requested pose is impossible: out of the arm's reach (the
            arm was clamped) or no base placement keeps the robot ``POSE_MARGIN_M`` clear
            of the object and the world.
        base: the base pose used, ``(x, y, yaw)`` in metres and radians.
        clearance: the smallest distance (m) from a robot collision geom to the object or
            the world in this pose, capped at the margin; negative is penetration.
        reachable: the arm reaches the pose (joint limits and link lengths), whatever
            the clearance.
    """

    origin: np.ndarray
    direction: np.ndarray
    ok: bool
    base: tuple[float, float, float]
    clearance: float = POSE_MARGIN_M
    reachable: bool = True
    reach: float = 0.30


class _Measured:
    """A clearance measurement that later poses of the same robot shape are judged from
    (:meth:`Clearance.distance`): per pair, a lower bound on its distance at ``anchor``
    (the base's ``(x, y)``), and the scene's pose then."""

    __slots__ = ("data", "anchor", "lower", "scene")

    def __init__(self, data, anchor, lower, scene):
        self.data, self.lower, self.scene = data, lower, scene
        self.anchor = (float(anchor[0]), float(anchor[1]))

    def slide(self, at) -> float:
        """How far (m) the base slid from the anchor to ``at``."""
        return math.hypot(at[0] - self.anchor[0], at[1] - self.anchor[1])


class Clearance:
    """How close the robot's collision geoms come to the object's and the world's.

    The geoms are those physics collides (MuJoCo collides a mesh as its convex hull, so a
    hollow object's collision geometry is its convex pieces, not its visual mesh). Pairs
    whose world bounding boxes, grown by the distance asked about, do not overlap are
    skipped; the rest go to ``mj_geomDistance``. One check costs tens of microseconds, a
    few when the pose only slid from one measured before (:meth:`distance`).

    Args:
        model: the compiled scene.
        robot_bodies: the robot's body ids (:func:`robot_body_ids`).
    """

    def __init__(self, model: mujoco.MjModel, robot_bodies):
        robot = set(int(b) for b in robot_bodies)
        body = model.geom_bodyid
        ct, ca = model.geom_contype, model.geom_conaffinity
        mine = [g for g in range(model.ngeom) if int(body[g]) in robot and (ct[g] or ca[g])]
        other = [g for g in range(model.ngeom) if int(body[g]) not in robot and (ct[g] or ca[g])]
        pairs = [(a, b) for a in mine for b in other if (ct[a] & ca[b]) or (ct[b] & ca[a])]
        self.model = model
        self.pairs = np.array(pairs, dtype=np.int64).reshape(-1, 2)
        self.geoms = np.array(sorted({g for p in pairs for g in p}), dtype=np.int64)
        self._pair_list = [(int(a), int(b)) for a, b in pairs]
        self._slot = {int(g): i for i, g in enumerate(self.geoms)}
        self._pa = np.array([self._slot[int(a)] for a, _ in pairs], dtype=np.int64)
        self._pb = np.array([self._slot[int(b)] for _, b in pairs], dtype=np.int64)
        aabb = model.geom_aabb[self.geoms]
        self._aabb_c, self._aabb_h = aabb[:, :3].copy(), aabb[:, 3:].copy()
        # Scene bodies that can move (not welded to the world): where they stand tells
        # whether a measurement still describes the scene.
        weld = model.body_weldid
        movable = sorted(
            {int(body[g]) for g in self.geoms if int(body[g]) not in robot and weld[body[g]]}
        )
        if movable and movable == list(range(movable[0], movable[-1] + 1)):
            self._scene_moving = slice(movable[0], movable[-1] + 1)  # a view, no copy
        else:
            self._scene_moving = np.array(movable, dtype=np.int64)
        # The last measurement of each recent robot shape that a later pose of that shape
        # may be proved clear from (distance): a pose that fails the margin is tried from
        # other wrist reaches, so a sonar line alternates between shapes.
        self._measured: collections.OrderedDict = collections.OrderedDict()
        # For many poses at once (Robot.sonar_poses): robot geoms against scene geoms,
        # for the clearance (the pairs above) and for contact (those and the explicit
        # <pair>s, all that mj_collision may report between the robot and the rest).
        explicit = []
        for a, b in zip(model.pair_geom1, model.pair_geom2):
            a, b = int(a), int(b)
            if (int(body[a]) in robot) != (int(body[b]) in robot):
                explicit.append((a, b) if int(body[a]) in robot else (b, a))
        touch = set(pairs) | set(explicit)
        self.robot_geoms = np.array(sorted({a for a, _ in touch}), dtype=np.int64)
        self.scene_geoms = np.array(sorted({b for _, b in touch}), dtype=np.int64)
        ri = {int(g): i for i, g in enumerate(self.robot_geoms)}
        si = {int(g): i for i, g in enumerate(self.scene_geoms)}
        self._masks = {}
        for name, which in (("clearance", pairs), ("contact", touch)):
            mask = np.zeros((len(ri), len(si)), dtype=bool)
            for a, b in which:
                mask[ri[a], si[b]] = True
            self._masks[name] = mask
        full = model.geom_aabb
        self._robot_c, self._robot_h = full[self.robot_geoms, :3], full[self.robot_geoms, 3:]
        self._scene_c, self._scene_h = full[self.scene_geoms, :3], full[self.scene_geoms, 3:]
        self._robot_c_any = bool(np.any(self._robot_c))
        lo = int(self.robot_geoms.min()) if len(self.robot_geoms) else 0
        hi = int(self.robot_geoms.max()) + 1 if len(self.robot_geoms) else 0
        self.robot_span = (lo, hi)
        self._robot_sel = self.robot_geoms - lo

    def scene_boxes(self, data: mujoco.MjData) -> tuple[np.ndarray, ...]:
        """World bounding boxes of :attr:`scene_geoms` now: centres, half sizes, lower
        and upper corners. They hold while the object and the world stand still (a
        sensing procedure moves only the robot)."""
        g = self.scene_geoms
        rot = data.geom_xmat[g].reshape(-1, 3, 3)
        centre = data.geom_xpos[g] + np.einsum("nij,nj->ni", rot, self._scene_c)
        half = np.einsum("nij,nj->ni", np.abs(rot), self._scene_h)
        return centre, half, centre - half, centre + half

    def close(self, xpos, xmat, scene, within: float, pairs: str = "clearance") -> np.ndarray:
        """For each of ``k`` robot poses, whether some robot-scene pair's bounding boxes
        come within ``within`` (m) of each other on every axis.

        Args:
            xpos, xmat: (k, m, 3) and (k, m, 9) world poses of the geoms
                ``robot_span[0]`` to ``robot_span[1] - 1`` (those of :attr:`robot_geoms`
                are read; a slice of ``data.geom_xpos`` and ``geom_xmat``).
            scene: :meth:`scene_boxes`.
            within: the distance asked about; 0 asks whether boxes overlap.
            pairs: ``"clearance"`` (the pairs :meth:`distance` measures) or
                ``"contact"`` (every pair ``mj_collision`` may report).

        Returns:
            (k,) bool. False proves the pose is farther than ``within`` from the scene
            (by those pairs); True only says the boxes do not prove it.
        """
        sel = self._robot_sel
        k, n = xpos.shape[0], len(sel)
        rot = xmat[:, sel].reshape(k, n, 3, 3)
        half = (np.abs(rot) @ self._robot_h[:, :, None])[..., 0]
        centre = xpos[:, sel]
        if self._robot_c_any:
            centre = centre + (rot @ self._robot_c[:, :, None])[..., 0]
        sc, sh, s_lo, s_hi = scene
        # Only a scene box near the box around all of a pose's robot geoms can be near
        # one of them: those (pose, scene geom) candidates are tested geom by geom.
        lo = (centre - half).min(axis=1) - within
        hi = (centre + half).max(axis=1) + within
        pose, geom = np.nonzero(((s_hi >= lo[:, None, :]) & (s_lo <= hi[:, None, :])).all(axis=2))
        out = np.zeros(k, dtype=bool)
        if len(pose):
            gap = np.abs(centre[pose] - sc[geom, None]) - half[pose] - sh[geom, None]
            hit = ((gap < within).all(axis=2) & self._masks[pairs].T[geom]).any(axis=1)
            out[pose[hit]] = True
        return out

    def distance(
        self, data: mujoco.MjData, within: float = POSE_MARGIN_M, shape=None, at=None, scene=None
    ) -> float:
        """The smallest robot-to-scene distance (m) after the last kinematics, capped at
        ``within``; negative values are penetration depths. The pairs measured are those
        whose world bounding boxes come within ``within`` on every axis.

        ``shape`` and ``at`` let most pairs be passed over without even their boxes:
        ``shape`` is anything that fixes the robot's configuration up to a sideways
        shift of the base (its heading and joint angles, compared exactly), ``at`` that
        shift (the base's ``(x, y)``, m). Each pair keeps a lower bound on its distance
        (its boxes' gap, or what ``mj_geomDistance`` measured, looking up to
        :data:`_CERTIFY_M` beyond ``within``). A robot that only slid ``d`` metres in a
        scene that stood still cannot have come more than ``d`` closer to anything, and
        neither can its boxes, so a pair whose bound less ``d`` still clears ``within``
        would not have been measured: only the other pairs' boxes are looked at, and the
        answer is the one without ``shape``. A sonar line slides the base a few
        millimetres per ping with the arm unchanged, so most of its poses look at one
        pair or none. ``scene`` is where the scene's bodies that can move stand
        (:meth:`scene_where`), if the caller took it after the scene last moved.
        """
        g = self.geoms
        if not len(g):
            return within
        m = self.model
        if shape is not None and scene is None:
            scene = self.scene_where(data)
        last = self._last_of(data, shape, scene)
        if last is not None:
            lower = last.lower - last.slide(at)
            best = within
            reach = within + _CERTIFY_M
            pairs = self._pair_list
            close = []
            for k in (lower < within + _CERTIFY_TOLERANCE_M).nonzero()[0].tolist():
                a, b = pairs[k]
                dist = mujoco.mj_geomDistance(m, data, a, b, reach, None)
                lower[k] = dist
                if dist < within - _BOX_SLACK_M:
                    best = min(best, float(dist))  # its boxes cannot be apart: it counts
                elif dist < within:
                    close.append((k, dist))
            if close:
                # Just under ``within``, a pair counts as it would without a shape: only if
                # the box test keeps it (mj_geomDistance may read a hair under the gap).
                kept = (self._gaps(data, [k for k, _ in close]) < within).all(axis=1)
                best = min([best] + [float(d) for (_, d), keep in zip(close, kept) if keep])
            # The same measurement as a new _Measured(data, at, lower, last.scene), kept
            # in place (a line scan slides one shape hundreds of times).
            last.anchor, last.lower = (float(at[0]), float(at[1])), lower
            self._measured.move_to_end(shape)
            return best
        gap = self._gaps(data)
        kept = (gap < within).all(axis=1)  # the pairs that count: the box test keeps them
        # With a shape, pairs up to _CERTIFY_M farther are measured too, so that their
        # bounds outlive a slide (mj_geomDistance's figure does not depend on the cap).
        reach = within + _CERTIFY_M if shape is not None else within
        near = (
            np.flatnonzero((gap < reach).all(axis=1)) if shape is not None else np.flatnonzero(kept)
        )
        best = within
        if shape is not None:
            lower = gap.max(axis=1)  # boxes apart along an axis bound the distance
        for k in near:
            a, b = self.pairs[k]
            dist = mujoco.mj_geomDistance(m, data, int(a), int(b), reach, None)
            if shape is not None:
                lower[k] = dist
            if dist < best and kept[k]:
                best = float(dist)
        if shape is not None:
            self._remember(shape, _Measured(data, at, lower, scene))
        return best

    def _remember(self, shape, measured: _Measured) -> None:
        """Keep ``measured`` as ``shape``'s last measurement (the most recent shapes only)."""
        self._measured[shape] = measured
        self._measured.move_to_end(shape)
        if len(self._measured) > _SHAPES_KEPT:
            self._measured.popitem(last=False)

    def _gaps(self, data: mujoco.MjData, pairs=None) -> np.ndarray:
        """Per pair (all, or the indices ``pairs``), the gap between the two geoms' world
        bounding boxes along each axis (m; negative where they overlap)."""
        g = self.geoms
        xmat = data.geom_xmat[g].reshape(-1, 3, 3)
        centre = data.geom_xpos[g] + np.einsum("nij,nj->ni", xmat, self._aabb_c)
        half = np.einsum("nij,nj->ni", np.abs(xmat), self._aabb_h)
        pa, pb = (self._pa, self._pb) if pairs is None else (self._pa[pairs], self._pb[pairs])
        return np.abs(centre[pa] - centre[pb]) - half[pa] - half[pb]

    def _last_of(self, data: mujoco.MjData, shape, scene: bytes):
        """The last measurement of ``shape`` in ``data``, if the scene has not moved since
        (``scene``: :meth:`scene_where` now)."""
        last = self._measured.get(shape) if shape is not None else None
        if last is None or last.data is not data or last.scene != scene:
            return None
        return last

    def scene_where(self, data: mujoco.MjData) -> bytes:
        """Where the scene's bodies that can move stand now, to compare exactly."""
        b = self._scene_moving
        return data.xpos[b].tobytes() + data.xquat[b].tobytes()


class Robot:
    """Kinematic access to the robot of a compiled CS-HERO scene.

    Args:
        model: the compiled scene (``models/hero/scene.xml`` plus any object).
        data: its data; poses are written into ``data.qpos`` (and the matching position
            set points into ``data.ctrl``, so a following physics step holds them).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData):
        self.model, self.data = model, data
        self._base_q = [int(model.joint(n).qposadr[0]) for n in BASE_JOINTS]
        self._arm_q = [int(model.joint(n).qposadr[0]) for n in ARM_JOINTS]
        self._arm_v = [int(model.joint(n).dofadr[0]) for n in ARM_JOINTS]
        self._base_v = [int(model.joint(n).dofadr[0]) for n in BASE_JOINTS]
        fingers = ("finger_left", "finger_right")
        #: qpos and qvel addresses of the two finger joints (left, right).
        self.finger_qposadr = [int(model.joint(n).qposadr[0]) for n in fingers]
        self.finger_dofadr = [int(model.joint(n).dofadr[0]) for n in fingers]
        self._base_u = [int(model.actuator(n).id) for n in BASE_JOINTS]
        self._arm_u = [int(model.actuator(n).id) for n in ARM_JOINTS]
        self.gripper_actuator = int(model.actuator("gripper").id)
        self.sonar_site = int(model.site("sonar").id)
        self.pinch_site = int(model.site("pinch_site").id)
        self.hand_body = int(model.body("hand").id)
        self._arm_range = [tuple(model.jnt_range[model.joint(n).id]) for n in ARM_JOINTS]

        # Arm geometry, read from the compiled model so the XML stays the one source.
        wrist = model.body("wrist")
        hand = model.body("hand")
        self._shoulder = tuple(model.body("shoulder").pos)  # in the base frame
        self._l1 = float(model.body("forearm").pos[0])
        self._l2 = float(wrist.pos[0])
        self.tool_length = {
            "sonar": float(hand.pos[0] + model.site_pos[self.sonar_site][0]),
            "pinch": float(hand.pos[0] + model.site_pos[self.pinch_site][0]),
        }
        self._reach = self._l1 + self._l2
        self.preferred_reach = _REACHES[0]  # wrist distance from the shoulder axis
        bodies = robot_body_ids(model)
        self.clearance = Clearance(model, bodies)
        self._robot_geom = np.isin(model.geom_bodyid, bodies)
        self.margin = POSE_MARGIN_M

    # ----------------------------------------------------------------- the base
    @property
    def base_pose(self) -> tuple[float, float, float]:
        """The base's ``(x, y, yaw)`` (m, rad) from its planar joints."""
        q = self.data.qpos
        return (float(q[self._base_q[0]]), float(q[self._base_q[1]]), float(q[self._base_q[2]]))

    def set_base_pose(self, x: float, y: float, yaw: float) -> None:
        """Move the base kinematically to ``(x, y, yaw)`` and hold it there.

        Sets the planar joints, zeroes their velocities and moves the base servos' set
        points, so physics steps afterwards keep the base where it was put. Call
        ``mj_forward`` or ``mj_kinematics`` before reading positions.
        """
        q, v, u = self.data.qpos, self.data.qvel, self.data.ctrl
        for i, val in zip(range(3), (x, y, yaw)):
            q[self._base_q[i]] = val
            v[self._base_v[i]] = 0.0
            u[self._base_u[i]] = val

    def stand_facing(self, point, heading: float, reach: float) -> tuple[float, float, float]:
        """Place the base facing ``heading`` with its shoulder axis ``reach`` m short of
        ``point`` (horizontally, along the heading); returns the base pose used."""
        base = self._facing(point, heading, reach)
        self.set_base_pose(*base)
        return base

    def _facing(self, point, heading: float, reach: float) -> tuple[float, float, float]:
        """The base pose :meth:`stand_facing` takes (nothing is moved)."""
        c, s = math.cos(heading), math.sin(heading)
        sx, sy = point[0] - reach * c, point[1] - reach * s
        bx = sx - c * self._shoulder[0] + s * self._shoulder[1]
        by = sy - s * self._shoulder[0] - c * self._shoulder[1]
        return (bx, by, heading)

    # ------------------------------------------------------------------ the arm
    @property
    def arm_qpos(self) -> np.ndarray:
        """The five arm joint angles (rad) in the order of :data:`ARM_JOINTS`."""
        return self.data.qpos[self._arm_q].copy()

    def set_arm(self, q, hold: bool = True) -> None:
        """Set the arm's joints kinematically (and, if ``hold``, their servo set points)."""
        qpos, qvel, ctrl = self.data.qpos, self.data.qvel, self.data.ctrl
        for i in range(5):
            qpos[self._arm_q[i]] = q[i]
            qvel[self._arm_v[i]] = 0.0
            if hold:
                ctrl[self._arm_u[i]] = q[i]

    def command_arm(self, q) -> None:
        """Send the five arm joint set points to the position servos."""
        ctrl = self.data.ctrl
        for i in range(5):
            ctrl[self._arm_u[i]] = q[i]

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
        bx, by, byaw = self.base_pose if base is None else base
        c, s = math.cos(byaw), math.sin(byaw)
        dx, dy = point[0] - bx, point[1] - by
        # The point in the base frame, relative to the shoulder.
        px = c * dx + s * dy - self._shoulder[0]
        py = -s * dx + c * dy - self._shoulder[1]
        pz = point[2] - self._shoulder[2]
        yaw = math.atan2(py, px) if px * px + py * py > 1e-12 else 0.0
        r = math.hypot(px, py)
        q, ok = self._plane_ik(r, pz, pitch, self.tool_length[tool])
        return [yaw, q[0], q[1], q[2], roll], ok and self._in_range(yaw, 0)

    def _in_range(self, value: float, joint: int) -> bool:
        lo, hi = self._arm_range[joint]
        return lo <= value <= hi

    def _plane_ik(self, r: float, z: float, pitch: float, tool_length: float):
        """Shoulder pitch, elbow and wrist pitch for a tool point at (r, z) in the arm plane.

        ``r`` is horizontal distance from the shoulder axis, ``z`` height above the
        shoulder. Elbow-up solution; out-of-reach targets are stretched toward.
        """
        cp, sp = math.cos(pitch), math.sin(pitch)
        wr, wz = r - tool_length * cp, z + tool_length * sp  # wrist pitch axis
        l1, l2 = self._l1, self._l2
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
            lo, hi = self._arm_range[i + 1]
            if not lo <= q[i] <= hi:
                ok = False
                q[i] = min(hi, max(lo, q[i]))
        return q, ok

    # ---------------------------------------------------------------- the sonar
    def pose_sonar(
        self,
        origin,
        direction,
        heading: float | None = None,
        check: bool = True,
        reach: float | None = None,
    ) -> SonarPose:
        """Place base and arm so the sonar site sits at ``origin`` beaming along ``direction``.

        The base turns to face the beam's horizontal direction (for a vertical beam it
        keeps facing ``heading``, rad, by default the direction from where the base
        stands to ``origin``), and the arm's inverse kinematics puts the sonar there
        from a wrist reach of 0.30 m. When that pose brings the robot within
        :data:`POSE_MARGIN_M` of the object or the world (the chassis under an object
        the arm reaches over, say), the base stands farther back -- then closer in --
        and the first pose that the arm reaches and that keeps the margin is taken.
        When none does, the pose is impossible: ``ok`` is False, and the robot is left
        in the clearest of the poses tried. Kinematic only (``mj_kinematics``), no
        physics.

        Args:
            origin: wanted sonar position, world frame (m).
            direction: wanted beam direction, world frame (need not be unit length).
            heading: base heading for (near-)vertical beams.
            check: False skips the clearance check (the first wrist reach is taken).
            reach: the wrist reach to use (m; e.g. the one a planned pose used, to
                realise that pose with the arm's tracking error): no other is tried.

        Returns:
            Where the sonar really is, whether the pose is possible, the base pose and
            the clearance.
        """
        ox, oy, oz, yaw, pitch, horizontal, longest = self._aim(origin, direction, heading)
        reaches = self._reaches(longest) if reach is None else (max(min(reach, longest), 0.12),)
        place = self._placer(oz, yaw, pitch, horizontal, reaches, check)
        ok, base, clear, reachable, reach, _ = place(ox, oy)
        xmat = self.data.site_xmat[self.sonar_site]
        return SonarPose(
            origin=self.data.site_xpos[self.sonar_site].copy(),
            direction=np.array((xmat[2], xmat[5], xmat[8])),
            ok=ok,
            base=base,
            clearance=float(clear),
            reachable=bool(reachable),
            reach=float(reach),
        )

    def sonar_down_line(self, points, heading: float):
        """:meth:`pose_sonar` with the beam straight down for each of ``points`` (all at
        one height), the base facing ``heading``: the poses of a wrist-sonar line scan.

        The arm's joints for each wrist reach are solved at most once for the whole line,
        the first time that reach is tried (they depend only on the height), so each
        point only places the base and checks the clearance; the answers are
        :meth:`pose_sonar`'s, by construction (the same arithmetic in the same order).

        Returns:
            ``(origins, directions, ok)``: (k, 3) where the sonar really is and where it
            beams (the site's +z), and whether each pose is possible. The robot is left
            in the last pose.
        """
        if heading is None:
            raise ValueError(
                "sonar_down_line: a heading is needed (pose_sonar's default "
                "depends on where each earlier pose left the base)"
            )
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        origins, directions = np.empty_like(points), np.empty_like(points)
        ok = np.zeros(len(points), dtype=bool)
        if not len(points):
            return origins, directions, ok
        if np.any(points[:, 2] != points[0, 2]):
            raise ValueError("sonar_down_line: the points must all be at one height")
        _, _, oz, yaw, pitch, horizontal, longest = self._aim(points[0], _DOWN, heading)
        place = self._placer(oz, yaw, pitch, horizontal, self._reaches(longest))
        site = self.data.site_xpos[self.sonar_site]
        xmat = self.data.site_xmat[self.sonar_site]
        for i, (ox, oy, _) in enumerate(points.tolist()):
            ok[i] = place(ox, oy)[0]
            origins[i] = site
            directions[i] = xmat[2], xmat[5], xmat[8]
        return origins, directions, ok

    def _placer(self, oz, yaw, pitch, horizontal, reaches, check: bool = True):
        """Sonar poses at height ``oz`` beaming one way (downward ``pitch``, horizontal
        share ``horizontal``) from a base facing ``yaw``, as ``place(ox, oy) -> (ok, base,
        clearance, reachable, reach, q)``: the robot is put in the first of ``reaches``
        whose pose for a sonar at ``(ox, oy)`` the arm reaches and that keeps the margin
        (not checked without ``check``), else in the clearest (``ok`` False), held there
        (base and arm joints ``(0, *q, 0)`` set, their velocities zeroed and servo set
        points moved), after ``mj_kinematics``.

        What the poses share is taken once: the heading's terms (as :meth:`_facing`
        computes them), each wrist reach's joints (solved when first needed) and robot
        shape (the fingers do not move), the joints already held and where the scene
        stands -- the same operations in the same order on the same numbers as posing
        each alone, so the same bits. A sonar line places hundreds of poses this way;
        nothing else may move the robot between them.
        """
        m, d, margin, distance = self.model, self.data, self.margin, self.clearance.distance
        qpos, ctrl = d.qpos, d.ctrl
        (b0, b1, b2), (u0, u1, u2) = self._base_q, self._base_u
        c, s = math.cos(yaw), math.sin(yaw)
        sh0, sh1 = self._shoulder[0], self._shoulder[1]
        cs0, ss1, ss0, cs1 = c * sh0, s * sh1, s * sh0, c * sh1
        fingers = (float(qpos[self.finger_qposadr[0]]), float(qpos[self.finger_qposadr[1]]))
        ls, z = self.tool_length["sonar"], oz - self._shoulder[2]
        plans: list = []  # per wrist reach tried so far: its joints, shape and base offset

        def plan(j: int):
            if j == len(plans):
                reach = reaches[j]
                r = reach + ls * horizontal  # sonar distance from the shoulder axis, in plane
                q, reachable = self._plane_ik(r, z, pitch, ls)
                arm = (0.0, *q, 0.0)
                plans.append((reach, r * c, r * s, arm, reachable, (yaw, *q, *fingers)))
            return plans[j]

        held = scene = None  # the arm joints in data (velocities zeroed); the scene

        def hold(base, arm) -> None:
            nonlocal held, scene
            if held is None:  # the first pose: everything a held pose sets
                self.set_base_pose(*base)
                self.set_arm(arm)
            else:  # the base's velocities are zero already, and maybe the arm is held
                qpos[b0], qpos[b1], qpos[b2] = base
                ctrl[u0], ctrl[u1], ctrl[u2] = base
                if arm is not held:
                    self.set_arm(arm)
            held = arm
            mujoco.mj_kinematics(m, d)
            if check and scene is None:  # only the robot moves: the scene stays put
                scene = self.clearance.scene_where(d)

        def place(ox: float, oy: float):
            best = None
            for j in range(len(reaches)):
                reach, rc, rs, arm, reachable, shape = plan(j)
                base = (ox - rc - cs0 + ss1, oy - rs - ss0 - cs1, yaw)  # _facing's sums
                hold(base, arm)
                clear = distance(d, margin, shape, base, scene) if check else margin
                if reachable and clear >= margin:
                    return True, base, clear, reachable, reach, arm[1:4]
                key = (reachable, clear)
                if best is None or key > best[0]:
                    best = (key, base, arm, reach)
            (reachable, clear), base, arm, reach = best
            hold(base, arm)
            return False, base, clear, reachable, reach, arm[1:4]

        return place

    @staticmethod
    @functools.lru_cache(maxsize=64)
    def _reaches(longest: float) -> tuple[float, ...]:
        """The wrist reaches :meth:`pose_sonar` tries, in turn, where the arm reaches
        ``longest`` m at most: :data:`_REACHES` within ``[0.12, longest]``, once each."""
        return tuple(dict.fromkeys(max(min(r, longest), 0.12) for r in _REACHES))

    def _aim(self, origin, direction, heading):
        """The sonar pose's geometry: ``(ox, oy, oz, yaw, pitch, horizontal, longest)``:
        the base heading, the beam's downward pitch and horizontal share, and the longest
        wrist reach the arm has at that height (m)."""
        ox, oy, oz = float(origin[0]), float(origin[1]), float(origin[2])
        dx, dy, dz = float(direction[0]), float(direction[1]), float(direction[2])
        norm = math.sqrt(dx * dx + dy * dy + dz * dz)
        dx, dy, dz = dx / norm, dy / norm, dz / norm
        horizontal = math.hypot(dx, dy)
        if horizontal > 1e-6:
            yaw = math.atan2(dy, dx)
        elif heading is not None:
            yaw = heading
        else:
            bx, by, _ = self.base_pose
            yaw = math.atan2(oy - by, ox - bx)
        pitch = math.atan2(-dz, horizontal)
        # Wrist pitch axis behind the sonar along the beam; its height fixes how far
        # out the wrist may stand.
        wz = oz - self.tool_length["sonar"] * dz - self._shoulder[2]
        max_r2 = (0.98 * self._reach) ** 2 - wz * wz
        longest = math.sqrt(max_r2) if max_r2 > 0.0 else 0.0
        return ox, oy, oz, yaw, pitch, horizontal, longest

    def _put(self, base, q) -> None:
        """Base and arm joints to ``base`` and ``(0, *q, 0)``, then ``mj_kinematics``: a
        pose for reading only (velocities and servo set points are left alone)."""
        qpos, (b0, b1, b2), (a0, a1, a2, a3, a4) = self.data.qpos, self._base_q, self._arm_q
        qpos[b0], qpos[b1], qpos[b2] = base
        qpos[a0], qpos[a4] = 0.0, 0.0
        qpos[a1], qpos[a2], qpos[a3] = q
        mujoco.mj_kinematics(self.model, self.data)

    def sonar_poses(
        self, origins, directions, heading: float | None = None, targets=None, scene=None
    ):
        """:meth:`pose_sonar` for many sonar poses at once, as a sensing procedure takes them.

        For each ``i``: the pose planned at ``origins[i]`` beaming along ``directions[i]``
        (``pose_sonar(origins[i], directions[i], heading)``: IK, clearance with the
        margin, other wrist reaches when the first fails); when it is possible, the pose
        the arm really takes at ``targets[i]`` (the command plus the arm's error) from the
        planned wrist reach (``pose_sonar(targets[i], ..., check=False, reach=...)``);
        and MuJoCo's collision pass on that pose (:meth:`contact_depth`).

        The answers are those of the one-at-a-time calls, by construction: the same IK
        code and MuJoCo's own kinematics for every pose. What is batched is the
        clearance: every robot geom's bounding box against every scene geom's, for all
        poses at once; only a pose whose boxes come within the margin (or that the
        arm cannot reach from its first wrist reach) is planned again by
        the full search of :meth:`pose_sonar` (through the same placer), which measures
        those pairs with ``mj_geomDistance``;
        and only a taken pose whose boxes overlap goes through ``mj_collision`` (boxes
        apart cannot be in contact). The robot is left in one of the poses; its
        velocities and servo set points are not touched, so the caller parks it.

        Args:
            origins: (k, 3) commanded sonar positions (m, world frame).
            directions: (k, 3) beam directions (or one (3,) for all).
            heading: base heading for (near-)vertical beams.
            targets: (k, 3) where the arm really puts the sonar; None: at the command
                (the pose taken is the planned one).
            scene: the scene's bounding boxes (:meth:`Clearance.scene_boxes`) when the
                caller keeps them while the object stands still; computed by default.

        Returns:
            ``(ok, origin, direction, depth)``: (k,) whether each pose is possible; (k, 3)
            the sonar site's real position and beam axis in the pose taken (undefined
            where not ok); (k,) the deepest contact MuJoCo finds in it (0 where not ok).
        """
        origins = np.asarray(origins, dtype=float).reshape(-1, 3)
        k = len(origins)
        dirs = np.asarray(directions, dtype=float)
        if dirs.shape != (k, 3):
            dirs = np.broadcast_to(dirs, (k, 3))
        ok = np.zeros(k, dtype=bool)
        origin, direction, depth = np.zeros((k, 3)), np.zeros((k, 3)), np.zeros(k)
        if k == 0:
            return ok, origin, direction, depth
        aims = self._beam_aims(dirs, heading)
        if aims is None:  # a vertical beam without a heading follows the base: in order
            for i in range(k):
                pose = self.pose_sonar(origins[i], dirs[i], heading)
                ok[i] = pose.ok
                if pose.ok and targets is not None:
                    pose = self.pose_sonar(targets[i], dirs[i], heading, False, pose.reach)
                origin[i], direction[i] = pose.origin, pose.direction
                depth[i] = self.contact_depth() if ok[i] else 0.0
            return ok, origin, direction, depth
        poses = self._solve_line(origins, aims, None)
        cl = self.clearance
        rg = slice(*cl.robot_span)
        xpos, xmat = self.data.geom_xpos, self.data.geom_xmat
        spos, smat = self.data.site_xpos[self.sonar_site], self.data.site_xmat[self.sonar_site]
        gpos = np.empty((k, rg.stop - rg.start, 3))
        gmat = np.empty((k, rg.stop - rg.start, 9))
        m, d, qpos = self.model, self.data, self.data.qpos
        (b0, b1, b2), (a0, a1, a2, a3, a4) = self._base_q, self._arm_q
        qpos[a0], qpos[a4] = 0.0, 0.0
        site = targets is None  # else the pose taken replaces the planned one
        for i, (_, _, (bx, by, byaw), (q1, q2, q3)) in enumerate(poses):
            qpos[b0], qpos[b1], qpos[b2], qpos[a1], qpos[a2], qpos[a3] = bx, by, byaw, q1, q2, q3
            mujoco.mj_kinematics(m, d)
            gpos[i], gmat[i] = xpos[rg], xmat[rg]
            if site:
                origin[i], direction[i] = spos, smat[2::3]
        if scene is None:
            scene = cl.scene_boxes(self.data)
        near = cl.close(gpos, gmat, scene, self.margin + _SLACK_M, "clearance")
        # These are planned by pose_sonar's full search, exact: pose_sonar(origins[i],
        # dirs[i], heading) written out, the poses of one aim (a scan line's: one height
        # and beam) sharing its placer, as they follow one another.
        aim = place = None
        for i in np.flatnonzero(near | ~np.array([p[0] for p in poses])).tolist():
            ox, oy, oz, yaw, pitch, horizontal, longest = self._aim(origins[i], dirs[i], heading)
            key = _AIM.pack(oz, yaw, pitch, horizontal, longest)  # compared bit for bit
            if key != aim:
                aim, place = key, self._placer(oz, yaw, pitch, horizontal, self._reaches(longest))
            taken, base, _, _, reach, q = place(ox, oy)
            poses[i][0:3] = taken, reach, base
            if not taken:
                continue
            poses[i][3] = list(q)
            gpos[i], gmat[i] = xpos[rg], xmat[rg]
            origin[i], direction[i] = spos, smat[2::3]
        for i in range(k):
            ok[i] = poses[i][0]
        if targets is not None:
            taken = np.flatnonzero(ok).tolist()
            points = np.asarray(targets, dtype=float).reshape(-1, 3)[taken]
            moved = self._solve_line(points, [aims[i] for i in taken], [poses[i][1] for i in taken])
            qpos[a0], qpos[a4] = 0.0, 0.0
            for i, (_, _, base, q) in zip(taken, moved):
                bx, by, byaw = base
                q1, q2, q3 = q
                qpos[b0], qpos[b1], qpos[b2], qpos[a1], qpos[a2], qpos[a3] = (
                    bx,
                    by,
                    byaw,
                    q1,
                    q2,
                    q3,
                )
                mujoco.mj_kinematics(m, d)
                gpos[i], gmat[i] = xpos[rg], xmat[rg]
                origin[i], direction[i] = spos, smat[2::3]
                poses[i][2:4] = base, q
        touching = ok & cl.close(gpos, gmat, scene, _SLACK_M, "contact")
        for i in np.flatnonzero(touching):
            self._put(poses[i][2], poses[i][3])
            depth[i] = self.contact_depth()
        return ok, origin, direction, depth

    def _beam_aims(self, directions: np.ndarray, heading) -> list | None:
        """Per beam of ``directions`` ((k, 3)), what :meth:`_aim` and :meth:`_plane_ik`
        take from its direction alone: ``(dz, horizontal, yaw, pitch, cos yaw, sin yaw,
        cos pitch, sin pitch)``, dz of the unit axis. A row with the same bits as the one
        before shares its terms (the same object: a scan line beams one way). None when
        a beam is vertical and ``heading`` is None (then the base's own pose sets the
        heading)."""
        atan2, cos, hypot, sin, sqrt = math.atan2, math.cos, math.hypot, math.sin, math.sqrt
        raw = np.ascontiguousarray(directions, dtype=float).tobytes()
        out: list = []
        last = aim = None
        for i, (dx, dy, dz) in enumerate(directions.tolist()):
            bits = raw[24 * i : 24 * i + 24]
            if bits != last:
                norm = sqrt(dx * dx + dy * dy + dz * dz)
                dx, dy, dz = dx / norm, dy / norm, dz / norm
                horizontal = hypot(dx, dy)
                if horizontal > 1e-6:
                    yaw = atan2(dy, dx)
                elif heading is None:
                    return None
                else:
                    yaw = heading
                pitch = atan2(-dz, horizontal)
                aim = (dz, horizontal, yaw, pitch, cos(yaw), sin(yaw), cos(pitch), sin(pitch))
                last = bits
            out.append(aim)
        return out

    def _solve_line(self, points: np.ndarray, aims: list, reaches):
        """``[reachable, reach, base, q]`` of sonar poses at ``points`` ((k, 3)) beaming as
        ``aims`` say (:meth:`_beam_aims`): :meth:`_aim`, :meth:`_plane_ik` and
        :meth:`_facing` from the first wrist reach (or ``reaches[i]``, clamped as
        :meth:`pose_sonar` clamps it), written out in one loop -- the same operations in
        the same order, so the same bits (tests/hero_sim/robot/test_kinematics.py checks
        it). A pose at the same height (bit for bit), with the same aim and wrist reach
        asked as the one before, shares its joints: only the base moves along a line."""
        acos, atan2, sin, sqrt = math.acos, math.atan2, math.sin, math.sqrt
        ls = self.tool_length["sonar"]
        sh0, sh1, sh2 = self._shoulder
        l1, l2 = self._l1, self._l2
        reach2 = (0.98 * self._reach) ** 2
        el_num = l1 * l1
        el_den = 2.0 * l1 * l2
        limits = self._arm_range[1:4]
        first = _REACHES[0]
        points = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
        z = points[:, 2].copy().view(np.int64)  # heights' bits
        same_z = [False, *(z[1:] == z[:-1]).tolist()]
        out = []
        last = None  # the aim, reach asked and solution of the pose before
        for i, (ox, oy, oz) in enumerate(points.tolist()):
            aim = aims[i]
            asked = first if reaches is None else reaches[i]
            if last is not None and same_z[i] and last[0] is aim and last[1] == asked:
                ok, reach, r, c, s, q = last[2]
                sx, sy = ox - r * c, oy - r * s
                base = (sx - c * sh0 + s * sh1, sy - s * sh0 - c * sh1, aim[2])
                out.append([ok, reach, base, q])
                continue
            dz, horizontal, yaw, pitch, c, s, cp, sp = aim
            wz = oz - ls * dz - sh2
            max_r2 = reach2 - wz * wz
            longest = sqrt(max_r2) if max_r2 > 0.0 else 0.0
            reach = max(min(asked, longest), 0.12)
            r = reach + ls * horizontal
            sx, sy = ox - r * c, oy - r * s
            base = (sx - c * sh0 + s * sh1, sy - s * sh0 - c * sh1, yaw)
            # _plane_ik(r, oz - sh2, pitch, ls)
            wr, wz = r - ls * cp, oz - sh2 + ls * sp
            cos_el = (wr * wr + wz * wz - el_num - l2 * l2) / el_den
            ok = -1.0 <= cos_el <= 1.0
            cos_el = min(1.0, max(-1.0, cos_el))
            elbow = acos(cos_el)
            shoulder = atan2(-wz, wr) - atan2(l2 * sin(elbow), l1 + l2 * cos_el)
            q = [shoulder, elbow, pitch - shoulder - elbow]
            for j, (lo, hi) in enumerate(limits):
                if not lo <= q[j] <= hi:
                    ok = False
                    q[j] = min(hi, max(lo, q[j]))
            out.append([ok, reach, base, q])
            last = (aim, asked, (ok, reach, r, c, s, q))
        return out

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
        r = max(horizontal_reach, 0.12)
        wz = math.sqrt(max(0.0, (0.98 * self._reach) ** 2 - r * r))
        return self._shoulder[2] + wz - self.tool_length["sonar"]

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
    from hero_sim.assets import robot_xml

    model = mujoco.MjModel.from_xml_path(str(robot_xml()))
    data = mujoco.MjData(model)
    robot = Robot(model, data)
    chassis = model.geom("chassis_col")
    return Reach(
        shoulder_height=float(robot._shoulder[2]),
        shoulder_ahead=float(robot._shoulder[0]),
        chassis_front=float(chassis.pos[0] + chassis.size[0]),
        arm_length=0.98 * robot._reach,
        tool_length=robot.tool_length["sonar"],
        preferred=robot.preferred_reach,
    )
