"""Benchmark agents on CSHero/ApproachRecognize-v0: the same seeded episode stream for each.

    python tools/bench_env.py                       # expanded's objects, every agent
    python tools/bench_env.py --scenario my.toml --episodes 40 --agents cs-id3,random
    python tools/bench_env.py --replay              # CS-ID3 through the env vs `cshero run`

Each agent meets a training stream of ``--episodes`` objects drawn from the scenario's
training set (episode ``i`` is ``reset(seed=SEED + i)``: the same objects, placements and
sensing noise for every agent), then the held-out test set once (Table 7's split in the
bundled scenarios; user ``[[objects]]`` work too), still learning. It prints, and writes as
JSON (and a PNG plot when matplotlib is installed):

* cost per training episode over time (seconds, without error costs), in blocks;
* first-attempt success on the test set;
* the total cost including error costs (minus the env's return);
* throughput: env steps per second on one core, with physics: per wall second and per
  second of the process's CPU time (which other jobs on the machine do not inflate).

``--repeat N`` runs each agent N more times, each in a fresh process by itself (so no
agent warms caches for another), checks that every repetition gives the same episodes,
and adds the median and the best of the repetitions' steps per CPU second: on a shared
machine whose speed swings, the best is the figure least inflated by other jobs.

``--against DIR`` (with ``--repeat N``) is before and after in one run: each agent's N
alone runs alternate with N runs of the same script importing another checkout's code
(``PYTHONPATH=DIR``, e.g. a ``git worktree`` of an older commit), so both meet the same
phases of the machine; it prints both medians, their ratio, and whether the other
checkout gives the same episodes.

``--replay`` runs CS-ID3 through the env on the replayed stream of the scenario's first
run (order 0, start 0; training until convergence, then the test pass) and prints its
figures beside the built-in runner's for the same run.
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

import gymnasium as gym
import numpy as np

from cslearn.framework import run_object
from hero_sim.envs import ENV_ID
from hero_sim.envs.agents import (
    EpisodeTracker,
    GymProbe,
    LearnerAgent,
    RandomAgent,
    run_training,
    test_options,
    training_options,
)
from hero_sim.scenarios import load_scenario
from hero_sim.task.runner import plan_runs, run_one

AGENTS = ("random", "ibl", "id3", "cs-ibl", "cs-id3")


def make_agent(name: str, env, seed: int):
    if name == "random":
        return RandomAgent(seed)
    return LearnerAgent(name, env.unwrapped.features)


def bench_agent(name: str, scenario, episodes: int, seed: int, error_cost: float) -> dict:
    env = gym.make(ENV_ID, scenario=scenario, error_cost=error_cost, debrief=name != "random")
    agent = make_agent(name, env, seed)
    costs, returns, steps = [], [], 0
    start, cpu0 = time.perf_counter(), time.process_time()
    for i in range(episodes):
        ep = agent.run_episode(env, seed=seed + i)
        costs.append(ep.cost)
        returns.append(ep.reward)
        steps += ep.steps
    test = []
    for j, options in enumerate(test_options(scenario, seed)):
        ep = agent.run_episode(env, seed=seed + 10_000 + j, options=options)
        test.append(
            {
                "object": ep.object,
                "first_attempt_success": ep.first_attempt_success,
                "cost": ep.cost,
                "attempts": ep.attempts,
            }
        )
        returns.append(ep.reward)
        steps += ep.steps
    wall = time.perf_counter() - start
    cpu = time.process_time() - cpu0
    return {
        "agent": name,
        "training_costs": costs,
        "test": test,
        "test_first_attempt_success": sum(t["first_attempt_success"] for t in test),
        "test_count": len(test),
        "total_cost_with_errors": -float(sum(returns)),
        "steps": steps,
        "wall_seconds": wall,
        "steps_per_second": steps / wall if wall else None,
        "cpu_seconds": cpu,
        "steps_per_cpu_second": steps / cpu if cpu else None,
    }


SPEED_KEYS = ("wall_seconds", "steps_per_second", "cpu_seconds", "steps_per_cpu_second")


def alone(name: str, args, code: str | None = None) -> dict:
    """One run of agent ``name`` by itself in a fresh process (this script), importing
    the code at ``code`` (a checkout's root, put first on ``PYTHONPATH``) or this one."""
    env = dict(os.environ)
    if code is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(Path(code).resolve()), env.get("PYTHONPATH", "")])
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "run"
        cmd = [sys.executable, __file__, "--scenario", args.scenario, "--agents", name]
        cmd += ["--episodes", str(args.episodes), "--seed", str(args.seed)]
        cmd += ["--error-cost", str(args.error_cost), "--out", str(out), "--no-plot"]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, env=env)
        return json.loads(out.with_suffix(".json").read_text())["agents"][0]


def repeated(name: str, args, times: int) -> tuple[list[dict], list[dict]]:
    """``times`` runs of agent ``name`` alone, and as many with ``args.against``'s code
    (none without it), alternating: this checkout, the other, this, the other..."""
    ours, theirs = [], []
    for _ in range(times):
        ours.append(alone(name, args))
        if args.against:
            theirs.append(alone(name, args, args.against))
    return ours, theirs


def speed_summary(runs: list[dict], reference: dict) -> dict:
    """Steps per CPU second of ``runs``: each, median, best; and whether every run gave
    the episodes of ``reference`` (a result without its speed keys)."""
    rates = [x["steps_per_cpu_second"] or 0.0 for x in runs]
    return {
        "steps_per_cpu_second": rates,
        "median": statistics.median(rates),
        "best": max(rates),
        "same_episodes": all(without_speed(x) == reference for x in runs),
    }


