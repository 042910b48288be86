"""Where the runs of a sweep go: executors, and what runs inside their workers.

An executor runs ``fn(spec)`` for each spec and yields ``(index, (seconds, result))`` as
each finishes (see :class:`Executor`); a run that raised comes back as data, not as an
exception (some exceptions do not unpickle). The executors (the seam that lets the same
runs go elsewhere):

* :class:`SerialExecutor` -- in this process, one after the other.
* :class:`ProcessExecutor` -- a pool of spawned processes on this machine (spawn, not fork:
  MuJoCo and Rerun start threads, and forking a process with threads is unsafe).
* :class:`RayExecutor` -- Ray tasks on a local instance or an existing cluster (the
  optional ``cluster`` extra).

The worker side (:func:`report_objects`, :func:`progress_observer`) is what ``fn`` calls
to move the sweep's progress bar while a run is under way: the run under way and where
its progress goes are context variables that :func:`_call` sets for the length of one
run. Spawned workers import :func:`_call` and :func:`_init_worker` from this module by
name.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import Any, Protocol

from cslearn.errors import CSLearnError
from hero_sim.defaults import EXECUTORS
from hero_sim.errors import CSHeroError
from hero_sim.events import ObjectFinished


class SweepRunError(RuntimeError):
    """A run of a sweep failed with a programming error; the message holds its traceback."""


# ---------------------------------------------------------------------- worker side
@dataclass(frozen=True)
class RunReporter:
    """Where the run under way reports its finished objects: ``sink(key, done)``."""

    key: str
    sink: Callable[[str, int], None]

    def objects(self, done: int) -> None:
        self.sink(self.key, done)


# The run under way in this thread, set by `_call` for exactly the length of one run (a
# context variable: scoped, per thread, never left set after the run).
_RUN: ContextVar[RunReporter | None] = ContextVar("cshero_sweep_run", default=None)
# A pool worker's progress sink: set once per worker process by the pool's initializer
# (a queue to the parent can only reach a worker when the process starts).
_WORKER_SINK: ContextVar[Callable[[str, int], None] | None] = ContextVar(
    "cshero_sweep_worker_sink", default=None
)


def report_objects(done: int = 1) -> None:
    """Tell the sweep's progress bar that the current run finished ``done`` objects.

    Call it from inside ``fn`` (for instance from an observer of ``ObjectFinished``, see
    :func:`progress_observer`); it is a no-op outside a sweep and on Ray.
    """
    run = _RUN.get()
    if run is not None:
        run.objects(done)


def progress_observer(event: Any) -> None:
    """A run observer that reports each finished object to the progress bar."""
    if isinstance(event, ObjectFinished):
        report_objects(1)


@dataclass(frozen=True)
class RunFailure:
    """A run that raised: carried back as data (some exceptions do not unpickle)."""

    key: str
    type_name: str
    message: str
    trace: str
    user_error: bool


def _call(
    fn: Callable[[Any], dict], spec: Any, sink: Callable[[str, int], None] | None = None
) -> tuple[float, Any]:
    """Run one spec; returns (wall seconds, result or RunFailure). Its finished objects go
    to ``sink``, else to this worker's sink (none on Ray)."""
    sink = sink if sink is not None else _WORKER_SINK.get()
    token = _RUN.set(RunReporter(spec.key, sink) if sink is not None else None)
    start = time.perf_counter()
    result: dict | RunFailure
    try:
        result = fn(spec)
    except Exception as exc:  # every failure goes back to the parent as data
        result = RunFailure(
            spec.key,
            type(exc).__name__,
            str(exc),
            traceback.format_exc(),
            isinstance(exc, CSLearnError),
        )
    finally:
        _RUN.reset(token)
    return time.perf_counter() - start, result


# How long a stopped worker may take to exit before this process goes on without it.
WORKER_EXIT_SECONDS = 3.0
# How often a pool worker checks that the process that started it is alive.
WATCHDOG_SECONDS = 0.5


