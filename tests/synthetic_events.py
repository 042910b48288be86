"""A synthetic stream of run events with the shape and size of a real robot run.

Observers (the Rerun recorder, progress displays) are benchmarked and tested against it
without compiling a MuJoCo scene. Nothing here is physics: the numbers are random draws
from a seeded generator, sized like a real run (bodies, pings per procedure, rays per
ping, frames per grasp).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from hero_sim import events as ev
from hero_sim.world.visual_meshes import box_mesh

ROBOT_BODIES = (
    "base",
    "torso",
    "shoulder",
    "upper_arm",
    "elbow",
    "forearm",
    "wrist",
    "sonar_mount",
    "gripper",
    "left_finger",
    "right_finger",
)


@dataclass(frozen=True)
class SyntheticRunSize:
    """How big the synthetic run is (defaults: a realistic full run)."""

    objects: int = 20
    procedures: int = 10  # sensing procedures per object
    pings: int = 80  # pings per procedure
    rays: int = 30  # rays per ping
    frames_per_move: int = 20  # body frames while the base moves
    frames_per_grasp: int = 200  # body frames of one grasp simulation
    image_size: int = 64  # overhead image side (pixels)


def cylinder_mesh(radius: float, height: float, segments: int = 48):
    """A closed cylinder standing on z = 0, as (vertices, faces)."""
    a = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    ring = np.stack([radius * np.cos(a), radius * np.sin(a)], axis=1)
    v = np.vstack(
        [
            np.c_[ring, np.zeros(segments)],
            np.c_[ring, np.full(segments, height)],
            [[0, 0, 0], [0, 0, height]],
        ]
    )
    i = np.arange(segments)
    j = (i + 1) % segments
    bottom, top = 2 * segments, 2 * segments + 1
    f = np.vstack(
        [
            np.c_[i, j, j + segments],
            np.c_[i, j + segments, i + segments],
            np.c_[np.full(segments, bottom), j, i],
            np.c_[np.full(segments, top), i + segments, j + segments],
        ]
    )
    return v, f


def synthetic_events(
    size: SyntheticRunSize = SyntheticRunSize(), seed: int = 0, scenario: str = "synthetic"
) -> Iterator[ev.Event]:
    """Yield the events of one synthetic run, in the order a runner emits them."""
    rng = np.random.default_rng(seed)
    bodies = (*ROBOT_BODIES, "object")
    nbody = len(bodies)
    slugs = [f"object-{k % 7}" for k in range(size.objects)]
    yield ev.RunStarted(
        scenario=scenario,
        learner="cs-id3",
        run_index=0,
        seed=seed,
        objects=slugs,
        body_names=bodies,
        meshes={b: box_mesh((0.05, 0.04, 0.03)) for b in ROBOT_BODIES}
        | {"waste_box": box_mesh((0.2, 0.2, 0.15))},
    )
    t = 0.0
    cost_so_far = 0.0
    errors = 0
    xpos = rng.normal(scale=0.3, size=(nbody, 3))
    xquat = np.tile([1.0, 0.0, 0.0, 0.0], (nbody, 1))

    def frame():
        nonlocal xpos
        xpos = xpos + rng.normal(scale=0.002, size=xpos.shape)
        return ev.BodyFrame(sim_time=t, xpos=xpos.copy(), xquat=xquat.copy())

    for k, slug in enumerate(slugs):
        start_cost = cost_so_far
        yield ev.ObjectStarted(
            index=k,
            slug=slug,
            sim_time=t,
            cost_so_far=cost_so_far,
            meshes={"object": cylinder_mesh(0.033, 0.12)},
        )
        yield ev.VisionImage(
            sim_time=t,
            image=rng.uniform(0, 0.12, (size.image_size, size.image_size)),
            extent=(-0.3, 0.3, -0.3, 0.3),
            center=tuple(rng.normal(scale=0.01, size=2)),
            axis_deg=float(rng.uniform(0, 360)),
        )
        yield ev.TreeSnapshot(
            object_index=k,
            text="Upright?@16in,0deg\n  = yes: Top-Hole?@6in,90deg",
            nodes=[
                {"id": "n0", "label": "Upright?@16in,0deg", "kind": "test"},
                {"id": "n1", "label": "Top-Hole?@6in,90deg", "kind": "test"},
                {"id": "n2", "label": "Pinch@6in,*", "kind": "leaf"},
            ],
            edges=[
                {"source": "n0", "target": "n1", "label": "yes, move 12.0 s"},
                {"source": "n1", "target": "n2", "label": "no, move 0.0 s"},
            ],
        )
        for p in range(size.procedures):
            pose0 = tuple(rng.normal(size=3))
            pose1 = tuple(rng.normal(size=3))
            move_s = float(rng.uniform(5, 50))
            for _ in range(size.frames_per_move):
                t += move_s / size.frames_per_move
                yield frame()
            yield ev.Moved(
                sim_time=t,
                from_pose=pose0,
                to_pose=pose1,
                seconds=move_s,
                label=f"to 16in,{p * 30}deg",
            )
            name = f"H-Sweep-1@16in,{p * 30}deg"
            for _ in range(size.pings):
                t += 0.05
                yield frame()
                d = rng.normal(size=(size.rays, 3))
                d /= np.linalg.norm(d, axis=1, keepdims=True)
                dist = np.where(
                    rng.uniform(size=size.rays) < 0.6, rng.uniform(0.1, 0.5, size.rays), -1.0
                )
                hits = dist[dist >= 0]
                yield ev.PingRecord(
                    sim_time=t,
                    procedure=name,
                    origin=xpos[7].copy(),
                    directions=d,
                    distances=dist,
                    echo_range=float(hits.min()) if hits.size else None,
                )
            cost = float(rng.uniform(1, 10))
            cost_so_far += cost + move_s
            yield ev.Measured(
                sim_time=t,
                feature=f"Top-Hole?@6in,{p * 30}deg",
                value=bool(rng.uniform() < 0.5),
                cost=cost,
            )
        yield ev.Predicted(sim_time=t, label="Pinch@6in,*", attempt_number=1)
        for _ in range(size.frames_per_grasp):
            t += 0.01
            yield frame()
        success = bool(rng.uniform() < 0.7)
        yield ev.GraspAttempted(
            sim_time=t,
            label="Pinch@6in,*",
            success=success,
            cause="lifted" if success else "slipped",
            cost=20.0,
        )
        cost_so_far += 20.0
        errors += not success
        yield ev.ObjectFinished(
            index=k,
            slug=slug,
            sim_time=t,
            correct=success,
            cost=cost_so_far - start_cost,
            cumulative_errors=errors,
            library_size=k + 1,
        )
    yield ev.RunFinished(
        learner="cs-id3",
        run_index=0,
        converged=False,
        summary={"errors": errors, "cost": cost_so_far},
    )
