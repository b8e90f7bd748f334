"""skrl's PPO on a kangaroo_gym task, with a Gymnasium vector env in worker processes.

    python examples/skrl_ppo.py --smoke                        # ~1k env steps and the autoreset check
    python examples/skrl_ppo.py --env kangaroo_gym/KangarooHop-v1 --timesteps 500000 --num-envs 2

The pitfall: with Gymnasium's default *next-step* autoreset, the step after an episode's end only resets that env
(the action is ignored, the reward is 0, and the "transition" joins two episodes), and skrl's trainer records it as a
real one. This example makes the vector env with **same-step** autoreset,
``gym.make_vec(..., vector_kwargs={"autoreset_mode": gym.vector.AutoresetMode.SAME_STEP})``: the step that ends an
episode returns the next episode's first observation (and the final one in ``info["final_obs"]``), so every recorded
transition is one real env step. ``KangarooPPO`` below hands skrl the final observation of each ended episode as the
transition's next observation, so its time-limit bootstrapping (``time_limit_bootstrap=True``) values the true final
state, not the next episode's first. ``--smoke`` counts, in every worker, the steps the sub-envs really took and
checks that it equals the transitions skrl recorded (with next-step autoreset one would be missing per episode end).

The workers are spawned interpreters (``context="spawn"``), so the id carries its module prefix,
``kangaroo_gym:kangaroo_gym/<Task>-v1``, and ``gym.make`` imports kangaroo_gym there.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import gymnasium as gym
import numpy as np
import torch
import torch.nn as nn
from skrl.agents.torch import ExperimentCfg
from skrl.agents.torch.ppo import PPO, PPO_CFG
from skrl.envs.wrappers.torch import wrap_env
from skrl.memories.torch import RandomMemory
from skrl.models.torch import DeterministicMixin, GaussianMixin, Model
from skrl.resources.preprocessors.torch import RunningStandardScaler
from skrl.trainers.torch import SequentialTrainer
from skrl.utils import set_seed


class StepCount(gym.Wrapper):
    """Counts the env's own ``step`` calls (read from the workers with ``get_attr``)."""

    def __init__(self, env):
        super().__init__(env)
        self.real_steps = 0

    def step(self, action):
        self.real_steps += 1
        return self.env.step(action)


class Policy(GaussianMixin, Model):
    def __init__(self, observation_space, action_space, device):
        Model.__init__(self, observation_space=observation_space, action_space=action_space, device=device)
        GaussianMixin.__init__(self, clip_actions=True, clip_log_std=True, min_log_std=-20, max_log_std=2)
        self.net = nn.Sequential(
            nn.Linear(self.num_observations, 64),
            nn.Tanh(),
            nn.Linear(64, 64),
            nn.Tanh(),
            nn.Linear(64, self.num_actions),
        )
        self.log_std_parameter = nn.Parameter(torch.zeros(self.num_actions))

    def compute(self, inputs, role=""):
        return self.net(inputs["observations"]), {"log_std": self.log_std_parameter}


class Value(DeterministicMixin, Model):
    def __init__(self, observation_space, action_space, device):
        Model.__init__(self, observation_space=observation_space, action_space=action_space, device=device)
        DeterministicMixin.__init__(self, clip_actions=False)
        self.net = nn.Sequential(
            nn.Linear(self.num_observations, 64), nn.Tanh(), nn.Linear(64, 64), nn.Tanh(), nn.Linear(64, 1)
        )

    def compute(self, inputs, role=""):
        return self.net(inputs["observations"]), {}


