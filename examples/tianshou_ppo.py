"""Tianshou's high-level PPO (``PPOExperimentBuilder``) on a kangaroo_gym task, the training envs in subprocesses.

    python examples/tianshou_ppo.py --smoke                    # ~256 env steps, one update, one test episode
    python examples/tianshou_ppo.py --env kangaroo_gym/KangarooHop-v1 --epochs 100 --epoch-steps 30000

Tianshou makes every env with ``gymnasium.make(task)``; the task here is the id with its module prefix,
``kangaroo_gym:kangaroo_gym/<Task>-v1``, so a worker that never imported kangaroo_gym (any start method) still finds
it. Tianshou's collector resets ended envs itself (its vector envs do not autoreset), so no fake transition enters
its buffer. Runs (logs, the policy) go to ``--log-dir`` (default runs/tianshou).
"""

from __future__ import annotations

import argparse
import json
import os
import time

from tianshou.highlevel.config import OnPolicyTrainingConfig
from tianshou.highlevel.env import EnvFactoryRegistered, VectorEnvType
from tianshou.highlevel.experiment import ExperimentConfig, PPOExperimentBuilder
from tianshou.highlevel.params.algorithm_params import PPOParams


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1")
    p.add_argument("--epochs", type=int, default=100)
    p.add_argument("--epoch-steps", type=int, default=30000)
    p.add_argument("--num-envs", type=int, default=2)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--log-dir", default="runs/tianshou")
    p.add_argument(
        "--smoke", action="store_true", help="a tiny run: 1 epoch of 256 env steps (one update), 1 test episode"
    )
    args = p.parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")  # inherited by the env workers
    t_start = time.time()
    task = f"kangaroo_gym:{args.env}"
    if args.smoke:  # Gymnasium's checker on the bare env; skip the render check (headless machine).
        import gymnasium as gym
        from gymnasium.utils.env_checker import check_env

        check_env(gym.make(task).unwrapped, skip_render_check=True)

    training = OnPolicyTrainingConfig(
        max_epochs=1 if args.smoke else args.epochs,
        epoch_num_steps=256 if args.smoke else args.epoch_steps,
        num_training_envs=args.num_envs,
        num_test_envs=1,
        test_step_num_episodes=1,
        collection_step_num_env_steps=256 if args.smoke else 2048,
        batch_size=128 if args.smoke else 64,
        update_step_num_repetitions=2 if args.smoke else 10,
    )
    experiment = (
        PPOExperimentBuilder(
            EnvFactoryRegistered(task=task, venv_type=VectorEnvType.SUBPROC_SHARED_MEM_DEFAULT_CONTEXT),
            ExperimentConfig(seed=args.seed, device="cpu", persistence_base_dir=args.log_dir, watch=False),
            training,
        )
        .with_ppo_params(
            PPOParams(gamma=0.99, gae_lambda=0.95, eps_clip=0.2, vf_coef=0.5, ent_coef=0.0, max_grad_norm=0.5, lr=3e-4)
        )
        .with_actor_factory_default((64, 64))
        .with_critic_factory_default((64, 64))
        .build()
    )
    result = experiment.run(run_name=f"{args.env.replace('/', '_')}__ppo__{args.seed}__{int(time.time())}")
    stats = result.trainer_result
    print(
        json.dumps(
            {
                "example": "tianshou_ppo",
                "env": args.env,
                "env_steps": None if stats is None else int(stats.train_step),
                "episodes": None if stats is None else int(stats.train_episode),
                "best_reward": None if stats is None else float(stats.best_reward),
                "seconds": round(time.time() - t_start, 1),
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
