"""Reading back an ``.rrd`` file written by :class:`~hero_sim.recording.writer.RerunRecorder`:
a summary of what it holds, for tests and checks."""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any

from hero_sim.errors import CSHeroError
from hero_sim.recording.layout import HIT_COLOR

# The columns the summary reads; the rest of a chunk is left alone.
_COLUMNS = (
    "sim_time",
    "object",
    "echo_range_m",
    "procedure",
    "n_rays",
    "TextLog:text",
    "TextLog:level",
    "Scalars:scalars",
    "Points3D:positions",
    "LineStrips3D:colors",
)


def read_recording(path: str | Path) -> dict[str, Any]:
    """Summarise an ``.rrd`` file written by :class:`RerunRecorder` (tests, checks).

    Returns:
        A dict with
        ``application_id``, ``recording_id``, ``has_blueprint`` (bool),
        ``complete`` (False when the writer was killed before closing the file),
        ``entity_paths`` (sorted, without the leading ``/``),
        ``objects`` (sorted distinct values on the ``object`` timeline),
        ``sim_time_range`` ((min, max) seconds or None),
        ``pings`` (list of {"sim_time", "object", "procedure", "n_rays", "echo_range",
        "echo_position", "strips", "hit_strips"} in time order; echo_range and
        echo_position None when there was no echo; strips / hit_strips count the drawn
        rays and those coloured as hits),
        ``log`` (list of {"sim_time", "object", "level", "text"} in time order),
        ``plots`` ({series: [values in object order]}),
        ``meshes`` (entity paths holding a Mesh3D),
        ``transforms`` ({entity: number of temporal transforms}).

    Raises:
        CSHeroError: the file is missing or is not a Rerun recording.
    """
    reader, complete, stores, chunks = _open(Path(path))
    summary = _Summary()
    for chunk in chunks:
        summary.add(chunk)
    return {
        "application_id": stores[0].application_id,
        "recording_id": stores[0].recording_id,
        "has_blueprint": bool(reader.blueprints()),
        "complete": complete,
        **summary.result(),
    }


def _open(path: Path) -> tuple[Any, bool, list[Any], list[Any]]:
    """The reader, whether the file is complete, its recordings and its chunks."""
    from rerun.chunk import RrdReader

    if not path.is_file():
        raise CSHeroError(f"no recording at {path}; run `cshero run` without --no-rrd first")
    try:
        with warnings.catch_warnings(record=True) as caught:
            # A file whose writer was killed has no footer; say so in the summary instead.
            warnings.simplefilter("always")
            reader = RrdReader(str(path))
        complete = not any("no footer" in str(w.message) for w in caught)
        stores = reader.recordings()
        if not stores:
            raise CSHeroError(f"{path} holds no recording")
        chunks = list(reader.stream())
    except CSHeroError:
        raise
    except Exception as exc:
        raise CSHeroError(f"{path} is not a readable Rerun recording: {exc}") from exc
    return reader, complete, stores, chunks


