"""Train a Ray RLlib agent (PPO or SAC, RLlib's new API stack) on a kangaroo_gym task, on this machine or on a Ray
cluster; resumable through RLlib's own checkpoints.

    python -m training.rllib --env kangaroo_gym/KangarooHop-v1 --address local --num-env-runners 2 --iterations 20
    ray get-auth-token --generate && ray start --head        # a token first: ray start refuses to start without one
    python -m training.rllib --env kangaroo_gym/KangarooHop-v1 --address auto --num-env-runners 2 --iterations 20 \\
        --json runs/rllib/hop.json
    python -m training.rllib --resume runs/rllib/kangaroo_gym_KangarooHop-v1__ppo__1__1766300000 --iterations 40
    ray stop

Needs the ``rllib`` extra (``pip install -e ".[rllib]"``; gymnasium is then 1.2.2, the release RLlib pins).

``--address``: ``local`` starts a private single-machine Ray (no dashboard) that ends with the run; ``auto`` joins the
cluster that ``ray start`` started on this machine; ``HOST:PORT`` joins the head there (``ray start --head --port``,
the driver on the cluster's network); ``ray://HOST:PORT`` goes through the Ray client of a remote head.
Ray's token authentication (``RAY_AUTH_MODE``, on by default since Ray 2.60) is left on: every machine of a cluster,
and this driver, needs the head's token in ``~/.ray/auth_token`` (or in a file named by ``RAY_AUTH_TOKEN_PATH``, or in
``RAY_AUTH_TOKEN``): ``ray get-auth-token`` on the head prints it (a client without it, or with another, is
refused). Every node also needs kangaroo_gym installed (the same venv).

``--algo sac`` runs RLlib's SAC on the new API stack; it trains and checkpoints, but was impractically slow
here (about 3 s per training step of one env step and one update on a busy 2-core machine: RLlib's timers put ~1.9 s
in the learner update and ~0.9 s in sampling the episode replay buffer), so PPO is the path this project uses.

The env reaches the env runners (fresh interpreters, possibly on other machines) through
``ray.tune.registry.register_env("kangaroo_gym", kangaroo_gym.make_env)`` and ``env_config={"env_id": ID, ...}``:
``make_env`` registers the ids in the worker before ``gym.make``.

Run directory (``--checkpoint-dir``, default ``{runs-dir}/{env with / as _}__{algo}__{seed}__{unix time}``):

    checkpoint/     the newest checkpoint, ``algo.save_to_path`` (written beside as checkpoint.tmp, then swapped in)
    tb/             TensorBoard events of RLlib's result metrics, one scalar per numeric leaf (``env_runners/...``,
                    ``learners/...``), step = env steps sampled
    run.json        the command, versions and, per iteration, env steps, wall time and episode return mean
                    (``--json PATH`` writes the same summary there too)

``--resume DIR`` (a run directory or a checkpoint directory) rebuilds the algorithm with
``Algorithm.from_checkpoint`` (its config, weights, optimizer state and iteration counter) and trains on until
``--iterations`` (a total, counted from the run's start). Evaluate a checkpoint with the project's harness:
``python -m evaluation.evaluate --env ID --policy rllib:RUN_DIR/checkpoint``.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as dt
import json
import math
import os
import platform
import shutil
import sys
import time
from pathlib import Path
from typing import Any

#: The name the kangaroo envs are registered under with Ray (``env_config["env_id"]`` picks the task).
RAY_ENV_NAME = "kangaroo_gym"
ALGOS = ("ppo", "sac")


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1", help="kangaroo_gym env id")
    p.add_argument("--env-kwargs", default=None, metavar="JSON", help="gym.make keywords as a JSON object")
    p.add_argument("--algo", choices=ALGOS, default="ppo")
    p.add_argument(
        "--address",
        default="local",
        help="local (a private Ray on this machine), auto (the cluster `ray start` started here), "
        "HOST:PORT (a head's GCS address) or ray://HOST:PORT (the Ray client of a remote head); "
        "default local",
    )
    p.add_argument(
        "--num-env-runners", type=int, default=2, help="env runner actors, 1 CPU each (0: sample in the driver)"
    )
    p.add_argument("--num-envs-per-env-runner", type=int, default=1)
    p.add_argument("--iterations", type=int, default=10, help="training iterations in all (a resumed run counts on)")
    p.add_argument(
        "--train-batch-size",
        type=int,
        default=None,
        help="env steps per iteration (PPO, default 4000) / per SGD batch (SAC, default 256)",
    )
    p.add_argument("--minibatch-size", type=int, default=128, help="PPO minibatch")
    p.add_argument("--num-epochs", type=int, default=10, help="PPO epochs per iteration")
    p.add_argument("--lr", type=float, default=None, help="learning rate (PPO default 3e-4; SAC actor/critic 3e-4)")
    p.add_argument("--hiddens", type=int, nargs="+", default=[256, 256], help="MLP layer sizes")
    p.add_argument("--sac-warmup", type=int, default=1000, help="SAC: env steps sampled before learning starts")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--runs-dir", default="runs/rllib")
    p.add_argument("--checkpoint-dir", default=None, help="run directory (default under --runs-dir)")
    p.add_argument("--checkpoint-every", type=int, default=1, help="iterations between checkpoints (and at the end)")
    p.add_argument("--resume", default=None, metavar="DIR", help="a run directory or checkpoint to continue from")
    p.add_argument("--json", default=None, metavar="PATH", help="also write the run summary here")
    p.add_argument("--quiet", action="store_true", help="no line per iteration")
    args = p.parse_args(argv)
    if args.iterations < 1:
        p.error("--iterations must be >= 1")
    if args.num_env_runners < 0:
        p.error("--num-env-runners must be >= 0")
    return args


def register() -> None:
    """Register ``kangaroo_gym.make_env`` with Ray's registry (pickled by reference: env runners in fresh processes
    import kangaroo_gym and build the env from ``env_config``)."""
    from ray.tune.registry import register_env

    import kangaroo_gym

    register_env(RAY_ENV_NAME, kangaroo_gym.make_env)


def build_config(args: argparse.Namespace):
    """The ``AlgorithmConfig`` of a new run."""
    from ray.rllib.core.rl_module.default_model_config import DefaultModelConfig

    env_config: dict[str, Any] = {"env_id": args.env, **(json.loads(args.env_kwargs) if args.env_kwargs else {})}
    if args.algo == "ppo":
        from ray.rllib.algorithms.ppo import PPOConfig

        config = PPOConfig().training(
            train_batch_size_per_learner=args.train_batch_size or 4000,
            minibatch_size=args.minibatch_size,
            num_epochs=args.num_epochs,
            lr=args.lr or 3e-4,
            gamma=0.99,
            lambda_=0.95,
            clip_param=0.2,
            vf_clip_param=math.inf,
        )
    else:
        from ray.rllib.algorithms.sac import SACConfig

        lr = args.lr or 3e-4
        config = SACConfig().training(
            train_batch_size_per_learner=args.train_batch_size or 256,
            actor_lr=lr,
            critic_lr=lr,
            alpha_lr=lr,
            gamma=0.99,
            tau=0.005,
            num_steps_sampled_before_learning_starts=args.sac_warmup,
            replay_buffer_config={"type": "EpisodeReplayBuffer", "capacity": 1_000_000},
        )
    return (
        config.environment(RAY_ENV_NAME, env_config=env_config)
        .framework("torch")
        .env_runners(num_env_runners=args.num_env_runners, num_envs_per_env_runner=args.num_envs_per_env_runner)
        .rl_module(
            model_config=DefaultModelConfig(
                fcnet_hiddens=list(args.hiddens), fcnet_activation="tanh" if args.algo == "ppo" else "relu"
            )
        )
        .debugging(seed=args.seed)
    )


def init_ray(address: str) -> None:
    import ray

    if address == "local":
        # A private Ray for this run: no dashboard (nothing more to listen on a port); token authentication as Ray
        # sets it (a token is made in ~/.ray/auth_token if there is none).
        ray.init(address="local", include_dashboard=False, log_to_driver=True)
    elif address == "auto" or address.startswith("ray://") or ":" in address:
        ray.init(address=address)
    else:
        raise SystemExit(f"--address: local, auto, HOST:PORT or ray://HOST:PORT, got {address!r}")


def checkpoint_path(path: str | Path) -> Path:
    """``path`` itself if it is a checkpoint (RLlib writes ``rllib_checkpoint.json`` into each), else its
    ``checkpoint/``."""
    path = Path(path).resolve()
    if (path / "rllib_checkpoint.json").exists():
        return path
    if (path / "checkpoint" / "rllib_checkpoint.json").exists():
        return path / "checkpoint"
    if (path / "checkpoint.old" / "rllib_checkpoint.json").exists():  # killed in the middle of the swap below
        return path / "checkpoint.old"
    raise SystemExit(f"no RLlib checkpoint in {path} (nor in {path / 'checkpoint'})")


def save_checkpoint(algo, run_dir: Path) -> Path:
    """``algo.save_to_path`` beside the newest checkpoint, then swapped in: a kill leaves the old or the new one."""
    final = run_dir / "checkpoint"
    tmp, old = run_dir / "checkpoint.tmp", run_dir / "checkpoint.old"
    shutil.rmtree(tmp, ignore_errors=True)
    algo.save_to_path(str(tmp.resolve()))
    if final.exists():
        shutil.rmtree(old, ignore_errors=True)
        os.replace(final, old)  # a kill from here to the next line leaves checkpoint.old, which --resume takes
    os.replace(tmp, final)
    shutil.rmtree(old, ignore_errors=True)
    return final


def _scalars(tree: Any, prefix: str = "") -> dict[str, float]:
    out: dict[str, float] = {}
    if isinstance(tree, dict):
        for k, v in tree.items():
            out.update(_scalars(v, f"{prefix}/{k}" if prefix else str(k)))
    elif isinstance(tree, (bool, int, float)) or type(tree).__module__ == "numpy" and getattr(tree, "ndim", 1) == 0:
        value = float(tree)
        if math.isfinite(value):
            out[prefix] = value
    return out


def env_steps_lifetime(result: dict) -> int:
    from ray.rllib.utils.metrics import ENV_RUNNER_RESULTS, NUM_ENV_STEPS_SAMPLED_LIFETIME

    value = result.get(NUM_ENV_STEPS_SAMPLED_LIFETIME)
    if value is None:
        value = result.get(ENV_RUNNER_RESULTS, {}).get(NUM_ENV_STEPS_SAMPLED_LIFETIME, 0)
    return int(value)


def episode_return_mean(result: dict) -> float | None:
    from ray.rllib.utils.metrics import ENV_RUNNER_RESULTS, EPISODE_RETURN_MEAN

    value = result.get(ENV_RUNNER_RESULTS, {}).get(EPISODE_RETURN_MEAN)
    return None if value is None or not math.isfinite(float(value)) else float(value)


class RLlibPolicy:
    """A trained RLlib policy with stable-baselines3's ``predict``, for ``evaluation.evaluate``
    (``--policy rllib:CHECKPOINT``): the checkpoint's RLModule (``learner_group/learner/rl_module/default_policy``),
    loaded without starting Ray; the deterministic action is the mode of its action distribution, clipped to the
    action space as RLlib's env runners clip it (the kangaroo envs' actions lie in [-1, 1], so RLlib's action
    normalisation is the identity)."""

    def __init__(self, path: str | Path, env=None):
        import numpy as np
        from ray.rllib.core.rl_module.rl_module import RLModule

        ckpt = checkpoint_path(path)
        module_dir = ckpt / "learner_group" / "learner" / "rl_module" / "default_policy"
        if not module_dir.exists():
            raise SystemExit(f"no RLModule at {module_dir}")
        self.module = RLModule.from_checkpoint(str(module_dir))
        self.module.eval()
        self.dist_cls = self.module.get_inference_action_dist_cls()
        space = env.action_space if env is not None else self.module.action_space
        self.low, self.high = np.asarray(space.low, np.float32), np.asarray(space.high, np.float32)

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        import numpy as np
        import torch

        with torch.no_grad():
            batch = torch.as_tensor(np.asarray(obs, np.float32)).reshape(1, -1)
            out = self.module.forward_inference({"obs": batch})
            dist = self.dist_cls.from_logits(out["action_dist_inputs"])
            action = (dist.to_deterministic() if deterministic else dist).sample()[0].numpy()
        return np.clip(action, self.low, self.high).astype(np.float32), state


def _versions() -> dict[str, str]:
    import gymnasium
    import ray
    import torch

    import kangaroo_gym

    return {
        "python": platform.python_version(),
        "ray": ray.__version__,
        "torch": torch.__version__,
        "gymnasium": gymnasium.__version__,
        "kangaroo_gym": kangaroo_gym.__version__,
    }


def _write_json(path: Path, data: dict) -> None:
    from training.atomic import write_text

    write_text(path, json.dumps(data, indent=2) + "\n")


def main(argv: list[str] | None = None) -> int:
    args = parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    # With --address local the env runners inherit this environment; on a cluster that `ray start` started they have
    # the environment `ray start` had (MUJOCO_GL matters only to rendering, which they do not do), and Ray puts this
    # driver's working directory on their sys.path (the repo's packages, when run from its root, on that machine).
    import ray
    from ray.rllib.algorithms.algorithm import Algorithm

    if args.resume:
        ckpt = checkpoint_path(args.resume)
        run_dir = (
            Path(args.checkpoint_dir)
            if args.checkpoint_dir
            else (ckpt.parent if ckpt.name in ("checkpoint", "checkpoint.old") else ckpt)
        )
        previous = json.loads((run_dir / "run.json").read_text()) if (run_dir / "run.json").exists() else {}
    else:
        ckpt, previous = None, {}
        run_dir = (
            Path(args.checkpoint_dir)
            if args.checkpoint_dir
            else Path(args.runs_dir) / (f"{args.env.replace('/', '_')}__{args.algo}__{args.seed}__{int(time.time())}")
        )
    run_dir.mkdir(parents=True, exist_ok=True)

    init_ray(args.address)
    try:
        # After ray.init: register_env writes to the cluster's KV store once Ray is up, or else at ray.init's
        # post-init hooks, which a Ray client (ray://) connection does not run (its env runners found no env).
        register()
        if ckpt is not None:
            algo = Algorithm.from_checkpoint(str(ckpt))
            print(f"resumed {ckpt} at iteration {algo.iteration}", flush=True)
        else:
            algo = build_config(args).build_algo()
        config = algo.config
        summary: dict[str, Any] = {
            "env": config.env_config.get("env_id"),
            "env_config": dict(config.env_config),
            "algo": type(algo).__name__.lower(),
            "address": args.address,
            "num_env_runners": config.num_env_runners,
            "num_envs_per_env_runner": config.num_envs_per_env_runner,
            "train_batch_size": config.train_batch_size_per_learner,
            "seed": config.seed,
            "run_dir": str(run_dir),
            "checkpoint": None,
            "versions": _versions(),
            "sessions": previous.get("sessions", []),
            "history": previous.get("history", []),
        }
        session = {
            "start": dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            "command": [sys.executable, "-m", "training.rllib", *(argv if argv is not None else sys.argv[1:])],
            "start_iteration": algo.iteration,
            "address": args.address,
            "num_env_runners": config.num_env_runners,
        }
        summary["sessions"].append(session)

        from tensorboardX import SummaryWriter

        writer = SummaryWriter(str(run_dir / "tb"))
        steps_start = env_steps_lifetime(summary["history"][-1]) if summary["history"] else 0
        steps_prev, train_time, sample_time = steps_start, 0.0, 0.0
        while algo.iteration < args.iterations:
            t0 = time.perf_counter()
            result = algo.train()
            wall = time.perf_counter() - t0
            train_time += wall
            steps = env_steps_lifetime(result)
            ret = episode_return_mean(result)
            sample_s = result.get("timers", {}).get("env_runner_sampling_timer")
            sample_s = float(sample_s) if isinstance(sample_s, (int, float)) and sample_s > 0 else None
            sample_time += sample_s or 0.0
            row = {
                "iteration": algo.iteration,
                "num_env_steps_sampled_lifetime": steps,
                "env_steps": steps - steps_prev,
                "wall_s": round(wall, 3),
                "env_steps_per_s": round((steps - steps_prev) / wall, 1) if wall > 0 else None,
                "sample_s": None if sample_s is None else round(sample_s, 3),
                "episode_return_mean": ret,
            }
            steps_prev = steps
            summary["history"].append(row)
            for key, value in _scalars(result).items():
                if not key.startswith("config/"):
                    writer.add_scalar(key, value, global_step=steps)
            writer.flush()
            if not args.quiet:
                print(
                    f"iter {row['iteration']:4d}  env steps {steps:9d}  {row['env_steps_per_s']} steps/s  "
                    f"return mean {ret if ret is None else round(ret, 2)}",
                    flush=True,
                )
            if algo.iteration % args.checkpoint_every == 0 or algo.iteration >= args.iterations:
                summary["checkpoint"] = str(save_checkpoint(algo, run_dir))
                _write_json(run_dir / "run.json", summary)
        writer.close()
        if summary["checkpoint"] is None:  # resumed at or past --iterations: nothing trained
            summary["checkpoint"] = str(ckpt)
        session_steps = steps_prev - steps_start
        session.update(
            end=dt.datetime.now(dt.UTC).isoformat(timespec="seconds"),
            end_iteration=algo.iteration,
            env_steps=session_steps,
            train_s=round(train_time, 2),
            sample_s=round(sample_time, 2),
        )
        last = summary["history"][-1] if summary["history"] else {}
        summary.update(
            iterations=algo.iteration,
            env_steps=steps_prev,
            # Env steps sampled per second of algo.train() wall time in this session (sampling and learning both).
            env_steps_per_s=round(session_steps / train_time, 1) if train_time > 0 else None,
            # The same over the sampling phases only (RLlib's env_runner_sampling_timer): what the env runners give.
            sample_env_steps_per_s=round(session_steps / sample_time, 1) if sample_time > 0 else None,
            episode_return_mean=last.get("episode_return_mean"),
        )
        _write_json(run_dir / "run.json", summary)
        if args.json:
            _write_json(Path(args.json), summary)
        print(
            json.dumps(
                {
                    k: summary[k]
                    for k in (
                        "iterations",
                        "env_steps",
                        "env_steps_per_s",
                        "sample_env_steps_per_s",
                        "episode_return_mean",
                        "checkpoint",
                    )
                }
            ),
            flush=True,
        )
        algo.stop()
        _remove_empty_logdir(algo)
    finally:
        ray.shutdown()
    return 0


def _remove_empty_logdir(algo) -> None:
    """RLlib's Trainable makes an empty directory in ~/ray_results per run outside Tune: remove it (logs are here)."""
    logdir = getattr(algo, "logdir", None)
    with contextlib.suppress(OSError, TypeError):
        if logdir and os.path.isdir(logdir) and not os.listdir(logdir):
            os.rmdir(logdir)


if __name__ == "__main__":
    sys.exit(main())