def quiet_worker() -> None:
    """A pool worker ignores Ctrl-C: the parent, which gets it too (a terminal sends it
    to the whole process group), stops the workers itself, instead of every worker
    printing its own traceback."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextmanager
def workers_start_quiet() -> Iterator[None]:
    """Start pool workers inside this: they begin with Ctrl-C ignored. A spawned worker
    inherits an ignored SIGINT through its exec, and Python then installs no
    KeyboardInterrupt handler, so a Ctrl-C that reaches the process group while a worker
    is still importing (before its initializer's :func:`quiet_worker`) prints no
    traceback. The parent ignores it only for the moment the workers are launched."""
    if threading.current_thread() is not threading.main_thread():
        yield  # only the main thread may change signal dispositions
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _init_worker(queue: Any, parent: int | None = None) -> None:
    """A pool worker's start: its progress goes to ``queue``; it watches its parent."""
    quiet_worker()
    _WORKER_SINK.set(lambda key, n: queue.put((key, n)))
    if parent is not None:
        threading.Thread(target=_watchdog, args=(parent,), daemon=True).start()


def _watchdog(parent: int) -> None:
    """Exit this worker when its parent dies (SIGKILL leaves no chance to stop the pool):
    the worker is then re-parented, so ``os.getppid()`` changes."""
    while True:
        time.sleep(WATCHDOG_SECONDS)
        if os.getppid() != parent:
            os._exit(3)


# ---------------------------------------------------------------------- executors
class Executor(Protocol):
    """Runs specs and yields ``(index, (seconds, result))`` as each finishes."""

    name: str

    def run(
        self,
        fn: Callable[[Any], dict],
        specs: Sequence[Any],
        on_objects: Callable[[str, int], None],
    ) -> Iterator[tuple[int, tuple[float, Any]]]: ...


class SerialExecutor:
    """Runs the specs one after the other in this process."""

    name = "serial"

    def run(
        self,
        fn: Callable[[Any], dict],
        specs: Sequence[Any],
        on_objects: Callable[[str, int], None],
    ) -> Iterator[tuple[int, tuple[float, Any]]]:
        for i, spec in enumerate(specs):
            yield i, _call(fn, spec, on_objects)


class ProcessExecutor:
    """A pool of worker processes on this machine.

    Args:
        workers: pool size (default: the number of cores). With one worker, or one spec,
            the runs go in-process: the same results without paying for a pool.
        start_method: ``"spawn"`` (default, safe with MuJoCo's and Rerun's threads) or
            ``"forkserver"``.
    """

    name = "process"

    def __init__(self, workers: int | None = None, start_method: str = "spawn"):
        if workers is not None and workers < 1:
            raise CSHeroError(f"--workers must be at least 1, not {workers}")
        if start_method not in ("spawn", "forkserver"):
            raise CSHeroError(f"start method must be 'spawn' or 'forkserver', not '{start_method}'")
        self.workers = workers or os.cpu_count() or 1
        self.start_method = start_method

    def run(
        self,
        fn: Callable[[Any], dict],
        specs: Sequence[Any],
        on_objects: Callable[[str, int], None],
    ) -> Iterator[tuple[int, tuple[float, Any]]]:
        workers = min(self.workers, len(specs))
        if workers <= 1:
            yield from SerialExecutor().run(fn, specs, on_objects)
            return
        ctx = multiprocessing.get_context(self.start_method)
        queue = ctx.SimpleQueue()
        drain = threading.Thread(target=_drain, args=(queue, on_objects), daemon=True)
        drain.start()
        pool = ProcessPoolExecutor(
            max_workers=workers,
            mp_context=ctx,
            initializer=_init_worker,
            initargs=(queue, os.getpid()),
        )
        finished = False
        try:
            with workers_start_quiet():  # the pool launches its workers at these submits
                pending = {pool.submit(_call, fn, spec): i for i, spec in enumerate(specs)}
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    index = pending.pop(future)
                    try:
                        outcome = future.result()
                    except BrokenProcessPool as exc:
                        raise SweepRunError(
                            f"a worker process died while running {specs[index].key} (a "
                            "crash or out of memory); the finished runs are stored -- "
                            "continue with --resume, or use fewer --workers"
                        ) from exc
                    yield index, outcome
            finished = True
        finally:
            workers_left = list(getattr(pool, "_processes", {}).values())
            if not finished:
                # A failed run or Ctrl-C: the runs in progress are lost anyway (their
                # results were never stored), so stop the workers instead of waiting.
                for process in workers_left:
                    process.terminate()
            pool.shutdown(wait=finished, cancel_futures=True)
            for process in workers_left:  # gone before this process is (SIGTERM is quick)
                process.join(timeout=WORKER_EXIT_SECONDS)
            queue.put(None)
            drain.join(timeout=5)


def _drain(queue: Any, on_objects: Callable[[str, int], None]) -> None:
    while (item := queue.get()) is not None:
        on_objects(*item)


class RayExecutor:
    """Ray tasks on a local Ray instance or an existing cluster (``pip install -e
    ".[cluster]"``).

    Args:
        address: ``None`` or ``"local"`` starts a local instance with ``workers`` CPUs
            (default: the number of cores); anything else (``"auto"``, ``"ray://host:10001"``,
            ``"host:6379"``) connects to that cluster. Its nodes need cs-hero installed at
            the same version.
        workers: CPUs of a local instance.
    """

    name = "ray"

    def __init__(self, address: str | None = None, workers: int | None = None):
        try:
            import ray  # noqa: F401  (the optional cluster extra)
        except ImportError as exc:
            raise CSHeroError(
                "--executor ray needs Ray, which is not installed; install the cluster "
                'extra with `pip install -e ".[cluster]"`'
            ) from exc
        self.address = None if address in (None, "", "local") else address
        self.workers = workers or os.cpu_count() or 1

    def run(
        self,
        fn: Callable[[Any], dict],
        specs: Sequence[Any],
        on_objects: Callable[[str, int], None],
    ) -> Iterator[tuple[int, tuple[float, Any]]]:
        import ray

        started_here = not ray.is_initialized()
        if started_here:
            try:
                if self.address is None:
                    # A local instance sees this process's import path, so functions of
                    # modules imported from a checkout (or tests) resolve in its workers.
                    ray.init(
                        num_cpus=self.workers,
                        include_dashboard=False,
                        log_to_driver=False,
                        runtime_env={
                            "env_vars": {"PYTHONPATH": os.pathsep.join(p for p in sys.path if p)}
                        },
                    )
                else:
                    ray.init(address=self.address, log_to_driver=False)
            except Exception as exc:  # Ray raises ConnectionError, RuntimeError, ...
                raise CSHeroError(
                    f"cannot connect to the Ray cluster at '{self.address}': "
                    f"{exc}; check --address (e.g. auto, host:6379, "
                    "ray://host:10001)"
                ) from exc
        refs: dict[Any, int] = {}
        try:
            task = ray.remote(_call)
            refs = {task.remote(fn, spec): i for i, spec in enumerate(specs)}
            while refs:
                done, _ = ray.wait(list(refs), num_returns=1)
                for ref in done:
                    yield refs.pop(ref), ray.get(ref)
        finally:
            for ref in list(refs):
                ray.cancel(ref, force=True)
            if started_here:
                ray.shutdown()


def make_executor(
    kind: str = "process", workers: int | None = None, address: str | None = None
) -> SerialExecutor | ProcessExecutor | RayExecutor:
    """The executor for ``--executor KIND --workers N --address ADDR``.

    Raises:
        CSHeroError: an unknown kind, a bad worker count, or Ray missing.
    """
    if kind == "serial" or (kind == "process" and workers == 1):
        return SerialExecutor()
    if kind == "process":
        return ProcessExecutor(workers)
    if kind == "ray":
        return RayExecutor(address, workers)
    raise CSHeroError(f"unknown executor '{kind}'; valid choices: {', '.join(EXECUTORS)}")
