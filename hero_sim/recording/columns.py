"""The high-rate rows of a recording (body frames, pings, log lines), buffered and sent as
columns: one ``send_columns`` call per entity instead of one ``log`` call per event (a
ping of 30 rays costs ~13 us that way against ~330 us logged on its own;
``tools/bench_recording.py``). Every row carries both timelines, so sending late is exact.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hero_sim import events as ev
from hero_sim.recording.layout import ECHO_COLOR, HIT_COLOR, MISS_COLOR, body_entity
from hero_sim.units import m_to_in

# Buffered high-rate rows are sent early when a buffer reaches this many rows, so a long
# object does not hold an unbounded amount of memory.
FLUSH_ROWS = 4096


@dataclass
class Rows:
    """Rows of one kind waiting to be sent as columns; each row has both timelines."""

    sim_time: list[float] = field(default_factory=list)
    obj: list[int] = field(default_factory=list)
    data: list[Any] = field(default_factory=list)

    def add(self, sim_time: float, obj: int, item: Any) -> None:
        self.sim_time.append(float(sim_time))
        self.obj.append(int(obj))
        self.data.append(item)

    def __len__(self) -> int:
        return len(self.data)

    def take(self) -> tuple[list[float], list[int], list[Any]]:
        out = (self.sim_time, self.obj, self.data)
        self.sim_time, self.obj, self.data = [], [], []
        return out


def timelines(times: Sequence[float], objs: Sequence[int]) -> list[Any]:
    """The two index columns of a batch of rows: ``sim_time`` and ``object``."""
    import rerun as rr

    return [
        rr.TimeColumn("sim_time", duration=np.asarray(times, dtype=np.float64)),
        rr.TimeColumn("object", sequence=np.asarray(objs, dtype=np.int64)),
    ]


class ColumnBuffers:
    """The buffered rows of one recording stream, sent as columns.

    Args:
        rec: the ``rerun.RecordingStream`` to send to.
        miss_length: how long (m) a ray without a hit is drawn.
    """

    def __init__(self, rec: Any, miss_length: float):
        self.rec = rec
        self.miss_length = float(miss_length)
        #: The robot's bodies, in the order of each BodyFrame's rows (from RunStarted).
        self.bodies: list[str] = []
        self.frames = Rows()
        self.pings = Rows()
        self.log = Rows()

    def add_frame(self, obj: int, e: ev.BodyFrame) -> None:
        self.frames.add(e.sim_time, obj, (np.asarray(e.xpos), np.asarray(e.xquat)))
        if len(self.frames) >= FLUSH_ROWS:
            self.send_frames()

    def add_ping(self, obj: int, e: ev.PingRecord) -> None:
        self.pings.add(e.sim_time, obj, e)
        if len(self.pings) >= FLUSH_ROWS:
            self.send_pings()

    def add_text(self, sim_time: float, obj: int, level: str, text: str) -> None:
        self.log.add(sim_time, obj, (level, text))
        if len(self.log) >= FLUSH_ROWS:
            self.send_log()

    def send(self) -> None:
        """Send every buffered row."""
        self.send_frames()
        self.send_pings()
        self.send_log()

    def send_log(self) -> None:
        import rerun as rr

        if not self.log:
            return
        times, objs, rows = self.log.take()
        self.rec.send_columns(
            "log",
            indexes=timelines(times, objs),
            columns=rr.TextLog.columns(text=[t for _, t in rows], level=[lv for lv, _ in rows]),
        )

    def send_frames(self) -> None:
        import rerun as rr

        if not self.frames:
            return
        times, objs, rows = self.frames.take()
        xpos = np.stack([p for p, _ in rows])  # (n, nbody, 3)
        xquat = np.stack([q for _, q in rows])  # (n, nbody, 4) w, x, y, z
        if xpos.shape[1] != len(self.bodies):
            raise ValueError(
                f"BodyFrame holds {xpos.shape[1]} bodies but RunStarted named {len(self.bodies)}"
            )
        xyzw = xquat[..., [1, 2, 3, 0]]  # Rerun wants x, y, z, w
        index = timelines(times, objs)
        for j, body in enumerate(self.bodies):
            self.rec.send_columns(
                body_entity(body),
                indexes=index,
                columns=rr.Transform3D.columns(translation=xpos[:, j], quaternion=xyzw[:, j]),
            )

    def send_pings(self) -> None:
        import rerun as rr

        if not self.pings:
            return
        times, objs, pings = self.pings.take()
        g = PingGeometry(pings, self.miss_length)
        index = timelines(times, objs)
        self.rec.send_columns(
            "world/sonar/rays",
            indexes=index,
            columns=rr.LineStrips3D.columns(strips=g.strips, colors=g.colors).partition(g.lengths),
        )
        echo_cols = rr.Points3D.columns(
            positions=g.echo_positions.astype(np.float32).reshape(-1, 3),
            labels=g.echo_labels,
            colors=[ECHO_COLOR] * len(g.echo_labels),
        ).partition(g.echo_counts)
        extra = rr.AnyValues.columns(
            echo_range_m=g.echo_m, procedure=[p.procedure for p in pings], n_rays=g.lengths
        )
        self.rec.send_columns("world/sonar/echo", indexes=index, columns=[*echo_cols, *extra])


class PingGeometry:
    """What a batch of pings draws: every ray as a 2-point strip (green hit, red miss) and
    each echo as a point on the ray whose hit is nearest the reported range (the ray that
    "returned" it), or on the beam's mean axis when no ray hit."""

    def __init__(self, pings: Sequence[ev.PingRecord], miss_length: float):
        # All rays of all pings as flat arrays; `seg` maps a ray to its ping.
        self.lengths = np.array([np.size(p.distances) for p in pings], dtype=np.int64)
        seg = np.repeat(np.arange(len(pings)), self.lengths)
        origins = np.array([np.ravel(p.origin) for p in pings], dtype=np.float64)
        dirs = np.concatenate([np.reshape(p.directions, (-1, 3)) for p in pings])
        dist = np.concatenate([np.ravel(p.distances) for p in pings]).astype(np.float64)
        hit = dist >= 0
        starts = origins[seg]
        ends = starts + dirs * np.where(hit, dist, miss_length)[:, None]
        self.strips = np.stack([starts, ends], axis=1).astype(np.float32)
        self.colors = np.where(hit[:, None], HIT_COLOR, MISS_COLOR).astype(np.uint8)
        self.echo_m = np.array(
            [math.nan if p.echo_range is None else float(p.echo_range) for p in pings]
        )
        has_echo = ~np.isnan(self.echo_m)
        axes = self._echo_axes(len(pings), seg, dirs, dist, hit)
        self.echo_positions = (origins + axes * np.nan_to_num(self.echo_m)[:, None])[has_echo]
        self.echo_labels = [f"{m_to_in(r):.2f} in" for r in self.echo_m[has_echo]]
        self.echo_counts = has_echo.astype(np.int64)

    def _echo_axes(
        self, n: int, seg: np.ndarray, dirs: np.ndarray, dist: np.ndarray, hit: np.ndarray
    ) -> np.ndarray:
        """Per ping, the direction its echo is drawn along."""
        lengths = self.lengths
        axes = np.zeros((n, 3))
        if len(seg):
            score = np.where(hit, np.abs(dist - np.nan_to_num(self.echo_m)[seg]), np.inf)
            order = np.lexsort((score, seg))  # by ping, best ray first
            first = np.cumsum(lengths) - lengths
            nonempty = lengths > 0
            best = order[first[nonempty]]
            axes[nonempty] = dirs[best]
            no_hit = np.zeros(n, dtype=bool)
            no_hit[nonempty] = ~np.isfinite(score[best])
            if no_hit.any():
                mean = np.zeros((n, 3))
                np.add.at(mean, seg, dirs)
                norm = np.linalg.norm(mean, axis=1, keepdims=True)
                mean = mean / np.where(norm > 0, norm, 1.0)
                axes[no_hit] = mean[no_hit]
        return axes
