"""The Rerun observer of a robot run: it writes the runner's events to an ``.rrd`` file
that ``rerun runs/quickstart-0.rrd`` replays (what goes where: :mod:`hero_sim.recording`).
Physics and learning code never call Rerun; only this package does.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from hero_sim import events as ev
from hero_sim.errors import CSHeroError
from hero_sim.recording import draw
from hero_sim.recording.columns import ColumnBuffers
from hero_sim.recording.layout import (
    APPLICATION_ID,
    DEFAULT_MISS_LENGTH,
    PLOT_SERIES,
    default_blueprint,
    partial_path,
)

# Finished objects reach the disk at most this often (s of wall time): what a killed run
# can lose beyond its current object.
DISK_FLUSH_SECONDS = 1.0

_NO_RRD = "pick another path with --rrd PATH or turn recording off with --no-rrd"


class RerunRecorder:
    """An observer that writes a run's events to an ``.rrd`` recording.

    Call it with every event (it is an :class:`~hero_sim.events.Observer`) and
    :meth:`close` it at the end (``RunFinished`` closes it too; so does leaving a ``with``
    block). Nothing is shown; open the file with ``rerun PATH``.

    The file is written as ``PATH.partial`` and renamed to ``PATH`` when closed (after an
    fsync): ``PATH`` is never a half-written file, and a run killed part-way leaves
    ``PATH.partial``, readable up to the last object it finished.

    Args:
        path: the ``.rrd`` file to write; its folder is created.
        scenario: the scenario key (names the recording).
        seed: the scenario seed (names the recording).
        application_id: Rerun's application id.
        run_index: which run of a sweep this is (part of the recording id).
        miss_length: how long (m) a ray without a hit is drawn.
        disk_flush_seconds: the least wall time between two pushes of finished objects
            to the file (0: after every object).

    Raises:
        CSHeroError: the file cannot be written.
    """

    def __init__(
        self,
        path: str | Path,
        scenario: str,
        seed: int,
        application_id: str = APPLICATION_ID,
        *,
        run_index: int = 0,
        miss_length: float = DEFAULT_MISS_LENGTH,
        disk_flush_seconds: float = DISK_FLUSH_SECONDS,
    ):
        import rerun as rr

        self.path = Path(path)
        self.scenario, self.seed = scenario, seed
        self.miss_length = float(miss_length)
        self.disk_flush_seconds = float(disk_flush_seconds)
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise CSHeroError(
                f"cannot create the folder for recording {self.path}: {exc}; {_NO_RRD}"
            ) from exc
        # A stable id: recording the same run twice gives the same id, so the viewer
        # treats the two files as the same recording rather than piling them up.
        self._rec = rr.RecordingStream(
            application_id, recording_id=f"{scenario}-{seed}-run{run_index}"
        )
        self.partial_path = partial_path(self.path)
        if self.path.is_dir():
            raise CSHeroError(f"cannot write recording {self.path}: it is a directory; {_NO_RRD}")
        try:
            self._rec.save(self.partial_path, default_blueprint=default_blueprint())
        except Exception as exc:  # rerun raises plain exceptions for an unwritable file
            raise CSHeroError(f"cannot write recording {self.path}: {exc}; {_NO_RRD}") from exc
        self._rec.send_recording_name(f"{scenario} seed {seed} run {run_index}")
        self._rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        for key, title in PLOT_SERIES.items():
            self._rec.log(f"plots/{key}", rr.SeriesLines(names=title), static=True)
        self._closed = False
        self._last_disk_flush = time.monotonic()
        self._obj = 0
        self._time = 0.0
        self._rows = ColumnBuffers(self._rec, self.miss_length)

    @property
    def object_index(self) -> int:
        """The index (in its run) of the object being recorded."""
        return self._obj

    # ------------------------------------------------------------------ observer API
    def __call__(self, event: ev.Event) -> None:
        if self._closed:
            return
        handler = self._HANDLERS.get(type(event))
        if handler is not None:
            handler(self, event)

    def __enter__(self) -> RerunRecorder:
        return self

    def __exit__(self, *exc_info: object) -> None:
        self.close()

    def flush(self) -> None:
        """Send every buffered row and push the data to the file."""
        self._rows.send()
        self._rec.flush()

    def close(self) -> None:
        """Flush and finish the file (idempotent)."""
        if self._closed:
            return
        self.flush()
        self._rec.disconnect()
        self._closed = True
        try:
            with open(self.partial_path, "rb") as f:
                os.fsync(f.fileno())
            os.replace(self.partial_path, self.path)
        except OSError as exc:
            raise CSHeroError(
                f"cannot finish recording {self.path}: {exc.strerror or exc}; the data is "
                f"in {self.partial_path}"
            ) from None

    # ------------------------------------------------------------------ timelines
    def _stamp(self, sim_time: float | None = None) -> None:
        if sim_time is not None:
            self._time = float(sim_time)
        self._rec.set_time("sim_time", duration=self._time)
        self._rec.set_time("object", sequence=self._obj)

    def _text(self, sim_time: float, level: str, text: str) -> None:
        self._time = float(sim_time)
        self._rows.add_text(sim_time, self._obj, level, text)

    def _mesh(self, name: str, verts: Any, faces: Any, static: bool) -> None:
        entity, color = draw.mesh_entity(name, self._rows.bodies)
        if not static:
            self._stamp()
        draw.mesh(self._rec, entity, color, verts, faces, static)

    # ------------------------------------------------------------------ handlers
    def _on_run_started(self, e: ev.RunStarted) -> None:
        self._rows.bodies = list(e.body_names)
        for name, (verts, faces) in e.meshes.items():
            self._mesh(name, verts, faces, static=True)
        self._stamp(0.0)
        self._text(
            self._time,
            "INFO",
            f"run {e.run_index} of {e.scenario}: learner {e.learner}, seed {e.seed}, "
            f"{len(e.objects)} objects: {', '.join(e.objects)}",
        )

    def _on_object_started(self, e: ev.ObjectStarted) -> None:
        self._obj = int(e.index)
        self._time = float(e.sim_time)
        self._stamp()
        # Each object of a run has its own mesh; log it on the timelines (not static,
        # which would shadow every later object's mesh).
        for name, (verts, faces) in getattr(e, "meshes", {}).items():
            self._mesh(name, verts, faces, static=False)
        self._text(
            self._time, "INFO", f"object {e.index}: {e.slug} (cost so far {e.cost_so_far:.1f} s)"
        )

    def _on_body_frame(self, e: ev.BodyFrame) -> None:
        self._time = float(e.sim_time)
        self._rows.add_frame(self._obj, e)

    def _on_vision(self, e: ev.VisionImage) -> None:
        self._stamp(e.sim_time)
        draw.vision(self._rec, e)

    def _on_moved(self, e: ev.Moved) -> None:
        self._text(e.sim_time, "INFO", draw.moved_text(e))

    def _on_ping(self, e: ev.PingRecord) -> None:
        self._time = float(e.sim_time)
        self._rows.add_ping(self._obj, e)

    def _on_measured(self, e: ev.Measured) -> None:
        self._text(e.sim_time, "INFO", draw.measured_text(e))

    def _on_tree(self, e: ev.TreeSnapshot) -> None:
        self._obj = int(e.object_index)
        self._stamp()
        draw.tree(self._rec, e)

    def _on_predicted(self, e: ev.Predicted) -> None:
        self._text(e.sim_time, *draw.predicted_text(e))

    def _on_grasp(self, e: ev.GraspAttempted) -> None:
        self._text(e.sim_time, *draw.grasp_text(e))

    def _on_object_finished(self, e: ev.ObjectFinished) -> None:
        import rerun as rr

        self._obj = int(e.index)
        self._text(e.sim_time, *draw.object_finished_text(e))
        self._stamp(e.sim_time)
        for key, value in (
            ("cumulative_errors", e.cumulative_errors),
            ("cost_per_object", e.cost),
            ("library_size", e.library_size),
        ):
            self._rec.log(f"plots/{key}", rr.Scalars([float(value)]))
        # Send the buffered rows and push them to disk so a run killed later still leaves
        # its finished objects readable -- but at most once a second: each send has a
        # fixed cost per entity and a blocking flush costs ~20 ms, as much as a quick
        # object's whole run. Rows carry their own timelines, so sending late is exact.
        now = time.monotonic()
        if now - self._last_disk_flush >= self.disk_flush_seconds:
            self.flush()
            self._last_disk_flush = now

    def _on_run_finished(self, e: ev.RunFinished) -> None:
        self._text(self._time, "INFO", draw.run_finished_text(e))
        self.close()

    _HANDLERS: dict[type, Callable[[RerunRecorder, Any], None]] = {
        ev.RunStarted: _on_run_started,
        ev.ObjectStarted: _on_object_started,
        ev.BodyFrame: _on_body_frame,
        ev.VisionImage: _on_vision,
        ev.Moved: _on_moved,
        ev.PingRecord: _on_ping,
        ev.Measured: _on_measured,
        ev.TreeSnapshot: _on_tree,
        ev.Predicted: _on_predicted,
        ev.GraspAttempted: _on_grasp,
        ev.ObjectFinished: _on_object_finished,
        ev.RunFinished: _on_run_finished,
    }
