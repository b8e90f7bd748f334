"""Record (``python tests/v0_fingerprint.py > tests/data/v0_fingerprint.json``) or recompute the -v0 fingerprint: a
seeded random-action run of every -v0 id (with and without slack wires), its return and its last observation."""

from __future__ import annotations

import json

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.tasks import TASKS, VARIANTS

#: (run name, -v0 id) of every task of the registry that has a -v0, planar ones first: ("Jump",
#: "kangaroo_gym/KangarooJump-v0"), ..., ("TailSit3D", "kangaroo_gym/KangarooTailSit3D-v0").
RUNS = tuple(
    (f"{task.short}{suffix}", task.env_id(variant, "v0"))
    for suffix, variant in VARIANTS
    for task in TASKS.values()
    if "v0" in task.versions and (suffix, variant) in task.variants
)
STEPS = 100


def fingerprint() -> dict[str, dict]:
    out = {}
    for name, env_id in RUNS:
        for slack in (False, True):
            env = gym.make(env_id, slack_wires=slack)
            obs, _ = env.reset(seed=5)
            rng = np.random.default_rng(5)
            total = 0.0
            for _ in range(STEPS):
                obs, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 10).astype(np.float32))
                total += reward
                if terminated or truncated:
                    break
            out[f"{name}{'-slack' if slack else ''}"] = {
                "return": total,
                "obs": obs.astype(float).tolist(),
                "info_keys": sorted(info),
            }
            env.close()
    return out


if __name__ == "__main__":
    import mujoco

    print(json.dumps({"mujoco": mujoco.__version__, "steps": STEPS, "runs": fingerprint()}, indent=1))
