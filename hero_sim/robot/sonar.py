"""Posing the wrist sonar: base and arm put so the sonar sits where a ping starts, beaming
where it should (:func:`pose_sonar`), for a line of downward pings at once
(:func:`sonar_down_line`) and for the many poses of a sensing procedure
(:func:`sonar_poses`, the clearance of all of them batched). The robot methods of the
same names (:class:`~hero_sim.robot.kinematics.Robot`) call these."""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass

import mujoco
import numpy as np

from .clearance import POSE_MARGIN_M, SLACK_M
from .placement import REACHES, aim, placer, wrist_reaches

_DOWN = (0.0, 0.0, -1.0)
#: A sonar aim's five numbers as bytes, to compare exactly (signed zeros too).
_AIM = struct.Struct("5d")
#: A beam's tilt (dz, horizontal part, pitch) as bytes: the arm's joints depend on it alone.
_TILT = struct.Struct("3d")


@dataclass(frozen=True)
class SonarPose:
    """Where :func:`pose_sonar` really put the sonar.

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


def pose_sonar(
    robot,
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
    ox, oy, oz, yaw, pitch, horizontal, longest = aim(robot, origin, direction, heading)
    reaches = wrist_reaches(longest) if reach is None else (max(min(reach, longest), 0.12),)
    place = placer(robot, oz, yaw, pitch, horizontal, reaches, check)
    ok, base, clear, reachable, reach, _ = place(ox, oy)
    xmat = robot.data.site_xmat[robot.sonar_site]
    return SonarPose(
        origin=robot.data.site_xpos[robot.sonar_site].copy(),
        direction=np.array((xmat[2], xmat[5], xmat[8])),
        ok=ok,
        base=base,
        clearance=float(clear),
        reachable=bool(reachable),
        reach=float(reach),
    )


def sonar_down_line(robot, points, heading: float):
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
    _, _, oz, yaw, pitch, horizontal, longest = aim(robot, points[0], _DOWN, heading)
    place = placer(robot, oz, yaw, pitch, horizontal, wrist_reaches(longest))
    site = robot.data.site_xpos[robot.sonar_site]
    xmat = robot.data.site_xmat[robot.sonar_site]
    for i, (ox, oy, _) in enumerate(points.tolist()):
        ok[i] = place(ox, oy)[0]
        origins[i] = site
        directions[i] = xmat[2], xmat[5], xmat[8]
    return origins, directions, ok


def sonar_poses(robot, origins, directions, heading: float | None = None, targets=None, scene=None):
    """:func:`pose_sonar` for many sonar poses at once, as a sensing procedure takes them.

    For each ``i``: the pose planned at ``origins[i]`` beaming along ``directions[i]``
    (``pose_sonar(origins[i], directions[i], heading)``: IK, clearance with the
    margin, other wrist reaches when the first fails); when it is possible, the pose
    the arm really takes at ``targets[i]`` (the command plus the arm's error) from the
    planned wrist reach (``pose_sonar(targets[i], ..., check=False, reach=...)``);
    and MuJoCo's collision pass on that pose (:meth:`Robot.contact_depth`).

    The answers are those of the one-at-a-time calls, by construction: the same IK
    code and MuJoCo's own kinematics for every pose. What is batched is the
    clearance: every robot geom's bounding box against every scene geom's, for all
    poses at once; only a pose whose boxes come within the margin (or that the
    arm cannot reach from its first wrist reach) is planned again by
    the full search of :func:`pose_sonar` (through the same placer), which measures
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
    aims = beam_aims(dirs, heading)
    if aims is None:  # a vertical beam without a heading follows the base: in order
        for i in range(k):
            pose = pose_sonar(robot, origins[i], dirs[i], heading)
            ok[i] = pose.ok
            if pose.ok and targets is not None:
                pose = pose_sonar(robot, targets[i], dirs[i], heading, False, pose.reach)
            origin[i], direction[i] = pose.origin, pose.direction
            depth[i] = robot.contact_depth() if ok[i] else 0.0
        return ok, origin, direction, depth
    poses = solve_line(robot, origins, aims, None)
    cl = robot.clearance
    if targets is None:
        batch = _Batch(robot, k, origin, direction)
        batch.pose_all(poses, site=True)
        if scene is None:
            scene = cl.scene_boxes(robot.data)
        near = cl.close(batch.gpos, batch.gmat, scene, robot.margin + SLACK_M, "clearance")
        _search(robot, batch, poses, near, origins, dirs, heading)
        ok[:] = [p[0] for p in poses]
        touching = ok & cl.close(batch.gpos, batch.gmat, scene, SLACK_M, "contact")
    else:
        batch = _Batch(robot, 2 * k, origin, direction)
        touching = _planned_and_taken(
            robot, batch, poses, ok, origins, dirs, heading, targets, aims, scene
        )
        origin[~ok], direction[~ok] = 0.0, 0.0  # as if never taken, as before
    for j in np.flatnonzero(touching).tolist():
        put(robot, poses[j][2], poses[j][3])
        depth[j] = robot.contact_depth()
    if targets is not None and not touching.any() and ok.any():
        j = int(np.flatnonzero(ok)[-1])  # the robot is left in the last pose taken
        put(robot, poses[j][2], poses[j][3])
    return ok, origin, direction, depth


def _planned_and_taken(robot, batch, poses, ok, origins, dirs, heading, targets, aims, scene):
    """:func:`sonar_poses` with the arm's error: every pose planned, and taken from its
    first wrist reach where that reaches, before one box test of both (the planned
    poses' margin, the taken poses' contact); the poses planned again by the full search
    are then taken again. Fills ``ok`` and ``poses`` (with the poses taken) and the
    sonar's origins and axes (``batch``: rows for both); returns which taken poses'
    boxes touch the scene."""
    k = len(poses)
    cl = robot.clearance
    batch.pose_all(poses, site=False)
    if scene is None:
        scene = cl.scene_boxes(robot.data)
    first = np.array([p[0] for p in poses])
    _take(robot, batch, poses, first, targets, aims, row=k)
    within = np.full(2 * k, SLACK_M)
    within[:k] = robot.margin + SLACK_M
    contact = np.zeros(2 * k, dtype=bool)
    contact[k:] = True
    hits = cl.close(batch.gpos, batch.gmat, scene, within, contact)
    near, touch = hits[:k], hits[k:]
    _search(robot, batch, poses, near, origins, dirs, heading)
    ok[:] = [p[0] for p in poses]
    again = ok & (near | ~first)
    if again.any():
        _take(robot, batch, poses, again, targets, aims, row=k)
        rows = k + np.flatnonzero(again)
        touch[again] = cl.close(batch.gpos[rows], batch.gmat[rows], scene, SLACK_M, "contact")
    return ok & touch


class _Batch:
    """The world poses of the robot geoms (those of ``Clearance.robot_span``) and the
    sonar site in each of ``k`` robot poses, kept pose by pose after kinematics."""

    def __init__(self, robot, k: int, origin: np.ndarray, direction: np.ndarray):
        self.robot = robot
        d = robot.data
        rg = slice(*robot.clearance.robot_span)
        # Views into data, made once: MuJoCo's arrays stay where they are, and making a
        # view costs as much as the copy from it.
        self.xpos, self.xmat = d.geom_xpos[rg], d.geom_xmat[rg]
        self.spos, self.saxis = d.site_xpos[robot.sonar_site], d.site_xmat[robot.sonar_site][2::3]
        self.gpos = np.empty((k, rg.stop - rg.start, 3))
        self.gmat = np.empty((k, rg.stop - rg.start, 9))
        self.origin, self.direction = origin, direction

    def keep(self, i: int, site: bool = True, row: int = 0) -> None:
        """Keep the current kinematics as pose ``i`` (the sonar site's too, if ``site``),
        its geoms in row ``row + i``."""
        self.gpos[row + i], self.gmat[row + i] = self.xpos, self.xmat
        if site:
            self.origin[i], self.direction[i] = self.spos, self.saxis

    def pose_all(self, poses: list, site: bool) -> None:
        """Put the robot in each of ``poses`` (:func:`solve_line`'s) and keep it."""
        robot = self.robot
        m, d, qpos = robot.model, robot.data, robot.data.qpos
        (b0, b1, b2), (a0, a1, a2, a3, a4) = robot.base_qposadr, robot.arm_qposadr
        qpos[a0], qpos[a4] = 0.0, 0.0
        for i, (_, _, (bx, by, byaw), (q1, q2, q3)) in enumerate(poses):
            qpos[b0], qpos[b1], qpos[b2], qpos[a1], qpos[a2], qpos[a3] = bx, by, byaw, q1, q2, q3
            mujoco.mj_kinematics(m, d)
            self.keep(i, site)


def _search(robot, batch: _Batch, poses: list, near, origins, dirs, heading) -> None:
    """Plan again, by :func:`pose_sonar`'s full search, the poses whose boxes come near
    the scene (``near``) or that the arm cannot reach from the first wrist reach.

    Exact: ``pose_sonar(origins[i], dirs[i], heading)`` written out, the poses of one aim
    (a scan line's: one height and beam) sharing its placer, as they follow one another.
    """
    last = place = None
    for i in np.flatnonzero(near | ~np.array([p[0] for p in poses])).tolist():
        ox, oy, oz, yaw, pitch, horizontal, longest = aim(robot, origins[i], dirs[i], heading)
        key = _AIM.pack(oz, yaw, pitch, horizontal, longest)  # compared bit for bit
        if key != last or place is None:
            last = key
            place = placer(robot, oz, yaw, pitch, horizontal, wrist_reaches(longest))
        taken, base, _, _, reach, q = place(ox, oy)
        poses[i][0:3] = taken, reach, base
        if not taken:
            continue
        poses[i][3] = list(q)
        batch.keep(i)


def _take(robot, batch: _Batch, poses: list, ok: np.ndarray, targets, aims: list, row: int = 0):
    """The poses the arm really takes at ``targets`` from each possible pose's planned
    wrist reach (``ok``: the poses to take), kept in ``batch`` (their geoms from row
    ``row`` on) and in ``poses`` in place of the planned ones."""
    m, d, qpos = robot.model, robot.data, robot.data.qpos
    (b0, b1, b2), (a0, a1, a2, a3, a4) = robot.base_qposadr, robot.arm_qposadr
    taken = np.flatnonzero(ok).tolist()
    points = np.asarray(targets, dtype=float).reshape(-1, 3)[taken]
    moved = solve_line(robot, points, [aims[i] for i in taken], [poses[i][1] for i in taken])
    qpos[a0], qpos[a4] = 0.0, 0.0
    for i, (_, _, base, q) in zip(taken, moved):
        bx, by, byaw = base
        q1, q2, q3 = q
        qpos[b0], qpos[b1], qpos[b2], qpos[a1], qpos[a2], qpos[a3] = bx, by, byaw, q1, q2, q3
        mujoco.mj_kinematics(m, d)
        batch.keep(i, True, row)
        poses[i][2:4] = base, q


def put(robot, base, q) -> None:
    """Base and arm joints to ``base`` and ``(0, *q, 0)``, then ``mj_kinematics``: a
    pose for reading only (velocities and servo set points are left alone)."""
    qpos, (b0, b1, b2), (a0, a1, a2, a3, a4) = (
        robot.data.qpos,
        robot.base_qposadr,
        robot.arm_qposadr,
    )
    qpos[b0], qpos[b1], qpos[b2] = base
    qpos[a0], qpos[a4] = 0.0, 0.0
    qpos[a1], qpos[a2], qpos[a3] = q
    mujoco.mj_kinematics(robot.model, robot.data)


def beam_aims(directions: np.ndarray, heading) -> list | None:
    """Per beam of ``directions`` ((k, 3)), what :func:`~hero_sim.robot.placement.aim` and
    :meth:`~hero_sim.robot.ik.ArmGeometry.plane_ik`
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


def solve_line(robot, points: np.ndarray, aims: list, reaches):
    """``[reachable, reach, base, q]`` of sonar poses at ``points`` ((k, 3)) beaming as
    ``aims`` say (:func:`beam_aims`): ``aim``, ``plane_ik`` and
    ``facing`` from the first wrist reach (or ``reaches[i]``, clamped as
    :func:`pose_sonar` clamps it), written out in one loop -- the same operations in
    the same order, so the same bits (tests/hero_sim/robot/test_kinematics.py checks
    it). A pose at the same height (bit for bit), with the same wrist reach asked and
    an aim of the same tilt (``dz``, horizontal part and pitch, bit for bit) as the one
    before, shares its joints: only the base moves, along a line or about the sonar (a
    sweep turning the beam sideways)."""
    acos, atan2, sin, sqrt = math.acos, math.atan2, math.sin, math.sqrt
    arm = robot.arm
    ls = arm.tool_length["sonar"]
    sh0, sh1, sh2 = arm.shoulder
    l1, l2 = arm.l1, arm.l2
    reach2 = (0.98 * arm.reach) ** 2
    el_num = l1 * l1
    el_den = 2.0 * l1 * l2
    limits = arm.arm_range[1:4]
    first = REACHES[0]
    points = np.ascontiguousarray(points, dtype=float).reshape(-1, 3)
    z = points[:, 2].copy().view(np.int64)  # heights' bits
    same_z = [False, *(z[1:] == z[:-1]).tolist()]
    out = []
    last = None  # the tilt, reach asked and solution of the pose before
    tilt_of, tilt, prev = _TILT.pack, b"", None
    for i, (ox, oy, oz) in enumerate(points.tolist()):
        aim = aims[i]
        asked = first if reaches is None else reaches[i]
        dz, horizontal, yaw, pitch, c, s, cp, sp = aim
        if aim is not prev:  # the aim's tilt, bit for bit
            tilt, prev = tilt_of(dz, horizontal, pitch), aim
        if last is not None and same_z[i] and last[0] == tilt and last[1] == asked:
            ok, reach, r, q = last[2]
            sx, sy = ox - r * c, oy - r * s
            base = (sx - c * sh0 + s * sh1, sy - s * sh0 - c * sh1, yaw)
            out.append([ok, reach, base, q])
            continue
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
        last = (tilt, asked, (ok, reach, r, q))
    return out
