"""Ray RLlib's PPO (new API stack) on a kangaroo_gym task, the envs in RLlib env runners (Ray worker processes).

    python examples/rllib_ppo.py --smoke                       # one small iteration on a private local Ray
    python examples/rllib_ppo.py --env kangaroo_gym/KangarooHop-v1 --iterations 100 --num-env-runners 2

The least RLlib needs: the env registered with Ray by name through ``kangaroo_gym.make_env``, which imports and
registers kangaroo_gym in each env runner (a fresh interpreter, possibly on another machine) before ``gym.make``, and
the task picked with ``env_config={"env_id": ...}``. For checkpoints, resume, TensorBoard, JSON summaries and a Ray
cluster use the project's ``python -m training.rllib`` (README: "RLlib on a Ray cluster").
"""

from __future__ import annotations

import argparse
import json
import os
import time

import ray
from ray.rllib.algorithms.ppo import PPOConfig
from ray.tune.registry import register_env

import kangaroo_gym


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1")
    p.add_argument("--iterations", type=int, default=100)
    p.add_argument("--num-env-runners", type=int, default=2)
    p.add_argument("--smoke", action="store_true", help="1 iteration of 256 env steps, 1 env runner")
    args = p.parse_args(argv)
    batch, epochs = 4000, 10
    if args.smoke:
        args.iterations, args.num_env_runners, batch, epochs = 1, 1, 256, 1
    os.environ.setdefault("MUJOCO_GL", "egl")  # inherited by the env runners of a local Ray
    t_start = time.time()
    if args.smoke:  # Gymnasium's checker on the bare env; skip the render check (headless machine).
        from gymnasium.utils.env_checker import check_env

        check_env(kangaroo_gym.make_env(args.env).unwrapped, skip_render_check=True)

    register_env("kangaroo_gym", kangaroo_gym.make_env)  # pickled by reference: env runners import kangaroo_gym
    config = (
        PPOConfig()
        .environment("kangaroo_gym", env_config={"env_id": args.env})
        .env_runners(num_env_runners=args.num_env_runners)
        .training(train_batch_size_per_learner=batch, minibatch_size=128, num_epochs=epochs, lr=3e-4)
    )
    ray.init(include_dashboard=False)  # a private local Ray; token authentication stays as Ray sets it (on)
    try:
        algo = config.build_algo()
        for _ in range(args.iterations):
            result = algo.train()
            print(
                f"iteration {algo.iteration}  env steps {result['num_env_steps_sampled_lifetime']}  return mean "
                f"{result['env_runners'].get('episode_return_mean')}",
                flush=True,
            )
        steps = int(result["num_env_steps_sampled_lifetime"])
        algo.stop()
        if os.path.isdir(algo.logdir) and not os.listdir(algo.logdir):  # the empty dir RLlib makes in ~/ray_results
            os.rmdir(algo.logdir)
    finally:
        ray.shutdown()
    print(
        json.dumps(
            {"example": "rllib_ppo", "env": args.env, "env_steps": steps, "seconds": round(time.time() - t_start, 1)}
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
