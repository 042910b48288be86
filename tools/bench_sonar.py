"""Benchmark of the sensing layer: prints figures, asserts nothing.

    python tools/bench_sonar.py [--repeats N] [--object SLUG] [--quick]

Prints, in one run:

* ray casting, side by side on the 16 oz tumbler (384-face mesh) and the 11x9x12 box
  (12 faces), from 0.5 m away at the sonar's height: rays per second of the Embree
  engine (``raycast.multi_ray``), of bare ``mj_multiRay``, and of ``sonar.ping`` with
  each engine; for a ping's 81 rays per call and for 8100 rays per call (the engine's
  own rate, per-call overhead spread out); and the bare ``embreex`` call;
* the wall time of one H-Sweep-1 deg with all its pings, best and median, with both
  engines (goal: 16 oz tumbler at 6 in, at most 4 ms median), at every sensing distance
  for a small and a large object;
* per procedure on the 16 oz tumbler (noise on, Embree): CPU per instance, its pings and
  rays, the effective rays per second within the procedure against one bare ``embreex``
  call on exactly those rays, and the work per ping beyond that call (``--procedures``:
  this table alone);
* unless ``--quick``: overhead vision, a full 72-feature tour, and the moving-cost
  calibration (the tour's moving seconds over the whole catalog and the figure-12 move).

``--kinematics`` instead times the forward kinematics of a batch of robot poses: the numpy
chain (all poses at once) against ``mj_kinematics`` once per pose.

``--run SCENARIO`` instead times the run phase of a robot scenario's first cs-id3 run (its
physics prepared first, as ``tools/bench_robot.py`` does) and counts its procedure
instances and pings, with the CPU time spent inside them (sensing alone: the run phase
also holds the learner, moving costs and, where execution noise is on and grasps are no
longer prepared up front, live grasp physics); it uses only APIs that main has too, so that
``PYTHONPATH=/path/to/main python tools/bench_sonar.py --run expanded`` measures main::

    python tools/bench_sonar.py --run expanded

``--against DIR --repeat N`` is before and after in one run: N run phases in fresh
processes with this checkout's code alternating with N importing the checkout at ``DIR``
(this, the other, this, ...); it prints every run, both medians and their ratios::

    python tools/bench_sonar.py --run expanded --against ../old-checkout --repeat 3

``--procedures --against DIR --repeat N`` alternates the per-procedure table the same way;
``--whole heavy|expanded --against DIR --repeat N`` times whole ``cshero`` processes (CPU
of the process and its workers, and wall): ``heavy`` is the sensing-heavy run (ID3, which
measures all 72 features of every object, on 30 presentations of six catalog objects,
with sonar noise: :data:`SENSING_HEAVY`), ``expanded`` is ``cshero run expanded --workers
2``, each checkout on its own bundled scenario::

    python tools/bench_sonar.py --procedures --against ../old-checkout --repeat 3
    python tools/bench_sonar.py --whole heavy --against ../old-checkout --repeat 3

The machine is shared: figures are best-of and median-of-N of wall time, and the median
of this thread's CPU time (which other jobs on the machine do not inflate); compare
engines within one run.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ENGINES = ("embree", "mujoco")


def _times(fn, repeats: int) -> tuple[list[float], list[float]]:
    """Wall and CPU (this thread) seconds of ``repeats`` calls of ``fn``."""
    wall, cpu = [], []
    for _ in range(repeats):
        c0, t0 = time.thread_time(), time.perf_counter()
        fn()
        wall.append(time.perf_counter() - t0)
        cpu.append(time.thread_time() - c0)
    return wall, cpu


def _rate(fn, rays_per_call: int, calls: int, rounds: int = 7) -> tuple[float, float, float]:
    """Rays per second of ``fn`` over ``rounds`` rounds of ``calls``: best and median by
    wall time, median by CPU time."""
    wall, cpu = _times(lambda: [fn() for _ in range(calls)], rounds)
    n = rays_per_call * calls
    return n / min(wall), n / statistics.median(wall), n / statistics.median(cpu)


def ray_rates(slug: str, repeats: int) -> None:
    from hero_sim.senses import raycast, sonar, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    world = World(get_object(slug))
    m, d = world.model, world.data
    sighting = vision.observe(world, keep_images=False)
    origin = np.array([sighting.center[0] - 0.5, sighting.center[1], 0.05])
    axis = np.array([1.0, 0.0, 0.0])
    rng = np.random.default_rng(0)
    ping_dirs = sonar.BEAM.cone() @ sonar.beam_frame(axis).T
    # 8100 rays: 100 beams spread over the object's face.
    yaws = np.radians(np.linspace(-6, 6, 10))
    pitches = np.radians(np.linspace(-4, 6, 10))
    big = np.vstack(
        [
            sonar.BEAM.cone() @ sonar.beam_frame([np.cos(y), np.sin(y), np.sin(p)]).T
            for y in yaws
            for p in pitches
        ]
    )
    groups, cutoff = sonar.SONAR_GROUPS, sonar.BEAM.max_range_in * 0.0254
    h = raycast.multi_ray(m, d, origin, big, groups, 1, -1, cutoff)
    obj = int(m.geom("object_visual").id)
    faces = int(m.mesh_facenum[m.geom_dataid[obj]])
    print(
        f"\n{slug} ({faces} faces), rays from 0.5 m at 5 cm height; "
        f"{np.mean(h.geom == obj):.0%} of the 8100 rays hit the object\n"
        "  (M rays/s: wall best / wall median / CPU median; us per call at the CPU median)"
    )
    calls = max(50, repeats * 10)
    c = raycast.caster(m, groups)
    built = c.scene(d, m)
    o32 = np.repeat(origin[None].astype(np.float32), len(ping_dirs), axis=0)
    d32 = ping_dirs.astype(np.float32)
    rows = [
        ("bare embreex call, 81 rays", lambda: built.scene.run(o32, d32), 81, calls),
    ]
    for engine in ENGINES:
        name = "Embree multi_ray" if engine == "embree" else "mj_multiRay    "
        rows += [
            (
                f"{name}, 81 rays/call",
                lambda e=engine: raycast.multi_ray(
                    m, d, origin, ping_dirs, groups, 1, -1, cutoff, engine=e
                ),
                81,
                calls,
            ),
            (
                f"{name}, 8100 rays/call",
                lambda e=engine: raycast.multi_ray(
                    m, d, origin, big, groups, 1, -1, cutoff, engine=e
                ),
                8100,
                max(3, calls // 50),
            ),
        ]
    for engine in ENGINES:
        rows.append(
            (
                f"sonar.ping ({engine}, noise on)",
                lambda e=engine: sonar.ping(m, d, origin, axis, rng, engine=e),
                sonar.BEAM.n_rays,
                calls,
            )
        )
    results = {}
    for label, fn, n, k in rows:
        fn()
        best, med, cpu = _rate(fn, n, k)
        results[label] = cpu
        print(
            f"  {label:34s} {best / 1e6:6.2f} / {med / 1e6:6.2f} / {cpu / 1e6:6.2f}"
            f"  ({n / cpu * 1e6:7.1f} us/call)"
        )
    e81 = results["Embree multi_ray, 81 rays/call"]
    j81 = results["mj_multiRay    , 81 rays/call"]
    pe, pj = results["sonar.ping (embree, noise on)"], results["sonar.ping (mujoco, noise on)"]
    e8k = results["Embree multi_ray, 8100 rays/call"]
    j8k = results["mj_multiRay    , 8100 rays/call"]
    print(
        f"  Embree / mj_multiRay (CPU): {e81 / j81:.1f}x at 81 rays, {e8k / j8k:.1f}x at 8100;"
        f" sonar.ping {pe / pj:.1f}x"
    )


def sweeps(slugs, repeats: int) -> None:
    from hero_sim.senses import procedures, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    print(
        f"\nH-Sweep-1 deg, noise on (ms per sweep over {repeats} runs: "
        "wall best / wall median / CPU median)"
    )
    rng = np.random.default_rng(0)
    saved = os.environ.get("HERO_SIM_RAYS")
    try:
        for slug in slugs:
            world = World(get_object(slug))
            sighting = vision.observe(world, keep_images=False)
            for dist in (6, 16, 24):
                line = f"  {slug:22s} {dist:2d} in:"
                for engine in ENGINES:
                    os.environ["HERO_SIM_RAYS"] = engine

                    def sweep(world=world, dist=dist, sighting=sighting):
                        return procedures.run_procedure(
                            world, "H-Sweep-1", dist, 0, sighting=sighting, rng=rng
                        )

                    n = len(sweep().pings)
                    wall, cpu = _times(sweep, repeats)
                    line += (
                        f"  {engine} {min(wall) * 1e3:5.2f} / {statistics.median(wall) * 1e3:5.2f}"
                        f" / {statistics.median(cpu) * 1e3:5.2f}"
                    )
                print(f"{line}   ({n} pings)")
    finally:
        if saved is None:
            os.environ.pop("HERO_SIM_RAYS", None)
        else:
            os.environ["HERO_SIM_RAYS"] = saved


#: The procedures of the per-procedure table, on the 16 oz tumbler (and where they run).
PROCEDURE_CASES = (
    ("H-Sweep-1", 6),
    ("H-Sweep-5", 6),
    ("V-Sweep-1", 6),
    ("V-Sweep-5", 6),
    ("S-Sweep-1", 6),
    ("H-Scan-0.3", 6),
    ("D-Scan-0.3", 6),
    ("H-Sweep-1", 24),
)


def procedure_figures(slug: str, repeats: int) -> list[dict]:
    """Per procedure instance (noise on, Embree): CPU seconds (median of ``repeats``), its
    pings and rays, and one bare ``embreex`` call on exactly those rays (the pings' cones
    from their origins), CPU median of as many calls. Uses only APIs every checkout of
    the project has (``run_procedure``, ``Ping``, ``raycast.caster``)."""
    import mujoco

    from hero_sim.senses import procedures, raycast, sonar, vision
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    os.environ["HERO_SIM_RAYS"] = "embree"
    world = World(get_object(slug))
    sighting = vision.observe(world, keep_images=False)
    rng = np.random.default_rng(0)
    out = []
    for name, dist in PROCEDURE_CASES:

        def run(name=name, dist=dist):
            return procedures.run_procedure(world, name, dist, 0, sighting=sighting, rng=rng)

        r = run()
        _, cpu = _times(run, repeats)
        origins = np.concatenate([np.repeat(p.origin[None], len(p.directions), 0) for p in r.pings])
        dirs = np.concatenate([p.directions for p in r.pings])
        mujoco.mj_kinematics(world.model, world.data)
        built = raycast.caster(world.model, sonar.SONAR_GROUPS).scene(world.data, world.model)
        o32, d32 = origins.astype(np.float32), dirs.astype(np.float32)
        _, bare = _times(lambda b=built, o=o32, d=d32: b.scene.run(o, d), max(repeats, 20))
        out.append(
            {
                "procedure": name,
                "distance_in": dist,
                "pings": len(r.pings),
                "rays": len(dirs),
                "cpu_s": statistics.median(cpu),
                "bare_s": statistics.median(bare),
            }
        )
    return out


def print_procedures(rows: list[dict], label: str = "") -> None:
    print(
        f"\nProcedures on the 16 oz tumbler, noise on, Embree{label} (CPU medians): effective "
        "rays/s within the procedure against one bare embreex call on the same rays, and "
        "the work per ping beyond that call"
    )
    for r in rows:
        eff, bare = r["rays"] / r["cpu_s"], r["rays"] / r["bare_s"]
        beyond = (r["cpu_s"] - r["bare_s"]) / r["pings"] * 1e6
        print(
            f"  {r['procedure']:10s} {r['distance_in']:2d} in: {r['cpu_s'] * 1e3:6.2f} ms, "
            f"{r['pings']:3d} pings, {r['rays']:5d} rays; {eff / 1e6:5.2f} M rays/s against "
            f"{bare / 1e6:5.2f} bare ({bare / eff:4.1f}x below); {beyond:5.0f} us per ping beyond"
        )


def rest(slug: str, repeats: int) -> None:
    from hero_sim.robot import motion
    from hero_sim.senses import procedures, vision
    from hero_sim.world.catalog import CATALOG, get_object
    from hero_sim.world.scene import World

    rng = np.random.default_rng(0)
    world = World(get_object(slug))
    sighting = vision.observe(world, keep_images=False)
    t, _ = _times(lambda: vision.observe(world), max(3, repeats // 4))
    print(
        f"\nOverhead vision (room image + fine window): {min(t) * 1e3:.0f} / "
        f"{statistics.median(t) * 1e3:.0f} ms"
    )
    t0 = time.perf_counter()
    tour = procedures.measure_all(world, sighting=sighting, rng=rng)
    wall = time.perf_counter() - t0
    pings = sum(len(r.pings) for r in tour.results)
    print(
        f"Full tour of {slug} (72 features, noise on): {wall:.2f} s wall, {pings} pings; "
        f"costs {tour.sensing_seconds:.0f} s sensing + {tour.moving_seconds:.0f} s moving "
        f"= {tour.seconds:.0f} s"
    )
    tours, fig12 = [], []
    for s in CATALOG:
        seen = vision.observe(World(get_object(s)), keep_images=False)
        tours.append(motion.tour_cost(seen).seconds)
        fig12.append(motion.position_move_cost(seen, (35, 250), (26, 270)).seconds)
    print(
        f"\nMoving cost of the calibration tour over {len(tours)} catalog objects: "
        f"mean {np.mean(tours):.0f} s (min {min(tours):.0f}, max {max(tours):.0f}); paper ~840 s"
    )
    print(
        f"Figure 12 move (35 in, 250 deg) -> (26 in, 270 deg): mean {np.mean(fig12):.1f} s; "
        "paper ~53 s"
    )
    print(
        f"Speeds: drive {motion.DRIVE_IN_PER_S} in/s, turn {motion.TURN_DEG_PER_S} deg/s, "
        f"localisation {motion.LOCALISE_S} s per move"
    )


def run_phase(scenario: str, json_out: str | None = None) -> None:
    import hero_sim
    from hero_sim.scenarios import load_scenario
    from hero_sim.scenarios.robot import execute_run, prepare_knowledge
    from hero_sim.senses import procedures
    from hero_sim.task.runner import plan_runs

    sc = load_scenario(scenario)
    t0 = time.perf_counter()
    knowledge = prepare_knowledge(sc)
    prepared = time.perf_counter() - t0
    # A checkout from before the task layer had its own spec takes the scenario itself.
    task = sc.task() if hasattr(sc, "task") else sc
    spec = plan_runs(task, [sc.learners[0]], sc.seed, knowledge)[0]
    count = {"procedures": 0, "pings": 0, "cpu": 0.0}
    real = procedures.run_procedure

    def counted(*a, **k):
        c0 = time.process_time()
        r = real(*a, **k)
        count["cpu"] += time.process_time() - c0
        count["procedures"] += 1
        count["pings"] += len(r.pings)
        return r

    procedures.run_procedure = counted  # the probe calls it through the module
    try:
        c0 = time.process_time()
        out = execute_run(spec)
        cpu = time.process_time() - c0
    finally:
        procedures.run_procedure = real
    n, k = max(1, count["pings"]), max(1, count["procedures"])
    print(f"{scenario} run phase, code from {Path(hero_sim.__file__).parent}")
    print(
        f"  physics prepared in {prepared:.1f} s; run: {out['wall_seconds']:.1f} s wall, "
        f"{cpu:.1f} s CPU; {out['objects']} objects, {count['procedures']} procedure "
        f"instances, {count['pings']} pings"
    )
    print(f"  CPU per ping {1e6 * cpu / n:.0f} us, per procedure instance {1e3 * cpu / k:.1f} ms")
    sensing = count["cpu"]
    print(
        f"  sensing alone (inside run_procedure): {sensing:.1f} s CPU "
        f"({sensing / max(cpu, 1e-9):.0%} of the run), per ping {1e6 * sensing / n:.0f} us, "
        f"per procedure instance {1e3 * sensing / k:.1f} ms"
    )
    if json_out:
        figures = {
            "code": str(Path(hero_sim.__file__).parent),
            "prepared_s": prepared,
            "wall_s": out["wall_seconds"],
            "cpu_s": cpu,
            "sensing_cpu_s": sensing,
            "objects": out["objects"],
            "procedures": count["procedures"],
            "pings": count["pings"],
        }
        Path(json_out).write_text(json.dumps(figures))


def run_phase_against(scenario: str, other: str, repeat: int) -> None:
    """``repeat`` run phases of this checkout alternating with as many of ``other``'s,
    each in a fresh process; prints each run, both medians and the ratios."""
    runs: dict[str, list[dict]] = {"this": [], "other": []}
    this = Path(__file__).resolve().parents[1]  # this script's checkout, whatever is installed
    for _ in range(repeat):
        for which, code in (("this", this), ("other", Path(other).resolve())):
            env = dict(os.environ)
            parts = [str(code), *filter(None, env.get("PYTHONPATH", "").split(os.pathsep))]
            env["PYTHONPATH"] = os.pathsep.join(parts)
            with tempfile.TemporaryDirectory() as tmp:
                out = Path(tmp) / "run.json"
                cmd = [sys.executable, __file__, "--run", scenario, "--json", str(out)]
                subprocess.run(cmd, check=True, env=env)
                runs[which].append(json.loads(out.read_text()))
    keys = ("wall_s", "cpu_s", "sensing_cpu_s")
    med = {w: {k: statistics.median(r[k] for r in rs) for k in keys} for w, rs in runs.items()}
    print(f"\n{scenario} run phase, {repeat} runs each, alternating (medians):")
    for w, rs in runs.items():
        r0 = rs[0]
        cpus = ", ".join(f"{r['cpu_s']:.1f}" for r in rs)
        print(
            f"  {w:5s} {r0['code']}: CPU {cpus} s "
            f"(median {med[w]['cpu_s']:.1f}), wall median {med[w]['wall_s']:.1f} s, sensing "
            f"median {med[w]['sensing_cpu_s']:.1f} s; {r0['objects']} objects, "
            f"{r0['procedures']} procedure instances, {r0['pings']} pings"
        )
    for key, what in (("cpu_s", "CPU"), ("wall_s", "wall"), ("sensing_cpu_s", "sensing CPU")):
        ratio = med["other"][key] / max(med["this"][key], 1e-9)
        print(f"  other / this, {what}: {ratio:.2f}x (above 1: this checkout is faster)")


#: The sensing-heavy run: ID3 measures all 72 features of every object (its discrimination
#: distance is infinite), 30 presentations of six catalog objects, with sonar noise.
SENSING_HEAVY = """kind = "robot"
description = "Sensing-heavy: ID3 measures all 72 features of 30 presentations of six objects"
seed = 0
learners = ["id3"]
training = ["soda-can-upright", "tumbler-16oz-lying", "closed-box-11x9x12",
            "open-box-lying-side", "coffee-cup-8oz", "soda-bottle-upright"]
