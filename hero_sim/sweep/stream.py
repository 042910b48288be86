"""The streamed JSON-lines file that makes a sweep resumable.

Each finished run is appended as soon as it arrives -- one line, flushed and fsynced -- so
killing the sweep at any moment loses at most the runs still in progress. The file's
first line identifies the sweep (scenario, seed, ...); every run's line carries a
checksum of its own content::

    {"format": "cshero-sweep/2", "sweep": {"scenario": "table8", "seed": 0}}
    {"check": "5d2c...", "key": "cs-id3/0", "result": {...}, "seconds": 41.2}
    {"check": "a01f...", "key": "cs-id3/1", "result": {...}, "seconds": 39.8}

A stream is checked whole before any of it is used: its kind and version, the type of
every field, every line's checksum. An empty file, a header cut short, a line that is not
one of these (forged, edited, garbled, a string where a number belongs) or a file that is
no sweep stream at all is refused, and left as it is. Only a last line cut short by a
kill mid-write is dropped (its run is redone).
"""

from __future__ import annotations

import fcntl
import hashlib
import json
import math
import os
import stat
from collections.abc import Collection, Mapping
from pathlib import Path
from typing import Any

from hero_sim.errors import CSHeroError, OutputError

from .identity import first_difference

KIND = "cshero-sweep"
VERSION = 2
FORMAT = f"{KIND}/{VERSION}"
_HEADER_KEYS = {"format", "sweep"}
_LINE_KEYS = {"check", "key", "result", "seconds"}
_START_OVER = "delete it (or drop --resume) to start the sweep over"


def header_line(sweep: Mapping[str, Any]) -> str:
    """The first line of a stream of the sweep ``sweep``."""
    return json.dumps({"format": FORMAT, "sweep": dict(sweep)}, sort_keys=True)


