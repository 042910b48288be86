"""One grasp attempt's physics: :class:`GraspRun` steps the scene, turns pinch-site goals
into arm set points (in the base pose the robot believes it has), and watches the object
and the contacts. The phases of an attempt (:mod:`hero_sim.grasping.phases`) are written
in its terms."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .contacts import Look, contacts_for
from .crush import WallLoad
from .plan import GraspPlan

BLOCK_N = 4.0  # contact force on the moving hand that means it is blocked (N)
PUSH_MM = 10.0  # the object moved this far before the fingers close: pushed
PUSH_DEG = 5.0  # ... or tilted this much
CONTROL_STEPS = 5  # physics steps per controller update (10 ms at 2 ms)
STILL_SPEED = 1e-3  # m/s or rad/s: every joint slower than this is still (a settle ends)
STALL_SPEED = 2e-3  # m/s: fingers slower than this, at the force limit, have stalled
CLOSED_OPENING = 5e-4  # m per finger: fingers this nearly closed have closed on nothing
FRAME_UPDATES = 5  # controller updates between frames handed to on_frame (50 ms)
T_SETTLE = 0.1  # s: the longest settle (before the approach, after it, after a block)


def segment(a, b):
    """``s -> a + (b - a) * s`` for 3-D points, as a tuple of Python floats: the same
    IEEE operations per coordinate as numpy's, without its per-call overhead (a goal is
    made every controller update)."""
    ax, ay, az = (float(v) for v in a)
    dx, dy, dz = (float(bv) - float(av) for av, bv in zip(a, b))
    return lambda s: (ax + dx * s, ay + dy * s, az + dz * s)


def smooth(t: float) -> float:
    """Minimum-jerk-like 0..1 ramp (smoothstep), so the servos never see a step."""
    t = min(max(t, 0.0), 1.0)
    return t * t * (3.0 - 2.0 * t)


def _tilt_deg(quat_a: np.ndarray, quat_b: np.ndarray) -> float:
    """Angle (deg) between the z axes of two orientations (has the object tipped?)."""
    za = np.empty(9)
    zb = np.empty(9)
    mujoco.mju_quat2Mat(za, quat_a)
    mujoco.mju_quat2Mat(zb, quat_b)
    c = float(np.clip(za[2] * zb[2] + za[5] * zb[5] + za[8] * zb[8], -1.0, 1.0))
    return math.degrees(math.acos(c))


def _quat_mat(q: np.ndarray) -> np.ndarray:
    m = np.empty(9)
    mujoco.mju_quat2Mat(m, q)
    return m.reshape(3, 3)


class GraspRun:
    """The state of one attempt: stepping, commanding, and watching the object."""

    def __init__(self, world, plan: GraspPlan, on_frame=None, believed=None, offsets=None):
        self.world, self.plan = world, plan
        self.believed = believed  # the base pose the robot thinks it has (plans in it)
        # Python floats: the per-update commands below are 5-element sums, where numpy's
        # per-call overhead costs more than the arithmetic (the same IEEE additions).
        self.offsets = (0.0,) * 5 if offsets is None else tuple(float(v) for v in offsets)
        if len(self.offsets) != 5:
            raise ValueError(f"arm tracking offsets: 5 joint values, not {len(self.offsets)}")
        self.on_frame = on_frame  # called with the data every FRAME_UPDATES updates
        self.m, self.d = world.model, world.data
        self.robot = world.robot
        self.contacts = contacts_for(world)
        self.contacts.touched = False
        # Until the fingers close, every physics step is checked for a touch of the
        # object (a push may last a single 2 ms step); from the closing on, every update
        # samples the fingers' load on the wall (WallLoad), for the crush model.
        self.watch_touch = True
        self.wall: WallLoad | None = None
        self.steps = 0
        self.updates = 0
        self._ik_point = self._cmd_point = None  # the goal last solved and commanded
        self._ik_q = [0.0] * 5
        self._cmd_extra = 0.0
        self.pushed = False  # the approach stopped because the object was pushed
        self.depth = 0.0
        self.max_force = 0.0
        qa = int(self.m.joint("object_free").qposadr[0])
        self.obj_q = slice(qa, qa + 7)
        self.rest = self.d.qpos[self.obj_q].copy()

    # -- stepping
    def step(self, n_updates: int, target=None) -> None:
        """Run ``n_updates`` controller updates; ``target(k)`` gives pinch-site goals."""
        m, d, robot, on_frame, mj_step = self.m, self.d, self.robot, self.on_frame, mujoco.mj_step
        for k in range(n_updates):
            if target is not None:
                point, extra = target(k + 1)
                if point is not self._ik_point:  # a held goal is solved once
                    q, _ = robot.arm_ik(point, self.plan.pitch, self.plan.roll, base=self.believed)
                    self._ik_point = point
                    self._ik_q = [qi + oi for qi, oi in zip(q, self.offsets)]
                if extra or point is not self._cmd_point or self._cmd_extra:
                    q = self._ik_q
                    robot.command_arm([q[0] + extra, *q[1:]])
                    self._cmd_point, self._cmd_extra = point, extra
            if self.watch_touch:
                note = self.contacts.note_touch
                for _ in range(CONTROL_STEPS):
                    mj_step(m, d, 1)
                    note(d)
            else:
                mj_step(m, d, CONTROL_STEPS)
            if self.wall is not None:
                self.wall.add(self.contacts.finger_loads(m, d))
            self.updates += 1
            if on_frame is not None and self.updates % FRAME_UPDATES == 0:
                on_frame(d)
        self.steps += n_updates * CONTROL_STEPS

    def updates_for(self, seconds: float) -> int:
        return max(1, int(round(seconds / (self.m.opt.timestep * CONTROL_STEPS))))

    def move(self, a: np.ndarray, b: np.ndarray, seconds: float) -> None:
        n = self.updates_for(seconds)
        along = segment(a, b)
        self.step(n, lambda k: (along(smooth(k / n)), 0.0))

    def approach(self, a: np.ndarray, b: np.ndarray, seconds: float) -> bool:
        """Move the pinch site from ``a`` to ``b``; True if the hand was blocked.

        The hand is blocked when it presses on the object (or the floor) harder than
        :data:`BLOCK_N`; it then stops where it is (HERO's touch sensor), so the servos
        do not crush what they ran into. A light push goes on (and may be judged
        ``pushed`` afterwards).
        """
        n = self.updates_for(seconds)
        self.pushed = False
        along = segment(a, b)
        for k in range(1, n + 1):
            goal = along(smooth(k / n))
            self.step(1, lambda _k, g=goal: (g, 0.0))
            if self.contacts.robot_push(self.m, self.d) > BLOCK_N:
                # Hold the joints where they are (the set points the arm had reached).
                self.hold_here()
                self.settle(None, T_SETTLE)
                return True
            if self.contacts.touched and self.past_push_limit():
                # Pushed before the fingers closed: the verdict is settled, stop here.
                self.hold_here()
                self.pushed = True
                return False
        return False

    def hold_here(self) -> None:
        """Hold the arm joints where they are (the set points the arm had reached)."""
        self.robot.command_arm(self.robot.arm_qpos)
        self._cmd_point = None

    def past_push_limit(self) -> bool:
        """The object has moved more than :data:`PUSH_MM` or tilted more than
        :data:`PUSH_DEG` from where it lay."""
        return self.moved() * 1000.0 > PUSH_MM or self.tilt() > PUSH_DEG

    def settle(self, goal, seconds: float) -> None:
        """Hold ``goal`` (or the arm's set points, for None) for at most ``seconds``,
        stopping as soon as every joint (the object's too) moves slower than
        :data:`STILL_SPEED`: waiting longer would change nothing."""
        target = None if goal is None else (lambda _k: (goal, 0.0))
        for k in range(self.updates_for(seconds)):
            self.step(1, target)
            if k >= 1 and float(np.abs(self.d.qvel).max()) < STILL_SPEED:
                return

    def stalled(self, act: int, limit: float) -> bool:
        """The gripper motor is at its force limit with the fingers (nearly) stopped, or
        the fingers are fully closed and stopped: closing further changes nothing."""
        speed = float(np.abs(self.d.qvel[self.robot.finger_dofadr]).max())
        if speed > STALL_SPEED:
            return False
        if self.robot.gripper_opening < CLOSED_OPENING:
            return True
        return abs(float(self.d.actuator_force[act])) >= limit * (1.0 - 1e-6)

    def look(self) -> Look:
        """What the contacts say now (and the deepest contact so far, :attr:`depth`)."""
        seen, depth = self.contacts.read(self.d)
        self.depth = max(self.depth, depth)
        return seen

    def start_closing(self) -> None:
        """The fingers start closing: stop watching for touches at every physics step,
        start sampling the fingers' load on the wall at every update."""
        self.watch_touch = False
        self.wall = WallLoad(self.m.opt.timestep * CONTROL_STEPS)

    def squeeze(self) -> tuple[float, float]:
        """Each finger's normal force on the object now (N); tracks the largest."""
        fl, fr = self.contacts.finger_forces(self.m, self.d)
        self.max_force = max(self.max_force, fl, fr)
        return fl, fr

    # -- the object
    @property
    def obj_pose(self) -> np.ndarray:
        return self.d.qpos[self.obj_q]

    def rise(self) -> float:
        return float(self.obj_pose[2] - self.rest[2])

    def moved(self) -> float:
        return float(np.hypot(*(self.obj_pose[:2] - self.rest[:2])))

    def tilt(self) -> float:
        return _tilt_deg(self.obj_pose[3:7], self.rest[3:7])

    def follow(self, point: np.ndarray) -> np.ndarray:
        """Where ``point`` (fixed to the object as it lay at rest) is now."""
        r0, r1 = _quat_mat(self.rest[3:7]), _quat_mat(self.obj_pose[3:7])
        return self.obj_pose[:3] + r1 @ (r0.T @ (np.asarray(point) - self.rest[:3]))

    def centre_error(self) -> float:
        """The pinch site's horizontal offset (m) across the approach from the object's
        true centre (the centre of its collision geoms' bounding box), now."""
        d, geoms = self.d, self.contacts.object_geoms
        rot = d.geom_xmat[geoms].reshape(-1, 3, 3)
        aabb = self.m.geom_aabb[geoms]
        centre = d.geom_xpos[geoms] + np.einsum("nij,nj->ni", rot, aabb[:, :3])
        half = np.einsum("nij,nj->ni", np.abs(rot), aabb[:, 3:])
        mid = 0.5 * ((centre - half).min(axis=0) + (centre + half).max(axis=0))
        heading = self.plan.heading
        lateral = np.array([-math.sin(heading), math.cos(heading)])
        return abs(float((d.site_xpos[self.robot.pinch_site][:2] - mid[:2]) @ lateral))

    def in_hand(self) -> tuple[np.ndarray, np.ndarray]:
        """The object's position and rotation in the hand frame."""
        hand = self.robot.hand_body
        rh = self.d.xmat[hand].reshape(3, 3)
        rel_p = rh.T @ (self.obj_pose[:3] - self.d.xpos[hand])
        return rel_p, rh.T @ _quat_mat(self.obj_pose[3:7])

    @property
    def time(self) -> float:
        return self.steps * self.m.opt.timestep
