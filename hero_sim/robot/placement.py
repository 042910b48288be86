"""Where the base stands for a wrist-sonar pose: the pose's geometry (:func:`aim`), the
wrist reaches tried in turn (:func:`wrist_reaches`), and the placer that puts the robot in
the first that the arm reaches and that keeps the clearance margin (:func:`placer`)."""

from __future__ import annotations

import functools
import math

import mujoco

#: Wrist reaches (m, from the shoulder axis) tried in turn when placing the base for a
#: sonar pose; the first pose that is reachable and clear of the margin is taken.
REACHES = (0.30, 0.36, 0.42, 0.48, 0.54, 0.60, 0.24, 0.18, 0.12)


@functools.lru_cache(maxsize=64)
def wrist_reaches(longest: float) -> tuple[float, ...]:
    """The wrist reaches a sonar pose tries, in turn, where the arm reaches ``longest`` m
    at most: :data:`REACHES` within ``[0.12, longest]``, once each."""
    return tuple(dict.fromkeys(max(min(r, longest), 0.12) for r in REACHES))


def aim(robot, origin, direction, heading):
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
        bx, by, _ = robot.base_pose
        yaw = math.atan2(oy - by, ox - bx)
    pitch = math.atan2(-dz, horizontal)
    # Wrist pitch axis behind the sonar along the beam; its height fixes how far
    # out the wrist may stand.
    arm_geometry = robot.arm
    wz = oz - arm_geometry.tool_length["sonar"] * dz - arm_geometry.shoulder[2]
    max_r2 = (0.98 * arm_geometry.reach) ** 2 - wz * wz
    longest = math.sqrt(max_r2) if max_r2 > 0.0 else 0.0
    return ox, oy, oz, yaw, pitch, horizontal, longest


def placer(robot, oz, yaw, pitch, horizontal, reaches, check: bool = True):
    """Sonar poses at height ``oz`` beaming one way (downward ``pitch``, horizontal
    share ``horizontal``) from a base facing ``yaw``, as ``place(ox, oy) -> (ok, base,
    clearance, reachable, reach, q)``: the robot is put in the first of ``reaches``
    whose pose for a sonar at ``(ox, oy)`` the arm reaches and that keeps the margin
    (not checked without ``check``), else in the clearest (``ok`` False), held there
    (base and arm joints ``(0, *q, 0)`` set, their velocities zeroed and servo set
    points moved), after ``mj_kinematics``.

    What the poses share is taken once: the heading's terms (as :meth:`ArmGeometry.facing`
    computes them), each wrist reach's joints (solved when first needed) and robot
    shape (the fingers do not move), the joints already held and where the scene
    stands -- the same operations in the same order on the same numbers as posing
    each alone, so the same bits. A sonar line places hundreds of poses this way;
    nothing else may move the robot between them.
    """
    m, d, margin, distance = robot.model, robot.data, robot.margin, robot.clearance.distance
    qpos, ctrl = d.qpos, d.ctrl
    (b0, b1, b2), (u0, u1, u2) = robot.base_qposadr, robot.base_actuators
    c, s = math.cos(yaw), math.sin(yaw)
    arm_geometry = robot.arm
    sh0, sh1 = arm_geometry.shoulder[0], arm_geometry.shoulder[1]
    cs0, ss1, ss0, cs1 = c * sh0, s * sh1, s * sh0, c * sh1
    fingers = (float(qpos[robot.finger_qposadr[0]]), float(qpos[robot.finger_qposadr[1]]))
    ls, z = arm_geometry.tool_length["sonar"], oz - arm_geometry.shoulder[2]
    plans: list = []  # per wrist reach tried so far: its joints, shape and base offset

    def plan(j: int):
        if j == len(plans):
            reach = reaches[j]
            r = reach + ls * horizontal  # sonar distance from the shoulder axis, in plane
            q, reachable = arm_geometry.plane_ik(r, z, pitch, ls)
            arm = (0.0, *q, 0.0)
            plans.append((reach, r * c, r * s, arm, reachable, (yaw, *q, *fingers)))
        return plans[j]

    held = scene = None  # the arm joints in data (velocities zeroed); the scene

    def hold(base, arm) -> None:
        nonlocal held, scene
        if held is None:  # the first pose: everything a held pose sets
            robot.set_base_pose(*base)
            robot.set_arm(arm)
        else:  # the base's velocities are zero already, and maybe the arm is held
            qpos[b0], qpos[b1], qpos[b2] = base
            ctrl[u0], ctrl[u1], ctrl[u2] = base
            if arm is not held:
                robot.set_arm(arm)
        held = arm
        mujoco.mj_kinematics(m, d)
        if check and scene is None:  # only the robot moves: the scene stays put
            scene = robot.clearance.scene_where(d)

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
        assert best is not None  # reaches is never empty
        (reachable, clear), base, arm, reach = best
        hold(base, arm)
        return False, base, clear, reachable, reach, arm[1:4]

    return place
