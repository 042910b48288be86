"""Grasp motions for a recording: the body frames of simulated grasps.

A grasp simulated live hands its frames to a recorder as it runs. A memoised grasp (the
nominal memo where nothing varies) has no frames of its own: :class:`Replays` simulates
it again once with a recorder, checks the replay against the record (physics is
deterministic, so a mismatch is an error, never something to paper over) and keeps the
frames for later attempts from the same state.
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from typing import Any

import numpy as np

from hero_sim import events as ev
from hero_sim.grasping.controllers import GraspOutcome
from hero_sim.task.knowledge import GraspRecord

#: One body frame of a grasp: (simulated seconds since its start, body positions, quats).
Frame = tuple[float, np.ndarray, np.ndarray]


def frame_recorder(ids: list[int], frames: list[Frame]) -> Callable[[Any], None]:
    """An ``on_frame(data)`` hook that appends the bodies ``ids`` of each step to ``frames``."""

    def on_frame(data: Any) -> None:
        frames.append((float(data.time), data.xpos[ids].copy(), data.xquat[ids].copy()))

    return on_frame


def emit_frames(observer: ev.Observer, clock: float, frames: list[Frame]) -> None:
    """Hand a grasp's frames to ``observer``, on the run's clock from ``clock`` on."""
    for t, xpos, xquat in frames:
        observer(ev.BodyFrame(sim_time=clock + t, xpos=xpos, xquat=xquat))


class Replays:
    """The frames of memoised grasps, each simulated again once (see the module doc)."""

    def __init__(self) -> None:
        self._trajectories: dict[Hashable, list[Frame]] = {}

    def frames(
        self,
        key: Hashable,
        record: GraspRecord,
        simulate: Callable[[Callable[[Any], None]], GraspOutcome],
        ids: list[int],
        what: str,
    ) -> list[Frame]:
        """The frames of the grasp ``key`` (its full starting state) that ended as
        ``record``; ``simulate(on_frame)`` replays it when it has not been replayed yet."""
        trajectory = self._trajectories.get(key)
        if trajectory is None:
            trajectory = []
            out = simulate(frame_recorder(ids, trajectory))
            if (record.success, record.cause) != (bool(out.success), out.cause or ""):
                raise RuntimeError(f"replay of {what} disagrees with the recorded outcome")
            self._trajectories[key] = trajectory
        return trajectory
