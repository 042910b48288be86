"""The shapes of the catalog's objects in their own frame: the visual surface and the
convex collision pieces of cups, cans, bottles, closed and open boxes (see
:mod:`hero_sim.world.meshes`). Building them needs trimesh."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hero_sim.errors import SimulationError
from hero_sim.units import INCH
from hero_sim.world.catalog import ObjectSpec

#: Segments around revolved shapes; 48 keeps a 4 in rim within 0.2 mm of a true circle.
SECTIONS = 48
#: Boxes in a cup's wall ring (MuJoCo's mug uses a ring of boxes too).
RING_BOXES = 16
#: Metres between the floor and the bottom of an upright cup's wall boards.
BOARD_LIFT = 0.0005
#: Metres by which the hub vertex of a revolved cap sits off the axis (see _revolve).
AXIS_HUB_OFFSET = (2.3e-4, 1.7e-4)
#: Inches by which a hull piece next to a body cylinder stays inside the body's radius.
HULL_INSET = 0.02


@dataclass(frozen=True)
class CollisionPiece:
    """One convex collision piece in the object's own frame (metres).

    ``kind`` is ``"box"`` (``size`` = half extents), ``"cylinder"`` (``size`` = radius,
    half length; axis = local z) or ``"mesh"`` (``vertices``, collided as their hull).
    """

    kind: str
    size: tuple[float, ...] = ()
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    vertices: tuple[tuple[float, float, float], ...] = ()


def stable_float(x: float) -> float:
    """Ten significant digits, and never -0.0, so the text is stable across platforms."""
    return float(f"{x:.10g}") + 0.0


def revolve(profile_in: list[tuple[float, float]], sections: int = SECTIONS):
    """A closed surface of revolution about z from an (r, z) profile in inches."""
    import trimesh

    prof = np.asarray(profile_in, dtype=float) * INCH
    mesh = trimesh.creation.revolve(prof, sections=sections)
    verts = np.array(mesh.vertices, float)
    # The caps are fans around a vertex on the axis, and a ray exactly through a shared
    # vertex misses every triangle of the fan (MuJoCo's barycentric test rounds both ways).
    # Rays down an object's centre line are common, so move the hub off the axis a little.
    on_axis = np.hypot(verts[:, 0], verts[:, 1]) < 1e-9
    verts[on_axis, :2] += AXIS_HUB_OFFSET
    return verts, np.asarray(mesh.faces, np.int64)


def axisymmetric(shape: str) -> bool:
    return shape in ("cup", "can", "bottle")


def hull_ring(profile_in, sections: int) -> tuple[tuple[float, float, float], ...]:
    """Points of (r, z) profile rings (inches) around z, for a convex hull piece."""
    pts = []
    for r, z in profile_in:
        for k in range(sections):
            phi = 2 * math.pi * k / sections
            pts.append((r * INCH * math.cos(phi), r * INCH * math.sin(phi), z * INCH))
    return tuple(tuple(round(v, 7) for v in p) for p in pts)


def cylinder_piece(radius_in: float, z0_in: float, z1_in: float) -> CollisionPiece:
    half = (z1_in - z0_in) / 2 * INCH
    return CollisionPiece(
        "cylinder", (radius_in * INCH, half), (0.0, 0.0, (z0_in + z1_in) / 2 * INCH)
    )


def cup_profile(spec: ObjectSpec) -> list[tuple[float, float]]:
    """The (r, z) profile in inches of a cup's wall solid, outside then inside."""
    bottom_d, top_d, h, b = spec.dims("bottom_diameter", "top_diameter", "height", "bottom")
    r1, r2 = bottom_d / 2, top_d / 2
    t = spec.wall
    slant = math.atan2(r2 - r1, h)
    t_h = t / math.cos(slant)  # horizontal thickness of a wall t thick normal to itself
    inner_at = lambda z: r1 + (r2 - r1) * z / h - t_h  # noqa: E731
    return [(0.0, 0.0), (r1, 0.0), (r2, h), (r2 - t_h, h), (inner_at(b), b), (0.0, b)]


