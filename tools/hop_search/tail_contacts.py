"""How often the tail touches the floor at the RaibertHopper's touchdowns (KangarooHop-v0, 5 episodes).

    PYTHONPATH=. .venv/bin/python tools/hop_search/tail_contacts.py '{"tail_cocontraction": 30}' 200

Prints the number of touchdowns, how many of them had a tail body on the floor within the first 3 control steps
(30 ms) of the stance, the control steps with a tail-floor contact in all, and the mean forward speed lost in
those 3 steps.
"""

from __future__ import annotations

import json
import sys

import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper


def main(kwargs: dict, first_seed: int, episodes: int = 5) -> None:
    env = gym.make("kangaroo_gym/KangarooHop-v0")
    m, d = env.unwrapped.model, env.unwrapped.data
    tail = {i for i in range(m.nbody) if "tail" in mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, i).lower()}
    floor = {i for i in range(m.ngeom) if m.geom_bodyid[i] == 0}
    n_td = tail_td = tail_steps = 0
    drops = []
    for seed in range(first_seed, first_seed + episodes):
        c = RaibertHopper(env, **kwargs)
        obs, _ = env.reset(seed=seed, options={"target_speed": 1.0})
        state, last, k_td, v_td, touched = None, None, -10, 0.0, False
        for k in range(1000):
            action, state = c.predict(obs, state)
            if state["phase"] == "stance" and last == "flight":
                n_td, k_td, v_td, touched = n_td + 1, k, float(c.kin.com_velocity()[0]), False
            touch = any((m.geom_bodyid[d.contact[j].geom1] in tail and d.contact[j].geom2 in floor)
                        or (m.geom_bodyid[d.contact[j].geom2] in tail and d.contact[j].geom1 in floor)
                        for j in range(d.ncon))
            tail_steps += touch
            if state["phase"] == "stance" and k - k_td <= 3:
                touched = touched or touch
                if k - k_td == 3:
                    tail_td += touched
                    drops.append(v_td - float(c.kin.com_velocity()[0]))
            last = state["phase"]
            obs, _, term, trunc, _ = env.step(action)
            if term or trunc:
                break
    print(kwargs, f"touchdowns {n_td}, tail on the floor within 30 ms {tail_td}, tail-floor steps {tail_steps}, "
          f"speed lost in 30 ms {np.mean(drops):.3f} m/s")


if __name__ == "__main__":
    main(json.loads(sys.argv[1]), int(sys.argv[2]))
