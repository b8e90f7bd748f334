"""Training throughput on this machine: env steps per second of ``model.learn`` for PPO with 1 and 2 envs.

    python -m training.benchmark_throughput                        # PPO, KangarooHop-v0, ~1 minute
    python -m training.benchmark_throughput --sac                  # and SAC with 1 env (gradient updates dominate)
    python -m training.benchmark_throughput --env kangaroo_gym/KangarooJump-v0 --steps 4096 --json

Each configuration builds the model from ``training/hyperparams/{algo}.yml`` (the network and batch sizes the real
runs use) and times ``learn`` over the same number of env steps, with Monitor, VecNormalize and the training
callbacks of ``training.train`` (episode metrics) but no checkpoints, evaluation or progress bar. ``steps/s`` is
the whole loop (collection + updates); ``collect`` is the share of wall time spent collecting rollouts (PPO).
The machine is shared: figures move by ±10 % between runs.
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
from training.train import _env_factory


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


def measure(algo: str, env_id: str, n_envs: int, vec_env: str, steps: int, overrides: dict | None = None,
            seed: int = 0) -> dict[str, float]:
    """Env steps per second of ``learn(steps)`` for one configuration."""
    hyperparams = load_hyperparams(default_conf_file(algo), env_id)
    hyperparams.update({"n_envs": n_envs, **(overrides or {})})
    exp = preprocess(hyperparams)
    subproc = vec_env == "subproc"
    env = make_vec_env(_env_factory(env_id, subproc), n_envs=n_envs, seed=seed,
                       monitor_kwargs=exp.monitor_kwargs, vec_env_cls=SubprocVecEnv if subproc else DummyVecEnv)
    if exp.normalize:
        env = VecNormalize(env, **exp.normalize_kwargs)
    model = {"ppo": PPO, "sac": SAC}[algo](exp.policy, env, seed=seed, verbose=0, device="cpu", **exp.model_kwargs)
    timer = _RolloutTimer()
    t0 = time.perf_counter()
    model.learn(steps, callback=[EpisodeInfoCallback(), timer])
    wall = time.perf_counter() - t0
    env.close()
    return {"algo": algo, "n_envs": n_envs, "vec_env": vec_env, "steps": model.num_timesteps,
            "wall_s": wall, "steps_per_s": model.num_timesteps / wall, "collect_fraction": timer.collect_s / wall}


def main(argv: list[str] | None = None) -> list[dict[str, float]]:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v0")
    p.add_argument("--steps", type=int, default=8192, help="env steps per PPO configuration (default 8192)")
    p.add_argument("--sac", action="store_true", help="also SAC, 1 env, 1000 steps after 1000 random ones")
    p.add_argument("--json", action="store_true", help="print the results as JSON instead of a table")
    p.add_argument("--num-threads", type=int, default=1, help="torch threads, as training.train (default 1)")
    args = p.parse_args(argv)
    torch.set_num_threads(args.num_threads)

    configs = [("ppo", 1, "dummy"), ("ppo", 2, "subproc"), ("ppo", 2, "dummy")]
    results = [measure(algo, args.env, n, vec, args.steps) for algo, n, vec in configs]
    if args.sac:
        # learning_starts random steps are cheap; time them with the updates that follow, then subtract.
        warm = measure("sac", args.env, 1, "dummy", 1000, {"learning_starts": 1000})
        full = measure("sac", args.env, 1, "dummy", 2000, {"learning_starts": 1000})
        dt = full["wall_s"] - warm["wall_s"]
        results.append({"algo": "sac", "n_envs": 1, "vec_env": "dummy", "steps": 1000, "wall_s": dt,
                        "steps_per_s": 1000 / dt, "collect_fraction": float("nan")})
    if args.json:
        print(json.dumps({"env": args.env, "results": results}, indent=1))
    else:
        print(f"training throughput on {args.env} (hyperparameters of training/hyperparams/, cpu, "
              f"{args.num_threads} torch thread(s))")
        print(f"{'algo':5} {'n_envs':>6} {'vec env':>8} {'steps':>6} {'wall s':>7} {'steps/s':>8} {'collect':>8}")
        for r in results:
            print(f"{r['algo']:5} {r['n_envs']:>6} {r['vec_env']:>8} {r['steps']:>6} {r['wall_s']:>7.1f} "
                  f"{r['steps_per_s']:>8.0f} {r['collect_fraction']:>8.0%}")
    return results


if __name__ == "__main__":
    main()