def cup(spec: ObjectSpec):
    from trimesh import transformations as tf

    verts, faces = revolve(cup_profile(spec))
    bottom_d, top_d, height, bottom = spec.dims(
        "bottom_diameter", "top_diameter", "height", "bottom"
    )
    r1, r2, h = (v * INCH for v in (bottom_d / 2, top_d / 2, height))
    t, b = spec.wall * INCH, bottom * INCH
    alpha = math.atan2(r2 - r1, h)
    # Ring of boxes along the wall, each a board t thick tilted by the taper angle. The
    # inner top edge is on the rim plane z = h; the outer bottom edge stops BOARD_LIFT
    # above the floor, so an upright cup stands on its base disc (a few contacts, not 32
    # board corners) while an upside-down one stands on its rim.
    n_hat_z = -math.sin(alpha)
    z_bot = -n_hat_z * t / 2 + BOARD_LIFT
    z_top = h + n_hat_z * t / 2
    length = (z_top - z_bot) / math.cos(alpha)
    r_mid = lambda z: r1 + (r2 - r1) * z / h - t / (2 * math.cos(alpha))  # noqa: E731
    half_width = r_mid(z_top) * math.tan(math.pi / RING_BOXES)  # boxes meet at the rim
    zc = (z_bot + z_top) / 2
    rc = r_mid(zc)
    pieces = []
    for k in range(RING_BOXES):
        phi = 2 * math.pi * k / RING_BOXES
        # local x: radial (wall normal before tilt), y: tangential, z: along the wall
        q = tf.quaternion_multiply(
            tf.quaternion_about_axis(phi, (0, 0, 1)), tf.quaternion_about_axis(alpha, (0, 1, 0))
        )  # w, x, y, z
        pos = (round(rc * math.cos(phi), 9), round(rc * math.sin(phi), 9), round(zc, 9))
        pieces.append(
            CollisionPiece(
                "box",
                (t / 2, half_width, length / 2),
                pos,
                tuple(round(v, 12) for v in q),
            )
        )
    # Base: a disc just inside the ring's bottom, so lying cups rest on a ring board.
    r_base = r1 - t / math.cos(alpha)
    pieces.append(CollisionPiece("cylinder", (r_base, b / 2), (0.0, 0.0, b / 2)))
    # A lying cup rests on a facet of the hull of its pieces. The boards are wider than
    # the wall's chord near the base, so that facet is not quite one board's face: take
    # the hull facet nearest the outward normal of the board on the own -y side.
    phi = -math.pi / 2
    board = np.array(
        [math.cos(alpha) * math.cos(phi), math.cos(alpha) * math.sin(phi), -math.sin(alpha)]
    )
    normal = nearest_hull_normal(pieces, board)
    return (
        verts,
        faces,
        pieces,
        {"taper_deg": math.degrees(alpha), "lying_down_normal": [stable_float(v) for v in normal]},
    )


def box_corners(piece: CollisionPiece) -> np.ndarray:
    """The 8 corners of a box piece in the own frame."""
    from trimesh import transformations as tf

    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    rot = tf.quaternion_matrix(piece.quat)[:3, :3]
    return (signs * np.asarray(piece.size)) @ rot.T + np.asarray(piece.pos)


def nearest_hull_normal(pieces, direction: np.ndarray) -> np.ndarray:
    """Outward normal of the hull facet of the box pieces nearest ``direction``."""
    import trimesh

    pts = np.vstack([box_corners(p) for p in pieces if p.kind == "box"])
    hull = trimesh.convex.convex_hull(pts)
    normals = np.asarray(hull.face_normals)
    return normals[int(np.argmax(normals @ direction))]


def soda_can(spec: ObjectSpec):
    diameter, h = spec.dims("diameter", "height")
    r = diameter / 2
    lid, neck = 1.065, 0.45  # 202 end (2 2/16 in), neck taper length
    profile = [
        (0.0, 0.40),
        (1.0, 0.0),
        (r, 0.30),
        (r, h - neck),
        (lid, h - 0.05),
        (lid, h),
        (lid - 0.06, h - 0.12),
        (0.0, h - 0.12),
    ]
    verts, faces = revolve(profile)
    # The neck's hull stays a hair inside the body's radius, so a lying can rests on its
    # smooth body cylinder alone; touching both, it rocks between cylinder and facets.
    pieces = [
        cylinder_piece(r, 0.0, h - neck),
        CollisionPiece("mesh", vertices=hull_ring([(r - HULL_INSET, h - neck), (lid, h)], 24)),
    ]
    return verts, faces, pieces, {}


def plain_can(spec: ObjectSpec):
    diameter, h = spec.dims("diameter", "height")
    r = diameter / 2
    verts, faces = revolve([(0.0, 0.0), (r, 0.0), (r, h), (0.0, h)])
    return verts, faces, [cylinder_piece(r, 0.0, h)], {}


def bottle_profile(spec: ObjectSpec) -> tuple[list[tuple[float, float]], float, float, float]:
    """(profile, shoulder start z, neck start z, cap radius) of a soda bottle, inches."""
    diameter, h = spec.dims("diameter", "height")
    r = diameter / 2
    body_top = 0.61 * h
    neck_z = 0.84 * h
    neck_r = 0.21 * diameter
    cap_r = 0.23 * diameter
    profile = [(0.0, 0.15), (r - 0.2, 0.0), (r, 0.25), (r, body_top)]
    for k in range(1, 8):  # quarter-ellipse shoulder: convex, like a PET soda shoulder
        th = k * math.pi / 2 / 8
        profile.append(
            (neck_r + (r - neck_r) * math.cos(th), body_top + (neck_z - body_top) * math.sin(th))
        )
    cap_z = neck_z + 0.06 * h
    profile += [(neck_r, neck_z), (neck_r, cap_z), (cap_r, cap_z), (cap_r, h), (0.0, h)]
    return profile, body_top, neck_z, cap_r


