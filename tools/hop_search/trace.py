"""Run one KangarooHop-v0 episode with a hopper and print a per-step trace (diagnostics for the hop search).

    MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python -m tools.hop_search.trace --policy hop-cycle --speed 1.0 \
        --seed 0 [--every 2] [--kwargs '{"push_force": 2.0}']
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import make_controller


def run(policy: str, speed: float, seed: int, kwargs: dict, seconds: float = 10.0, every: int = 1,
        quiet: bool = False, env_kwargs: dict | None = None):
    env = gym.make("kangaroo_gym/KangarooHop-v0", **(env_kwargs or {}))
    c = make_controller(policy, env, **kwargs)
    obs, info = env.reset(seed=seed, options={"target_speed": speed})
    state, t, x0 = None, 0.0, env.unwrapped.com_x
    steps = int(round(seconds / env.unwrapped.dt))
    for k in range(steps):
        action, state = c.predict(obs, state)
        obs, reward, term, trunc, info = env.step(action)
        t += env.unwrapped.dt
        if not quiet and k % every == 0:
            b = env.unwrapped
            print(f"{t:5.2f} {state['phase']:8s} h={info['torso_height']:.3f} p={info['torso_pitch']:+.3f} "
                  f"vx={info['forward_speed']:+.2f} feet={np.round(info['foot_contact'], 0)} "
                  f"tail={info['tail_contact']:.0f} hops={info['hop_count']} q={np.round(obs[:3], 2)} "
                  f"x={b.com_x - x0:.2f}")
        if term or trunc:
            break
    b = env.unwrapped
    out = dict(t=t, hops=info["hop_count"], mean_speed=(b.com_x - x0) / t, success=bool(info["is_success"]),
               fell=bool(term))
    env.close()
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--policy", default="hop-cycle")
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--kwargs", default="{}")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args()
    print(run(a.policy, a.speed, a.seed, json.loads(a.kwargs), a.seconds, a.every, a.quiet))
