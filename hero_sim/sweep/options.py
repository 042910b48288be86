"""A scenario's sweep settings: where its runs go, and which of them record."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from hero_sim.defaults import DEFAULT_RECORD_FIRST, DEFAULT_RUNS_DIR, EXECUTORS
from hero_sim.errors import CSHeroError

from .executors import ProcessExecutor, RayExecutor, SerialExecutor, make_executor
from .specs import recording_paths


@dataclass(frozen=True)
class SweepOptions:
    """Where the runs of a scenario go, and which of them record.

    Attributes:
        record: False records nothing (``--no-rrd``).
        rrd: the recording path instead of ``runs/<scenario>-<seed>.rrd``.
        record_first: record only the first N runs (None or -1: all; 0: none).
        executor: ``process`` (a local pool), ``ray`` or ``serial``.
        workers: parallel runs (None: the number of cores; 1: in this process).
        address: a Ray cluster address (``executor="ray"`` only).
        resume: continue a sweep from its stream, skipping finished runs.
        quiet: no progress display.

    Raises:
        CSHeroError: contradictory or out-of-range values.
    """

    record: bool = True
    rrd: str | None = None
    record_first: int | None = DEFAULT_RECORD_FIRST
    executor: str = "process"
    workers: int | None = None
    address: str | None = None
    resume: bool = False
    quiet: bool = False

    def __post_init__(self) -> None:
        if not self.record and self.rrd:
            raise CSHeroError("--rrd PATH and --no-rrd contradict each other; give one of them")
        if self.workers is not None and self.workers < 1:
            raise CSHeroError(f"--workers must be at least 1, not {self.workers}")
        if self.executor not in EXECUTORS:
            raise CSHeroError(
                f"unknown executor '{self.executor}'; valid choices: {', '.join(EXECUTORS)}"
            )
        if self.address and self.executor != "ray":
            raise CSHeroError("--address is for Ray clusters; add --executor ray")
        if self.record_first is not None and self.record_first < -1:
            raise CSHeroError(
                f"--record-first must be -1 (all), 0 (none) or a count, not {self.record_first}"
            )

    def make_executor(self) -> SerialExecutor | ProcessExecutor | RayExecutor:
        return make_executor(self.executor, self.workers, self.address)

    def recording_paths(
        self, keys: Sequence[str], scenario: str, seed: int, runs_dir: str | Path = DEFAULT_RUNS_DIR
    ) -> list[Path | None]:
        return recording_paths(
            keys,
            scenario,
            seed,
            rrd=self.rrd,
            record=self.record,
            record_first=self.record_first,
            runs_dir=runs_dir,
        )