def bottle(spec: ObjectSpec):
    profile, body_top, neck_z, cap_r = bottle_profile(spec)
    diameter, height = spec.dims("diameter", "height")
    verts, faces = revolve(profile)
    shoulder = [
        (min(r_, diameter / 2 - HULL_INSET), z) for r_, z in profile if body_top <= z <= neck_z
    ]  # inset: see soda_can
    pieces = [
        cylinder_piece(diameter / 2, 0.0, body_top),
        CollisionPiece("mesh", vertices=hull_ring(shoulder, 24)),
        cylinder_piece(cap_r, neck_z, height),
    ]
    return verts, faces, pieces, {}


def box_mesh(lo, hi):
    """Vertices and outward-wound faces of an axis-aligned box."""
    import trimesh

    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    return np.asarray(m.vertices) + (lo + hi) / 2, np.asarray(m.faces, np.int64)


def box_extents(spec: ObjectSpec):
    size = spec.size
    if size is None:
        raise SimulationError(f"object {spec.slug!r} ({spec.shape}) has no size")
    x, y, z = (v * INCH for v in size)
    return np.array([-x / 2, -y / 2, 0.0]), np.array([x / 2, y / 2, z])


def closed_box(spec: ObjectSpec):
    lo, hi = box_extents(spec)
    verts, faces = box_mesh(lo, hi)
    half = tuple((hi - lo) / 2)
    return verts, faces, [CollisionPiece("box", half, tuple((hi + lo) / 2))], {}


def open_box(spec: ObjectSpec):
    """Five boards of thickness ``wall``; the +x face is the opening."""
    lo, hi = box_extents(spec)
    t = spec.wall * INCH
    ilo = lo + np.array([t, t, t])  # the cavity: inset by t except at the opening
    ihi = hi - np.array([0.0, t, t])
    ihi[0] = hi[0]
    verts, faces = open_box_surface(lo, hi, ilo, ihi)
    boards = [  # (lo, hi) of each board
        ((lo[0], lo[1], lo[2]), (lo[0] + t, hi[1], hi[2])),  # back (closed face)
        ((lo[0] + t, lo[1], lo[2]), (hi[0], lo[1] + t, hi[2])),  # -y side
        ((lo[0] + t, hi[1] - t, lo[2]), (hi[0], hi[1], hi[2])),  # +y side
        ((lo[0] + t, lo[1] + t, lo[2]), (hi[0], hi[1] - t, lo[2] + t)),  # -z end
        ((lo[0] + t, lo[1] + t, hi[2] - t), (hi[0], hi[1] - t, hi[2])),  # +z end
    ]
    pieces = [
        CollisionPiece(
            "box", tuple((np.array(b) - np.array(a)) / 2), tuple((np.array(b) + np.array(a)) / 2)
        )
        for a, b in boards
    ]
    return verts, faces, pieces, {}


def open_box_surface(lo, hi, ilo, ihi):
    """A watertight wall solid: a box with a cavity that opens through its +x face."""
    o = np.array(
        [
            [lo[0], lo[1], lo[2]],
            [lo[0], hi[1], lo[2]],
            [lo[0], hi[1], hi[2]],
            [lo[0], lo[1], hi[2]],
            [hi[0], lo[1], lo[2]],
            [hi[0], hi[1], lo[2]],
            [hi[0], hi[1], hi[2]],
            [hi[0], lo[1], hi[2]],
        ]
    )
    i = np.array(
        [
            [ilo[0], ilo[1], ilo[2]],
            [ilo[0], ihi[1], ilo[2]],
            [ilo[0], ihi[1], ihi[2]],
            [ilo[0], ilo[1], ihi[2]],
            [ihi[0], ilo[1], ilo[2]],
            [ihi[0], ihi[1], ilo[2]],
            [ihi[0], ihi[1], ihi[2]],
            [ihi[0], ilo[1], ihi[2]],
        ]
    )
    verts = np.vstack([o, i])
    quads = [  # outside, counter-clockwise seen from outside
        (0, 3, 2, 1),  # -x back
        (0, 4, 7, 3),  # -y
        (1, 2, 6, 5),  # +y
        (0, 1, 5, 4),  # -z
        (3, 7, 6, 2),  # +z
        # inside of the cavity, facing into it (reversed)
        (8, 9, 10, 11),  # back
        (8, 11, 15, 12),  # -y wall
        (9, 13, 14, 10),  # +y wall
        (8, 12, 13, 9),  # -z wall
        (11, 10, 14, 15),  # +z wall
        # the rim on the +x face: outer rectangle minus the cavity opening
        (4, 5, 13, 12),
        (5, 6, 14, 13),
        (6, 7, 15, 14),
        (7, 4, 12, 15),
    ]
    faces = []
    for a, b, c, d in quads:
        faces += [(a, b, c), (a, c, d)]
    return verts, np.array(faces, np.int64)


BUILDERS = {"cup": cup, "bottle": bottle, "box": closed_box, "open-box": open_box}
