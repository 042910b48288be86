"""Reading the contacts of a grasp attempt: which of the robot's geoms touch the object,
with which finger and how hard, and what its finger touch sensors read
(:class:`GraspContacts`, one per world: :func:`contacts_for`)."""

from __future__ import annotations

import weakref
from typing import NamedTuple

import mujoco
import numpy as np

TOUCH_N = 0.05  # a finger touch sensor above this reads contact


class Look(NamedTuple):
    """What the contacts say at one moment of an attempt.

    Attributes:
        left, right: each finger (pad or body) touches the object (the referee's view).
        robot: some part of the robot touches the object.
        left_sensor, right_sensor: the robot's finger touch sensors read contact.
        grounded: the object touches something that is not the robot (floor, room).
    """

    left: bool = False
    right: bool = False
    robot: bool = False
    left_sensor: bool = False
    right_sensor: bool = False
    grounded: bool = False


class GraspContacts:
    """Which geoms are the object's and which finger each robot geom belongs to."""

    def __init__(self, model: mujoco.MjModel):
        obj = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "object")
        self.is_object = np.array([model.geom_bodyid[g] == obj for g in range(model.ngeom)])
        collides = (model.geom_contype != 0) | (model.geom_conaffinity != 0)
        #: The object's collision geoms (what physics touches).
        self.object_geoms = np.flatnonzero(self.is_object & collides)
        left = model.body("left_finger").id
        right = model.body("right_finger").id
        robot_root = model.body("base").id
        self.finger = np.zeros(model.ngeom, dtype=np.int8)
        self.is_robot = np.zeros(model.ngeom, dtype=bool)
        for g in range(model.ngeom):
            b = int(model.geom_bodyid[g])
            self.finger[g] = 1 if b == left else 2 if b == right else 0
            self.is_robot[g] = model.body_rootid[b] == robot_root
        self.touch_adr = [
            int(model.sensor_adr[model.sensor(n).id]) for n in ("left_pad_touch", "right_pad_touch")
        ]
        self._force = np.zeros(6)
        self.touched = False  # the robot touched the object (robot_push, note_touch)

    def robot_push(self, model: mujoco.MjModel, data: mujoco.MjData) -> float:
        """Total normal force (N) of contacts between the robot and anything else.

        Also notes in :attr:`touched` whether the robot touches the object.
        """
        n = data.ncon
        if n == 0:
            return 0.0
        geom = data.contact.geom[:n]
        rob = self.is_robot[geom]
        hits = np.nonzero(rob[:, 0] ^ rob[:, 1])[0]
        if len(hits) and not self.touched:
            self.touched = bool(self.is_object[geom[hits]].any())
        total = 0.0
        force = self._force
        for i in hits:
            mujoco.mj_contactForce(model, data, int(i), force)
            total += force[0]
        return total

    def note_touch(self, data: mujoco.MjData) -> bool:
        """Note in :attr:`touched` whether the robot touches the object now (cheap
        enough to call after every physics step); returns :attr:`touched`."""
        if self.touched:
            return True
        n = data.ncon
        if n:
            geom = data.contact.geom[:n]
            rob, obj = self.is_robot[geom], self.is_object[geom]
            self.touched = bool(((rob[:, 0] & obj[:, 1]) | (rob[:, 1] & obj[:, 0])).any())
        return self.touched

    def finger_loads(
        self, model: mujoco.MjModel, data: mujoco.MjData
    ) -> tuple[float, float, float]:
        """``(left normal, right normal, lift)`` (N): each finger's normal force on the
        object (the sum over its contacts), and the vertical part of the net force both
        fingers exert on it -- what carries its weight once it is off the floor (the
        squeeze and the fingers' opposing friction cancel in the sum; a push along the
        floor is horizontal)."""
        n = data.ncon
        normal = [0.0, 0.0]
        lift = 0.0
        if n:
            geom = data.contact.geom[:n]
            obj = self.is_object[geom]
            other = np.where(obj[:, 0], geom[:, 1], geom[:, 0])
            fing = self.finger[other]
            hits = np.nonzero((obj[:, 0] ^ obj[:, 1]) & (fing > 0))[0]
            force = self._force
            for i in hits.tolist():
                mujoco.mj_contactForce(model, data, i, force)
                normal[int(fing[i]) - 1] += force[0]
                frame = data.contact.frame[i]  # rows: normal, tangent 1, tangent 2
                lift += force[0] * frame[2] + force[1] * frame[5] + force[2] * frame[8]
        return normal[0], normal[1], abs(float(lift))

    def finger_forces(self, model: mujoco.MjModel, data: mujoco.MjData) -> tuple[float, float]:
        """Normal force (N) of each finger (pad or body) on the object, ``(left, right)``."""
        n = data.ncon
        out = [0.0, 0.0]
        if n == 0:
            return 0.0, 0.0
        geom = data.contact.geom[:n]
        obj = self.is_object[geom]
        other = np.where(obj[:, 0], geom[:, 1], geom[:, 0])
        fing = self.finger[other]
        hits = np.nonzero((obj[:, 0] ^ obj[:, 1]) & (fing > 0))[0]
        force = self._force
        for i in hits:
            mujoco.mj_contactForce(model, data, int(i), force)
            out[int(fing[i]) - 1] += force[0]
        return out[0], out[1]

    def read(self, data: mujoco.MjData) -> tuple[Look, float]:
        """What the contacts say now, and the deepest contact involving the object (m)."""
        sd = data.sensordata
        sense_l = bool(sd[self.touch_adr[0]] > TOUCH_N)
        sense_r = bool(sd[self.touch_adr[1]] > TOUCH_N)
        n = data.ncon
        if n == 0:
            return Look(False, False, False, sense_l, sense_r, False), 0.0
        geom = data.contact.geom[:n]
        obj = self.is_object[geom]
        involves = obj[:, 0] | obj[:, 1]
        depth = float(max(0.0, -data.contact.dist[:n][involves].min())) if involves.any() else 0.0
        other = np.where(obj[:, 0], geom[:, 1], geom[:, 0])
        with_obj = involves & ~(obj[:, 0] & obj[:, 1])
        finger = self.finger[other][with_obj]
        by_robot = self.is_robot[other][with_obj]
        robot = bool(by_robot.any())
        left = bool((finger == 1).any())
        right = bool((finger == 2).any())
        grounded = bool((~by_robot).any())
        return Look(left, right, robot, sense_l, sense_r, grounded), depth


#: The contact tables of each world's model, made once per world (they depend only on
#: the compiled model) and dropped with the world.
_TABLES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def contacts_for(world) -> GraspContacts:
    """The :class:`GraspContacts` of ``world``'s model (made on first use)."""
    cached = _TABLES.get(world)
    if cached is None:
        cached = _TABLES[world] = GraspContacts(world.model)
    return cached