class _Summary:
    """What the chunks of a recording hold, gathered one chunk at a time."""

    def __init__(self) -> None:
        self.paths: set[str] = set()
        self.objects: set[int] = set()
        self.times: list[float] = []
        self.pings: list[dict[str, Any]] = []
        self.rays: list[dict[str, Any]] = []
        self.log: list[dict[str, Any]] = []
        self.plots: dict[str, list[tuple[int, float, float]]] = {}
        self.meshes: set[str] = set()
        self.transforms: dict[str, int] = {}

    def add(self, chunk: Any) -> None:
        entity = chunk.entity_path.lstrip("/")
        if entity.startswith("__"):
            return  # Rerun's own properties
        self.paths.add(entity)
        table = chunk.to_record_batch()
        names = table.schema.names
        cols = {n: _pylist(table.column(n)) for n in names if n in _COLUMNS}
        n = table.num_rows
        t = [_seconds(v) for v in cols.get("sim_time", [None] * n)]
        o = cols.get("object", [None] * n)
        self.objects.update(int(v) for v in o if v is not None)
        self.times.extend(v for v in t if v is not None)
        if "Mesh3D:vertex_positions" in names:
            self.meshes.add(entity)
        if "Transform3D:translation" in names and not chunk.is_static:
            self.transforms[entity] = self.transforms.get(entity, 0) + n
        if entity == "world/sonar/echo" and "echo_range_m" in cols:
            self._echoes(cols, t, o)
        if entity == "world/sonar/rays" and "LineStrips3D:colors" in cols:
            self._rays(cols, t, o)
        if "TextLog:text" in cols:
            levels = cols.get("TextLog:level", [None] * n)
            for i in range(n):
                self.log.append(
                    {
                        "sim_time": t[i],
                        "object": o[i],
                        "level": _first(levels[i]),
                        "text": _first(cols["TextLog:text"][i]),
                    }
                )
        if entity.startswith("plots/") and "Scalars:scalars" in cols:
            key = entity[len("plots/") :]
            for i in range(n):
                v = _first(cols["Scalars:scalars"][i])
                if v is not None:
                    self.plots.setdefault(key, []).append((o[i] or 0, t[i] or 0.0, v))

    def _echoes(self, cols: dict[str, list[Any]], t: list[Any], o: list[Any]) -> None:
        for i in range(len(t)):
            r = _first(cols["echo_range_m"][i])
            self.pings.append(
                {
                    "sim_time": t[i],
                    "object": o[i],
                    "procedure": _first(cols["procedure"][i]),
                    "n_rays": _first(cols["n_rays"][i]),
                    "echo_range": None if r is None or math.isnan(r) else r,
                    "echo_position": _first(cols["Points3D:positions"][i]),
                }
            )

    def _rays(self, cols: dict[str, list[Any]], t: list[Any], o: list[Any]) -> None:
        hit = _packed(HIT_COLOR)
        for i in range(len(t)):
            colors = cols["LineStrips3D:colors"][i] or []
            self.rays.append(
                {
                    "sim_time": t[i],
                    "object": o[i],
                    "strips": len(colors),
                    "hit_strips": sum(1 for c in colors if c == hit),
                }
            )

    def result(self) -> dict[str, Any]:
        # sorted() is stable: rows at the same instant keep the order they were logged in,
        # and the rays and echoes of one ping were sent with the same index, so they pair up.
        pings = sorted(self.pings, key=_order)
        for ping, ray in zip(pings, sorted(self.rays, key=_order)):
            ping["strips"], ping["hit_strips"] = ray["strips"], ray["hit_strips"]
        return {
            "entity_paths": sorted(self.paths),
            "objects": sorted(self.objects),
            "sim_time_range": (min(self.times), max(self.times)) if self.times else None,
            "pings": pings,
            "log": sorted(self.log, key=_order),
            "plots": {k: [v for _, _, v in sorted(rows)] for k, rows in self.plots.items()},
            "meshes": sorted(self.meshes),
            "transforms": self.transforms,
        }


def _order(row: dict[str, Any]) -> tuple[int, float]:
    return (row["object"] if row["object"] is not None else -1, row["sim_time"] or 0.0)


def _first(value: Any) -> Any:
    """A component cell is a list (a batch); the recorder writes one value per row."""
    if isinstance(value, list):
        return value[0] if value else None
    return value


def _packed(rgba: tuple[int, int, int, int]) -> int:
    r, g, b, a = rgba
    return (r << 24) | (g << 16) | (b << 8) | a


def _pylist(column: Any) -> list[Any]:
    import pyarrow as pa

    if pa.types.is_duration(column.type):
        # Durations are nanoseconds; Python's timedelta would refuse sub-microsecond ones.
        return [None if v is None else v * 1e-9 for v in column.cast(pa.int64()).to_pylist()]
    return list(column.to_pylist())


def _seconds(value: Any) -> float | None:
    return None if value is None else float(value)
