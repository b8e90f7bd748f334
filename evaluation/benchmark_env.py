"""How close ``env.step()`` comes to the speed of the bare physics of the same model.

For KangarooHop-v1 and KangarooHop3D-v1 (the default robot), the superseded -v0 ids (also with ``slack_wires=True``:
a spool joint and a rope constraint per wire) and, as the reference, Gymnasium's Hopper-v5, in one run:

  env      ``env.step(action)`` of ``gym.make(id)`` (with the wrappers a user gets: TimeLimit, OrderEnforcing,
           PassiveEnvChecker), on pre-generated uniform random actions, resetting when an episode ends;
  physics  a plain loop ``data.ctrl[:] = ctrl; mujoco.mj_step(model, data, frame_skip)`` on the same model with the
           controls the env applied, restarted from the env's reset states: the same trajectory, the same number
           of ``mj_step`` calls per control step, no Python around it.

ratio = env control steps per second / physics control steps per second. The last lines compare the two robots'
physics in the same run: -v1 physics time per control step (20 steps of 0.5 ms) over -v0's (10 of 1 ms), and per
``mj_step``; the last, what a ``reset()`` costs with ``randomize=True`` against the nominal robot. Resets are not timed (episodes of
random actions are short: timing resets would measure ``reset()``, not ``step()``). Env and physics take turns
episode by episode, so that both see the same load on a shared machine, and the median over repeats is printed.

    python -m evaluation.benchmark_env                 # table
    python -m evaluation.benchmark_env --json          # {"kangaroo_gym/KangarooHop-v1": {"env_steps_per_s": ..,
                                                       #   "physics_steps_per_s": .., "ratio": ..}, ..., "hopper_v5_ratio": ..,
                                                       #   "v1_over_v0_physics_per_control_step": {..}, ...}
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

KANGAROO_IDS = ("kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooHop3D-v1")
V0_IDS = ("kangaroo_gym/KangarooHop-v0", "kangaroo_gym/KangarooHop3D-v0")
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


def _time_interleaved(
    env: gym.Env, actions: np.ndarray, seed: int, ctrls: np.ndarray, segments, physics_data: mujoco.MjData
) -> tuple[float, float]:
    """Seconds in env.step and in the bare physics loop, episode by episode in turns, so that both see the same
    load on a shared machine. Resets (env.reset, mj_setState) are not timed."""
    base = env.unwrapped
    model, frame_skip = base.model, base.frame_skip
    ctrl, mj_step, step = physics_data.ctrl, mujoco.mj_step, env.step
    env_time = physics_time = 0.0
    env.reset(seed=seed)
    for begin, end, state in segments:
        episode = actions[begin:end]
        start = time.perf_counter()
        for action in episode:
            step(action)
        env_time += time.perf_counter() - start
        env.reset()

        mujoco.mj_setState(model, physics_data, state, _STATE)
        mujoco.mj_forward(model, physics_data)
        episode_ctrls = ctrls[begin:end]
        start = time.perf_counter()
        for c in episode_ctrls:
            ctrl[:] = c
            mj_step(model, physics_data, frame_skip)
        physics_time += time.perf_counter() - start
    return env_time, physics_time


def benchmark(env_id: str, steps: int, repeats: int, seed: int = 0, env_kwargs: dict | None = None) -> dict:
    env = gym.make(env_id, **(env_kwargs or {}))
    rng = np.random.default_rng(seed)
    space = env.action_space
    actions = rng.uniform(space.low, space.high, (steps, space.shape[0])).astype(np.float32)
    ctrls, segments = _record(env, actions, seed)
    physics_data = mujoco.MjData(env.unwrapped.model)
    env_rates, physics_rates, ratios = [], [], []
    for _ in range(repeats):
        env_time, physics_time = _time_interleaved(env, actions, seed, ctrls, segments, physics_data)
        env_rates.append(steps / env_time)
        physics_rates.append(steps / physics_time)
        ratios.append(physics_time / env_time)
    env.close()
    return {
        "env_steps_per_s": statistics.median(env_rates),
        "physics_steps_per_s": statistics.median(physics_rates),
        "ratio": statistics.median(ratios),
        "frame_skip": env.unwrapped.frame_skip,
        "episodes": len(segments),
        "repeats": repeats,
        "steps": steps,
    }


def benchmark_resets(env_id: str, resets: int, repeats: int) -> dict:
    """Seconds per ``reset()`` of the nominal robot and with ``randomize=True`` (a new robot written into the
    model and ``mj_setConst``), in turns, median over repeats."""
    envs = {"nominal": gym.make(env_id).unwrapped, "randomized": gym.make(env_id, randomize=True).unwrapped}
    times: dict[str, list[float]] = {k: [] for k in envs}
    for _ in range(repeats):
        for name, env in envs.items():
            start = time.perf_counter()
            for seed in range(resets):
                env.reset(seed=seed)
            times[name].append((time.perf_counter() - start) / resets)
    out = {f"{k}_reset_ms": 1e3 * statistics.median(v) for k, v in times.items()}
    out["ratio"] = out["randomized_reset_ms"] / out["nominal_reset_ms"]
    return out


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=5000, help="control steps per measurement")
    parser.add_argument("--repeats", type=int, default=5, help="measurements per env (the median is shown)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", action="store_true", help="print one JSON object instead of a table")
    args = parser.parse_args(argv)

    results = {env_id: benchmark(env_id, args.steps, args.repeats, args.seed) for env_id in KANGAROO_IDS + V0_IDS}
    for env_id in V0_IDS:
        results[f"{env_id} slack"] = benchmark(env_id, args.steps, args.repeats, args.seed, {"slack_wires": True})
    hopper = benchmark(REFERENCE_ID, args.steps, args.repeats, args.seed)
    resets = benchmark_resets(KANGAROO_IDS[0], 200, args.repeats)
    # -v1 against -v0 physics (same run): time per control step, and per mj_step
    cost = {}
    for new, old in zip(KANGAROO_IDS, V0_IDS):
        per_control = results[old]["physics_steps_per_s"] / results[new]["physics_steps_per_s"]
        per_mj_step = per_control * results[old]["frame_skip"] / results[new]["frame_skip"]
        cost[new.split("/")[-1]] = {"per_control_step": per_control, "per_mj_step": per_mj_step}
    if args.json:
        out = {
            env_id: {k: r[k] for k in ("env_steps_per_s", "physics_steps_per_s", "ratio")}
            for env_id, r in results.items()
        }
        out["hopper_v5_ratio"] = hopper["ratio"]
        out["v1_over_v0_physics_per_control_step"] = {k: v["per_control_step"] for k, v in cost.items()}
        out["v1_over_v0_physics_per_mj_step"] = {k: v["per_mj_step"] for k, v in cost.items()}
        out["reset"] = resets
        print(json.dumps(out))
        return
    print(f"{'env':40s} {'frame_skip':>10s} {'env steps/s':>12s} {'physics steps/s':>16s} {'ratio':>6s}")
    for env_id, r in [*results.items(), (REFERENCE_ID, hopper)]:
        print(
            f"{env_id:40s} {r['frame_skip']:>10d} {r['env_steps_per_s']:>12.0f} {r['physics_steps_per_s']:>16.0f} "
            f"{r['ratio']:>6.3f}"
        )
    for name, c in cost.items():
        print(
            f"{name} physics / its -v0's: {c['per_control_step']:.2f} per control step, "
            f"{c['per_mj_step']:.2f} per mj_step"
        )
    print(
        f"({args.steps} pre-generated random actions per measurement, median of {args.repeats} repeats; "
        f"resets not timed)"
    )
    print(
        f"{KANGAROO_IDS[0]} reset(): nominal {resets['nominal_reset_ms']:.2f} ms, randomize=True "
        f"{resets['randomized_reset_ms']:.2f} ms ({resets['ratio']:.1f}x; 200 resets, median of {args.repeats})"
    )


if __name__ == "__main__":
    main()
