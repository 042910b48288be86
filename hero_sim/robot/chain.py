"""Forward kinematics of the robot's kinematic tree in numpy, for many poses at once.

:class:`Chain` reads the tree from the compiled model -- each body's frame in its parent
(``body_pos``, ``body_quat``), its joints (``jnt_type``, ``jnt_axis``, ``jnt_pos``,
``qpos0``) and the frames of its geoms and sites -- so it follows the model file. A pose
is a row of ``qpos``; every frame of every pose is a 4x4 homogeneous transform, and one
matrix product per joint serves all the poses of a batch, where ``mj_kinematics`` is
called once per pose. The answers are MuJoCo's to rounding (below 1e-15 m and in the
rotation matrices; tests/hero_sim/robot/test_chain.py holds them to ``mj_kinematics``
within 1e-12), not bit for bit: MuJoCo composes and normalises quaternions body by body.

The sensing procedures pose the robot with ``mj_kinematics`` all the same: its answers
are the physics' own, bit for bit, and on batches of the sizes the procedures cast it
is also the faster (``python tools/bench_sonar.py --kinematics`` prints both).
"""

from __future__ import annotations

import mujoco
import numpy as np

from hero_sim.errors import InvalidArgumentError


def _rotation(quat) -> np.ndarray:
    """A unit quaternion's rotation matrix (3x3), as MuJoCo computes it."""
    out = np.empty(9)
    mujoco.mju_quat2Mat(out, np.asarray(quat, dtype=float))
    return out.reshape(3, 3)


def _frame(pos, quat) -> np.ndarray:
    """The 4x4 transform of a frame at ``pos`` turned by ``quat`` in its parent."""
    t = np.eye(4)
    t[:3, :3] = _rotation(quat)
    t[:3, 3] = pos
    return t


