"""Time per ``predict`` of each analytic controller next to the env's step time, in one run.

For every controller, on its task's env (planar and 3D): the env is driven by the controller for ``--steps``
control steps (resetting when an episode ends); ``predict`` and ``env.step`` are timed separately around each call
(``time.perf_counter``), so both figures come from the same trajectory. Medians over ``--repeats`` repeats, since
the machine is shared. ``--clock cpu`` times with the process's CPU time (``time.process_time``) instead: on a
machine shared with other jobs the wall time also counts the time slices given to them, the CPU time much less
(both figures of a case are measured the same way, so their ratio stays comparable). Target (issue 25): every
``predict`` at most a quarter of the env step it drives.

    python -m evaluation.benchmark_controllers            # table: us per predict, us per env.step, ratio
    python -m evaluation.benchmark_controllers --json     # the same as JSON
    python -m evaluation.benchmark_controllers --steps 300 --repeats 1 --clock cpu
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import gymnasium as gym
import numpy as np

import kangaroo_gym.envs  # noqa: F401  (registers the ids)
from kangaroo_gym.controllers import make_controller

CASES = (
    ("raibert", "kangaroo_gym/KangarooHop-v1"),
    ("raibert", "kangaroo_gym/KangarooHop3D-v1"),
    ("hop-cycle", "kangaroo_gym/KangarooHop-v1"),
    ("jump-paper", "kangaroo_gym/KangarooJump-v1"),
    ("jump-max", "kangaroo_gym/KangarooJump-v1"),
    ("jump-land", "kangaroo_gym/KangarooJump-v1"),
    ("tailsit", "kangaroo_gym/KangarooTailSit-v1"),
)


CLOCKS = {"wall": time.perf_counter, "cpu": time.process_time}


def time_case(name: str, env_id: str, steps: int, seed: int = 0, clock: str = "wall") -> dict[str, float]:
    now = CLOCKS[clock]
    env = gym.make(env_id)
    controller = make_controller(name, env)
    obs, _ = env.reset(seed=seed)
    state = None
    predict_t, step_t = [], []
    episode = 0
    for _ in range(steps):
        t0 = now()
        action, state = controller.predict(obs, state)
        t1 = now()
        obs, _, terminated, truncated, _ = env.step(action)
        t2 = now()
        predict_t.append(t1 - t0)
        step_t.append(t2 - t1)
        if terminated or truncated:
            episode += 1
            obs, _ = env.reset(seed=seed + episode)
            state = None
    env.close()
    predict_us = 1e6 * float(np.mean(predict_t))
    step_us = 1e6 * float(np.mean(step_t))
    return {"predict_us": predict_us, "env_step_us": step_us, "predict_over_step": predict_us / step_us}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=500, help="control steps per repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument(
        "--clock",
        choices=sorted(CLOCKS),
        default="wall",
        help="wall: time.perf_counter; cpu: this process's CPU time (steadier on a shared machine)",
    )
    args = parser.parse_args(argv)
    results = {}
    for name, env_id in CASES:
        runs = [time_case(name, env_id, args.steps, seed=r, clock=args.clock) for r in range(args.repeats)]
        results[f"{name} @ {env_id}"] = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
    if args.json:
        print(json.dumps(results, indent=1))
    else:
        width = max(len(k) for k in results)
        print(f"{'controller @ env'.ljust(width)}  predict (us)  env.step (us)  predict / step")
        for key, r in results.items():
            print(
                f"{key.ljust(width)}  {r['predict_us']:12.1f}  {r['env_step_us']:13.1f}  {r['predict_over_step']:14.2f}"
            )
    return results


if __name__ == "__main__":
    main()
