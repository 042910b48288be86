"""Casting many rays from one point into the compiled scene: ``mj_multiRay``'s answers,
from a BVH (Embree, through ``embreex``).

:func:`multi_ray` has ``mj_multiRay``'s meaning -- for each ray, the nearest surface of a
geom that ``mj_ray`` would consider (``geomgroup``, ``flg_static``, ``bodyexclude``, no
invisible geoms), its distance in units of the direction vector (-1 for a miss) and the
surface normal there -- and two engines:

* ``"embree"`` (the default): the eligible geoms' triangles, in their world poses, in one
  Embree BVH. Mesh geoms bring their compiled triangles, boxes their 12 faces and planes
  a quad (so these are *exactly* the surfaces MuJoCo intersects). The BVH is built once
  per model and pose of the eligible geoms (the sonar's: floor, walls, waste box and
  object -- never the robot) and rebuilt when any of them moves; a few poses are kept.
  Embree works in single precision, so it only *chooses* the triangle each ray hits; the
  distance and normal are then computed in double precision from that triangle's plane.
  Rays whose answer that cannot settle (a ray nearly parallel to the face it hit, a
  ray starting behind a one-sided plane) are cast again with ``mj_ray``.
* ``"mujoco"``: one ``mj_multiRay`` call (brute force over each mesh's triangles).

:func:`cast_rays` is the same with one origin per ray (the pings of a scan line in one
Embree call).

The engine comes from the ``engine`` argument, else the ``HERO_SIM_RAYS`` environment
variable (``embree`` or ``mujoco``), else Embree when ``embreex`` imports, with one
warning when it does not. A scene holding a geom type a triangle BVH cannot represent
exactly (sphere, capsule, cylinder, ellipsoid, height field, SDF) is cast with
``mj_multiRay``.

Differences from ``mj_multiRay``, measured by tests/hero_sim/senses/test_raycast.py over
10^5 random rays: distances agree to about 1e-12 m; a ray can name a different geom only
where two geoms' surfaces coincide (an object's base on the floor, seen from inside the
object) or where it passes within single-precision rounding (~1e-7 m) of a silhouette
edge. Hits farther than ``cutoff`` are misses here, while ``mj_multiRay`` only culls
geoms by bounding sphere beyond it (no sonar range reaches its 10.7 m).
"""

from __future__ import annotations

import os
import warnings
import weakref
from collections import OrderedDict
from typing import NamedTuple

import numpy as np

from hero_sim.world.visual_meshes import geom_mesh

ENV = "HERO_SIM_RAYS"
ENGINES = ("embree", "mujoco")
#: How many poses of the scene each model keeps a BVH for.
SCENES_PER_MODEL = 4
#: Below this |cos| between a ray and the face it hit, the ray is cast again with mj_ray.
_GRAZING = 1e-9
#: Half-size (m) given to an infinite plane's quad.
_INFINITE_PLANE = 50.0

_warned: set[str] = set()
_embreex_error: str | None = None
_embreex_checked = False


def _warn_once(key: str, message: str) -> None:
    if key not in _warned:
        _warned.add(key)
        warnings.warn(message, RuntimeWarning, stacklevel=3)


def embree_available() -> bool:
    """Whether ``embreex`` imports (checked once)."""
    global _embreex_checked, _embreex_error
    if not _embreex_checked:
        _embreex_checked = True
        try:
            import embreex.mesh_construction  # noqa: F401
            import embreex.rtcore_scene  # noqa: F401
        except Exception as e:  # ImportError, or a broken binary wheel
            _embreex_error = f"{type(e).__name__}: {e}"
    return _embreex_error is None


