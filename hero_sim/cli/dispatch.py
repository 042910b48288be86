"""Running a parsed ``cshero`` command: the one place where a user's mistake becomes one
``cshero: error:`` line on stderr and exit status 2, and an interruption exit status 130.

* **Errors**: :class:`cslearn.errors.CSLearnError` (every project error) is printed as
  one line.
* **stdout**: a closed stdout is refused before the work; a stdout that cannot be
  written (``/dev/full``, a pipe whose reader left) is one error line, not a traceback at
  exit. What went to files (the result document, the ``.jsonl`` stream) stays.
* **Signals**: SIGTERM is taken as Ctrl-C, so either one -- sent to ``cshero`` alone or
  to its whole process group -- ends the command through the same clean-up: the
  executors stop their workers, and the command exits 130.
"""

from __future__ import annotations

import argparse
import importlib
import os
import signal
import sys
import threading
from types import FrameType
from typing import Any, TextIO

from cslearn.errors import CSLearnError
from hero_sim.errors import OutputError

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130


def run_command(module: str, args: argparse.Namespace) -> int:
    """Import the command's ``module`` and run its ``main(args)``; returns the exit status."""
    restore = _take_sigterm()
    original = sys.stdout
    try:
        stdout = _checked_stdout()
        sys.stdout = stdout  # type: ignore[assignment]
        code = int(importlib.import_module(module).main(args) or 0)
        stdout.flush()
        return code
    except CSLearnError as exc:
        print(f"cshero: error: {exc}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt as exc:
        detail = f"; {exc.args[0]}" if exc.args else ""
        print(f"cshero: interrupted{detail}", file=sys.stderr)
        return EXIT_INTERRUPTED
    finally:
        sys.stdout = original
        restore()


def _interrupt(signum: int, frame: FrameType | None) -> None:
    raise KeyboardInterrupt()


def _take_sigterm() -> Any:
    """Make SIGTERM raise KeyboardInterrupt (in the main thread); returns the undo."""
    if threading.current_thread() is not threading.main_thread():
        return lambda: None
    previous = signal.signal(signal.SIGTERM, _interrupt)
    return lambda: signal.signal(signal.SIGTERM, previous)


def _checked_stdout() -> GuardedStream:
    stream = sys.stdout
    if isinstance(stream, GuardedStream):
        return stream
    try:
        if stream is None or os.fstat(stream.fileno()) is None:
            raise OSError
    except (OSError, ValueError, AttributeError):
        # no file descriptor: an in-memory stream (tests) is fine; a closed one is not
        if stream is None or getattr(stream, "closed", False):
            raise OutputError(
                "stdout is closed; give cshero a stdout (or send the output to a file)"
            ) from None
    return GuardedStream(stream)


class GuardedStream:
    """stdout, whose write errors become one :class:`OutputError` (a full disk, a pipe
    whose reader left); after one, the rest of the output is dropped, so nothing fails
    again at exit."""

    def __init__(self, stream: TextIO):
        self._stream = stream
        self._broken = False

    def write(self, text: str) -> int:
        if self._broken:
            return len(text)
        try:
            return self._stream.write(text)
        except OSError as exc:
            self._fail(exc)
            return 0

    def flush(self) -> None:
        if self._broken:
            return
        try:
            self._stream.flush()
        except OSError as exc:
            self._fail(exc)

    def _fail(self, exc: OSError) -> None:
        self._broken = True
        try:  # point fd 1 at /dev/null so the interpreter's last flush cannot fail
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, self._stream.fileno())
            os.close(devnull)
        except (OSError, ValueError, AttributeError):
            pass
        raise OutputError(f"cannot write to stdout: {exc.strerror or exc}") from None

    def __getattr__(self, name: str) -> Any:
        return getattr(self._stream, name)
