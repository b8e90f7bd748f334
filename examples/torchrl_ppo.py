"""TorchRL's PPO (the structure of TorchRL's PPO tutorial) on a kangaroo_gym task, the envs in a ``ParallelEnv``.

    python examples/torchrl_ppo.py --smoke                     # ~500 env steps, check_env_specs, one update
    python examples/torchrl_ppo.py --env kangaroo_gym/KangarooHop-v1 --total-frames 1000000 --num-envs 2

``ParallelEnv`` workers are fresh interpreters (TorchRL starts them with ``spawn``), which have not imported
kangaroo_gym: each builds its env through ``functools.partial(make_env, ...)``, a module-level function that makes
``GymEnv("kangaroo_gym:kangaroo_gym/<Task>-v1")`` (the prefix makes ``gym.make`` import kangaroo_gym, which registers
the ids). TorchRL resets ended episodes itself and keeps their final observation under ``("next", ...)``, so no
fake transition reaches the loss. ``check_env_specs`` checks the specs; Gymnasium's ``check_env`` runs on the bare env.
"""

from __future__ import annotations

import argparse
import functools
import json
import os
import time

import torch
from tensordict.nn import NormalParamExtractor, TensorDictModule
from torch import nn
from torchrl.data import LazyTensorStorage, ReplayBuffer, SamplerWithoutReplacement
from torchrl.envs import Compose, DoubleToFloat, EnvCreator, ParallelEnv, RewardSum, StepCounter, TransformedEnv
from torchrl.envs.libs.gym import GymEnv
from torchrl.envs.utils import check_env_specs
from torchrl.modules import MLP, ProbabilisticActor, TanhNormal, ValueOperator
from torchrl.objectives import ClipPPOLoss
from torchrl.objectives.value import GAE

try:  # TorchRL >= 0.13 names the single-process collector Collector
    from torchrl.collectors import Collector
except ImportError:  # older releases
    from torchrl.collectors import SyncDataCollector as Collector


def _has_auto_register() -> bool:
    import inspect

    return "auto_register_policy_transforms" in inspect.signature(Collector.__init__).parameters


def make_env(env_id: str) -> GymEnv:
    """Runs in each worker: the module prefix makes gym.make import (and so register) kangaroo_gym."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    return GymEnv(f"kangaroo_gym:{env_id}")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1")
    p.add_argument("--num-envs", type=int, default=2)
    p.add_argument("--frames-per-batch", type=int, default=2048)
    p.add_argument("--total-frames", type=int, default=1_000_000)
    p.add_argument("--epochs", type=int, default=10)
    p.add_argument("--minibatch", type=int, default=64)
    p.add_argument("--lr", type=float, default=3e-4)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--smoke", action="store_true", help="a tiny run: 2 envs, 2 batches of 256 frames")
    args = p.parse_args(argv)
    if args.smoke:
        args.frames_per_batch, args.total_frames, args.epochs, args.minibatch = 256, 512, 2, 128
    os.environ.setdefault("MUJOCO_GL", "egl")
    t_start = time.time()
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    if args.smoke:  # Gymnasium's checker on the bare env; skip the render check (headless machine).
        import gymnasium as gym
        from gymnasium.utils.env_checker import check_env

        check_env(gym.make(f"kangaroo_gym:{args.env}").unwrapped, skip_render_check=True)

    base = ParallelEnv(args.num_envs, EnvCreator(functools.partial(make_env, args.env)))
    env = TransformedEnv(base, Compose(DoubleToFloat(), StepCounter(), RewardSum()))
    env.set_seed(args.seed)
    check_env_specs(env)

    obs_dim = env.observation_spec["observation"].shape[-1]
    act_spec = env.action_spec_unbatched if hasattr(env, "action_spec_unbatched") else env.action_spec
    act_dim = act_spec.shape[-1]
    actor_net = nn.Sequential(
        MLP(in_features=obs_dim, out_features=2 * act_dim, num_cells=[64, 64], activation_class=nn.Tanh),
        NormalParamExtractor(),
    )
    policy = ProbabilisticActor(
        module=TensorDictModule(actor_net, in_keys=["observation"], out_keys=["loc", "scale"]),
        spec=act_spec,
        in_keys=["loc", "scale"],
        distribution_class=TanhNormal,
        distribution_kwargs={"low": act_spec.space.low, "high": act_spec.space.high},
        return_log_prob=True,
    )
    value = ValueOperator(
        MLP(in_features=obs_dim, out_features=1, num_cells=[64, 64], activation_class=nn.Tanh), in_keys=["observation"]
    )

    collector = Collector(
        env,
        policy,
        frames_per_batch=args.frames_per_batch,
        total_frames=args.total_frames,
        **({"auto_register_policy_transforms": False} if _has_auto_register() else {}),
    )
    buffer = ReplayBuffer(storage=LazyTensorStorage(args.frames_per_batch), sampler=SamplerWithoutReplacement())
    advantage = GAE(gamma=0.99, lmbda=0.95, value_network=value, average_gae=True)
    loss_module = ClipPPOLoss(
        actor_network=policy,
        critic_network=value,
        clip_epsilon=0.2,
        entropy_bonus=True,
        entropy_coeff=1e-4,
        critic_coeff=1.0,
        loss_critic_type="smooth_l1",
    )
    optim = torch.optim.Adam(loss_module.parameters(), args.lr)

    frames, episodes, returns = 0, 0, []
    for batch in collector:
        frames += batch.numel()
        done = batch["next", "done"].squeeze(-1)
        if done.any():
            ended = batch["next", "episode_reward"].squeeze(-1)[done]
            episodes += int(done.sum())
            returns.extend(ended.tolist())
        for _ in range(args.epochs):
            with torch.no_grad():
                advantage(batch)
            buffer.extend(batch.reshape(-1).cpu())
            for _ in range(args.frames_per_batch // args.minibatch):
                sub = buffer.sample(args.minibatch)
                losses = loss_module(sub)
                loss = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
                optim.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(loss_module.parameters(), 1.0)
                optim.step()
        collector.update_policy_weights_()
        recent = returns[-10:]
        print(
            f"frames {frames}  episodes {episodes}  return (last 10) "
            f"{sum(recent) / len(recent) if recent else float('nan'):.2f}  "
            f"{frames / (time.time() - t_start):.0f} frames/s",
            flush=True,
        )
    collector.shutdown()
    if not env.is_closed:
        env.close()
    print(
        json.dumps(
            {
                "example": "torchrl_ppo",
                "env": args.env,
                "env_steps": frames,
                "episodes": episodes,
                "seconds": round(time.time() - t_start, 1),
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