def resolve_engine(engine: str | None = None) -> str:
    """The engine to use: ``engine``, else ``$HERO_SIM_RAYS``, else ``"embree"``.

    Falls back to ``"mujoco"``, warning once, when Embree is asked for but ``embreex``
    does not import.

    Raises:
        ValueError: an unknown engine name.
    """
    name = (engine or os.environ.get(ENV) or "embree").strip().lower()
    if name not in ENGINES:
        raise ValueError(
            f"unknown ray engine {name!r} (from {'the engine argument' if engine else ENV}); "
            f"use one of {', '.join(ENGINES)}"
        )
    if name == "embree" and not embree_available():
        _warn_once(
            "embreex",
            f"embreex is not importable ({_embreex_error}); ray casting falls back to "
            "mj_multiRay (slower, same results). Install it with 'pip install embreex'.",
        )
        return "mujoco"
    return name


# --------------------------------------------------------------------- geometry


def _local_triangles(model, g: int) -> np.ndarray | None:
    """(k, 3, 3) triangles of geom ``g`` in its own frame, exactly the surface ``mj_ray``
    intersects; None for a type that triangles cannot represent exactly.

    Boxes and meshes come from the recording's tessellation in
    :mod:`hero_sim.world.visual_meshes` (a box's 12 faces, a mesh's compiled triangles);
    its cylinders and capsules are approximations, so they are not used here. A plane is
    a quad of its size (an infinite one: ``_INFINITE_PLANE``).
    """
    import mujoco

    t, size = int(model.geom_type[g]), model.geom_size[g]
    T = mujoco.mjtGeom
    if t in (T.mjGEOM_BOX, T.mjGEOM_MESH):
        verts, faces = geom_mesh(model, g)
        return np.asarray(verts, float)[np.asarray(faces)]
    if t == T.mjGEOM_PLANE:
        hx = float(size[0]) if size[0] > 0 else _INFINITE_PLANE
        hy = float(size[1]) if size[1] > 0 else _INFINITE_PLANE
        v = np.array([[-hx, -hy, 0], [hx, -hy, 0], [hx, hy, 0], [-hx, hy, 0]], float)
        return v[np.array([[0, 1, 2], [0, 2, 3]])]
    return None


def ray_geoms(model, geomgroup, flg_static: int = 1, bodyexclude: int = -1) -> list[int]:
    """The geoms ``mj_ray`` considers with these arguments: in an enabled group (0-5),
    not invisible (alpha 0, of the geom or its material), not of ``bodyexclude``, not
    static when ``flg_static`` is 0."""
    out = []
    for g in range(model.ngeom):
        group = int(model.geom_group[g])
        if geomgroup is not None and (group < 0 or group > 5 or not geomgroup[group]):
            continue
        body = int(model.geom_bodyid[g])
        if body == bodyexclude:
            continue
        if not flg_static and int(model.body_weldid[body]) == 0:
            continue
        mat = int(model.geom_matid[g])
        alpha = model.mat_rgba[mat][3] if mat >= 0 else model.geom_rgba[g][3]
        if alpha == 0:
            continue
        out.append(g)
    return out


class _Built:
    """One pose of the scene: world triangles' planes (double), the BVH (single).

    Row ``-1`` of every per-triangle array is a dummy for Embree's miss (-1), so a whole
    ping is gathered without compaction: geom -1, zero normal, never a tie.
    """

    def __init__(self, tris: np.ndarray, tri_geom: np.ndarray, plane_tri: np.ndarray):
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        length = np.linalg.norm(n, axis=1)
        keep = length > 0  # degenerate triangles have no plane (and no hits in MuJoCo)
        tris, tri_geom, plane_tri = tris[keep], tri_geom[keep], plane_tri[keep]
        normal = n[keep] / length[keep, None]
        offset = np.einsum("ij,ij->i", normal, tris[:, 0])
        # plane[i] = (unit normal, -offset): a point p is on triangle i's plane when
        # plane[i] . (p, 1) = 0.
        self.plane = np.vstack([np.c_[normal, -offset], np.zeros((1, 4))])
        self.tri_geom = np.append(tri_geom, -1).astype(np.int32)
        self.plane_tri = np.append(plane_tri, False)
        self.scene = rtcore_scene.EmbreeScene()
        TriangleMesh(self.scene, np.ascontiguousarray(tris, dtype=np.float32))