orders = 1
start_distances = [35]
start_orientations = [250]
noise = true
grasp_costs = "table5"
window = 30
max_objects = 30
"""

#: Whole-process runs of ``cshero``: the sensing-heavy run, and the bundled expanded
#: experiment with two workers.
COMMANDS = {
    "heavy": ["run", "{heavy}", "--no-rrd", "--quiet"],
    "expanded": ["run", "expanded", "--workers", "2", "--no-rrd", "--quiet"],
}


def _env_for(code: Path) -> dict:
    env = dict(os.environ)
    parts = [str(code), *filter(None, env.get("PYTHONPATH", "").split(os.pathsep))]
    env["PYTHONPATH"] = os.pathsep.join(parts)
    return env


def whole_process(which: str, code: Path, tmp: Path) -> dict:
    """CPU (user + system, the process and its workers) and wall seconds of one
    ``cshero`` run of ``COMMANDS[which]`` importing the checkout at ``code``."""
    import resource

    heavy = tmp / "sensing_heavy.toml"
    heavy.write_text(SENSING_HEAVY)
    args = [a.format(heavy=heavy) for a in COMMANDS[which]]
    cmd = [sys.executable, "-c", "import sys; from hero_sim.cli import main; sys.exit(main())"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    env = _env_for(code)
    subprocess.run([*cmd, *args], check=True, env=env, cwd=tmp, stdout=subprocess.DEVNULL)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return {"code": str(code), "cpu_s": cpu, "wall_s": wall}


def procedures_child(repeats: int, json_out: str) -> None:
    Path(json_out).write_text(json.dumps(procedure_figures("tumbler-16oz-upright", repeats)))


def against(mode: str, other: str, repeat: int, repeats: int) -> None:
    """``repeat`` runs of this checkout alternating with as many of ``other``'s (this,
    the other, this, ...), each in a fresh process; every run and both medians."""
    this = Path(__file__).resolve().parents[1]  # this script's checkout, whatever is installed
    codes = {"this": this, "other": Path(other).resolve()}
    runs: dict[str, list] = {"this": [], "other": []}
    for _ in range(repeat):
        for which, code in codes.items():
            with tempfile.TemporaryDirectory() as tmp:
                if mode == "procedures":
                    out = Path(tmp) / "procedures.json"
                    cmd = [sys.executable, __file__, "--procedures", "--repeats", str(repeats)]
                    subprocess.run([*cmd, "--json", str(out)], check=True, env=_env_for(code))
                    runs[which].append(json.loads(out.read_text()))
                else:
                    runs[which].append(whole_process(mode, code, Path(tmp)))
            print(f"  ran {which} ({codes[which]})", flush=True)
    print(f"\n{mode}: {repeat} runs of each checkout, alternating; medians")
    if mode == "procedures":
        med = {}
        for which, rs in runs.items():
            rows = []
            for i, row in enumerate(rs[0]):
                rows.append(
                    {
                        **row,
                        "cpu_s": statistics.median(r[i]["cpu_s"] for r in rs),
                        "bare_s": statistics.median(r[i]["bare_s"] for r in rs),
                    }
                )
            med[which] = rows
            print_procedures(rows, f" ({which}: {codes[which]})")
        print("\n  other / this, CPU per procedure instance:")
        for a, b in zip(med["this"], med["other"]):
            print(
                f"  {a['procedure']:10s} {a['distance_in']:2d} in: {b['cpu_s'] / a['cpu_s']:.2f}x"
            )
        return
    for which, rs in runs.items():
        cpus = ", ".join(f"{r['cpu_s']:.1f}" for r in rs)
        walls = ", ".join(f"{r['wall_s']:.1f}" for r in rs)
        print(f"  {which:5s} {codes[which]}: CPU {cpus} s; wall {walls} s")
    for key, what in (("cpu_s", "CPU"), ("wall_s", "wall")):
        m = {w: statistics.median(r[key] for r in rs) for w, rs in runs.items()}
        print(
            f"  {what}: this {m['this']:.1f} s, other {m['other']:.1f} s; other / this "
            f"{m['other'] / max(m['this'], 1e-9):.2f}x (above 1: this checkout is faster)"
        )


def kinematics_figures(repeats: int) -> None:
    """Posing the robot for ``n`` sonar poses, CPU per batch (median of ``repeats``): the
    numpy chain (:class:`hero_sim.robot.chain.Chain`, all poses at once) against
    ``mj_kinematics`` once per pose with the robot geoms and sonar site copied out, as
    the sensing procedures' batches do, for batch sizes the procedures cast."""
    import mujoco

    from hero_sim.robot.chain import Chain
    from hero_sim.robot.clearance import robot_body_ids
    from hero_sim.world.catalog import get_object
    from hero_sim.world.scene import World

    world = World(get_object("tumbler-16oz-upright"))
    robot, m, d = world.robot, world.model, world.data
    lo, hi = robot.clearance.robot_span
    chain = Chain(m, robot_body_ids(m), range(lo, hi), [robot.sonar_site])
    rng = np.random.default_rng(0)
    print("\nForward kinematics of n robot poses (base, arm, fingers), CPU per batch (median):")
    for n in (10, 48, 200):
        rows = np.tile(d.qpos, (n, 1))
        for adr in robot.base_qposadr + robot.arm_qposadr:
            rows[:, adr] = rng.uniform(-1.0, 1.0, n)
        gpos, gmat = np.empty((n, hi - lo, 3)), np.empty((n, hi - lo, 9))
        site, axis = np.empty((n, 3)), np.empty((n, 3))

        def one_by_one(rows=rows, gpos=gpos, gmat=gmat, site=site, axis=axis):
            for i, row in enumerate(rows):
                d.qpos[:] = row
                mujoco.mj_kinematics(m, d)
                gpos[i], gmat[i] = d.geom_xpos[lo:hi], d.geom_xmat[lo:hi]
                site[i], axis[i] = (
                    d.site_xpos[robot.sonar_site],
                    d.site_xmat[robot.sonar_site][2::3],
                )

        _, mj = _times(one_by_one, repeats)
        _, fk = _times(lambda rows=rows: chain.poses(rows), repeats)
        print(
            f"  n = {n:3d}: numpy chain {statistics.median(fk) * 1e6:7.1f} us, "
            f"mj_kinematics per pose {statistics.median(mj) * 1e6:7.1f} us"
        )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument(
        "--object", default="closed-box-11x9x12", help="object of the tour and the large sweep"
    )
    ap.add_argument("--quick", action="store_true", help="ray rates and sweeps only")
    ap.add_argument(
        "--procedures", action="store_true", help="only the per-procedure table (tumbler)"
    )
    ap.add_argument(
        "--whole",
        choices=sorted(COMMANDS),
        help="with --against: whole-process cshero runs (heavy: the sensing-heavy run)",
    )
    ap.add_argument(
        "--kinematics",
        action="store_true",
        help="only the forward kinematics of a batch: numpy chain against mj_kinematics",
    )
    ap.add_argument("--run", metavar="SCENARIO", help="only time a robot scenario's run phase")
    ap.add_argument(
        "--against",
        metavar="DIR",
        help="with --run: alternate with run phases importing the checkout at DIR",
    )
    ap.add_argument("--repeat", type=int, help="with --against: runs of each (default 3)")
    ap.add_argument("--json", metavar="FILE", help=argparse.SUPPRESS)  # --against's children
    args = ap.parse_args()
    if args.against and not (args.run or args.procedures or args.whole):
        ap.error("--against needs --run SCENARIO, --procedures or --whole heavy|expanded")
    if args.whole and not args.against:
        ap.error("--whole goes with --against DIR (it times both checkouts)")
    if args.against and not (Path(args.against) / "hero_sim" / "__init__.py").is_file():
        ap.error(f"--against {args.against}: not a checkout of this project (no hero_sim/ there)")
    if args.repeat is not None and not args.against:
        ap.error("--repeat N goes with --against DIR (the runs of each checkout)")
    if args.repeat is not None and args.repeat < 1:
        ap.error(f"--repeat {args.repeat}: at least 1 run of each checkout")
    if args.run and args.against:
        run_phase_against(args.run, args.against, args.repeat or 3)
        return
    if args.against:
        mode = "procedures" if args.procedures else args.whole
        against(mode, args.against, args.repeat or 3, args.repeats)
        return
    if args.kinematics:
        kinematics_figures(args.repeats)
        return
    if args.procedures:
        if args.json:
            procedures_child(args.repeats, args.json)
        else:
            print_procedures(procedure_figures("tumbler-16oz-upright", args.repeats))
        return
    if args.run:
        run_phase(args.run, args.json)
        return
    from hero_sim.senses import raycast

    print(f"ray engine by default: {raycast.resolve_engine()}")
    for slug in ("tumbler-16oz-upright", "closed-box-11x9x12"):
        ray_rates(slug, args.repeats)
    sweeps(dict.fromkeys(("tumbler-16oz-upright", "closed-box-2x2x2", args.object)), args.repeats)
    print_procedures(procedure_figures("tumbler-16oz-upright", args.repeats))
    if not args.quick:
        rest(args.object, args.repeats)


if __name__ == "__main__":
    main()
