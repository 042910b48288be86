"""The Rerun recorder: what it writes can be read back and agrees with the events fed in."""

from __future__ import annotations

import math

import numpy as np
import pytest
from rerun.chunk import RrdReader

from hero_sim import events as ev
from hero_sim.errors import CSHeroError
from hero_sim.recording.layout import HIT_COLOR, PLOT_SERIES, body_entity
from hero_sim.recording.reader import read_recording
from hero_sim.recording.writer import RerunRecorder
from tests.synthetic_events import ROBOT_BODIES, SyntheticRunSize, synthetic_events

SIZE = SyntheticRunSize(
    objects=3, procedures=2, pings=6, rays=8, frames_per_move=3, frames_per_grasp=5, image_size=24
)

# Hand-made pings whose echo geometry is known, inserted into the first object: a hit on
# +x at 0.3 m; a ping with no echo; a ping with an echo but no ray hit (drawn on the beam's
# mean axis); a ping with a different ray count (the buffers are ragged).
X, Y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
HANDMADE = [
    ev.PingRecord(
        sim_time=0.5,
        procedure="hand-hit",
        origin=np.zeros(3),
        directions=np.stack([X, Y]),
        distances=np.array([0.3, -1.0]),
        echo_range=0.3,
    ),
    ev.PingRecord(
        sim_time=0.6,
        procedure="hand-miss",
        origin=np.ones(3),
        directions=np.stack([X, Y, X]),
        distances=np.array([-1.0, -1.0, -1.0]),
        echo_range=None,
    ),
    ev.PingRecord(
        sim_time=0.7,
        procedure="hand-echo-no-hit",
        origin=np.zeros(3),
        directions=np.stack([Y, Y]),
        distances=np.array([-1.0, -1.0]),
        echo_range=0.2,
    ),
]
# A known vision detection: 60 x 60 pixels over [-0.3, 0.3]^2, row 0 at +y.
VISION = ev.VisionImage(
    sim_time=0.4,
    image=np.zeros((60, 60), dtype=np.uint8),
    extent=(-0.3, 0.3, -0.3, 0.3),
    center=(0.1, 0.2),
    axis_deg=90.0,
)
# A rotated body: 90 deg about z, MuJoCo order (w, x, y, z).
QUAT_WXYZ = np.array([math.cos(math.pi / 4), 0.0, 0.0, math.sin(math.pi / 4)])


def _events() -> list:
    stream = list(synthetic_events(SIZE, seed=3))
    first_object = next(i for i, e in enumerate(stream) if isinstance(e, ev.ObjectStarted))
    nbody = len(stream[0].body_names)
    frame = ev.BodyFrame(
        sim_time=0.45, xpos=np.zeros((nbody, 3)), xquat=np.tile(QUAT_WXYZ, (nbody, 1))
    )
    return stream[: first_object + 1] + [VISION, frame, *HANDMADE] + stream[first_object + 1 :]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    events = _events()
    path = tmp_path_factory.mktemp("rrd") / "runs" / "synthetic-3.rrd"
    recorder = RerunRecorder(path, "synthetic", 3)
    for e in events:
        recorder(e)
    recorder.close()
    return events, path, read_recording(path)


def _of(events, kind):
    return [e for e in events if isinstance(e, kind)]


def _column(path, entity, column):
    """Every row of one component column of an entity, in the order written."""
    rows = []
    for chunk in RrdReader(str(path)).stream():
        if chunk.entity_path.lstrip("/") == entity and not chunk.is_static:
            batch = chunk.to_record_batch()
            if column in batch.schema.names:
                rows.extend(batch.column(column).to_pylist())
    return rows


def test_entity_paths_name_what_they_hold(recorded):
    _, _, summary = recorded
    paths = set(summary["entity_paths"])
    expected = (
        {body_entity(b) for b in ROBOT_BODIES}
        | {
            "world/object",
            "world/object/mesh",
            "world/scene/waste_box",
            "world/sonar/rays",
            "world/sonar/echo",
            "vision/image",
            "vision/center",
            "vision/axis",
            "tree/graph",
            "tree/text",
            "log",
        }
        | {f"plots/{k}" for k in PLOT_SERIES}
    )
    assert expected <= paths, sorted(expected - paths)
    assert {f"world/robot/{b}/mesh" for b in ROBOT_BODIES} <= set(summary["meshes"])
    assert summary["has_blueprint"] and summary["complete"]
    assert summary["application_id"] == "cshero"


def test_object_timeline_has_every_object(recorded):
    events, _, summary = recorded
    assert summary["objects"] == [e.index for e in _of(events, ev.ObjectStarted)]
    assert len(summary["objects"]) == SIZE.objects


def test_ping_records_agree_with_the_events(recorded):
    events, _, summary = recorded
    fed = sorted(_of(events, ev.PingRecord), key=lambda p: p.sim_time)
    got = summary["pings"]
    assert len(got) == len(fed)
    for p, g in zip(fed, got):
        assert g["procedure"] == p.procedure
        assert g["sim_time"] == pytest.approx(p.sim_time, abs=1e-9)
        assert g["n_rays"] == g["strips"] == len(p.distances)
        assert g["hit_strips"] == int(np.sum(p.distances >= 0))
        if p.echo_range is None:
            assert g["echo_range"] is None and g["echo_position"] is None
        else:
            assert g["echo_range"] == pytest.approx(p.echo_range)


def test_echo_point_lies_on_the_ray_that_returned_it(recorded):
    _, _, summary = recorded
    by_name = {p["procedure"]: p for p in summary["pings"] if p["procedure"].startswith("hand")}
    assert by_name["hand-hit"]["echo_position"] == pytest.approx([0.3, 0.0, 0.0], abs=1e-6)
    assert by_name["hand-echo-no-hit"]["echo_position"] == pytest.approx([0, 0.2, 0], abs=1e-6)
    assert by_name["hand-miss"]["hit_strips"] == 0