class KangarooPPO(PPO):
    """skrl's PPO, given each ended episode's final observation (same-step autoreset keeps it in
    ``infos["final_obs"]``) as that transition's next observation, for the time-limit bootstrap."""

    def record_transition(self, *, next_observations, terminated, truncated, infos, **kwargs):
        done = (terminated | truncated).view(-1)
        if done.any() and isinstance(infos, dict) and "final_obs" in infos:
            next_observations = next_observations.clone()
            for i in torch.nonzero(done).view(-1).tolist():
                next_observations[i] = torch.as_tensor(
                    np.asarray(infos["final_obs"][i]), dtype=torch.float32, device=next_observations.device
                ).view(-1)
        super().record_transition(
            next_observations=next_observations, terminated=terminated, truncated=truncated, infos=infos, **kwargs
        )
        self.recorded += int(terminated.numel())
        self.episode_ends += int(done.sum())


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1")
    p.add_argument("--timesteps", type=int, default=500_000, help="vector steps (each steps every sub-env)")
    p.add_argument("--num-envs", type=int, default=2)
    p.add_argument("--rollouts", type=int, default=1024, help="vector steps per PPO update")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--experiment-dir", default="runs/skrl")
    p.add_argument(
        "--autoreset",
        choices=("same-step", "next-step"),
        default="same-step",
        help="next-step (Gymnasium's default) only to see the fake transitions it makes: fake_transitions",
    )
    p.add_argument("--smoke", action="store_true", help="a tiny run (2 envs x 256 steps) and the autoreset check")
    args = p.parse_args(argv)
    if args.smoke:
        args.num_envs, args.rollouts, args.timesteps = 2, 256, 512
    os.environ.setdefault("MUJOCO_GL", "egl")  # inherited by the spawned workers
    t_start = time.time()
    if args.smoke:  # Gymnasium's checker on the bare env; skip the render check (headless machine).
        from gymnasium.utils.env_checker import check_env

        check_env(gym.make(f"kangaroo_gym:{args.env}").unwrapped, skip_render_check=True)

    set_seed(args.seed)
    torch.set_num_threads(1)
    mode = gym.vector.AutoresetMode.SAME_STEP if args.autoreset == "same-step" else gym.vector.AutoresetMode.NEXT_STEP
    vec = gym.make_vec(
        f"kangaroo_gym:{args.env}",
        num_envs=args.num_envs,
        vectorization_mode="async",
        vector_kwargs={"autoreset_mode": mode, "context": "spawn"},
        wrappers=[StepCount],
    )
    env = wrap_env(vec, wrapper="gymnasium")
    device = env.device
    memory = RandomMemory(memory_size=args.rollouts, num_envs=env.num_envs, device=device)
    models = {
        "policy": Policy(env.observation_space, env.action_space, device),
        "value": Value(env.observation_space, env.action_space, device),
    }
    cfg = PPO_CFG(
        rollouts=args.rollouts,
        learning_epochs=2 if args.smoke else 10,
        mini_batches=4 if args.smoke else 32,
        discount_factor=0.99,
        gae_lambda=0.95,
        learning_rate=3e-4,
        grad_norm_clip=0.5,
        ratio_clip=0.2,
        value_clip=0.2,
        entropy_loss_scale=0.0,
        value_loss_scale=0.5,
        time_limit_bootstrap=True,
        observation_preprocessor=RunningStandardScaler,
        observation_preprocessor_kwargs={"size": env.observation_space, "device": device},
        experiment=ExperimentCfg(directory=args.experiment_dir, write_interval="auto", checkpoint_interval="auto"),
    )
    agent = KangarooPPO(
        models=models,
        memory=memory,
        observation_space=env.observation_space,
        action_space=env.action_space,
        device=device,
        cfg=cfg,
    )
    agent.recorded = agent.episode_ends = 0
    trainer = SequentialTrainer(
        env=env,
        agents=agent,
        cfg={
            "timesteps": args.timesteps,
            "headless": True,
            "disable_progressbar": args.smoke,
            "close_environment_at_exit": False,
        },
    )
    trainer.train()
    real_steps = int(sum(vec.get_attr("real_steps")))
    env.close()
    out = {
        "example": "skrl_ppo",
        "env": args.env,
        "env_steps": agent.recorded,
        "sub_env_steps": real_steps,
        "episode_ends": agent.episode_ends,
        "fake_transitions": agent.recorded - real_steps,
        "autoreset_mode": args.autoreset,
        "seconds": round(time.time() - t_start, 1),
    }
    if args.smoke and args.autoreset == "same-step":
        assert agent.episode_ends > 0, "no episode ended: the check below proves nothing"
        assert agent.recorded == real_steps, out  # every recorded transition is a real env step
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
