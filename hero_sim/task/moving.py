"""Where the robot's base stands in front of one object, and what moving costs.

A :class:`Navigator` knows what overhead vision saw of the object (where it is, its axis,
its silhouette), where the base stands now, and every move it made. Poses come from
:func:`hero_sim.robot.motion.stand_pose`, move times from
:func:`hero_sim.robot.motion.move_cost` (memoised on the run's environment: many
presentations of an object ask the same moves).
"""

from __future__ import annotations

from collections.abc import Iterable

from hero_sim import events as ev
from hero_sim.robot import motion
from hero_sim.task.environment import RobotEnvironment
from hero_sim.task.knowledge import ObjectKnowledge, WorldState
from hero_sim.units import in_to_m

Pose = tuple[float, float, float]  # base x, y (m), yaw (rad), world frame

_MOVES_KEPT = 200_000  # memoised moves per run before the memo starts afresh


class Navigator:
    """The base in front of one object: its pose, its moves and what they cost.

    Args:
        env: the run's environment (its move memo, clock and observer).
        k: what vision saw of the object.
        stands: the memo of base poses to use (shared by presentations of a nominal state).
    """

    def __init__(self, env: RobotEnvironment, k: ObjectKnowledge, stands: dict):
        self.env = env
        self.pose: Pose = (0.0, 0.0, 0.0)
        self.position = ""
        self.moves: list[dict] = []
        self.see(k, stands)

    def see(self, k: ObjectKnowledge, stands: dict) -> None:
        """The object as vision (re-)located it: poses are worked out from there on."""
        self.k = k
        self._obstacle = motion.obstacle_of(k)
        self._stands = stands

    def start(self, d_in: float, theta: float) -> None:
        """Stand at the start: ``d_in`` inches from the object's centre along ``theta``."""
        self.pose = self.stand(in_to_m(d_in) - self.k.near_face(theta), theta)
        self.position = f"{d_in:g}in,{theta:g}deg (start)"

    def stand(self, beyond_face_m: float, theta: float) -> Pose:
        """The base pose with the sonar ``beyond_face_m`` beyond the near face along theta."""
        key = (beyond_face_m, theta)
        pose = self._stands.get(key)
        if pose is None:
            pose = self._stands[key] = tuple(motion.stand_pose(self.k, beyond_face_m, theta))
        return pose

    def at_position(self, d_in: float, theta: float) -> Pose:
        """The base pose of sensing position ``(d_in, theta)``."""
        return self.stand(in_to_m(d_in), theta)

    def between(self, here: Pose, target: Pose) -> float:
        """Seconds the base needs from ``here`` to ``target`` (memoised)."""
        if here == target:
            return 0.0  # already standing there
        key = (self._obstacle, here, target)
        seconds = self.env.moves.get(key)
        if seconds is None:
            seconds = float(motion.move_cost(here, target, self._obstacle).seconds)
            if len(self.env.moves) > _MOVES_KEPT:
                self.env.moves.clear()
            self.env.moves[key] = seconds
        return seconds

    def seconds_to(self, target: Pose) -> float:
        return self.between(self.pose, target)

    def nearest(self, thetas: Iterable[int], distance_in: float) -> int:
        """Of approach orientations ``thetas``, the one whose position at ``distance_in``
        the base reaches soonest."""
        return min(thetas, key=lambda t: self.seconds_to(self.stand(in_to_m(distance_in), t)))

    def move(self, target: Pose, label: str, state: WorldState) -> float:
        """Drive to ``target`` (the position named ``label``): logged, charged on the run's
        clock and announced; returns its seconds."""
        seconds = self.seconds_to(target)
        env = self.env
        if seconds > 0:
            self.moves.append({"from": self.position, "to": label, "seconds": seconds})
            if env.observer is not None and env.frames is not None:
                env.observer(
                    ev.Moved(
                        sim_time=env.clock,
                        from_pose=self.pose,
                        to_pose=target,
                        seconds=seconds,
                        label=label,
                    )
                )
                env.frames.move(env.world_at(state), self.pose, target, env.clock, seconds)
            env.clock += seconds
        self.pose, self.position = target, label
        return seconds