class Chain:
    """The world frames of a tree of bodies hanging from the world, and of chosen geoms
    and sites on them, for many joint configurations at once.

    Args:
        model: the compiled scene.
        bodies: the tree's body ids (each body's parent is in it, or is the world).
        geoms: geom ids (on those bodies) whose frames :meth:`poses` returns.
        sites: site ids (on those bodies) whose frames :meth:`poses` returns.

    Raises:
        InvalidArgumentError: a body hangs from a body outside the tree, is a mocap
            body or has a joint other than a hinge or a slide; a geom or site is not on
            the tree.
    """

    def __init__(self, model: mujoco.MjModel, bodies, geoms=(), sites=()):
        bodies = sorted(int(b) for b in bodies)  # MuJoCo orders parents before children
        slot = {b: i for i, b in enumerate(bodies)}
        self.parent: list[int] = []  # the parent's slot, -1 for the world
        self.fixed = np.empty((len(bodies), 4, 4))  # each body's frame in its parent
        hinges, slides = [], []  # (slot of the joint in order, joint id)
        self.order: list[tuple[int, list[int]]] = []  # per body: its joints' positions
        count = 0
        for i, b in enumerate(bodies):
            pid = int(model.body_parentid[b])
            if pid and pid not in slot:
                raise InvalidArgumentError(
                    "Chain", "bodies", f"body {b}'s parent {pid} is not in the tree"
                )
            if model.body_mocapid[b] >= 0:
                raise InvalidArgumentError("Chain", "bodies", f"body {b} is a mocap body")
            self.parent.append(slot[pid] if pid else -1)
            self.fixed[i] = _frame(model.body_pos[b], model.body_quat[b])
            joints = []
            for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]):
                kind = int(model.jnt_type[j])
                if kind == mujoco.mjtJoint.mjJNT_HINGE:
                    hinges.append((count, j))
                elif kind == mujoco.mjtJoint.mjJNT_SLIDE:
                    slides.append((count, j))
                else:
                    raise InvalidArgumentError(
                        "Chain", "bodies", f"joint {j} is neither a hinge nor a slide"
                    )
                joints.append(count)
                count += 1
            self.order.append((i, joints))
        self.njoint = count
        self._hinge_at = np.array([c for c, _ in hinges], dtype=np.int64)
        self._slide_at = np.array([c for c, _ in slides], dtype=np.int64)
        h = [j for _, j in hinges]
        s = [j for _, j in slides]
        self._hinge_q = model.jnt_qposadr[h].astype(np.int64)
        self._slide_q = model.jnt_qposadr[s].astype(np.int64)
        self._hinge_q0 = model.qpos0[self._hinge_q].copy()
        self._slide_q0 = model.qpos0[self._slide_q].copy()
        axis = model.jnt_axis[h] / np.linalg.norm(model.jnt_axis[h], axis=1, keepdims=True)
        cross = np.zeros((len(h), 3, 3))  # [axis]x, so that cross @ v = axis x v
        cross[:, 0, 1], cross[:, 0, 2] = -axis[:, 2], axis[:, 1]
        cross[:, 1, 0], cross[:, 1, 2] = axis[:, 2], -axis[:, 0]
        cross[:, 2, 0], cross[:, 2, 1] = -axis[:, 1], axis[:, 0]
        self._cross, self._outer = cross, axis[:, :, None] * axis[:, None, :]
        self._hinge_pos = model.jnt_pos[h].copy()
        self._slide_axis = model.jnt_axis[s] / np.linalg.norm(
            model.jnt_axis[s], axis=1, keepdims=True
        )
        self.geoms = np.asarray(geoms, dtype=np.int64)
        self.sites = np.asarray(sites, dtype=np.int64)
        for what, ids, body in (
            ("geom", self.geoms, model.geom_bodyid),
            ("site", self.sites, model.site_bodyid),
        ):
            missing = [int(g) for g in ids if int(body[g]) not in slot]
            if missing:
                raise InvalidArgumentError(
                    "Chain", what + "s", f"{missing} are not on the tree's bodies"
                )
        self._geom_body = np.array(
            [slot[int(model.geom_bodyid[g])] for g in self.geoms], dtype=np.int64
        )
        self._site_body = np.array(
            [slot[int(model.site_bodyid[g])] for g in self.sites], dtype=np.int64
        )
        self._geom_local = np.array(
            [_frame(model.geom_pos[g], model.geom_quat[g]) for g in self.geoms]
        ).reshape(-1, 4, 4)
        self._site_local = np.array(
            [_frame(model.site_pos[g], model.site_quat[g]) for g in self.sites]
        ).reshape(-1, 4, 4)

    def joints(self, qpos: np.ndarray) -> np.ndarray:
        """(n, njoint, 4, 4): each joint's motion in the frame before it, per pose of
        ``qpos`` ((n, nq) rows)."""
        n = len(qpos)
        out = np.zeros((n, self.njoint, 4, 4))
        out[:, :, 0, 0] = out[:, :, 1, 1] = out[:, :, 2, 2] = out[:, :, 3, 3] = 1.0
        if len(self._hinge_at):
            angle = qpos[:, self._hinge_q] - self._hinge_q0
            c, s = np.cos(angle)[..., None, None], np.sin(angle)[..., None, None]
            # Rodrigues: c I + s [a]x + (1 - c) a a^T, about the joint's anchor.
            rot = s * self._cross + (1.0 - c) * self._outer
            rot[..., 0, 0] += c[..., 0, 0]
            rot[..., 1, 1] += c[..., 0, 0]
            rot[..., 2, 2] += c[..., 0, 0]
            out[:, self._hinge_at, :3, :3] = rot
            if np.any(self._hinge_pos):
                p = self._hinge_pos
                out[:, self._hinge_at, :3, 3:] = p[:, :, None] - rot @ p[:, :, None]
        if len(self._slide_at):
            shift = qpos[:, self._slide_q] - self._slide_q0
            out[:, self._slide_at, :3, 3:] = (self._slide_axis * shift[..., None])[..., None]
        return out

    def bodies(self, qpos: np.ndarray) -> np.ndarray:
        """(n, nbody, 4, 4): every body's world frame, per pose of ``qpos`` ((n, nq))."""
        qpos = np.atleast_2d(np.asarray(qpos, dtype=float))
        moves = self.joints(qpos)
        out = np.empty((len(qpos), len(self.parent), 4, 4))
        for i, joints in self.order:
            p = self.parent[i]
            t = self.fixed[i] if p < 0 else out[:, p] @ self.fixed[i]
            for j in joints:
                t = t @ moves[:, j]
            out[:, i] = t
        return out

    def poses(self, qpos: np.ndarray):
        """World frames of the chosen geoms and sites per pose of ``qpos`` ((n, nq)):
        ``(geom_xpos, geom_xmat, site_xpos, site_xmat)``, shaped (n, g, 3), (n, g, 9),
        (n, s, 3), (n, s, 9) like MuJoCo's ``data.geom_xpos`` and ``geom_xmat``."""
        frames = self.bodies(qpos)
        n = len(frames)
        out = []
        for body, local in (
            (self._geom_body, self._geom_local),
            (self._site_body, self._site_local),
        ):
            t = frames[:, body] @ local
            out += [t[..., :3, 3], t[..., :3, :3].reshape(n, len(body), 9)]
        return tuple(out)
