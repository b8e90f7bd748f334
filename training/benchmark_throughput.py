"""Training throughput on this machine: env steps per second of ``model.learn`` for PPO and SAC with 1 and 2 envs,
and what a vector env stepping the physics in MuJoCo's own threads (``mujoco.rollout``) could gain over them.

    python -m training.benchmark_throughput                        # PPO, KangarooHop-v1, ~2 minutes
    python -m training.benchmark_throughput --sac                  # and SAC with 1 and 2 envs
    python -m training.benchmark_throughput --vec                  # and bare vector-env stepping, rollout bound
    python -m training.benchmark_throughput --env kangaroo_gym/KangarooJump-v1 --steps 4096 --json

Each configuration builds the model from ``training/hyperparams/{algo}.yml`` (the network and batch sizes the real
runs use) and times ``learn`` over the same number of env steps, with Monitor, VecNormalize and the training
callbacks of ``training.train`` (episode metrics) but no checkpoints, evaluation or progress bar. ``steps/s`` is
the whole loop (collection + updates); ``collect`` is the share of wall time spent collecting rollouts (PPO).

``--vec``: env steps per second of ``VecEnv.step`` alone on random actions (DummyVecEnv with 1 and 2 envs,
SubprocVecEnv with 2), and the ceiling of a rollout-based vector env: two copies of the model stepped one control
step at a time by ``mujoco.rollout`` with 1 and 2 threads (state out and back in, as such a vector env would do),
physics only, so before any of the env's Python (wire modules, observation, reward), which a real one would add.
The machine is shared: figures move by ±10 % between runs; compare within one run.
"""

from __future__ import annotations

import argparse
import json
import time

import torch
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize

from training.callbacks import EpisodeInfoCallback
from training.config import default_conf_file, load_hyperparams, preprocess
from training.train import env_factory


class _RolloutTimer(BaseCallback):
    """Wall time spent between rollout start and end (PPO: collection; the rest of ``learn`` is updates)."""

    def __init__(self):
        super().__init__()
        self.collect_s = 0.0

    def _on_rollout_start(self) -> None:
        self._t = time.perf_counter()

    def _on_rollout_end(self) -> None:
        self.collect_s += time.perf_counter() - self._t

    def _on_step(self) -> bool:
        return True


def measure(
    algo: str, env_id: str, n_envs: int, vec_env: str, steps: int, overrides: dict | None = None, seed: int = 0
) -> dict[str, float]:
    """Env steps per second of ``learn(steps)`` for one configuration."""
    hyperparams = load_hyperparams(default_conf_file(algo), env_id)
    hyperparams.update({"n_envs": n_envs, **(overrides or {})})
    exp = preprocess(hyperparams)
    subproc = vec_env == "subproc"
    env = make_vec_env(
        env_factory(env_id, subproc),
        n_envs=n_envs,
        seed=seed,
        monitor_kwargs=exp.monitor_kwargs,
        vec_env_cls=SubprocVecEnv if subproc else DummyVecEnv,
    )
    if exp.normalize:
        env = VecNormalize(env, **exp.normalize_kwargs)
    model = {"ppo": PPO, "sac": SAC}[algo](exp.policy, env, seed=seed, verbose=0, device="cpu", **exp.model_kwargs)
    timer = _RolloutTimer()
    t0 = time.perf_counter()
    model.learn(steps, callback=[EpisodeInfoCallback(), timer])
    wall = time.perf_counter() - t0
    env.close()
    return {
        "algo": algo,
        "n_envs": n_envs,
        "vec_env": vec_env,
        "steps": model.num_timesteps,
        "wall_s": wall,
        "steps_per_s": model.num_timesteps / wall,
        "collect_fraction": timer.collect_s / wall,
    }


