"""Where a recording puts things: the entity paths, the colours, the viewer's layout, and
the file a recording is written to until it is finished."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

APPLICATION_ID = "cshero"

# Colours (RGBA): what a viewer tells apart at a glance.
HIT_COLOR = (40, 200, 80, 255)
MISS_COLOR = (220, 60, 60, 120)
ECHO_COLOR = (255, 230, 0, 255)
ROBOT_COLOR = (150, 155, 170, 255)
OBJECT_COLOR = (235, 140, 40, 255)
SCENE_COLOR = (200, 200, 200, 255)

# Rays of a ping are drawn as 2-point strips; a miss is drawn this long (m) so the beam's
# cone stays visible without reaching across the room.
DEFAULT_MISS_LENGTH = 0.6

# Buffered high-rate rows are sent early when a buffer reaches this many rows, so a long
# object does not hold an unbounded amount of memory.
FLUSH_ROWS = 4096

# Finished objects reach the disk at most this often (s of wall time): what a killed run
# can lose beyond its current object.
DISK_FLUSH_SECONDS = 1.0

PLOT_SERIES = {
    "cumulative_errors": "cumulative errors",
    "cost_per_object": "cost per object (s)",
    "library_size": "library size (examples)",
}


def body_entity(body: str) -> str:
    """The entity path of a body: ``world/object`` for the object, else ``world/robot/<b>``."""
    return "world/object" if body == "object" else f"world/robot/{escape(body)}"


def escape(part: str) -> str:
    """One part of an entity path, escaped as Rerun wants it."""
    import rerun as rr

    return str(rr.escape_entity_path_part(part))


def default_blueprint() -> Any:
    """The layout: the 3-D world left; vision and the tree middle; log and plots right."""
    import rerun.blueprint as rrb

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="world", name="World (robot, object, sonar)"),
            rrb.Vertical(
                rrb.Spatial2DView(origin="vision", name="Overhead vision"),
                rrb.Tabs(
                    # Longer links and node collisions keep the tree's boxes apart.
                    rrb.GraphView(
                        origin="tree/graph",
                        name="Decision tree",
                        force_link=rrb.archetypes.ForceLink(distance=160.0),
                        force_collision_radius=rrb.archetypes.ForceCollisionRadius(
                            enabled=True, strength=1.0
                        ),
                    ),
                    rrb.TextDocumentView(origin="tree/text", name="Tree (text)"),
                ),
            ),
            rrb.Vertical(
                rrb.TextLogView(origin="log", name="Event log"),
                rrb.Tabs(
                    *(
                        rrb.TimeSeriesView(origin=f"plots/{key}", name=title)
                        for key, title in PLOT_SERIES.items()
                    )
                ),
            ),
            column_shares=[3, 2, 2],
        ),
        rrb.TimePanel(timeline="sim_time"),
        collapse_panels=False,
    )


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals, so the viewer shades the meshes."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    face_n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
    normals = np.zeros_like(v)
    for k in range(3):
        np.add.at(normals, f[:, k], face_n)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.where(length > 0, length, 1.0)


def partial_path(path: str | Path) -> Path:
    """Where a recording is written until it is finished: ``x.rrd`` -> ``x.rrd.partial``."""
    path = Path(path)
    return path.with_name(path.name + ".partial")
