"""How close the robot comes to everything else: :class:`Clearance` measures the gap
between the robot's collision geoms and the object's and the world's, for one pose or
for many at once, and proves most poses clear from earlier measurements."""

from __future__ import annotations

import collections
import math
from typing import cast

import mujoco
import numpy as np

#: How close (m) a sonar pose may bring any robot collision geom to the object or the
#: world: closer, and the pose is refused (docs/how-it-works.md, "Where the sonar can go").
POSE_MARGIN_M = 0.005
#: Bounding boxes within this much (m) of a limit are taken as across it: the batched
#: box test (:meth:`Clearance.close`) rounds differently from the one-pose test.
SLACK_M = 1e-9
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


def robot_body_ids(model: mujoco.MjModel) -> list[int]:
    """Bodies of the robot, in model order: the tree of the top body carrying ``base_x``.

    Empty when the model has no robot.
    """
    jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "base_x")
    if jid < 0:
        return []
    root = int(model.body_rootid[int(model.jnt_bodyid[jid])])
    return [b for b in range(1, model.nbody) if model.body_rootid[b] == root]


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
            self._scene_moving: slice | np.ndarray = slice(movable[0], movable[-1] + 1)  # a view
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

    def close(self, xpos, xmat, scene, within, pairs="clearance") -> np.ndarray:
        """For each of ``k`` robot poses, whether some robot-scene pair's bounding boxes
        come within ``within`` (m) of each other on every axis.

        Args:
            xpos, xmat: (k, m, 3) and (k, m, 9) world poses of the geoms
                ``robot_span[0]`` to ``robot_span[1] - 1`` (those of :attr:`robot_geoms`
                are read; a slice of ``data.geom_xpos`` and ``geom_xmat``).
            scene: :meth:`scene_boxes`.
            within: the distance asked about; 0 asks whether boxes overlap. A (k,)
                array asks each pose its own (planned and taken poses in one test).
            pairs: ``"clearance"`` (the pairs :meth:`distance` measures) or
                ``"contact"`` (every pair ``mj_collision`` may report); a (k,) bool
                array: ``"contact"`` for the poses where True, ``"clearance"`` elsewhere.

        Returns:
            (k,) bool. False proves the pose is farther than ``within`` from the scene
            (by those pairs); True only says the boxes do not prove it.
        """
        sel = self._robot_sel
        k = xpos.shape[0]
        # Each world box is |R| h about R c; the three products are summed by hand, as
        # numpy's reductions and stacked matmuls over axes of three are several times
        # slower (the slack absorbs any different rounding).
        mat = xmat[:, sel]
        a = np.abs(mat)
        h = self._robot_h
        half = a[..., 0::3] * h[:, 0:1] + a[..., 1::3] * h[:, 1:2] + a[..., 2::3] * h[:, 2:3]
        centre = xpos[:, sel]
        if self._robot_c_any:
            c = self._robot_c
            centre = centre + (
                mat[..., 0::3] * c[:, 0:1] + mat[..., 1::3] * c[:, 1:2] + mat[..., 2::3] * c[:, 2:3]
            )
        sc, sh, s_lo, s_hi = scene
        # Only a scene box near the box around all of a pose's robot geoms can be near
        # one of them: those (pose, scene geom) candidates are tested geom by geom.
        w = np.asarray(within, dtype=float)
        if w.ndim:
            w = w[:, None]
        lo = (centre - half).min(axis=1) - w
        hi = (centre + half).max(axis=1) + w
        near = (s_hi >= lo[:, None, :]) & (s_lo <= hi[:, None, :])
        pose, geom = np.nonzero(near[..., 0] & near[..., 1] & near[..., 2])
        out = np.zeros(k, dtype=bool)
        if len(pose):
            reach = w[pose, :, None] if w.ndim else w
            gap = np.abs(centre[pose] - sc[geom, None]) - half[pose] - sh[geom, None] < reach
            if isinstance(pairs, str):
                mask = self._masks[pairs].T[geom]
            else:
                contact = np.asarray(pairs, dtype=bool)[pose, None]
                mask = np.where(
                    contact, self._masks["contact"].T[geom], self._masks["clearance"].T[geom]
                )
            hit = (gap[..., 0] & gap[..., 1] & gap[..., 2] & mask).any(axis=1)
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
                kept = cast(np.ndarray, (self._gaps(data, [k for k, _ in close]) < within).all(1))
                best = min([best] + [float(d) for (_, d), keep in zip(close, kept) if keep])
            # The same measurement as a new _Measured(data, at, lower, last.scene), kept
            # in place (a line scan slides one shape hundreds of times).
            last.anchor, last.lower = (float(at[0]), float(at[1])), lower
            self._measured.move_to_end(shape)
            return best
        gap = self._gaps(data)
        kept = cast(np.ndarray, (gap < within).all(axis=1))  # the pairs that count (box test)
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

    def has_measured(self, shape) -> bool:
        """Whether a measurement of robot shape ``shape`` is kept (:meth:`distance`)."""
        return shape in self._measured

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