def test_every_grasp_attempt_and_measurement_is_logged(recorded):
    events, _, summary = recorded
    lines = summary["log"]
    for g in _of(events, ev.GraspAttempted):
        match = [
            row
            for row in lines
            if row["text"].startswith(f"grasp {g.label}:")
            and g.cause in row["text"]
            and row["sim_time"] == pytest.approx(g.sim_time)
        ]
        assert len(match) == 1, g
        assert match[0]["level"] == ("INFO" if g.success else "WARN")
        assert ("success" if g.success else "failure") in match[0]["text"]
    for m in _of(events, ev.Measured):
        assert any(
            row["text"].startswith(f"measure {m.feature} = ")
            and row["sim_time"] == pytest.approx(m.sim_time)
            for row in lines
        )
    assert sum(row["text"].startswith("move ") for row in lines) == len(_of(events, ev.Moved))
    assert sum(row["text"].startswith("prediction ") for row in lines) == len(
        _of(events, ev.Predicted)
    )


def test_plots_follow_the_finished_objects(recorded):
    events, _, summary = recorded
    done = _of(events, ev.ObjectFinished)
    assert summary["plots"]["cumulative_errors"] == [e.cumulative_errors for e in done]
    assert summary["plots"]["library_size"] == [e.library_size for e in done]
    assert summary["plots"]["cost_per_object"] == pytest.approx([e.cost for e in done])


def test_body_transforms_on_the_timeline_in_rerun_quaternion_order(recorded):
    events, path, summary = recorded
    frames = len(_of(events, ev.BodyFrame))
    assert summary["transforms"][body_entity("base")] == frames
    assert summary["transforms"]["world/object"] == frames
    quats = _column(path, body_entity("base"), "Transform3D:quaternion")
    # Rerun stores x, y, z, w: the hand-made 90 deg yaw must come out with z = w = 0.707.
    expected = [0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)]
    assert any(np.allclose(q[0], expected, atol=1e-6) for q in quats)


def test_vision_centre_in_pixels_with_row_zero_at_plus_y(recorded):
    _, path, _ = recorded
    centres = _column(path, "vision/center", "Points2D:positions")
    # x = 0.1 m -> column 40 of 60; y = 0.2 m -> row 10 (0.1 m below the +y edge).
    assert centres[0][0] == pytest.approx([40.0, 10.0])
    arrows = _column(path, "vision/axis", "Arrows2D:vectors")
    # 90 deg (world +y) points up the image: negative row direction.
    assert arrows[0][0][0] == pytest.approx(0.0, abs=1e-4) and arrows[0][0][1] < 0


def test_tree_graph_labels_carry_branch_labels(recorded):
    _, path, _ = recorded
    labels = _column(path, "tree/graph", "GraphNodes:labels")
    assert any(label.startswith("yes, move 12.0 s\n") for label in labels[0])
    text = _column(path, "tree/text", "TextDocument:text")
    assert len(text) == SIZE.objects and "Upright?" in text[0][0]


def test_hit_colour_is_the_documented_one(recorded):
    _, path, _ = recorded
    colors = _column(path, "world/sonar/rays", "LineStrips3D:colors")
    packed = (HIT_COLOR[0] << 24) | (HIT_COLOR[1] << 16) | (HIT_COLOR[2] << 8) | HIT_COLOR[3]
    assert any(packed in row for row in colors)


def test_events_after_close_are_ignored_and_close_is_idempotent(tmp_path):
    path = tmp_path / "x.rrd"
    recorder = RerunRecorder(path, "s", 0)
    recorder(ev.ObjectStarted(index=0, slug="a", sim_time=0.0, cost_so_far=0.0))
    recorder.close()
    recorder.close()
    recorder(ev.ObjectStarted(index=5, slug="b", sim_time=1.0, cost_so_far=0.0))
    assert read_recording(path)["objects"] == [0]


def test_unwritable_path_and_unreadable_file_raise_cshero_errors(tmp_path):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    with pytest.raises(CSHeroError, match="--no-rrd"):
        RerunRecorder(blocker / "x.rrd", "s", 0)
    with pytest.raises(CSHeroError, match="no recording"):
        read_recording(tmp_path / "missing.rrd")
    with pytest.raises(CSHeroError, match="not a readable Rerun recording"):
        read_recording(blocker)


KILLED_RUN = """
import os, sys
from hero_sim import events as ev
from hero_sim.recording.writer import RerunRecorder
from tests.synthetic_events import SyntheticRunSize, synthetic_events
recorder = RerunRecorder(sys.argv[1], "synthetic", 0, disk_flush_seconds=0)
for e in synthetic_events(SyntheticRunSize(objects=4, procedures=1, pings=5, rays=4)):
    recorder(e)
    if isinstance(e, ev.PingRecord) and e.sim_time > 0 and recorder.object_index == 2:
        os._exit(9)  # killed in the middle of the third object
"""


@pytest.mark.slow
def test_a_killed_run_leaves_its_finished_objects_readable(tmp_path):
    import subprocess
    import sys
    from pathlib import Path

    path = tmp_path / "killed.rrd"
    repo = Path(__file__).resolve().parents[3]
    proc = subprocess.run(
        [sys.executable, "-c", KILLED_RUN, str(path)], cwd=repo, capture_output=True, text=True
    )
    assert proc.returncode == 9, proc.stderr
    assert not path.exists()  # written atomically: only a finished recording has its name
    summary = read_recording(path.with_name(path.name + ".partial"))
    assert not summary["complete"]
    assert summary["objects"][:2] == [0, 1]
    assert summary["plots"]["library_size"] == [1, 2]
