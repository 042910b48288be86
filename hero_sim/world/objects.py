"""Putting a catalog or user object into a MuJoCo model, and resting it on the floor.

The object is body ``object`` (a child of the worldbody) with free joint ``object_free``.
Its body frame is the object's *own frame* (the frame of its mesh, see
:mod:`hero_sim.world.catalog`): origin at the centre of the base, z along the upright
axis. How the object lies on the floor -- placement and facing -- is only its pose, given
by :func:`rest_qpos`, so all placements of one physical object compile the same body.

Placement to orientation (object frame of ``docs/design.md``, yaw 0; then yaw rotates
everything about world z):

* upright: own z up, own +x toward ``facing``.
* upside-down: own z down (a half turn about own x), own +x toward ``facing``.
* lying cup, can, bottle: own z (the top) toward ``facing``, resting on its own -y side.
  A tapered cup rests on one board of its wall ring, so its axis rises toward the rim by
  the taper angle, as a real tumbler's does.
* lying box: own z toward ``facing``, resting on its own -y face.
* lying open box: opening up -- resting on its back (own -x face), own z toward 0 deg;
  opening down -- resting on its rim; opening sideways -- own +x toward ``facing``,
  resting on its own -y side, so its long own z axis lies at ``facing - 90``.

The rest pose puts the lowest point of the collision pieces exactly on z = 0 and the
centre of the placed visual mesh's footprint (its bounding rectangle) at (x, y).
"""

from __future__ import annotations

import functools
import math

import mujoco
import numpy as np

from hero_sim.world.catalog import ObjectSpec
from hero_sim.world.meshes import CollisionPiece, Geometry, load_geometry

BODY = "object"
JOINT = "object_free"
VISUAL = "object_visual"
VISUAL_GROUP = 1
COLLISION_GROUP = 3

# Friction comes from the pair of materials in contact (catalog.MATERIALS). The object's
# collision pieces carry its hard-surface coefficient (floor_friction): against the robot's
# bare parts (friction 0.2) MuJoCo takes the larger, so that applies. Against the floor and
# the rubber finger pads, explicit <pair>s set the pair's own coefficient (see add_object).
TORSIONAL, ROLLING = 0.005, 0.0001
# Contact softness of the object's pieces: stiffer than MuJoCo's default (0.02) so a thin
# wall is not pressed 1 cm deep, and the time constant stays >= 2x a 4 ms timestep.
SOLREF = (0.01, 1.0)
SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
CONDIM = 3
#: Geoms of the scene that touch the object through an explicit pair, and how: the rubber
#: pads (condim 4: resists twist about the pinch axis) and the floor, with their stiff
#: contact (time constant 2x the 2 ms timestep).
PAD_GEOMS = ("left_pad", "right_pad")
FLOOR_GEOM = "floor"
STIFF_SOLREF = (0.004, 1.0)
STIFF_SOLIMP = (0.95, 0.99, 0.001, 0.5, 2.0)
RGBA = {
    "cup": (0.92, 0.92, 0.88, 1.0),
    "can": (0.75, 0.1, 0.1, 1.0),
    "bottle": (0.35, 0.65, 0.4, 1.0),
    "box": (0.72, 0.55, 0.36, 1.0),
    "open-box": (0.72, 0.55, 0.36, 1.0),
}


def geometry(obj: ObjectSpec) -> Geometry:
    """The object's geometry at its catalog mass (cached)."""
    geom = load_geometry(obj)
    return geom if math.isclose(geom.mass, obj.mass, rel_tol=1e-6) else geom.with_mass(obj.mass)


def add_object(spec: mujoco.MjSpec, obj: ObjectSpec) -> mujoco.MjsBody:
    """Add ``obj`` as body ``object`` with a free joint to ``spec``'s worldbody.

    The visual mesh geom ``object_visual`` (group 1, no contacts) is what rays hit; the
    convex pieces ``object_col_<i>`` (group 3) are what collides. Mass and inertia are set
    explicitly (thin-shell values), so geom densities play no part.

    Returns:
        The new body. Place it with :func:`rest_qpos` after compiling.
    """
    geom = geometry(obj)
    body = spec.worldbody.add_body(name=BODY)
    body.add_freejoint(name=JOINT)
    body.explicitinertial = True
    body.mass = float(geom.mass)
    body.ipos = geom.com.tolist()
    body.fullinertia = geom.inertia.tolist()

    spec.add_mesh(
        name=f"{BODY}_visual_mesh",
        uservert=geom.vertices.ravel().tolist(),
        userface=geom.faces.ravel().tolist(),
    )
    body.add_geom(
        name=VISUAL,
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname=f"{BODY}_visual_mesh",
        group=VISUAL_GROUP,
        contype=0,
        conaffinity=0,
        mass=0.0,
        rgba=list(RGBA[obj.shape]),
    )
    material = obj.surface
    friction = [material.floor_friction, TORSIONAL, ROLLING]
    for i, piece in enumerate(geom.pieces):
        kw = dict(
            name=f"{BODY}_col_{i}",
            group=COLLISION_GROUP,
            contype=1,
            conaffinity=1,
            condim=CONDIM,
            friction=friction,
            solref=list(SOLREF),
            solimp=list(SOLIMP),
            pos=list(piece.pos),
            quat=list(piece.quat),
            mass=0.0,
            rgba=[0.5, 0.5, 0.8, 0.4],
        )
        if piece.kind == "box":
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=list(piece.size), **kw)
        elif piece.kind == "cylinder":
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[*piece.size, 0.0], **kw)
        else:
            mesh_name = f"{BODY}_col_mesh_{i}"
            spec.add_mesh(
                name=mesh_name, uservert=np.asarray(piece.vertices, float).ravel().tolist()
            )
            body.add_geom(type=mujoco.mjtGeom.mjGEOM_MESH, meshname=mesh_name, **kw)
    add_material_pairs(spec, obj, len(geom.pieces))
    return body


