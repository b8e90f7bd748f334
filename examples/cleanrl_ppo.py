"""CleanRL-style PPO (one file, torch only) on a kangaroo_gym task, with Gymnasium vector envs in worker processes.

    python examples/cleanrl_ppo.py --smoke                      # ~1k env steps, well under a minute
    python examples/cleanrl_ppo.py --env kangaroo_gym/KangarooHop-v1 --total-timesteps 1000000 --num-envs 2

The structure of CleanRL's ``ppo_continuous_action.py`` (rollout buffer, GAE, clipped surrogate, value clipping,
advantage normalisation, observation/reward normalisation wrappers), with two changes for Gymnasium 1.x:

* the vector env is an ``AsyncVectorEnv`` whose workers are *spawned* (fresh interpreters that never imported
  kangaroo_gym), so each makes its env from the id with its module prefix, ``kangaroo_gym:kangaroo_gym/<Task>-v1``
  (``gym.make`` imports ``kangaroo_gym`` first, which registers the ids);
* it uses same-step autoreset (``AutoresetMode.SAME_STEP``): the step that ends an episode already returns the next
  episode's first observation and the final one in ``info["final_obs"]``, so no fake transition (Gymnasium's default
  next-step autoreset spends one step, action ignored, on the reset) enters the buffer, and a time-limit truncation
  is bootstrapped from the value of the true final observation.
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
from torch.distributions.normal import Normal


def parse_args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1")
    p.add_argument("--total-timesteps", type=int, default=1_000_000)
    p.add_argument("--num-envs", type=int, default=2)
    p.add_argument("--num-steps", type=int, default=2048, help="steps per env per rollout")
    p.add_argument("--learning-rate", type=float, default=3e-4)
    p.add_argument("--gamma", type=float, default=0.99)
    p.add_argument("--gae-lambda", type=float, default=0.95)
    p.add_argument("--num-minibatches", type=int, default=32)
    p.add_argument("--update-epochs", type=int, default=10)
    p.add_argument("--clip-coef", type=float, default=0.2)
    p.add_argument("--ent-coef", type=float, default=0.0)
    p.add_argument("--vf-coef", type=float, default=0.5)
    p.add_argument("--max-grad-norm", type=float, default=0.5)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--save", default=None, metavar="PATH", help="save the agent's state_dict here at the end")
    p.add_argument("--smoke", action="store_true", help="a tiny run (2 envs x 256 steps x 2 updates) and checks")
    args = p.parse_args(argv)
    if args.smoke:
        args.num_envs, args.num_steps, args.total_timesteps = 2, 256, 2 * 256 * 2
        args.update_epochs, args.num_minibatches = 2, 4
    args.batch_size = args.num_envs * args.num_steps
    args.minibatch_size = args.batch_size // args.num_minibatches
    args.num_iterations = max(1, args.total_timesteps // args.batch_size)
    return args


def make_env(env_id: str, gamma: float):
    """A thunk for one worker: built in a spawned interpreter, so the id carries its module prefix."""

    def thunk():
        env = gym.make(f"kangaroo_gym:{env_id}")
        env = gym.wrappers.RecordEpisodeStatistics(env)
        env = gym.wrappers.ClipAction(env)
        env = gym.wrappers.NormalizeObservation(env)
        env = gym.wrappers.TransformObservation(env, lambda obs: np.clip(obs, -10, 10), env.observation_space)
        env = gym.wrappers.NormalizeReward(env, gamma=gamma)
        env = gym.wrappers.TransformReward(env, lambda r: float(np.clip(r, -10, 10)))
        return env

    return thunk


def layer_init(layer, std=np.sqrt(2), bias_const=0.0):
    torch.nn.init.orthogonal_(layer.weight, std)
    torch.nn.init.constant_(layer.bias, bias_const)
    return layer


class Agent(nn.Module):
    def __init__(self, obs_dim: int, act_dim: int):
        super().__init__()
        self.critic = nn.Sequential(
            layer_init(nn.Linear(obs_dim, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, 1), std=1.0),
        )
        self.actor_mean = nn.Sequential(
            layer_init(nn.Linear(obs_dim, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, 64)),
            nn.Tanh(),
            layer_init(nn.Linear(64, act_dim), std=0.01),
        )
        self.actor_logstd = nn.Parameter(torch.zeros(1, act_dim))

    def get_value(self, x):
        return self.critic(x)

    def get_action_and_value(self, x, action=None):
        mean = self.actor_mean(x)
        std = torch.exp(self.actor_logstd.expand_as(mean))
        probs = Normal(mean, std)
        if action is None:
            action = probs.sample()
        return action, probs.log_prob(action).sum(1), probs.entropy().sum(1), self.critic(x)


def main(argv=None) -> int:
    args = parse_args(argv)
    os.environ.setdefault("MUJOCO_GL", "egl")  # inherited by the spawned workers
    t_start = time.time()
    if args.smoke:  # Gymnasium's checker on the bare env; skip the render check (headless machine).
        from gymnasium.utils.env_checker import check_env

        check_env(gym.make(f"kangaroo_gym:{args.env}").unwrapped, skip_render_check=True)

    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(1)
    envs = gym.vector.AsyncVectorEnv(
        [make_env(args.env, args.gamma) for _ in range(args.num_envs)],
        context="spawn",
        autoreset_mode=gym.vector.AutoresetMode.SAME_STEP,
    )
    assert isinstance(envs.single_action_space, gym.spaces.Box), "continuous actions only"
    obs_dim = int(np.prod(envs.single_observation_space.shape))
    act_dim = int(np.prod(envs.single_action_space.shape))
    agent = Agent(obs_dim, act_dim)
    optimizer = torch.optim.Adam(agent.parameters(), lr=args.learning_rate, eps=1e-5)

    obs = torch.zeros((args.num_steps, args.num_envs, obs_dim))
    actions = torch.zeros((args.num_steps, args.num_envs, act_dim))
    logprobs = torch.zeros((args.num_steps, args.num_envs))
    rewards = torch.zeros((args.num_steps, args.num_envs))
    dones = torch.zeros((args.num_steps, args.num_envs))  # the episode ended at this step (terminated or truncated)
    values = torch.zeros((args.num_steps, args.num_envs))

    global_step, episodes, returns = 0, 0, []
    next_obs, _ = envs.reset(seed=args.seed)
    next_obs = torch.tensor(next_obs, dtype=torch.float32)
    for iteration in range(1, args.num_iterations + 1):
        frac = 1.0 - (iteration - 1.0) / args.num_iterations
        optimizer.param_groups[0]["lr"] = frac * args.learning_rate
        for step in range(args.num_steps):
            global_step += args.num_envs
            obs[step] = next_obs
            with torch.no_grad():
                action, logprob, _, value = agent.get_action_and_value(next_obs)
            values[step] = value.flatten()
            actions[step], logprobs[step] = action, logprob
            next_obs_np, reward, terminations, truncations, infos = envs.step(action.numpy())
            reward = torch.tensor(reward, dtype=torch.float32)
            # Same-step autoreset: a truncated episode's final observation is in infos; bootstrap from its value.
            if truncations.any() and "final_obs" in infos:
                for i in np.flatnonzero(truncations & ~terminations):
                    final = torch.tensor(infos["final_obs"][i], dtype=torch.float32).unsqueeze(0)
                    with torch.no_grad():
                        reward[i] += args.gamma * agent.get_value(final).item()
            rewards[step] = reward
            dones[step] = torch.tensor(np.logical_or(terminations, truncations), dtype=torch.float32)
            next_obs = torch.tensor(next_obs_np, dtype=torch.float32)
            if "final_info" in infos and "episode" in infos["final_info"]:
                ended = infos["final_info"]["_episode"]
                for r in np.asarray(infos["final_info"]["episode"]["r"])[ended]:
                    episodes += 1
                    returns.append(float(r))

        with torch.no_grad():  # GAE; dones[t] cuts the bootstrap from step t to t + 1 (a new episode)
            next_value = agent.get_value(next_obs).reshape(1, -1)
            advantages = torch.zeros_like(rewards)
            lastgaelam = 0
            for t in reversed(range(args.num_steps)):
                nextvalues = next_value if t == args.num_steps - 1 else values[t + 1]
                nonterminal = 1.0 - dones[t]
                delta = rewards[t] + args.gamma * nextvalues * nonterminal - values[t]
                advantages[t] = lastgaelam = delta + args.gamma * args.gae_lambda * nonterminal * lastgaelam
            returns_t = advantages + values

        b_obs, b_actions = obs.reshape(-1, obs_dim), actions.reshape(-1, act_dim)
        b_logprobs, b_advantages = logprobs.reshape(-1), advantages.reshape(-1)
        b_returns, b_values = returns_t.reshape(-1), values.reshape(-1)
        b_inds = np.arange(args.batch_size)
        for _epoch in range(args.update_epochs):
            np.random.shuffle(b_inds)
            for start in range(0, args.batch_size, args.minibatch_size):
                mb = b_inds[start : start + args.minibatch_size]
                _, newlogprob, entropy, newvalue = agent.get_action_and_value(b_obs[mb], b_actions[mb])
                ratio = (newlogprob - b_logprobs[mb]).exp()
                mb_adv = b_advantages[mb]
                mb_adv = (mb_adv - mb_adv.mean()) / (mb_adv.std() + 1e-8)
                pg_loss = torch.max(
                    -mb_adv * ratio, -mb_adv * torch.clamp(ratio, 1 - args.clip_coef, 1 + args.clip_coef)
                ).mean()
                newvalue = newvalue.view(-1)
                v_clipped = b_values[mb] + torch.clamp(newvalue - b_values[mb], -args.clip_coef, args.clip_coef)
                v_loss = 0.5 * torch.max((newvalue - b_returns[mb]) ** 2, (v_clipped - b_returns[mb]) ** 2).mean()
                loss = pg_loss - args.ent_coef * entropy.mean() + v_loss * args.vf_coef
                optimizer.zero_grad()
                loss.backward()
                nn.utils.clip_grad_norm_(agent.parameters(), args.max_grad_norm)
                optimizer.step()
        recent = returns[-10:]
        print(
            f"iteration {iteration}/{args.num_iterations}  env steps {global_step}  episodes {episodes}  "
            f"return (last 10) {np.mean(recent) if recent else float('nan'):.2f}  "
            f"{global_step / (time.time() - t_start):.0f} steps/s",
            flush=True,
        )
    envs.close()
    if args.save:
        torch.save(agent.state_dict(), args.save)
    print(
        json.dumps(
            {
                "example": "cleanrl_ppo",
                "env": args.env,
                "env_steps": global_step,
                "episodes": episodes,
                "seconds": round(time.time() - t_start, 1),
            }
        )
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