def line_check(key: str, seconds: float, result: Any) -> str:
    """The checksum a run's line carries: SHA-256 of its other fields, canonical JSON."""
    text = json.dumps([key, seconds, result], sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def run_line(key: str, seconds: float, result: Any) -> str:
    """The line of one finished run (``TypeError`` when ``result`` is not JSON)."""
    seconds = round(seconds, 3)
    row = {"key": key, "seconds": seconds, "result": result}
    row["check"] = line_check(key, seconds, json.loads(json.dumps(result)))
    return json.dumps(row, sort_keys=True)


def read_stream(
    path: str | Path,
    sweep: Mapping[str, Any] | None = None,
    keys: Collection[str] | None = None,
) -> tuple[dict[str, Any], dict[str, dict], int]:
    """Read and check a sweep's JSON-lines file (see the module docstring).

    Args:
        path: the file.
        sweep: when given, the identity the file's header must match.
        keys: when given, the run keys of the sweep: a line of another key is refused.

    Returns:
        (header identity, {key: line dict with "key", "seconds", "result"}, the byte
        length of the readable part).

    Raises:
        CSHeroError: not a sweep stream, a garbled or edited line, another sweep's file.
    """
    path = Path(path)
    data = _read(path)
    if not data.strip():
        raise CSHeroError(f"{path} is empty: it holds no sweep to resume; {_START_OVER}")
    chunks = data.split(b"\n")  # every chunk but the last was a complete, ended line
    identity: dict[str, Any] | None = None
    done: dict[str, dict] = {}
    offset = good_end = 0
    for number, raw in enumerate(chunks, start=1):
        line_end = offset + len(raw) + (1 if number < len(chunks) else 0)
        last = not any(c.strip() for c in chunks[number:])
        if raw.strip():
            row = _parse(path, number, raw, cut_ok=last and identity is not None)
            if row is None:
                break  # the last line, cut short by a kill mid-write: that run is redone
            if identity is None:
                identity = _header(path, row)
            else:
                run = _run(path, number, row, keys)
                if run["key"] in done:
                    raise CSHeroError(
                        f"{path}: line {number} repeats run {run['key']!r}; the file is "
                        f"corrupt -- {_START_OVER}"
                    )
                done[run["key"]] = run
            good_end = line_end
        offset = line_end
    if identity is None:
        raise CSHeroError(f"{path} has no sweep header; {_START_OVER}")
    if sweep is not None:
        _same_sweep(path, identity, sweep)
    return identity, done, good_end


def _read(path: Path) -> bytes:
    """The bytes of a regular file, refused before reading when it is anything else (a
    FIFO or a device would block or never end)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    except OSError as exc:
        raise CSHeroError(f"{path}: cannot be read: {exc.strerror or exc}") from None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise CSHeroError(f"{path} is not a regular file, so not a sweep stream")
        with os.fdopen(os.dup(fd), "rb") as f:
            return f.read()
    except OSError as exc:
        raise CSHeroError(f"{path}: cannot be read: {exc.strerror or exc}") from None
    finally:
        os.close(fd)


def _parse(path: Path, number: int, raw: bytes, cut_ok: bool) -> dict[str, Any] | None:
    """One line as a JSON object; None for a last line cut short (when ``cut_ok``)."""
    try:
        row = json.loads(raw, parse_constant=_no_constant)
    except (ValueError, RecursionError):
        if cut_ok and not raw.endswith(b"}"):
            return None
        what = "the sweep header" if number == 1 else "valid JSON"
        raise CSHeroError(
            f"{path}: line {number} is not {what}; the file is corrupt or no sweep "
            f"stream -- {_START_OVER}"
        ) from None
    if not isinstance(row, dict):
        raise CSHeroError(f"{path}: line {number} is not a JSON object -- {_START_OVER}")
    return row


def _no_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON number")


def _header(path: Path, row: dict[str, Any]) -> dict[str, Any]:
    fmt = row.get("format")
    if not isinstance(fmt, str) or not fmt.startswith(KIND + "/"):
        raise CSHeroError(
            f"{path} is not a cshero sweep file (its first line is not a '{FORMAT}' "
            "header); pick another path or drop --resume"
        )
    if fmt != FORMAT:
        raise CSHeroError(
            f"{path} is a '{fmt}' stream; this cshero reads '{FORMAT}' -- {_START_OVER}"
        )
    if set(row) != _HEADER_KEYS or not isinstance(row["sweep"], dict):
        raise CSHeroError(
            f"{path}: the header is not format and sweep (an object); the file is "
            f"corrupt -- {_START_OVER}"
        )
    return dict(row["sweep"])


def _run(
    path: Path, number: int, row: dict[str, Any], keys: Collection[str] | None
) -> dict[str, Any]:
    """A run's line, its fields and checksum checked."""
    where = f"{path}: line {number}"
    if set(row) != _LINE_KEYS:
        raise CSHeroError(
            f"{where} is not a run result (keys {sorted(_LINE_KEYS)}) -- {_START_OVER}"
        )
    key, seconds, result, check = row["key"], row["seconds"], row["result"], row["check"]
    if not isinstance(key, str) or not key:
        raise CSHeroError(f"{where}: key must be a run's name -- {_START_OVER}")
    if isinstance(seconds, bool) or not isinstance(seconds, (int, float)):
        raise CSHeroError(f"{where}: seconds must be a number, not {seconds!r} -- {_START_OVER}")
    if not math.isfinite(seconds) or seconds < 0:
        raise CSHeroError(f"{where}: seconds must be >= 0, not {seconds!r} -- {_START_OVER}")
    if not isinstance(result, dict):
        raise CSHeroError(f"{where}: the result must be a JSON object -- {_START_OVER}")
    if check != line_check(key, seconds, result):
        raise CSHeroError(
            f"{where} does not match its checksum: it was edited or damaged -- {_START_OVER}"
        )
    if keys is not None and key not in keys:
        raise CSHeroError(f"{where}: {key!r} is not a run of this sweep -- {_START_OVER}")
    return {"key": key, "seconds": seconds, "result": result}


def _same_sweep(path: Path, identity: Mapping[str, Any], sweep: Mapping[str, Any]) -> None:
    wanted = json.loads(json.dumps(dict(sweep)))
    if wanted == identity:
        return
    diff = None
    if isinstance(identity.get("settings"), dict) and isinstance(wanted.get("settings"), dict):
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


def check_replaceable(path: Path) -> None:
    """Refuse to start a fresh stream over an existing file that is not a sweep stream
    (a fresh sweep replaces an old stream of its own, nothing else)."""
    try:
        st = path.stat()
    except FileNotFoundError:
        return
    except OSError as exc:
        raise OutputError(f"{path}: {exc.strerror or exc}") from None
    if not stat.S_ISREG(st.st_mode):
        raise OutputError(f"the .jsonl stream {path} is not a regular file; pick another --json")
    if st.st_size == 0:
        return
    with open(path, "rb") as f:
        first = f.readline(4096)
    if not first.startswith(b'{"format": "' + KIND.encode() + b"/"):
        raise OutputError(
            f"the .jsonl stream {path} exists and is not a cshero sweep stream; it is left "
            "alone -- pick another --json path or move the file"
        )


class StreamWriter:
    """Appends one JSON line per finished run, flushed and fsynced at once.

    A write that fails (a full disk, an I/O error) raises :class:`OutputError`; what was
    appended before stays, and ``--resume`` continues from it.
    """

    def __init__(self, path: Path, sweep: Mapping[str, Any], resume_from: int | None):
        path.parent.mkdir(parents=True, exist_ok=True)
        if resume_from is None:
            check_replaceable(path)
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
        self.path = path
        keep = resume_from or 0  # None: a fresh sweep
        # Drop a line cut short by a kill, so the next line starts cleanly.
        needs_newline = bool(keep) and os.pread(fd, 1, keep - 1) != b"\n"
        os.ftruncate(fd, keep)
        self._file = os.fdopen(fd, "a", encoding="utf-8")
        self._failed = False
        if keep == 0:
            self._write(header_line(sweep))
        elif needs_newline:
            self._write("")

    def _write(self, line: str) -> None:
        try:
            self._file.write(line + "\n")
            self._file.flush()
            os.fsync(self._file.fileno())
        except OSError as exc:
            self._failed = True
            raise OutputError(
                f"cannot append to the sweep stream {self.path}: {exc.strerror or exc}; the "
                "runs stored before are kept -- make room and continue with --resume"
            ) from None

    def append(self, key: str, seconds: float, result: dict) -> dict:
        try:
            line = run_line(key, seconds, result)
        except TypeError as exc:
            raise TypeError(
                f"the result of run {key} is not JSON-serialisable: {exc}; "
                "return builtins (lists, not numpy arrays)"
            ) from exc
        self._write(line)
        row = json.loads(line)
        del row["check"]
        return row

    def close(self) -> None:
        try:
            self._file.close()
        except OSError:
            if not self._failed:  # a failed write was reported already
                raise
