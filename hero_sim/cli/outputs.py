"""Output paths of the command line: ``-`` means stdout everywhere; a file path is checked
to be writable before any work starts, so a run never fails after its work is done; and
:func:`lock_outputs` takes an advisory lock per output prefix, so two runs cannot write the
same files at once."""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import stat
import sys
import tempfile
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import TextIO

from hero_sim.errors import OutputError

STDOUT = "-"


# The longest name a file of an output gets beside it while it is written: the atomic
# replacement's ".NAME.XXXXXXXX.tmp" and a recording's "NAME.partial".
_TEMP_EXTRA = len("..12345678.tmp")
NAME_MAX = 255


def is_stream(path: str | Path | None) -> bool:
    """Whether ``path`` is written as a stream (stdout, or an existing device or pipe such
    as ``/dev/stdout`` or ``/dev/null``) rather than replaced atomically."""
    if path is None:
        return False
    if str(path) == STDOUT:
        return True
    try:
        mode = os.stat(path).st_mode
    except OSError:
        return False
    return stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)


def check_writable(path: str | None, flag: str) -> None:
    """Raise :class:`OutputError` unless ``path`` (a file to be written) can be created.

    The folder is created when missing (as ``runs/`` is); an empty path, a path ending in
    ``/``, an existing folder, a name too long for the file or its temporary beside it, a
    path under a file, or a folder where no file can be created (tried for real) are
    errors naming the flag. A symlink is followed (its target is what is written); a
    device or a pipe is written as a stream, so it must be open for writing now (a FIFO
    with a reader).
    """
    try:
        _check_writable(path, flag)
    except OSError as exc:  # a name too long, a loop of links, ...
        raise OutputError(f"{flag} {path}: {exc.strerror or exc}") from None


def _check_writable(path: str | None, flag: str) -> None:
    if path is None or path == STDOUT:
        return
    if not str(path).strip():
        raise OutputError(f"{flag}: the path is empty; give a file name (or '-' for stdout)")
    if str(path).endswith(("/", os.sep)) or Path(path).is_dir():
        raise OutputError(f"{flag} {path}: is a directory; give a file name")
    if is_stream(path):
        _check_stream(path, flag)
        return
    try:
        p = Path(path).resolve() if Path(path).is_symlink() else Path(path)
    except RuntimeError:  # Python 3.11 reports a loop of symlinks so
        raise OutputError(f"{flag} {path}: a loop of symlinks; give a file name") from None
    if len(p.name.encode()) + _TEMP_EXTRA > NAME_MAX:
        raise OutputError(
            f"{flag} {path}: the name is too long ({len(p.name.encode())} bytes; at most "
            f"{NAME_MAX - _TEMP_EXTRA}, to leave room for the temporary file beside it)"
        )
    parent = p.parent if str(p.parent) else Path(".")
    try:
        parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        raise OutputError(f"{flag} {path}: {parent} is not a directory") from None
    except OSError as exc:
        raise OutputError(f"{flag} {path}: cannot create {parent}: {exc.strerror}") from None
    if not os.access(parent, os.W_OK | os.X_OK):
        raise OutputError(f"{flag} {path}: the folder {parent} is not writable")
    try:  # a real probe: permissions can lie (root, read-only mounts, quotas)
        fd, probe = tempfile.mkstemp(prefix=f".{p.name[:64]}.", suffix=".probe", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise OutputError(f"{flag} {path}: cannot write in {parent}: {exc.strerror}") from None
    if p.exists() and not os.access(p, os.W_OK):
        raise OutputError(f"{flag} {path}: the file is not writable")
    if p.exists() and not p.is_file():
        raise OutputError(f"{flag} {path}: is not a regular file; give a file name")


def _check_stream(path: str, flag: str) -> None:
    """A device or pipe must be writable now, without waiting for a reader."""
    if path == STDOUT:
        return
    try:
        fd = os.open(path, os.O_WRONLY | os.O_NONBLOCK)
    except OSError as exc:
        why = "a pipe nobody reads" if exc.errno == errno.ENXIO else exc.strerror or str(exc)
        raise OutputError(f"{flag} {path}: cannot be written: {why}") from None
    os.close(fd)


def lock_path(path: str | Path) -> Path:
    """The lock file of an output prefix: ``runs/table8-0.json`` (and ``.jsonl``, ``.rrd``)
    -> ``runs/.table8-0.lock``."""
    p = Path(path)
    return p.with_name(f".{p.stem or p.name}.lock")


@contextlib.contextmanager
def lock_outputs(paths: Iterable[str | Path | None]) -> Iterator[list[Path]]:
    """Hold an exclusive advisory lock (``fcntl.flock``) on each output prefix of ``paths``
    (None and ``-`` are skipped) while the block runs.

    Raises:
        OutputError: another process holds one of the locks; the message names its pid.
    """
    # an output written as a stream (stdout, a device) has no prefix of files to guard
    locks = sorted({lock_path(p).resolve() for p in paths if p is not None and not is_stream(p)})
    held: list[int] = []
    try:
        for lock in locks:
            lock.parent.mkdir(parents=True, exist_ok=True)
            try:
                fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
            except OSError as exc:
                raise OutputError(f"cannot create the lock file {lock}: {exc.strerror}") from None
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                other = os.pread(fd, 64, 0).decode(errors="replace").strip() or "unknown"
                os.close(fd)
                stem = lock.name[1 : -len(".lock")]
                raise OutputError(
                    f"another cshero run (pid {other}) is writing {lock.parent / stem}.*; "
                    "wait for it to finish, or pick other output paths (--json, --rrd)"
                ) from None
            held.append(fd)
            os.ftruncate(fd, 0)
            os.pwrite(fd, f"{os.getpid()}\n".encode(), 0)
        yield locks
    finally:
        for fd in held:
            with contextlib.suppress(OSError):
                os.ftruncate(fd, 0)
            os.close(fd)


def human_stream(json_target: str | None) -> TextIO:
    """Where the tables go: stderr when the document goes to stdout."""
    return sys.stderr if json_target == STDOUT else sys.stdout