def _runs(ids) -> list[slice]:
    """Contiguous runs of sorted ``ids`` as slices."""
    out: list[slice] = []
    for i in ids:
        if out and out[-1].stop == i:
            out[-1] = slice(out[-1].start, i + 1)
        else:
            out.append(slice(i, i + 1))
    return out


class _Caster:
    """A model's eligible geoms: their triangles (own frames) and the BVHs built so far.

    Geoms welded to the world are placed once, from kinematics at ``qpos0``; the others
    (the object, anything else that moves) are read from the caller's data, and their
    poses are the key of a built BVH.
    """

    def __init__(self, model, geoms: list[int]):
        import mujoco

        self.geoms = np.array(geoms, dtype=np.int64)
        self.unsupported: list[str] = []
        local = []
        for g in geoms:
            tri = _local_triangles(model, g)
            if tri is None:
                kind = mujoco.mjtGeom(int(model.geom_type[g])).name
                self.unsupported.append(f"{model.geom(g).name or g} ({kind})")
                tri = np.zeros((0, 3, 3))
            local.append(tri)
        plane = mujoco.mjtGeom.mjGEOM_PLANE
        self.has_planes = any(int(model.geom_type[g]) == plane for g in geoms)
        static = [int(model.body_weldid[model.geom_bodyid[g]]) == 0 for g in geoms]
        self.moving = [g for g, s in zip(geoms, static) if not s]
        self._key_slices = _runs(self.moving)
        rest = mujoco.MjData(model)
        mujoco.mj_kinematics(model, rest)
        self._static = self._place(
            rest, [(g, t) for g, t, s in zip(geoms, local, static) if s], model
        )
        self._moving_local = [(g, t) for g, t, s in zip(geoms, local, static) if not s]
        self._model_types = model.geom_type
        self.homogeneous = np.array([0.0, 0.0, 0.0, -1.0])  # scratch for _embree_cast
        self.built: OrderedDict[bytes, _Built] = OrderedDict()
        self.builds = 0  # how many BVHs were built (tests check the cache)

    @staticmethod
    def _place(data, pieces, model):
        import mujoco

        tris, owner, plane = [], [], []
        for g, local in pieces:
            rot = data.geom_xmat[g].reshape(3, 3)
            tris.append(local @ rot.T + data.geom_xpos[g])
            owner.append(np.full(len(local), g))
            plane.append(np.full(len(local), model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE))
        if not tris:
            return np.zeros((0, 3, 3)), np.zeros(0, np.int64), np.zeros(0, bool)
        return np.concatenate(tris), np.concatenate(owner), np.concatenate(plane)

    def key(self, data) -> bytes:
        """The moving geoms' world poses, as bytes: the key of a built BVH."""
        xpos, xmat = data.geom_xpos, data.geom_xmat
        return b"".join(xpos[s].tobytes() + xmat[s].tobytes() for s in self._key_slices)

    def scene(self, data, model) -> _Built:
        key = self.key(data)
        built = self.built.get(key)
        if built is not None:
            if len(self.built) > 1:
                self.built.move_to_end(key)
            return built
        moving = self._place(data, self._moving_local, model)
        tris, owner, plane = (np.concatenate([a, b]) for a, b in zip(self._static, moving))
        built = _Built(tris, owner, plane)
        self.builds += 1
        self.built[key] = built
        while len(self.built) > SCENES_PER_MODEL:
            self.built.popitem(last=False)
        return built


# model -> {(geomgroup, flg_static, bodyexclude): _Caster}
_CASTERS: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


_last: list = [None, None, b"", None]  # model, geomgroup object, its bytes + flags, caster


def caster(model, geomgroup, flg_static: int = 1, bodyexclude: int = -1) -> _Caster:
    """The cached caster of ``model`` for these ``mj_ray`` arguments."""
    group_key = b"all" if geomgroup is None else np.asarray(geomgroup, np.uint8).tobytes()
    key = group_key + b"|%d|%d" % (int(flg_static), int(bodyexclude))
    if _last[0] is model and _last[1] is geomgroup and _last[2] == key:
        return _last[3]
    per_model = _CASTERS.get(model)
    if per_model is None:
        per_model = _CASTERS[model] = {}
    c = per_model.get(key)
    if c is None:
        c = per_model[key] = _Caster(model, ray_geoms(model, geomgroup, flg_static, bodyexclude))
    _last[:] = [model, geomgroup, key, c]
    return c


