"""How close ``env.step()`` comes to the speed of the bare physics of the same model.

For KangarooHop-v0, KangarooHop3D-v0 and, as the reference, Gymnasium's Hopper-v5, in one run:

  env      ``env.step(action)`` of ``gym.make(id)`` (with the wrappers a user gets: TimeLimit, OrderEnforcing,
           PassiveEnvChecker), on pre-generated uniform random actions, resetting when an episode ends;
  physics  a plain loop ``data.ctrl[:] = ctrl; mujoco.mj_step(model, data, frame_skip)`` on the same model with the
           controls the env applied, restarted from the env's reset states: the same trajectory, the same number
           of ``mj_step`` calls per control step, no Python around it.

ratio = env control steps per second / physics control steps per second. Resets are not timed (episodes of
random actions are short: timing resets would measure ``reset()``, not ``step()``). Every repeat runs env and
physics back to back and the median of the per-repeat figures is printed, because the machine is shared.

    python -m evaluation.benchmark_env                 # table
    python -m evaluation.benchmark_env --json          # {"kangaroo_gym/KangarooHop-v0": {"env_steps_per_s": ..,
                                                       #   "physics_steps_per_s": .., "ratio": ..}, ..., "hopper_v5_ratio": ..}
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym.envs  # noqa: F401  (registers the kangaroo_gym ids)

KANGAROO_IDS = ("kangaroo_gym/KangarooHop-v0", "kangaroo_gym/KangarooHop3D-v0")
REFERENCE_ID = "Hopper-v5"
_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS


def _record(env: gym.Env, actions: np.ndarray, seed: int):
    """One untimed pass: the controls the env applied and the episode segments with their start states."""
    base = env.unwrapped
    model, data = base.model, base.data
    ctrls = np.zeros((len(actions), model.nu))
    state = np.zeros(mujoco.mj_stateSize(model, _STATE))
    env.reset(seed=seed)
    segments, start = [], 0
    mujoco.mj_getState(model, data, state, _STATE)
    start_state = state.copy()
    for k, action in enumerate(actions):
        _, _, terminated, truncated, _ = env.step(action)
        ctrls[k] = data.ctrl
        if terminated or truncated or k == len(actions) - 1:
            segments.append((start, k + 1, start_state))
            env.reset()
            mujoco.mj_getState(model, data, state, _STATE)
            start_state, start = state.copy(), k + 1
    return ctrls, segments


def _time_env(env: gym.Env, actions: np.ndarray, seed: int) -> float:
    """Seconds spent in env.step over all actions (resets excluded)."""
    env.reset(seed=seed)
    elapsed, start = 0.0, time.perf_counter()
    step = env.step
    for action in actions:
        _, _, terminated, truncated, _ = step(action)
        if terminated or truncated:
            elapsed += time.perf_counter() - start
            env.reset()
            start = time.perf_counter()
    return elapsed + time.perf_counter() - start


def _time_physics(model: mujoco.MjModel, ctrls: np.ndarray, segments, frame_skip: int) -> float:
    """Seconds of the bare physics loop over the same segments and controls."""
    data = mujoco.MjData(model)
    ctrl, step = data.ctrl, mujoco.mj_step
    elapsed = 0.0
    for begin, end, state in segments:
        mujoco.mj_setState(model, data, state, _STATE)
        mujoco.mj_forward(model, data)
        segment = ctrls[begin:end]
        start = time.perf_counter()
        for c in segment:
            ctrl[:] = c
            step(model, data, frame_skip)
        elapsed += time.perf_counter() - start
    return elapsed


def benchmark(env_id: str, steps: int, repeats: int, seed: int = 0) -> dict:
    env = gym.make(env_id)
    rng = np.random.default_rng(seed)
    space = env.action_space
    actions = rng.uniform(space.low, space.high, (steps, space.shape[0])).astype(np.float32)
    ctrls, segments = _record(env, actions, seed)
    model, frame_skip = env.unwrapped.model, env.unwrapped.frame_skip
    env_rates, physics_rates, ratios = [], [], []
    for _ in range(repeats):
        env_rate = steps / _time_env(env, actions, seed)
        physics_rate = steps / _time_physics(model, ctrls, segments, frame_skip)
        env_rates.append(env_rate)
        physics_rates.append(physics_rate)
        ratios.append(env_rate / physics_rate)
    env.close()
    return {"env_steps_per_s": statistics.median(env_rates),
            "physics_steps_per_s": statistics.median(physics_rates),
            "ratio": statistics.median(ratios),
            "frame_skip": frame_skip, "episodes": len(segments), "repeats": repeats, "steps": steps}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=5000, help="control steps per measurement")
    parser.add_argument("--repeats", type=int, default=5, help="env/physics measurement pairs (median is shown)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    args = parser.parse_args(argv)

    results = {env_id: benchmark(env_id, args.steps, args.repeats, args.seed) for env_id in KANGAROO_IDS}
    hopper = benchmark(REFERENCE_ID, args.steps, args.repeats, args.seed)
    if args.json:
        out = {env_id: {k: r[k] for k in ("env_steps_per_s", "physics_steps_per_s", "ratio")}
               for env_id, r in results.items()}
        out["hopper_v5_ratio"] = hopper["ratio"]
        print(json.dumps(out))
        return
    print(f"{'env':34s} {'frame_skip':>10s} {'env steps/s':>12s} {'physics steps/s':>16s} {'ratio':>6s}")
    for env_id, r in [*results.items(), (REFERENCE_ID, hopper)]:
        print(f"{env_id:34s} {r['frame_skip']:>10d} {r['env_steps_per_s']:>12.0f} {r['physics_steps_per_s']:>16.0f} "
              f"{r['ratio']:>6.3f}")
    print(f"({args.steps} pre-generated random actions per measurement, median of {args.repeats} repeats; "
          f"resets not timed)")


if __name__ == "__main__":
    main()
