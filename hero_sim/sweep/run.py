"""Run a sweep: send its specs to an executor, stream each finished run, resume.

A run is executed by a top-level function ``fn(spec) -> dict`` whose result is
JSON-serialisable. :func:`run_sweep` sends the specs to an executor
(:mod:`.executors`) and appends each finished run to a JSON-lines file as soon as it
arrives (:mod:`.stream`). ``resume=True`` skips the keys already in the file.

Results are returned in spec order whatever the completion order, and are always the
JSON round trip of what ``fn`` returned, so fresh, resumed, serial and parallel sweeps
return equal values. A run that fails with a programming error raises
:class:`SweepRunError` (defined with the executors, which raise it too when a worker
process dies).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from hero_sim.errors import CSHeroError

from .executors import ProcessExecutor, RayExecutor, RunFailure, SerialExecutor, SweepRunError
from .identity import sweep_identity
from .progress import Progress
from .stream import StreamWriter, read_stream


def run_sweep(
    specs: Sequence[Any],
    fn: Callable[[Any], dict],
    executor: SerialExecutor | ProcessExecutor | RayExecutor | None = None,
    jsonl_path: str | Path | None = None,
    *,
    resume: bool = False,
    progress: bool = True,
    on_result: Callable[[Any, dict], None] | None = None,
    sweep: Mapping[str, Any] | None = None,
    progress_stream=None,
) -> list[dict]:
    """Run every spec, stream each finished run to ``jsonl_path``, return results in order.

    Args:
        specs: the runs; each has a unique ``key`` (str) and pickles. Specs with an
            ``n_objects`` attribute let the progress bar count objects.
        fn: a top-level function ``fn(spec) -> dict`` (JSON-serialisable); it may call
            :func:`report_objects` as objects finish.
        executor: where the runs go (default: a :class:`ProcessExecutor`).
        jsonl_path: the JSON-lines stream; None keeps results in memory only.
        resume: skip runs already in ``jsonl_path`` (their stored results are returned);
            without it the file is started afresh.
        progress: draw the progress bar on stderr (False for ``--quiet``).
        on_result: called in this process as ``on_result(spec, result)`` after each new
            run is stored (not for resumed ones).
        sweep: the identity written in the header and checked on resume (default:
            scenario and seed of the specs, see :func:`sweep_identity`).
        progress_stream: where the bar is drawn (default stderr).

    Returns:
        One result per spec, in spec order.

    Raises:
        CSHeroError: a run raised a CSHeroError (its message), the file belongs to
            another sweep or is corrupt, or an executor problem a user can fix.
        SweepRunError: a run failed with a programming error (the worker's traceback).
    """
    specs = list(specs)
    keys = [s.key for s in specs]
    if len(set(keys)) != len(keys):
        dup = sorted({k for k in keys if keys.count(k) > 1})
        raise ValueError(f"sweep keys must be unique; repeated: {', '.join(dup)}")
    identity = dict(sweep) if sweep is not None else sweep_identity(specs)
    executor = executor if executor is not None else ProcessExecutor()

    stored: dict[str, dict] = {}
    stream = None
    if jsonl_path is not None:
        path = Path(jsonl_path)
        resume_from = None
        if resume and path.exists():
            _, stored, resume_from = read_stream(path, identity, keys)
        stream = StreamWriter(path, identity, resume_from)
    results: dict[str, dict] = {k: row["result"] for k, row in stored.items() if k in keys}
    todo = [s for s in specs if s.key not in results]
    bar = _progress_bar(specs, results, progress, progress_stream)
    runs = executor.run(fn, todo, bar.objects) if todo else iter(())
    try:
        if todo:
            bar.draw(force=True)
            for i, (seconds, result) in runs:
                spec = todo[i]
                results[spec.key] = _store(spec, seconds, result, stream)
                bar.run_done(spec.key, _objects_of(results[spec.key], None, default=None))
                if on_result is not None:
                    on_result(spec, results[spec.key])
    finally:
        # Close the executor's generator now (not when the traceback is freed), so a
        # pool's workers stop as soon as the sweep does.
        close = getattr(runs, "close", None)
        if close is not None:
            close()
        bar.close()
        if stream is not None:
            stream.close()
    return [results[k] for k in keys]


def _progress_bar(
    specs: Sequence[Any], results: Mapping[str, Any], enabled: bool, stream: Any
) -> Progress:
    """The bar of a sweep of ``specs`` of which ``results`` are done already."""
    counts = [getattr(s, "n_objects", None) for s in specs]
    known = [c for c in counts if isinstance(c, int)]
    objects_total = sum(known) if specs and len(known) == len(counts) else None
    objects_done = sum(
        _objects_of(results[s.key], getattr(s, "n_objects", None)) or 0
        for s in specs
        if s.key in results
    )
    return Progress(
        len(specs), len(results), objects_total, objects_done, stream=stream, enabled=enabled
    )


def _store(spec: Any, seconds: float, result: Any, stream: StreamWriter | None) -> dict:
    """A finished run's result as stored (the JSON round trip), appended to the stream."""
    if isinstance(result, RunFailure):
        raise _failure_error(result)
    if stream is not None:
        return stream.append(spec.key, seconds, result)["result"]
    return json.loads(json.dumps(result))


def _objects_of(result: Any, expected: int | None, default: int | None = 0) -> int | None:
    """Objects a finished run covered: its result's ``objects`` count if it has one."""
    if isinstance(result, dict):
        n = result.get("objects", result.get("n_objects"))
        if isinstance(n, int):
            return n
        if isinstance(n, list):
            return len(n)
    return expected if expected is not None else default


def _failure_error(failure: RunFailure) -> Exception:
    if failure.user_error:
        return CSHeroError(f"run {failure.key}: {failure.message}")
    return SweepRunError(
        f"run {failure.key} failed with {failure.type_name}: "
        f"{failure.message}\n--- worker traceback ---\n{failure.trace}"
    )