# ------------------------------------------------------------------------- casting


class Hits(NamedTuple):
    """What a bundle of rays hit.

    Attributes:
        geom: (n,) int32 geom ids, -1 for a miss.
        dist: (n,) distances in units of each direction's length, -1 for a miss.
        normal: (n, 3) unit surface normals at the hits (world frame; the side is that of
            the face's winding, not necessarily facing the ray); zero for a miss.
        cos: (n,) dot product of each direction with its normal (0 for a miss).
    """

    geom: np.ndarray
    dist: np.ndarray
    normal: np.ndarray
    cos: np.ndarray


def _mj_multi_ray(model, data, origin, dirs, geomgroup, flg_static, bodyexclude, cutoff) -> Hits:
    import mujoco

    n = dirs.shape[0]
    geomid = np.empty(n, dtype=np.int32)
    dist = np.empty(n)
    normal = np.empty((n, 3))
    mujoco.mj_multiRay(
        model,
        data,
        origin,
        np.ascontiguousarray(dirs).ravel(),
        None if geomgroup is None else np.asarray(geomgroup, np.uint8),
        int(flg_static),
        int(bodyexclude),
        geomid,
        dist,
        normal.ravel(),
        n,
        float(cutoff),
    )
    normal[geomid < 0] = 0.0
    return Hits(geomid, dist, normal, np.einsum("ij,ij->i", dirs, normal))


def _mj_ray(model, data, origin, direction, geomgroup, flg_static, bodyexclude):
    import mujoco

    gid = np.empty(1, dtype=np.int32)
    nrm = np.empty(3)
    grp = None if geomgroup is None else np.asarray(geomgroup, np.uint8)
    dist = mujoco.mj_ray(
        model,
        data,
        origin,
        np.asarray(direction, float),
        grp,
        int(flg_static),
        int(bodyexclude),
        gid,
        nrm,
    )
    return int(gid[0]), float(dist), nrm


def multi_ray(
    model,
    data,
    origin,
    dirs,
    geomgroup,
    flg_static: int = 1,
    bodyexclude: int = -1,
    cutoff: float = np.inf,
    *,
    engine: str | None = None,
) -> Hits:
    """Cast rays ``dirs`` from ``origin``: ``mj_multiRay``'s answer, by either engine.

    Args:
        model, data: the compiled scene, kinematics up to date (geom poses are read from
            ``data``, as ``mj_ray`` reads them).
        origin: (3,) the rays' common start (m, world frame).
        dirs: (n, 3) directions; distances are in units of their lengths.
        geomgroup, flg_static, bodyexclude: as for ``mj_ray``.
        cutoff: hits farther than this are misses.
        engine: ``"embree"`` or ``"mujoco"``; default :func:`resolve_engine`.

    Returns:
        The :class:`Hits`.
    """
    origin = np.asarray(origin, dtype=float)
    dirs = np.asarray(dirs, dtype=float).reshape(-1, 3)
    c = _embree_caster(model, geomgroup, flg_static, bodyexclude, resolve_engine(engine))
    if c is not None:
        return _embree_cast(
            c, model, data, origin, dirs, geomgroup, flg_static, bodyexclude, cutoff
        )
    return _mj_multi_ray(model, data, origin, dirs, geomgroup, flg_static, bodyexclude, cutoff)


def _embree_caster(model, geomgroup, flg_static, bodyexclude, name: str):
    """The Embree scene to cast with, or None for ``mj_multiRay``: the engine is
    "mujoco", or the scene has geoms Embree cannot represent exactly (said once)."""
    if name != "embree":
        return None
    c = caster(model, geomgroup, flg_static, bodyexclude)
    if not c.unsupported:
        return c
    _warn_once(
        f"unsupported:{id(c)}",
        "the Embree ray engine cannot represent geoms "
        f"{', '.join(c.unsupported)} exactly; their scene is cast with mj_multiRay",
    )
    return None


