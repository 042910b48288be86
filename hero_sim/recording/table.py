"""Rerun recordings of table-driven runs (the simple example, the synthetic domain).

These runs have no robot and no scene, so a recording holds what the learner did: an
event log of every measurement (value, cost), prediction and attempt, and the plots of
cumulative errors, cost per object and library size, on the ``object`` timeline and on
a ``sim_time`` timeline that is the run's cumulated cost. The events are made from the
run's records after it finished, through the same observer as robot runs.
"""

from __future__ import annotations

from pathlib import Path

from cslearn.runs import RunResult
from hero_sim import events as ev
from hero_sim.recording.writer import RerunRecorder


def record_run(
    path: str | Path, scenario: str, seed: int, result: RunResult, run_index: int = 0
) -> Path:
    """Write ``result`` (one learner's run) to the recording ``path``; returns the path."""
    recorder = RerunRecorder(path, scenario, seed, run_index=run_index)
    try:
        recorder(
            ev.RunStarted(
                scenario=scenario,
                learner=result.learner,
                run_index=run_index,
                seed=seed,
                objects=[r.name for r in result.records],
                body_names=[],
            )
        )
        clock, errors = 0.0, 0
        for r in result.records:
            recorder(
                ev.ObjectStarted(index=r.index - 1, slug=r.name, sim_time=clock, cost_so_far=clock)
            )
            for m in r.measurements:
                clock += m.cost
                recorder(
                    ev.Measured(
                        sim_time=clock,
                        feature=m.feature,
                        value=m.value,
                        cost=m.cost,
                        revealed=dict(m.revealed),
                    )
                )
            if r.predicted is None:
                recorder(ev.Predicted(sim_time=clock, label=None, attempt_number=1))
            for k, a in enumerate(r.attempts):
                if k or r.predicted is not None:
                    recorder(ev.Predicted(sim_time=clock, label=a.label, attempt_number=k + 1))
                clock += a.cost
                recorder(
                    ev.GraspAttempted(
                        sim_time=clock, label=a.label, success=a.success, cause=a.cause, cost=a.cost
                    )
                )
            errors += r.error
            recorder(
                ev.ObjectFinished(
                    index=r.index - 1,
                    slug=r.name,
                    sim_time=clock,
                    correct=not r.error,
                    cost=r.cost,
                    cumulative_errors=errors,
                    library_size=r.library_size,
                )
            )
        recorder(
            ev.RunFinished(
                learner=result.learner,
                run_index=run_index,
                converged=result.converged,
                summary=result.metrics(),
            )
        )
    finally:
        recorder.close()
    return Path(path)