def main(argv: list[str] | None = None) -> list[dict[str, float]]:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1")
    p.add_argument("--steps", type=int, default=8192, help="env steps per PPO configuration (default 8192)")
    p.add_argument("--sac", action="store_true", help="also SAC, 1 and 2 envs, 1000 steps after 1000 random ones")
    p.add_argument("--vec", action="store_true", help="also bare vector-env stepping and the rollout ceiling")
    p.add_argument("--vec-steps", type=int, default=300, help="steps per env of each --vec measurement")
    p.add_argument("--json", action="store_true", help="print the results as JSON instead of a table")
    p.add_argument("--num-threads", type=int, default=1, help="torch threads, as training.train (default 1)")
    args = p.parse_args(argv)
    torch.set_num_threads(args.num_threads)

    configs = [("ppo", 1, "dummy"), ("ppo", 2, "subproc"), ("ppo", 2, "dummy")]
    results = [measure(algo, args.env, n, vec, args.steps) for algo, n, vec in configs]
    if args.sac:
        # learning_starts random steps are cheap; time them with the updates that follow, then subtract.
        for n_envs, vec in ((1, "dummy"), (2, "subproc")):
            warm = measure("sac", args.env, n_envs, vec, 1000, {"learning_starts": 1000})
            full = measure("sac", args.env, n_envs, vec, 2000, {"learning_starts": 1000})
            dt = full["wall_s"] - warm["wall_s"]
            steps = full["steps"] - warm["steps"]
            results.append(
                {
                    "algo": "sac",
                    "n_envs": n_envs,
                    "vec_env": vec,
                    "steps": steps,
                    "wall_s": dt,
                    "steps_per_s": steps / dt,
                    "collect_fraction": float("nan"),
                }
            )
    vec = vec_rates(args.env, args.vec_steps) if args.vec else None
    if args.json:
        print(json.dumps({"env": args.env, "results": results, "vec": vec}, indent=1))
    else:
        print(
            f"training throughput on {args.env} (hyperparameters of training/hyperparams/, cpu, "
            f"{args.num_threads} torch thread(s))"
        )
        print(f"{'algo':5} {'n_envs':>6} {'vec env':>8} {'steps':>6} {'wall s':>7} {'steps/s':>8} {'collect':>8}")
        for r in results:
            print(
                f"{r['algo']:5} {r['n_envs']:>6} {r['vec_env']:>8} {r['steps']:>6} {r['wall_s']:>7.1f} "
                f"{r['steps_per_s']:>8.0f} {r['collect_fraction']:>8.0%}"
            )
        if vec:
            print(
                f"\nbare vector-env stepping, env steps/s (random actions, {args.vec_steps} steps per env, "
                f"median of 3, interleaved):"
            )
            for name, rate in vec.items():
                print(f"  {name:44s} {rate:8.0f}")
    return results


def vec_rates(env_id: str, steps: int, repeats: int = 3) -> dict[str, float]:
    """Env steps per second of bare ``VecEnv.step`` and of the rollout ceiling (module docstring), interleaved."""
    import mujoco
    import numpy as np
    from mujoco import rollout

    def vec_env(n: int, cls) -> tuple:
        env = make_vec_env(env_factory(env_id, cls is SubprocVecEnv), n_envs=n, seed=0, vec_env_cls=cls)
        actions = np.random.default_rng(0).uniform(-0.3, 0.3, (steps, n, env.action_space.shape[0]))
        env.reset()
        return env, actions

    def step_vec(env, actions) -> float:
        t0 = time.perf_counter()
        for a in actions:
            env.step(a)
        return actions.shape[0] * actions.shape[1] / (time.perf_counter() - t0)

    probe = gym_make(env_id)
    model, frame_skip = probe.model, probe.frame_skip
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    datas = [mujoco.MjData(model) for _ in range(2)]
    for d in datas:
        mujoco.mj_resetDataKeyframe(model, d, 0)
        mujoco.mj_forward(model, d)
    ctrls = np.random.default_rng(0).uniform(0.0, 0.5, (steps, 2, 1, model.nu)).repeat(frame_skip, axis=2)
    state = np.zeros((2, mujoco.mj_stateSize(model, spec)))
    out = np.zeros((2, frame_skip, state.shape[1]))
    sensors = np.zeros((2, frame_skip, model.nsensordata))
    warm = np.zeros((2, model.nv))

    def step_rollout(nthread: int) -> float:
        workers = [mujoco.MjData(model) for _ in range(nthread)]
        t0 = time.perf_counter()
        for c in ctrls:
            for i, d in enumerate(datas):
                mujoco.mj_getState(model, d, state[i], spec)
                warm[i] = d.qacc_warmstart
            rollout.rollout(
                [model, model],
                workers,
                state,
                c,
                nstep=frame_skip,
                initial_warmstart=warm,
                state=out,
                sensordata=sensors,
                persistent_pool=True,
                skip_checks=True,
            )
            for i, d in enumerate(datas):
                mujoco.mj_setState(model, d, out[i, -1], spec)
        return 2 * len(ctrls) / (time.perf_counter() - t0)

    envs = {
        "DummyVecEnv, 1 env": vec_env(1, DummyVecEnv),
        "DummyVecEnv, 2 envs": vec_env(2, DummyVecEnv),
        "SubprocVecEnv, 2 envs": vec_env(2, SubprocVecEnv),
    }
    rates: dict[str, list[float]] = {name: [] for name in envs}
    rates.update(
        {
            "rollout ceiling, 2 models, 1 thread (physics only)": [],
            "rollout ceiling, 2 models, 2 threads (physics only)": [],
        }
    )
    for _ in range(repeats):
        for name, (env, actions) in envs.items():
            rates[name].append(step_vec(env, actions))
        rates["rollout ceiling, 2 models, 1 thread (physics only)"].append(step_rollout(1))
        rates["rollout ceiling, 2 models, 2 threads (physics only)"].append(step_rollout(2))
    for env, _ in envs.values():
        env.close()
    rollout.shutdown_persistent_pool()
    return {name: float(np.median(r)) for name, r in rates.items()}


def gym_make(env_id: str):
    import gymnasium as gym

    import kangaroo_gym  # noqa: F401

    return gym.make(env_id).unwrapped


if __name__ == "__main__":
    main()
