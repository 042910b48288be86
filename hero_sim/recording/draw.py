"""What one event of a run looks like in the viewer: the overhead image with its
detection, the decision tree, a mesh, and the event log's lines. Each function logs on a
``rerun.RecordingStream`` whose timelines the caller has set."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from hero_sim import events as ev
from hero_sim.recording.layout import (
    ECHO_COLOR,
    HIT_COLOR,
    OBJECT_COLOR,
    ROBOT_COLOR,
    SCENE_COLOR,
    body_entity,
    escape,
    vertex_normals,
)
from hero_sim.units import m_to_in, rad_to_deg


def vision(rec: Any, e: ev.VisionImage) -> None:
    """The overhead image (``vision/image``), the detected centre and its 0-deg axis."""
    import rerun as rr

    image = np.asarray(e.image)
    if image.dtype != np.uint8:
        # A float height map: scale to 0..255 so any viewer shows it as grey levels.
        finite = np.nan_to_num(image.astype(np.float64), nan=0.0)
        top = float(finite.max()) if finite.size else 0.0
        lo = float(min(finite.min(), 0.0)) if finite.size else 0.0
        image = ((finite - lo) / (top - lo if top > lo else 1.0) * 255).astype(np.uint8)
    h, w = image.shape[:2]
    x0, x1, y0, y1 = e.extent
    sx, sy = w / (x1 - x0), h / (y1 - y0)  # pixels per metre; row 0 is the +y edge
    cx, cy = (e.center[0] - x0) * sx, (y1 - e.center[1]) * sy
    a = math.radians(e.axis_deg)
    length = 0.25 * min(w, h)
    rec.log("vision/image", rr.Image(image))
    rec.log(
        "vision/center",
        rr.Points2D(
            [[cx, cy]],
            radii=[max(1.0, 0.01 * w)],
            colors=[ECHO_COLOR],
            # one label (two at one point overlap);
            # "+ 0.0" prints -0.0 as 0.0
            labels=[
                f"centre ({round(e.center[0], 3) + 0.0:.3f}, "
                f"{round(e.center[1], 3) + 0.0:.3f}) m, "
                f"0 deg axis at {e.axis_deg:.1f} deg"
            ],
        ),
    )
    rec.log(
        "vision/axis",
        rr.Arrows2D(
            origins=[[cx, cy]],
            vectors=[[length * math.cos(a), -length * math.sin(a)]],
            colors=[HIT_COLOR],
        ),
    )


def tree(rec: Any, e: ev.TreeSnapshot) -> None:
    """The tree in use: as text (``tree/text``) and as a graph (``tree/graph``)."""
    import rerun as rr

    rec.log(
        "tree/text",
        rr.TextDocument(
            f"## Decision tree for object {e.object_index}\n\n```\n{e.text}\n```",
            media_type=rr.MediaType.MARKDOWN,
        ),
    )
    if e.nodes:
        into = {str(edge["target"]): str(edge.get("label", "")) for edge in e.edges}
        ids = [str(n["id"]) for n in e.nodes]
        labels = [
            (f"{into[i]}\n" if into.get(i) else "") + str(n.get("label", i))
            for i, n in zip(ids, e.nodes)
        ]
        colors = [OBJECT_COLOR if n.get("kind") == "leaf" else ROBOT_COLOR for n in e.nodes]
        rec.log(
            "tree/graph",
            rr.GraphNodes(ids, labels=labels, colors=colors, show_labels=True),
            rr.GraphEdges(
                [(str(x["source"]), str(x["target"])) for x in e.edges], graph_type="directed"
            ),
        )
    else:
        # No tree for this object (e.g. an empty library): clear last object's graph.
        rec.log("tree/graph", rr.Clear(recursive=False))


def mesh_entity(name: str, bodies: list[str]) -> tuple[str, tuple[int, int, int, int]]:
    """Where a mesh named ``body/part`` goes, and its colour: under its body when the first
    part names a robot body or the object, else under ``world/scene``."""
    body, _, part = str(name).partition("/")
    if body in bodies or body == "object":
        entity = f"{body_entity(body)}/{escape(part) if part else 'mesh'}"
        return entity, OBJECT_COLOR if body == "object" else ROBOT_COLOR
    return f"world/scene/{'/'.join(escape(p) for p in str(name).split('/'))}", SCENE_COLOR


def mesh(rec: Any, entity: str, color: Any, verts: Any, faces: Any, static: bool) -> None:
    """One triangle mesh, with vertex normals so the viewer shades it."""
    import rerun as rr

    verts = np.asarray(verts, dtype=np.float32)
    faces = np.asarray(faces, dtype=np.uint32)
    rec.log(
        entity,
        rr.Mesh3D(
            vertex_positions=verts,
            triangle_indices=faces,
            vertex_normals=vertex_normals(verts, faces),
            albedo_factor=color,
        ),
        static=static,
    )


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.3g}"
    return str(value)


def moved_text(e: ev.Moved) -> str:
    (x0, y0, t0), (x1, y1, t1) = e.from_pose, e.to_pose
    what = f" {e.label}" if e.label else ""
    return (
        f"move{what}: ({m_to_in(x0):.1f}, {m_to_in(y0):.1f}) in "
        f"{rad_to_deg(t0):.0f} deg -> ({m_to_in(x1):.1f}, {m_to_in(y1):.1f})"
        f" in {rad_to_deg(t1):.0f} deg, {e.seconds:.1f} s"
    )


def measured_text(e: ev.Measured) -> str:
    extra = ""
    if e.revealed:
        extra = (
            " (also revealed: " + ", ".join(f"{k}={_fmt(v)}" for k, v in e.revealed.items()) + ")"
        )
    return f"measure {e.feature} = {_fmt(e.value)}, cost {e.cost:.1f} s{extra}"


def predicted_text(e: ev.Predicted) -> tuple[str, str]:
    """The level and the line of a prediction."""
    if e.label is None:
        return "WARN", f"prediction {e.attempt_number}: none (no grasp predicted)"
    return "INFO", f"prediction {e.attempt_number}: {e.label}"


def grasp_text(e: ev.GraspAttempted) -> tuple[str, str]:
    """The level and the line of a grasp attempt."""
    outcome = "success" if e.success else "failure"
    line = f"grasp {e.label}: {outcome} ({e.cause}), cost {e.cost:.1f} s"
    if e.centre_error_mm is not None:
        line += f", hand centred {e.centre_error_mm:.1f} mm off the object's centre"
    return "INFO" if e.success else "WARN", line


def object_finished_text(e: ev.ObjectFinished) -> tuple[str, str]:
    """The level and the line of a finished object."""
    line = (
        f"object {e.index} ({e.slug}) done: first prediction "
        f"{'right' if e.correct else 'wrong'}, cost {e.cost:.1f} s, "
        f"{e.cumulative_errors} errors so far, library {e.library_size}"
    )
    return "INFO" if e.correct else "WARN", line


def run_finished_text(e: ev.RunFinished) -> str:
    return f"run {e.run_index} finished ({e.learner}): converged={e.converged}; " + json.dumps(
        dict(e.summary), default=str
    )