def print_speed(label: str, s: dict) -> None:
    print(
        f"{label:8} median {s['median']:6.1f}  best {s['best']:6.1f}  "
        f"(runs: {', '.join(f'{x:.1f}' for x in s['steps_per_cpu_second'])}; "
        f"{'the same episodes every run' if s['same_episodes'] else 'EPISODES DIFFER'})",
        flush=True,
    )


def without_speed(r: dict) -> dict:
    return {k: v for k, v in r.items() if k not in SPEED_KEYS}


def replay(scenario, seed: int) -> dict:
    """CS-ID3 through the env on the first run's stream, beside the built-in run."""
    spec = plan_runs(scenario.task(), ["cs-id3"], seed)[0]
    built_in = run_one(spec)
    env = gym.make(ENV_ID, scenario=scenario, debrief=True)
    agent = LearnerAgent("cs-id3", env.unwrapped.features)
    result = run_training(
        agent,
        env.unwrapped,
        training_options(scenario, seed),
        scenario.window,
        scenario.max_objects,
    )
    first = 0
    for options in test_options(scenario, seed):
        probe = GymProbe(EpisodeTracker(env.unwrapped, None, options))
        rec = run_object(agent.learner, probe, index=1)
        probe.finish()
        first += not rec.error
    ours = dict(result.metrics())
    ours["test_first_attempt_success"] = first if scenario.test else None
    theirs = dict(built_in["metrics"])
    theirs["test_first_attempt_success"] = (
        built_in["test"]["first_attempt_success"] if "test" in built_in else None
    )
    return {"env": ours, "runner": theirs, "equal": ours == theirs}


def blocks(values, n=10) -> list[float]:
    return [float(np.mean(values[i : i + n])) for i in range(0, len(values), n)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="expanded")
    ap.add_argument("--episodes", type=int, default=60)
    ap.add_argument("--agents", default=",".join(AGENTS))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--error-cost", type=float, default=300.0)
    ap.add_argument("--out", default="runs/bench_env")
    ap.add_argument("--replay", action="store_true")
    ap.add_argument(
        "--repeat",
        type=int,
        default=0,
        metavar="N",
        help="run each agent N more times alone, each in a fresh process, for speed figures",
    )
    ap.add_argument(
        "--against",
        metavar="DIR",
        help="with --repeat: alternate each alone run with one importing the code of the "
        "checkout at DIR (before and after in one run)",
    )
    ap.add_argument("--no-plot", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.replay and args.repeat:
        ap.error("--repeat times the benchmark; --replay only compares figures")
    if args.against and not args.repeat:
        ap.error("--against needs --repeat N: it alternates N alone runs of each checkout")
    if args.against and not (Path(args.against) / "hero_sim" / "__init__.py").is_file():
        ap.error(f"--against {args.against}: not a checkout of this project (no hero_sim/ there)")
    scenario = load_scenario(args.scenario)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    if args.replay:
        r = replay(scenario, args.seed)
        for k in r["env"]:
            print(f"{k:28s} env {r['env'][k]!s:>22}   runner {r['runner'][k]!s:>22}")
        print("identical" if r["equal"] else "DIFFERENT")
        out.with_suffix(".replay.json").write_text(json.dumps(r, indent=1))
        return
    results = []
    print(
        f"{scenario.name}: {args.episodes} training episodes (seeds {args.seed}..), then "
        f"{len(scenario.test)} test objects; error cost {args.error_cost:g} s"
    )
    head = (
        f"{'agent':8} {'cost/episode, blocks of 10':40} {'test 1st':>8} "
        f"{'total+errors':>12} {'steps/s':>8} {'/CPU s':>8}"
    )
    print(head)
    print("-" * len(head))
    for name in args.agents.split(","):
        r = bench_agent(name, scenario, args.episodes, args.seed, args.error_cost)
        results.append(r)
        curve = " ".join(f"{c:.0f}" for c in blocks(r["training_costs"]))
        print(
            f"{name:8} {curve:40} {r['test_first_attempt_success']:>4}/{r['test_count']:<3} "
            f"{r['total_cost_with_errors']:>12.0f} {r['steps_per_second']:>8.1f} "
            f"{r['steps_per_cpu_second']:>8.1f}",
            flush=True,
        )
    if args.repeat > 0:
        print(f"\nsteps per CPU second, each agent alone in a fresh process, {args.repeat} runs:")
        if args.against:
            print(f"(alternating with the code at {args.against}: 'other' below)")
        for r in results:
            ours, theirs = repeated(r["agent"], args, args.repeat)
            episodes = without_speed(r)
            r["alone"] = speed_summary(ours, episodes)
            print_speed(r["agent"], r["alone"])
            if args.against:
                # Same episodes as this checkout's: the other code answers the same.
                r["against"] = dict(speed_summary(theirs, episodes), code=str(args.against))
                print_speed("  other", r["against"])
                ratio = r["alone"]["median"] / r["against"]["median"]
                print(f"  this / other, medians: {ratio:.2f}", flush=True)
    doc = {
        "scenario": scenario.name,
        "seed": args.seed,
        "episodes": args.episodes,
        "error_cost": args.error_cost,
        "agents": results,
    }
    out.with_suffix(".json").write_text(json.dumps(doc, indent=1))
    print(f"written: {out.with_suffix('.json')}")
    if args.no_plot:
        return
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(no plot: pip install matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    for r in results:
        ax.plot(np.cumsum(r["training_costs"]), label=r["agent"])
    ax.set_xlabel("training episode")
    ax.set_ylabel("cumulative cost (s, without error costs)")
    ax.set_title(f"{scenario.name}: agents on {ENV_ID}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out.with_suffix(".png"), dpi=120)
    print(f"written: {out.with_suffix('.png')}")


if __name__ == "__main__":
    main()
