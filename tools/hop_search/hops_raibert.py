"""Per-hop summary of one RaibertHopper episode on KangarooHop-v0: one line at each phase change.

    MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python -m tools.hop_search.hops_raibert --speed 1.0 --seed 100 \
        [--seconds 10] [--kwargs '{"speed_gain": 0.07}']

Per phase change (the step that enters the new phase): time, the phase entered, the previous phase's duration,
COM forward speed and height, torso pitch and pitch rate, the mean contact point relative to the COM (x, z; at
touchdown this is where the foot landed, next to the flight's foot target ``tgt``), the left hip / knee angles,
and the tail base angle.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.search_raibert import to_kwargs


def run(speed: float, seed: int, kwargs: dict, seconds: float, env_kwargs: dict | None = None) -> dict:
    env = gym.make("kangaroo_gym/KangarooHop-v0", **(env_kwargs or {}))
    base = env.unwrapped
    c = RaibertHopper(env, **to_kwargs(kwargs))  # SPACE names (swing_scale) or kwargs
    obs, info = env.reset(seed=seed, options={"target_speed": speed})
    state, x0, t, last_phase, t_phase, target = None, base.com_x, 0.0, None, 0.0, (np.nan, np.nan)
    print("    t  enter   prev_dur   vx     h     pitch  rate   foot_x  foot_z  tgt_x  tgt_z   hip   knee  tail0")
    for _ in range(int(round(seconds / base.dt))):
        action, state = c.predict(obs, state)
        if state["phase"] == "flight" and "foot_target" in state:
            target = state["foot_target"]
        if state["phase"] != last_phase:
            kin = c.kin
            p = 0.5 * (kin.foot_point(0, c.contact_along) + kin.foot_point(1, c.contact_along)) - kin.com()
            print(f"{t:5.2f} {state['phase']:7s} {t - t_phase:6.3f} {kin.com_velocity()[0]:+6.2f} {kin.com()[2]:.3f} "
                  f"{obs[29]:+.3f} {obs[32]:+6.2f}  {p[0]:+.3f} {p[2]:+.3f}  {target[0]:+.3f} {target[1]:+.3f} "
                  f"{obs[0]:+.2f} {obs[1]:+.2f} {obs[6]:+.2f}")
            last_phase, t_phase = state["phase"], t
        obs, reward, term, trunc, info = env.step(action)
        t += base.dt
        if term or trunc:
            break
    out = dict(t=round(t, 2), hops=info["hop_count"], mean_speed=(base.com_x - x0) / t, fell=bool(term),
               success=bool(info["is_success"]))
    env.close()
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--kwargs", default="{}")
    ap.add_argument("--env-kwargs", default="{}", help='JSON: KangarooHop-v0 kwargs, e.g. \'{"slack_wires": true}\'')
    a = ap.parse_args()
    print(run(a.speed, a.seed, json.loads(a.kwargs), a.seconds, json.loads(a.env_kwargs)))
