"""Table 5's grasp procedures as scripted controllers, judged by contact physics.

Every procedure runs the same script with different hand poses:

1. **sense** -- the object's centre, major axis and near faces come from overhead vision
   (a :class:`~hero_sim.senses.vision.Sighting`). The wrist sonar, looking down from
   above (``mj_ray`` against the object meshes and the floor, geom groups 0 and 1), then
   re-finds the object relative to the robot -- a scan across the approach line and one
   along it (:func:`centre_on_object`), which takes out the base's localisation error --
   and reads its height profile along the line. No catalog dimension is read.
2. **approach pose** -- the base stands on the approach line (object-frame angle
   ``theta``) facing the object, with the pinch site 6 in from the near face, and is
   held there by its servos; the gripper opens.
3. **approach** -- front grasps slide the hand along the line into the grasp pose; top
   grasps carry it over the object and lower it. The hand stops when it presses on
   something harder than :data:`BLOCK_N` (HERO's touch sensor).
4. **close** -- the fingers close at :data:`CLOSE_SPEED`; the gripper servo's force limit
   is the procedure's grip force (twice it on the tendon), so once the pads touch they
   press with that force per pad whatever the object's width. Like a current-limited
   gripper motor, the closing ends when the fingers stall (at the force limit, or fully
   closed on nothing); the command then jumps to its end, which keeps the saturated servo
   pressing with the same force, and the squeeze settles for :data:`T_SQUEEZE`.
5. **lift** and **hold while carrying** -- the hand rises 3 in, then the arm swings
   toward the waste box for 2 s. The arm's joint torques are limited (payload), so a
   load it cannot hold sags instead of rising.

Judging is the referee's, on the physical state (causes in the order they are checked):

* ``pushed`` -- before the fingers close, the hand touched the object and it moved more
  than 10 mm or tilted more than 5 deg from where it lay (watched at every controller
  update of the approach: the attempt ends as soon as that happens);
* ``jam`` -- the hand stopped more than :data:`JAM_MM` short of its grasp pose measured
  against the object (the target moves with the object), touching it;
* ``crushed`` -- a finger's measured normal force on the object exceeded the material's
  crush force (a rule on top of rigid contact; :data:`hero_sim.world.catalog.MATERIALS`);
* ``missed``, ``roll-away``, ``knock-over`` -- after closing, no finger touches the object
  (it stayed, rolled more than 30 mm, or tipped more than 30 deg);
* ``overload`` -- the object is in the fingers but the hand could not rise 2 in: the arm's
  torque limits cannot hold it;
* ``slip`` -- otherwise not held: success needs the object at least 2 in above its rest
  height, touching both fingers (anywhere on a finger), for 2 s of carrying, drifting
  less than 10 mm and 10 deg relative to the hand.

A settle (before the approach, after it) ends early once every joint, the object's
too, moves slower than :data:`STILL_SPEED`. The carry is always the full :data:`HOLD_S`.

Nothing but contact forces moves the object. The robot's own view -- its finger touch
sensors both reading contact at the end, with the hand up -- is reported beside the
referee's verdict (:attr:`GraspOutcome.perceived`).

The procedures differ in hand pose (see :data:`PROCEDURES`):

* ``Front-Pinch`` -- hand level, fingers closing vertically on the thin top wall at the
  near face (an open box's edge, a lying tumbler's rim);
* ``Front-Wrap`` -- hand level, fingers closing sideways round the body, low down;
* ``Top-Pinch`` -- hand pointing down, fingers straddling the near wall's rim, closing
  along the approach;
* ``Top-Vert-Grip`` -- hand pointing down over the centre, fingers closing along the
  approach direction ("vertical" in the robot's view from above);
* ``Top-Hor-Grip`` -- the same with the fingers closing across the approach;
* ``No-Grab`` -- does nothing and takes no time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import mujoco
import numpy as np

from cslearn.errors import UnknownNameError
from hero_sim.robot.kinematics import GRIPPER_OPEN
from hero_sim.units import in_to_m
from hero_sim.world.scene import mujoco_warnings

from .noise import ExecutionError, GraspNoise, draw_error
from .table5 import GRASP_DISTANCE_IN, GRIP_MAX_N, PROCEDURES, GraspProcedure

STANDOFF = in_to_m(GRASP_DISTANCE_IN)  # Table 5: every grasp starts 6 in from the near face
LIFT = in_to_m(3.0)  # the hand rises this far; success needs >= 2 in
MIN_LIFT = in_to_m(2.0)
HOLD_S = 2.0  # seconds the object must stay in the hand while carried
CARRY_YAW = 0.35  # rad the shoulder swings toward the waste box while carrying
DRIFT_MM = 10.0  # allowed drift of the object relative to the hand over the carry
DRIFT_DEG = 10.0
JAM_MM = 12.0  # a hand this far short of its grasp pose (relative to the object), touching it
BLOCK_N = 4.0  # contact force on the moving hand that means it is blocked (N)
PUSH_MM = 10.0  # the object moved this far before the fingers close: pushed
PUSH_DEG = 5.0  # ... or tilted this much
TOUCH_N = 0.05  # a finger touch sensor above this reads contact
CLOSE_SPEED = 0.07  # m/s per finger: the fingers' closing speed
CLOSE_PAST = -0.01  # m: the closing command ends this far past fully closed
CONTROL_STEPS = 5  # physics steps per controller update (10 ms at 2 ms)
STILL_SPEED = 1e-3  # m/s or rad/s: every joint slower than this is still (a settle ends)
STALL_SPEED = 2e-3  # m/s: fingers slower than this, at the force limit, have stalled
STALL_UPDATES = 3  # ... for this many controller updates in a row (30 ms)
CLOSED_OPENING = 5e-4  # m per finger: fingers this nearly closed have closed on nothing
FRAME_UPDATES = 5  # controller updates between frames handed to on_frame (50 ms)

# Phase durations (s of simulated time).
T_SETTLE, T_TRAVEL, T_APPROACH, T_SQUEEZE, T_LIFT = 0.1, 0.5, 0.7, 0.15, 0.6
# Where the arm stands, as reach of the pinch site from the shoulder axis at the
# approach pose (m): close to the body so the grasp pose further out stays in reach.
FRONT_START_REACH, TOP_START_REACH = 0.30, 0.22
PINCH_EDGE_WINDOW = 0.025  # m inside the near face where a pinch looks for the edge
FRONT_MIN_Z = 0.027  # a level hand's palm (18 mm half-height) clears the floor by 9 mm


@dataclass(frozen=True)
class GraspOutcome:
    """The physical result of one grasp attempt.

    Attributes:
        success: the referee's verdict: the object was lifted and carried in the hand
            (see module docstring).
        cause: ``None`` on success, else one of :data:`CAUSES`.
        lift_height: the object's rise above its rest height at the end (m).
        sim_time: simulated seconds the attempt took.
        max_penetration: deepest contact involving the object seen during the attempt (m).
        procedure, theta_deg: what was attempted.
        held_time: simulated seconds the object stayed in the hand while carried.
        drift_mm, drift_deg: the object's largest motion relative to the hand during
            the carry.
        touches: the robot's finger touch sensors at the end, ``(left, right)``.
        warnings: MuJoCo warnings raised (empty when the simulation stayed stable).
        steps: physics steps taken.
        detail: a sentence saying what happened.
        grip_n: the commanded grip force per pad (N).
        pad_force_n: the measured normal force per finger on the object once the
            squeeze settled (mean of the two fingers; 0 when they closed on nothing).
        pad_forces_n: the same for each finger, ``(left, right)``.
        max_pad_force_n: the largest single finger's normal force seen at the checks.
        pushed_mm, pushed_deg: how far the object moved and tilted before the fingers
            closed.
        fingers: contact anywhere on each finger with the object at the end (the
            referee's view), ``(left, right)``.
        perceived: what the robot's own senses say: both touch sensors read contact at
            the end and the hand rose (its joints); compare with ``success``.
    """

    success: bool
    cause: str | None
    lift_height: float
    sim_time: float
    max_penetration: float
    procedure: str = ""
    theta_deg: float = 0.0
    held_time: float = 0.0
    drift_mm: float = 0.0
    drift_deg: float = 0.0
    touches: tuple[bool, bool] = (False, False)
    warnings: dict = field(default_factory=dict)
    steps: int = 0
    detail: str = ""
    grip_n: float = 0.0
    pad_force_n: float = 0.0
    pad_forces_n: tuple[float, float] = (0.0, 0.0)
    max_pad_force_n: float = 0.0
    pushed_mm: float = 0.0
    pushed_deg: float = 0.0
    fingers: tuple[bool, bool] = (False, False)
    perceived: bool = False


#: Every failure cause a grasp can report.
CAUSES = ("pushed", "jam", "crushed", "missed", "roll-away", "knock-over", "overload", "slip")


def get_procedure(name: str) -> GraspProcedure:
    """The procedure called ``name``; :class:`UnknownNameError` lists the valid ones."""
    try:
        return PROCEDURES[name]
    except KeyError:
        raise UnknownNameError("grasp procedure", name, PROCEDURES) from None


# ---------------------------------------------------------------------- sensing
@dataclass(frozen=True)
class Profile:
    """The object's top along the approach line, from the wrist sonar looking down.

    Attributes:
        s: distance along the approach line from the object centre toward the robot (m).
        z: height of the first return below the sonar at each ``s`` (m; 0 = floor).
    """

    s: np.ndarray
    z: np.ndarray

    @property
    def top(self) -> float:
        """The highest point seen (m)."""
        return float(self.z.max())

    def front_edge(self, near: float, window: float) -> tuple[float, float]:
        """``(height, s)`` of the top's front edge within ``window`` inside ``near``.

        The height is the highest return in that band; ``s`` the outermost point that
        comes within 3 mm of it.
        """
        band = (self.s >= near - window) & (self.s <= near + PROFILE_STEP)
        if not band.any():
            return 0.0, near
        height = float(self.z[band].max())
        at_top = band & (self.z >= height - 0.003)
        return height, float(self.s[at_top].max())


SONAR_GROUPS = np.array([1, 1, 0, 0, 0, 0], dtype=np.uint8)  # floor, room, object meshes
PROFILE_STEP = 0.0025  # m between sonar returns along the line
PROFILE_HEIGHT = 0.55  # m: the lowest profile height (above every catalog object)
_DOWN = np.array([0.0, 0.0, -1.0])


def sonar_profile(
    world,
    sighting,
    theta_deg: float,
    error: ExecutionError | None = None,
    pivot=None,
    offset: float = 0.0,
    height: float | None = None,
) -> Profile:
    """Scan the wrist sonar along the approach line, looking down, and read the top.

    The arm carries the sonar along the line from beyond the near face to beyond the far
    face (as in a D-Scan), pinging straight down at each step with ``mj_ray`` against the
    floor, room and object meshes (never the robot). The line is planned in the robot's
    believed frame (``offset`` m to the left of vision's centre line); with a base
    localisation ``error`` the rays really start where the displaced robot puts them
    (turned about ``pivot``, the believed base position, and shifted). ``height`` is where
    the sonar looks down from (default: :func:`look_height`).
    """
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    s = np.arange(-far - 0.01, near + 0.01, PROFILE_STEP)
    if height is None:
        height = look_height(world, sighting, theta_deg, error, pivot)
    origins, beams, dists = _down_line(world, sighting, theta_deg, s, height, error, pivot, offset)
    hit = dists >= 0
    z = np.zeros_like(s)
    z[hit] = origins[hit, 2] + beams[hit, 2] * dists[hit]
    return Profile(s=s, z=np.maximum(z, 0.0))


def look_height(world, sighting, theta_deg: float, error=None, pivot=None) -> float:
    """A first look from as high as the arm lifts the sonar: the profile runs from
    :data:`PROFILE_HEIGHT`, or 0.15 m above a taller object's top."""
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    s = np.arange(-far - 0.01, near + 0.01, PROFILE_STEP)[:: max(1, int(0.0254 / PROFILE_STEP))]
    ceiling = world.robot.sonar_ceiling(world.robot.preferred_reach)
    origins, _, dists = _down_line(world, sighting, theta_deg, s, ceiling, error, pivot)
    height = PROFILE_HEIGHT
    for origin_z, dist in zip(origins[:, 2].tolist(), dists.tolist()):
        if dist >= 0:
            height = max(height, origin_z - dist + 0.15)
    return float(height)


def _down_line(world, sighting, theta_deg, s, height, error, pivot, offset=0.0):
    """The wrist sonar pinging straight down from ``height`` at the points ``s`` m along
    the approach line (from vision's centre toward the robot, ``offset`` m to its left),
    planned in the believed frame and displaced by the base's localisation ``error``:
    ``(origins, beams, distances)``, a distance -1 where the ping met nothing."""
    # Python floats, not numpy scalars: the same IEEE double arithmetic, without numpy's
    # per-operation overhead (a line has up to a hundred points).
    cx, cy = (float(c) for c in sighting.center)
    u = sighting.direction(theta_deg)  # from the centre toward the robot
    ux, uy = float(u[0]), float(u[1])
    vx, vy = -uy, ux  # to the left of the approach
    displace = _displacer(error, pivot)
    points = []
    for si in s.tolist():
        # A hair off the line keeps rays off mesh edges (rays through vertices can miss).
        x = cx + si * ux + offset * vx + 1.1e-6
        y = cy + si * uy + offset * vy + 0.7e-6
        if displace is not None:
            x, y = displace(x, y)
        points.append((x, y, height))
    origins, beams, _ = world.robot.sonar_down_line(points, math.atan2(-u[1], -u[0]))
    # The rays meet only the floor, room and object (never the robot), so they can be
    # cast after the arm has visited every point.
    m, d, ray = world.model, world.data, mujoco.mj_ray
    geomid = np.array([-1], dtype=np.int32)
    dists = np.array(
        [
            ray(m, d, origin, beam, SONAR_GROUPS, 1, -1, geomid)
            for origin, beam in zip(origins, beams)
        ]
    )
    return origins, beams, dists


def _displacer(error: ExecutionError | None, pivot):
    """Where points planned in the believed frame really are, as ``(x, y) -> (x, y)``:
    turned by the heading error about ``pivot`` (the believed base position; None: about
    each point itself) and shifted by the position error. The turn's cosine and sine are
    taken once for the many points of a scan. None when there is no error."""
    if error is None or error.is_zero:
        return None
    dx, dy, dyaw = error.base
    c, s = math.cos(dyaw), math.sin(dyaw)
    fixed = None if pivot is None else (pivot[0], pivot[1])

    def displace(x: float, y: float) -> tuple[float, float]:
        px, py = (x, y) if fixed is None else fixed
        rx, ry = x - px, y - py
        return px + c * rx - s * ry + dx, py + s * rx + c * ry + dy

    return displace


def _real_base(believed, error: ExecutionError) -> tuple[float, float, float]:
    """The base pose the robot really has when it believes it has ``believed``."""
    bx, by, byaw = believed
    dx, dy, dyaw = error.base
    return (bx + dx, by + dy, byaw + dyaw)


RAISED = 0.003  # m: a sonar return this far above the floor is the object
EDGE_SPLITS = 8  # bisections of an edge between two sonar samples (2.5 mm / 256)


class _Ranger:
    """Single downward sonar pings at believed-frame points (for centring scans)."""

    def __init__(self, world, error: ExecutionError | None, pivot, height: float):
        self.m, self.d = world.model, world.data
        self.height = height
        self.displace = _displacer(error, pivot)
        self.geomid = np.array([-1], dtype=np.int32)
        self._point = np.array([0.0, 0.0, height])  # mj_ray's origin, refilled per ping

    def z(self, x: float, y: float) -> float:
        x, y = x + 1.1e-6, y + 0.7e-6
        if self.displace is not None:
            x, y = self.displace(x, y)
        point = self._point
        point[0], point[1] = x, y
        dist = mujoco.mj_ray(self.m, self.d, point, _DOWN, SONAR_GROUPS, 1, -1, self.geomid)
        return self.height - dist if dist >= 0 else 0.0

    def extent(self, origin, direction, lo: float, hi: float) -> tuple[float, float] | None:
        """Outermost ``t`` in ``[lo, hi]`` along ``origin + t * direction`` where the sonar
        sees the object (``(t_min, t_max)``), edges refined by bisection; None if nothing."""
        ts = np.arange(lo, hi + PROFILE_STEP / 2, PROFILE_STEP).tolist()
        ox, oy = float(origin[0]), float(origin[1])
        dx, dy = float(direction[0]), float(direction[1])

        def sees(t: float) -> bool:
            return self.z(ox + t * dx, oy + t * dy) > RAISED

        # Only the outermost samples that see the object matter, so the scan looks in
        # from each end and stops at the first return (a ping changes nothing).
        i0 = next((i for i, t in enumerate(ts) if sees(t)), None)
        if i0 is None:
            return None
        i1 = next((i for i in range(len(ts) - 1, i0, -1) if sees(ts[i])), i0)

        def refine(inside: float, outside: float) -> float:
            for _ in range(EDGE_SPLITS):
                mid = 0.5 * (inside + outside)
                if sees(mid):
                    inside = mid
                else:
                    outside = mid
            return 0.5 * (inside + outside)

        t0 = refine(ts[i0], ts[i0 - 1]) if i0 > 0 else ts[i0]
        t1 = refine(ts[i1], ts[i1 + 1]) if i1 + 1 < len(ts) else ts[i1]
        return t0, t1


@dataclass(frozen=True)
class _Centred:
    """Vision's sighting with its centre moved to where the wrist sonar found the object
    (the robot's believed frame); directions and faces are vision's."""

    sighting: object
    center: tuple[float, float]

    def direction(self, theta_deg: float) -> np.ndarray:
        return self.sighting.direction(theta_deg)

    def near_face(self, theta_deg: float) -> float:
        return self.sighting.near_face(theta_deg)


def centre_on_object(
    world, sighting, theta_deg: float, error, pivot, height: float = PROFILE_HEIGHT
) -> tuple[object, float]:
    """Find the object with the wrist sonar before a grasp: ``(view, lateral shift m)``.

    A scan across the approach line through vision's centre finds the object's sides,
    one along the line its near face (edges bisected to a hundredth of a millimetre).
    Where they differ from vision's silhouette -- because the base is not quite where it
    believes -- the robot moves its plan by the difference, as HERO's grasp scripts
    re-found objects with the wrist sonar. Without error the shifts are the sonar's
    disagreement with vision, a fraction of a millimetre.
    """
    center = np.asarray(sighting.center, dtype=float)
    u = sighting.direction(theta_deg)
    v = np.array([-u[1], u[0]])
    ranger = _Ranger(world, error, pivot, height)
    left, right = sighting.near_face(theta_deg + 90.0), sighting.near_face(theta_deg - 90.0)
    across = ranger.extent(center, v, -right - CENTRE_MARGIN, left + CENTRE_MARGIN)
    shift_t = 0.0
    if across is not None:
        shift_t = 0.5 * (across[0] + across[1]) - 0.5 * (left - right)
    line = center + shift_t * v
    near, far = sighting.near_face(theta_deg), sighting.near_face(theta_deg + 180.0)
    along = ranger.extent(line, u, -far - CENTRE_MARGIN, near + CENTRE_MARGIN)
    shift_s = 0.0
    if along is not None:
        shift_s = along[1] - near
    moved = center + shift_s * u + shift_t * v
    return _Centred(sighting, (float(moved[0]), float(moved[1]))), shift_t


CENTRE_MARGIN = 0.03  # m beyond vision's silhouette that a centring scan looks


# -------------------------------------------------------------------- the plan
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
            _opening(procedure),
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
            _opening(procedure),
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
    return GraspPlan(heading, start, via, grasp, math.pi / 2, procedure.roll, _opening(procedure))


# ------------------------------------------------------------- the controller
class _Contacts:
    """Which geoms are the object's and which finger each robot geom belongs to."""

    def __init__(self, model: mujoco.MjModel):
        obj = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "object")
        self.is_object = np.array([model.geom_bodyid[g] == obj for g in range(model.ngeom)])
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
        self.touched = False  # the robot touched the object (set by robot_push)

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

    def read(self, data: mujoco.MjData):
        """(left finger on object, right finger on object, robot touches object, deepest m,
        left touch sensor, right touch sensor)."""
        sd = data.sensordata
        sense_l = bool(sd[self.touch_adr[0]] > TOUCH_N)
        sense_r = bool(sd[self.touch_adr[1]] > TOUCH_N)
        n = data.ncon
        if n == 0:
            return False, False, False, 0.0, sense_l, sense_r
        geom = data.contact.geom[:n]
        obj = self.is_object[geom]
        involves = obj[:, 0] | obj[:, 1]
        depth = float(max(0.0, -data.contact.dist[:n][involves].min())) if involves.any() else 0.0
        other = np.where(obj[:, 0], geom[:, 1], geom[:, 0])
        with_obj = involves & ~(obj[:, 0] & obj[:, 1])
        finger = self.finger[other][with_obj]
        robot = bool(self.is_robot[other][with_obj].any())
        left = bool((finger == 1).any())
        right = bool((finger == 2).any())
        return left, right, robot, depth, sense_l, sense_r


def _contacts_for(world) -> _Contacts:
    cached = getattr(world, "_grasp_contacts", None)
    if cached is None:
        cached = _Contacts(world.model)
        world._grasp_contacts = cached
    return cached


def _segment(a, b):
    """``s -> a + (b - a) * s`` for 3-D points, as a tuple of Python floats: the same
    IEEE operations per coordinate as numpy's, without its per-call overhead (a goal is
    made every controller update)."""
    ax, ay, az = (float(v) for v in a)
    dx, dy, dz = (float(bv) - float(av) for av, bv in zip(a, b))
    return lambda s: (ax + dx * s, ay + dy * s, az + dz * s)


def _smooth(t: float) -> float:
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


class _Run:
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
        self.contacts = _contacts_for(world)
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
            mj_step(m, d, CONTROL_STEPS)
            self.updates += 1
            if on_frame is not None and self.updates % FRAME_UPDATES == 0:
                on_frame(d)
        self.steps += n_updates * CONTROL_STEPS

    def updates_for(self, seconds: float) -> int:
        return max(1, int(round(seconds / (self.m.opt.timestep * CONTROL_STEPS))))

    def move(self, a: np.ndarray, b: np.ndarray, seconds: float) -> None:
        n = self.updates_for(seconds)
        along = _segment(a, b)
        self.step(n, lambda k: (along(_smooth(k / n)), 0.0))

    def approach(self, a: np.ndarray, b: np.ndarray, seconds: float) -> bool:
        """Move the pinch site from ``a`` to ``b``; True if the hand was blocked.

        The hand is blocked when it presses on the object (or the floor) harder than
        :data:`BLOCK_N`; it then stops where it is (HERO's touch sensor), so the servos
        do not crush what they ran into. A light push goes on (and may be judged
        ``pushed`` afterwards).
        """
        n = self.updates_for(seconds)
        self.contacts.touched = False
        self.pushed = False
        along = _segment(a, b)
        for k in range(1, n + 1):
            goal = along(_smooth(k / n))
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
        speed = float(np.abs(self.d.qvel[self.robot._finger_v]).max())
        if speed > STALL_SPEED:
            return False
        if self.robot.gripper_opening < CLOSED_OPENING:
            return True
        return abs(float(self.d.actuator_force[act])) >= limit * (1.0 - 1e-6)

    def look(self):
        """(left finger, right finger, robot touches object, left sensor, right sensor)."""
        left, right, robot, depth, sl, sr = self.contacts.read(self.d)
        self.depth = max(self.depth, depth)
        return left, right, robot, sl, sr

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

    def in_hand(self) -> tuple[np.ndarray, np.ndarray]:
        """The object's position and rotation in the hand frame."""
        hand = self.robot.hand_body
        rh = self.d.xmat[hand].reshape(3, 3)
        rel_p = rh.T @ (self.obj_pose[:3] - self.d.xpos[hand])
        return rel_p, rh.T @ _quat_mat(self.obj_pose[3:7])

    @property
    def time(self) -> float:
        return self.steps * self.m.opt.timestep


def _not_held_cause(run: _Run) -> str:
    """Why an object that is not in the hand got away."""
    if run.tilt() > 30.0:
        return "knock-over"
    if run.moved() > 0.03:
        return "roll-away"
    return "missed"


def _crush_n(world) -> float:
    obj = getattr(world, "obj", None)
    return obj.surface.crush_n if obj is not None else math.inf


def run_grasp(
    world,
    procedure: str,
    theta_deg: float,
    sighting,
    on_frame=None,
    *,
    noise: GraspNoise | None = None,
    rng: np.random.Generator | None = None,
    error: ExecutionError | None = None,
    grip_n: float | None = None,
) -> GraspOutcome:
    """Execute one grasp procedure in physics and judge it.

    The object must already be placed at rest (``world.place_object``); the robot's base
    is placed kinematically at the approach pose, everything after that is simulated.

    Args:
        world: a :class:`~hero_sim.world.scene.World` with an object.
        procedure: a name in :data:`PROCEDURES`.
        theta_deg: approach orientation in the object frame (degrees).
        sighting: overhead vision of the object as placed
            (:func:`hero_sim.senses.vision.observe`).
        on_frame: optional ``on_frame(data)``, called every ``FRAME_UPDATES`` controller
            updates (a recording's view of the motion; it must not change ``data``).
        noise, rng: execution noise (:class:`~hero_sim.grasping.noise.GraspNoise`) and
            the generator its draws come from: the base stands off its believed pose by
            a localisation error and the arm's set points carry tracking offsets. The
            robot plans in the pose it believes it has. Placement noise is the caller's
            (the object is already placed: see
            :func:`~hero_sim.grasping.noise.perturbed_placement`).
        error: an already drawn :class:`~hero_sim.grasping.noise.ExecutionError`
            (a replay of a perturbed attempt); it overrides ``noise`` and ``rng``.
        grip_n: grip force per pad (N); default the procedure's
            (:attr:`~hero_sim.grasping.table5.GraspProcedure.grip_n`).

    Returns:
        The :class:`GraspOutcome`; No-Grab returns a failure with cause ``None`` and
        zero time (it grasps nothing).
    """
    proc = get_procedure(procedure)
    if proc.approach is None:
        return GraspOutcome(
            False,
            None,
            0.0,
            0.0,
            0.0,
            procedure=proc.name,
            theta_deg=theta_deg,
            detail="No-Grab does nothing",
        )
    m, d, robot = world.model, world.data, world.robot
    grip = float(proc.grip_n if grip_n is None else grip_n)
    if not (0.0 < grip <= GRIP_MAX_N):
        raise ValueError(f"grip force {grip} N per pad is outside (0, {GRIP_MAX_N}]")
    err = error if error is not None else draw_error(noise, rng)
    # Approach pose: the shoulder on the approach line, the pinch site 6 in out -- where
    # the robot believes it stands; it really stands off that by the localisation error.
    reach = FRONT_START_REACH if proc.approach == "front" else TOP_START_REACH
    u = sighting.direction(theta_deg)
    start_xy = np.asarray(sighting.center) + (sighting.near_face(theta_deg) + STANDOFF) * u
    pivot = robot.stand_facing(start_xy, math.atan2(-u[1], -u[0]), reach)[:2]
    # The wrist sonar re-finds the object (in the believed frame), then scans its top.
    height = look_height(world, sighting, theta_deg, err, pivot)
    view, _ = centre_on_object(world, sighting, theta_deg, err, pivot, height)
    profile = sonar_profile(world, view, theta_deg, err, pivot, height=height)
    plan = plan_grasp(proc, view, profile, theta_deg)
    believed = robot.stand_facing(plan.start, plan.heading, reach)
    robot.set_base_pose(*_real_base(believed, err))
    q0, _ = robot.arm_ik(plan.start, plan.pitch, plan.roll, base=believed)
    robot.set_arm(np.asarray(q0) + np.asarray(err.joints))
    robot.set_gripper(plan.opening, kinematic=True)
    # The gripper motor's current limit: twice the grip per pad on the tendon.
    act = robot.gripper_actuator
    m.actuator_forcerange[act] = (-2.0 * grip, 2.0 * grip)
    mujoco.mj_forward(m, d)

    run = _Run(world, plan, on_frame, believed=believed, offsets=err.joints)
    crush = _crush_n(world)
    pushed = (0.0, 0.0)

    def outcome(
        success,
        cause,
        detail,
        held=0.0,
        drift=(0.0, 0.0),
        look=None,
        force=(0.0, 0.0),
        perceived=False,
    ):
        left, right, _, sl, sr = look if look is not None else (False,) * 5
        return GraspOutcome(
            success,
            cause,
            run.rise(),
            run.time,
            run.depth,
            procedure=proc.name,
            theta_deg=theta_deg,
            held_time=held,
            drift_mm=drift[0],
            drift_deg=drift[1],
            touches=(sl, sr),
            warnings=mujoco_warnings(d),
            steps=run.steps,
            detail=detail,
            grip_n=grip,
            pad_force_n=0.5 * (force[0] + force[1]),
            pad_forces_n=(float(force[0]), float(force[1])),
            max_pad_force_n=run.max_force,
            pushed_mm=pushed[0],
            pushed_deg=pushed[1],
            fingers=(left, right),
            perceived=perceived,
        )

    run.settle(plan.start, T_SETTLE)
    if plan.via is not None:
        run.move(plan.start, plan.via, T_TRAVEL)
    blocked = run.approach(plan.via if plan.via is not None else plan.start, plan.grasp, T_APPROACH)
    if not blocked and not run.pushed:
        run.settle(plan.grasp, T_SETTLE)
    seen = run.look()
    pushed = (run.moved() * 1000.0, run.tilt())
    touched = run.contacts.touched or seen[2]
    if touched and (pushed[0] > PUSH_MM or pushed[1] > PUSH_DEG):
        return outcome(
            False,
            "pushed",
            f"the hand pushed the object {pushed[0]:.0f} mm and tilted it {pushed[1]:.0f} deg "
            "before the fingers closed",
            look=seen,
        )
    # Judged against the object: where the grasp pose is now that the object has moved.
    short = float(np.linalg.norm(d.site_xpos[robot.pinch_site] - run.follow(plan.grasp)))
    if (blocked or seen[2]) and short > JAM_MM / 1000.0:
        what = "the object" if seen[2] else "the floor"
        return outcome(
            False,
            "jam",
            f"the hand was blocked by {what} {short * 1000:.0f} mm short of the grasp pose",
            look=seen,
        )

    # Close at a finite speed to past closed; the force limit sets the squeeze. Like a
    # current-limited gripper motor, the closing ends once the fingers stall (at the force
    # limit, or fully closed): the command then jumps to its end, which keeps the servo
    # saturated, so the squeeze is the same as if the ramp had run on.
    n_close = run.updates_for((plan.opening - CLOSE_PAST) / CLOSE_SPEED)
    limit = 2.0 * grip
    still = 0
    for k in range(n_close):
        d.ctrl[act] = plan.opening + (CLOSE_PAST - plan.opening) * (k + 1) / n_close
        run.step(1, lambda _k: (plan.grasp, 0.0))
        if k % 10 == 9:
            run.look()
        still = still + 1 if run.stalled(act, limit) else 0
        if still >= STALL_UPDATES:
            d.ctrl[act] = CLOSE_PAST
            break
    run.step(run.updates_for(T_SQUEEZE), lambda k: (plan.grasp, 0.0))
    seen = run.look()
    force = run.squeeze()
    if run.max_force > crush:
        return outcome(
            False,
            "crushed",
            f"a finger pressed {run.max_force:.1f} N on a wall that gives at {crush:.0f} N",
            look=seen,
            force=force,
        )
    if not (seen[0] or seen[1]):
        return outcome(
            False, _not_held_cause(run), "the fingers closed on nothing of the object", look=seen
        )

    # Lift straight up.
    top = plan.grasp + np.array([0.0, 0.0, LIFT])
    n_lift = run.updates_for(T_LIFT)
    rising = _segment(plan.grasp, top)
    for chunk in range(3):
        run.step(
            n_lift // 3,
            lambda k, c0=chunk: (rising(_smooth((c0 * (n_lift // 3) + k) / n_lift)), 0.0),
        )
        seen = run.look()
    run.squeeze()
    hand_rise = float(d.site_xpos[robot.pinch_site][2] - plan.grasp[2])
    if (seen[0] or seen[1]) and run.rise() < MIN_LIFT and hand_rise < MIN_LIFT:
        return outcome(
            False,
            "overload",
            f"the hand rose only {hand_rise / 0.0254:.1f} in with the object in its fingers: "
            "the arm's torque limits cannot lift it",
            look=seen,
            force=force,
        )

    # Hold while carrying toward the waste box: swing the shoulder, keep checking.
    waste = d.site("waste_drop").xpos
    bx, by, byaw = robot.base_pose
    bearing = math.atan2(waste[1] - by, waste[0] - bx) - byaw
    swing = math.copysign(CARRY_YAW, math.sin(bearing))
    ref_p, ref_r = run.in_hand()
    n_hold = run.updates_for(HOLD_S)
    checks = 8
    held = 0.0
    upd = m.opt.timestep * CONTROL_STEPS
    worst_mm = worst_deg = 0.0
    for i in range(checks):
        k0 = i * n_hold // checks
        k1 = (i + 1) * n_hold // checks
        run.step(k1 - k0, lambda k, k0=k0: (top, swing * _smooth((k0 + k) / n_hold)))
        seen = run.look()
        run.squeeze()
        rel_p, rel_r = run.in_hand()
        worst_mm = max(worst_mm, float(np.linalg.norm(rel_p - ref_p)) * 1000.0)
        cos_a = (np.trace(ref_r.T @ rel_r) - 1.0) / 2.0
        worst_deg = max(worst_deg, math.degrees(math.acos(min(1.0, max(-1.0, cos_a)))))
        in_hand = (
            seen[0]
            and seen[1]
            and run.rise() >= MIN_LIFT
            and worst_mm <= DRIFT_MM
            and worst_deg <= DRIFT_DEG
        )
        if not in_hand:
            break
        held = k1 * upd
    drift = (worst_mm, worst_deg)
    hand_rise = float(d.site_xpos[robot.pinch_site][2] - plan.grasp[2])
    perceived = bool(seen[3] and seen[4] and hand_rise >= MIN_LIFT)
    if run.max_force > crush:
        return outcome(
            False,
            "crushed",
            f"a finger pressed {run.max_force:.1f} N on a wall that gives at {crush:.0f} N",
            held,
            drift,
            seen,
            force,
            perceived,
        )
    if held >= HOLD_S - 1e-9:
        return outcome(
            True,
            None,
            f"lifted {run.rise() / 0.0254:.1f} in and carried {HOLD_S:.0f} s",
            held,
            drift,
            seen,
            force,
            perceived,
        )
    if not (seen[0] or seen[1]) and run.rise() < MIN_LIFT:
        cause = _not_held_cause(run)
        if cause == "missed":
            cause = "slip"
    else:
        cause = "slip"
    return outcome(
        False,
        cause,
        f"held {held:.2f} s; rise {run.rise() / 0.0254:.1f} in, "
        f"drift {worst_mm:.0f} mm / {worst_deg:.0f} deg, fingers {seen[:2]}",
        held,
        drift,
        seen,
        force,
        perceived,
    )


def _opening(procedure: GraspProcedure) -> float:
    """Per-finger opening (m) before closing: the procedure's, or fully open."""
    return GRIPPER_OPEN if procedure.opening is None else procedure.opening