def add_material_pairs(spec: mujoco.MjSpec, obj: ObjectSpec, n_pieces: int) -> None:
    """Explicit contact pairs of the object's pieces with the pads and the floor.

    A pair replaces MuJoCo's automatic contact of its two geoms, so the pair's friction --
    rubber against the object's material, floor against it -- is what applies, whatever
    the geoms' own values. Geoms the spec does not have (a test's bare floor) are skipped.
    """
    material = obj.surface
    partners = [(g, material.pad_friction, 4) for g in PAD_GEOMS]
    partners.append((FLOOR_GEOM, material.floor_friction, 3))
    for name, mu, condim in partners:
        if spec.geom(name) is None:
            continue
        for i in range(n_pieces):
            spec.add_pair(
                name=f"{name}_{BODY}_{i}",
                geomname1=name,
                geomname2=f"{BODY}_col_{i}",
                condim=condim,
                friction=[mu, mu, TORSIONAL, ROLLING, ROLLING],
                solref=list(STIFF_SOLREF),
                solimp=list(STIFF_SOLIMP),
            )


# ------------------------------------------------------------------- placement


def _rz(deg: float) -> np.ndarray:
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rest_frame(down_own, forward_own) -> np.ndarray:
    """Rotation (own -> placed) that turns ``down_own`` to -Z and aims ``forward_own``'s
    horizontal part at +X."""
    n = np.asarray(down_own, float)
    n /= np.linalg.norm(n)
    d = np.asarray(forward_own, float)
    u = d - (d @ n) * n
    u /= np.linalg.norm(u)
    w = -n
    v = np.cross(w, u)
    return np.vstack([u, v, w])


def placement_rotation(obj: ObjectSpec) -> np.ndarray:
    """The own -> object-frame rotation (3x3) of ``obj``'s placement at yaw 0."""
    x, y, z = np.eye(3)
    if obj.placement == "upright":
        frame = _rest_frame(-z, x)
    elif obj.placement == "upside-down":
        frame = _rest_frame(z, x)
    elif obj.shape == "open-box" and obj.opening == "up":
        frame = _rest_frame(-x, z)
    elif obj.shape == "open-box" and obj.opening == "down":
        frame = _rest_frame(x, z)
    elif obj.shape == "open-box":
        frame = _rest_frame(-y, x)
    elif obj.shape == "cup":  # on the hull facet found by the generator
        frame = _rest_frame(geometry(obj).info["lying_down_normal"], z)
    else:
        frame = _rest_frame(-y, z)
    return _rz(obj.facing) @ frame


def _lowest(piece: CollisionPiece, rot: np.ndarray) -> float:
    """Lowest z of a collision piece after rotating the own frame by ``rot``."""
    pos = rot @ np.asarray(piece.pos)
    if piece.kind == "mesh":
        return float((np.asarray(piece.vertices) @ rot.T)[:, 2].min())
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(piece.quat, float))
    axes = rot @ mat.reshape(3, 3)  # columns: the piece's local axes in the placed frame
    if piece.kind == "box":
        return float(pos[2] - np.abs(axes[2, :]) @ np.asarray(piece.size))
    radius, half = piece.size
    az = axes[2, 2]
    return float(pos[2] - radius * math.sqrt(max(0.0, 1 - az * az)) - half * abs(az))


def placed_bounds(obj: ObjectSpec) -> tuple[np.ndarray, np.ndarray]:
    """(lo, hi) corners in metres of the placed visual mesh in the object frame at yaw 0
    (origin: footprint centre on the floor)."""
    rot, origin = _rest_terms(obj)
    pts = geometry(obj).vertices @ rot.T + origin
    return pts.min(axis=0), pts.max(axis=0)


def _rest_origin(obj: ObjectSpec, rot: np.ndarray) -> np.ndarray:
    """Where the own-frame origin goes, in the object frame at yaw 0."""
    geom = geometry(obj)
    pts = geom.vertices @ rot.T
    centre = (pts.min(axis=0) + pts.max(axis=0)) / 2
    lowest = min(_lowest(p, rot) for p in geom.pieces)
    return np.array([-centre[0], -centre[1], -lowest])


@functools.lru_cache(maxsize=256)
def _rest_terms(obj: ObjectSpec) -> tuple[np.ndarray, np.ndarray]:
    """``obj``'s placement rotation and rest origin (read-only): they depend on the object
    alone, and every reset of a world places it again (several times per sensing step)."""
    rot = placement_rotation(obj)
    origin = _rest_origin(obj, rot)
    rot.flags.writeable = origin.flags.writeable = False
    return rot, origin


def rest_qpos(obj: ObjectSpec, x: float = 0.0, y: float = 0.0, yaw_deg: float = 0.0) -> np.ndarray:
    """Free-joint qpos (x, y, z, qw, qx, qy, qz) resting ``obj`` on the floor z = 0.

    Args:
        obj: the object and its placement.
        x, y: world position in metres of the footprint centre.
        yaw_deg: rotation about world z of the object frame (its 0 deg axis).
    """
    rot, origin = _rest_terms(obj)
    yaw = _rz(yaw_deg)
    pos = yaw @ origin + np.array([x, y, 0.0])
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, (yaw @ rot).ravel())
    return np.concatenate([pos, quat])
