"""The streamed JSON-lines file that makes a sweep resumable.

Each finished run is appended as soon as it arrives -- one line, flushed and fsynced -- so
killing the sweep at any moment loses at most the runs still in progress. The file's
first line identifies the sweep (scenario, seed, ...); resuming a file of another sweep
is refused::

    {"format": "cshero-sweep/1", "sweep": {"scenario": "table8", "seed": 0}}
    {"key": "cs-id3/0", "seconds": 41.2, "result": {...}}
    {"key": "cs-id3/1", "seconds": 39.8, "result": {...}}
"""

from __future__ import annotations

import fcntl
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from hero_sim.errors import CSHeroError

from .identity import first_difference

FORMAT = "cshero-sweep/1"


def _header_line(sweep: Mapping[str, Any]) -> str:
    return json.dumps({"format": FORMAT, "sweep": dict(sweep)}, sort_keys=True)


def read_stream(
    path: str | Path, sweep: Mapping[str, Any] | None = None
) -> tuple[dict[str, Any] | None, dict[str, dict], int]:
    """Read a sweep's JSON-lines file.

    A last line cut short (the sweep was killed while writing it) is ignored; any other
    unreadable line is an error.

    Args:
        path: the file.
        sweep: when given, the identity the file's header must match.

    Returns:
        (header identity or None when the file has no complete header, {key: line dict
        with "key", "seconds", "result"}, the byte length of the readable part).

    Raises:
        CSHeroError: not a sweep file, a corrupt line, or another sweep's file.
    """
    path = Path(path)
    data = path.read_bytes()
    chunks = data.split(b"\n")  # every chunk but the last was a complete, ended line
    identity: dict[str, Any] | None = None
    done: dict[str, dict] = {}
    offset = good_end = 0
    for number, raw in enumerate(chunks, start=1):
        line_end = offset + len(raw) + (1 if number < len(chunks) else 0)
        if raw.strip():
            try:
                row = json.loads(raw)
            except ValueError:
                if not any(c.strip() for c in chunks[number:]):
                    break  # the last line, cut short by a kill mid-write: that run is redone
                raise CSHeroError(
                    f"{path}: line {number} is not valid JSON; the file is "
                    "corrupt -- delete it (or drop --resume) to start the "
                    "sweep over"
                ) from None
            if identity is None:
                if not (isinstance(row, dict) and row.get("format") == FORMAT):
                    raise CSHeroError(
                        f"{path} is not a cshero sweep file (its first line "
                        f"is not a '{FORMAT}' header); pick another path or "
                        "drop --resume"
                    )
                identity = dict(row.get("sweep", {}))
            elif isinstance(row, dict) and isinstance(row.get("key"), str) and "result" in row:
                done[row["key"]] = row
            else:
                raise CSHeroError(
                    f"{path}: line {number} is not a run result; the file is "
                    "corrupt -- delete it (or drop --resume) to start over"
                )
            good_end = line_end
        offset = line_end
    if identity is not None and sweep is not None:
        wanted = json.loads(json.dumps(dict(sweep)))
        if wanted != identity:
            diff = None
            if isinstance(identity.get("settings"), dict) and isinstance(
                wanted.get("settings"), dict
            ):
                diff = first_difference(identity["settings"], wanted["settings"])
            if diff is None:
                diff = ", ".join(
                    f"{k}: file {identity.get(k)!r} vs now {wanted.get(k)!r}"
                    for k in sorted(set(identity) | set(wanted))
                    if identity.get(k) != wanted.get(k)
                )
            raise CSHeroError(
                f"{path} belongs to another sweep: {diff}; resume it with the same "
                "settings, pick another output path, or drop --resume to start over"
            )
    return identity, done, good_end


class StreamWriter:
    """Appends one JSON line per finished run, flushed and fsynced at once."""

    def __init__(self, path: Path, sweep: Mapping[str, Any], resume_from: int | None):
        path.parent.mkdir(parents=True, exist_ok=True)
        # Opened without truncating and locked (advisory, fcntl.flock) before anything is
        # cut: a second sweep on the same file stops here instead of corrupting it.
        fd = os.open(path, os.O_RDWR | os.O_CREAT | os.O_APPEND, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(fd)
            raise CSHeroError(
                f"{path} is being written by another sweep right now; wait for it to "
                "finish, or pick another output path"
            ) from None
        keep = resume_from or 0  # None: a fresh sweep
        # Drop a line cut short by a kill, so the next line starts cleanly.
        needs_newline = bool(keep) and os.pread(fd, 1, keep - 1) != b"\n"
        os.ftruncate(fd, keep)
        self._file = os.fdopen(fd, "a", encoding="utf-8")
        if keep == 0:
            self._write(_header_line(sweep))
        elif needs_newline:
            self._file.write("\n")

    def _write(self, line: str) -> None:
        self._file.write(line + "\n")
        self._file.flush()
        os.fsync(self._file.fileno())

    def append(self, key: str, seconds: float, result: dict) -> dict:
        try:
            line = json.dumps({"key": key, "seconds": round(seconds, 3), "result": result})
        except TypeError as exc:
            raise TypeError(
                f"the result of run {key} is not JSON-serialisable: {exc}; "
                "return builtins (lists, not numpy arrays)"
            ) from exc
        self._write(line)
        return json.loads(line)

    def close(self) -> None:
        self._file.close()