def cast_rays(
    model,
    data,
    origins,
    dirs,
    geomgroup,
    flg_static: int = 1,
    bodyexclude: int = -1,
    cutoff: float = np.inf,
    *,
    engine: str | None = None,
) -> Hits:
    """As :func:`multi_ray`, with one origin per ray: ``origins`` and ``dirs`` are both
    (n, 3). Embree casts them in one call; the MuJoCo engine makes one ``mj_multiRay``
    call per run of rays sharing an origin."""
    origins = np.asarray(origins, dtype=float).reshape(-1, 3)
    dirs = np.asarray(dirs, dtype=float).reshape(-1, 3)
    name = resolve_engine(engine)
    c = _embree_caster(model, geomgroup, flg_static, bodyexclude, name)
    if c is not None:
        return _embree_cast(
            c, model, data, origins, dirs, geomgroup, flg_static, bodyexclude, cutoff
        )
    n = len(dirs)  # no usable Embree scene: each run of rays goes to mj_multiRay
    out = Hits(np.empty(n, np.int32), np.empty(n), np.empty((n, 3)), np.empty(n))
    if n == 0:
        return out
    starts = np.flatnonzero(np.r_[True, np.any(origins[1:] != origins[:-1], axis=1)])
    for a, b in zip(starts, np.r_[starts[1:], n]):
        h = _mj_multi_ray(
            model, data, origins[a], dirs[a:b], geomgroup, flg_static, bodyexclude, cutoff
        )
        for mine, theirs in zip(out, h):
            mine[a:b] = theirs
    return out


def _embree_cast(c, model, data, origin, dirs, geomgroup, flg_static, bodyexclude, cutoff) -> Hits:
    n = dirs.shape[0]
    if n == 0 or len(c.geoms) == 0:
        return Hits(np.full(n, -1, np.int32), np.full(n, -1.0), np.zeros((n, 3)), np.zeros(n))
    built = c.scene(data, model)
    many = origin.ndim == 2  # one origin per ray
    if many:
        o32 = origin.astype(np.float32)
    else:
        o32 = np.empty((n, 3), dtype=np.float32)
        o32[:] = origin
    prim = built.scene.run(o32, dirs.astype(np.float32))
    # Distance and normal in double precision from the plane of the triangle hit (the
    # dummy row -1 of a miss has a zero normal, so cos = 0 there).
    plane = built.plane.take(prim, axis=0)
    normal = plane[:, :3]
    cos = np.einsum("ij,ij->i", normal, dirs)
    geomid = built.tri_geom.take(prim)
    hit = prim >= 0
    dist = np.full(n, -1.0)
    # plane . (-origin, -1) = offset - normal . origin
    if many:
        num = plane[:, 3] + np.einsum("ij,ij->i", normal, origin)
        np.negative(num, out=num)
    else:
        oh = c.homogeneous
        np.negative(origin, out=oh[:3])
        num = plane @ oh
    # A ray (nearly) parallel to the face it hit cannot be placed by the plane.
    np.divide(num, cos, out=dist, where=np.abs(cos) > _GRAZING)
    redo = hit ^ (dist >= 0.0)  # hits that the plane put behind the origin, or grazing
    if c.has_planes:  # a plane is one-sided: a ray from behind goes through it
        redo |= built.plane_tri[prim] & (cos > 0.0)
    if redo.any():  # settle these with MuJoCo itself
        for i in np.flatnonzero(redo):
            o = origin[i] if many else origin
            g, d, nv = _mj_ray(model, data, o, dirs[i], geomgroup, flg_static, bodyexclude)
            nv = nv if g >= 0 else np.zeros(3)
            geomid[i], dist[i], normal[i], cos[i] = g, d, nv, float(np.dot(nv, dirs[i]))
    if cutoff < np.inf:
        far = dist > cutoff
        if far.any():
            geomid[far], dist[far], normal[far], cos[far] = -1, -1.0, 0.0, 0.0
    return Hits(geomid, dist, normal, cos)
