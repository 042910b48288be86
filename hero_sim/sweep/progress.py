"""The sweep's progress display: runs, objects, elapsed and estimated time left."""

from __future__ import annotations

import shutil
import sys
import threading
import time


def _clock(seconds: float) -> str:
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """A one-line progress bar on stderr: runs, objects, elapsed, estimated time left.

    On a terminal it redraws in place (at most 10 times a second); elsewhere (a log
    file, CI) it prints one line per finished run. Standard library only.

    Args:
        total: runs in the sweep.
        done: runs already finished (resumed).
        objects_total: objects over all runs, when known.
        objects_done: objects of the runs already finished.
        stream: where to draw (default stderr).
        enabled: False draws nothing (``--quiet``).
    """

    def __init__(
        self,
        total: int,
        done: int = 0,
        objects_total: int | None = None,
        objects_done: int = 0,
        stream=None,
        enabled: bool = True,
    ):
        self.total, self.done = total, done
        self.objects_total = objects_total
        self._objects_finished = objects_done  # from finished runs
        self._objects_live: dict[str, int] = {}  # runs in progress
        self._finished_keys: set[str] = set()  # late reports of these are ignored
        self._start_done, self._start_objects = done, objects_done
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._start = time.monotonic()
        self._last_draw = 0.0
        self._lock = threading.Lock()
        self._width = 0

    @property
    def objects_done(self) -> int:
        return self._objects_finished + sum(self._objects_live.values())

    def objects(self, key: str, n: int = 1) -> None:
        """``n`` more objects of run ``key`` are finished."""
        with self._lock:
            if key in self._finished_keys:
                return  # a worker's report that arrived after its run's result
            self._objects_live[key] = self._objects_live.get(key, 0) + n
        if self.tty:
            self.draw()

    def run_done(self, key: str, objects: int | None = None) -> None:
        """Run ``key`` finished, with ``objects`` objects (None: what it reported)."""
        with self._lock:
            self._finished_keys.add(key)
            live = self._objects_live.pop(key, 0)
            self._objects_finished += live if objects is None else objects
            self.done += 1
        self.draw(force=True)

    def eta(self) -> float | None:
        """Estimated seconds left, from the pace since this sweep started or resumed
        (objects when known; runs read back from the stream do not count)."""
        elapsed = time.monotonic() - self._start
        if self.objects_total:
            new = self.objects_done - self._start_objects
            left = self.objects_total - self.objects_done
            return elapsed / new * left if new > 0 else None
        new = self.done - self._start_done
        return elapsed / new * (self.total - self.done) if new > 0 else None

    def line(self) -> str:
        parts = [f"runs {self.done}/{self.total}"]
        if self.objects_total:
            parts.append(f"objects {self.objects_done}/{self.objects_total}")
        elif self.objects_done:
            parts.append(f"objects {self.objects_done}")
        parts.append(f"{_clock(time.monotonic() - self._start)} elapsed")
        eta = self.eta()
        parts.append(f"~{_clock(eta)} left" if eta is not None else "estimating time left")
        frac = self.done / self.total if self.total else 1.0
        if self.objects_total:
            frac = self.objects_done / self.objects_total
        bar = "#" * int(20 * frac) + "." * (20 - int(20 * frac))
        return f"sweep [{bar}] " + " | ".join(parts)

    def draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        if not self.tty and not force:
            return
        if not force and now - self._last_draw < 0.1:
            return
        self._last_draw = now
        with self._lock:
            text = self.line()
        if self.tty:
            # Longer than the terminal, "\r" would redraw on a new line each time.
            width = max(20, shutil.get_terminal_size().columns - 1)
            if len(text) > width:
                text = "sweep " + text.split("] ", 1)[-1]  # drop the bar, keep the counts
            text = text[:width]
            pad = max(0, self._width - len(text))
            self.stream.write("\r" + text + " " * pad)
            self._width = len(text)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()
