"""The COM's advance in each second of RaibertHopper episodes on KangarooHop-v0 (where the 10 s mean speed is lost).

    MUJOCO_GL=egl OMP_NUM_THREADS=1 PYTHONPATH=. .venv/bin/python tools/hop_search/speed_profile.py \
        [--kwargs '{"speed_integral_gain": 0.03}'] [--seeds 0,1,2] [--speed 1.0]

One line per seed: time up, mean speed since reset (the task's), the COM advance (m) in each whole second, and the
env's ``is_success`` at the end.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.search_cycle import episode
from tools.hop_search.search_raibert import to_kwargs


def profile(env, controller, speed: float, seed: int, seconds: float = 10.0) -> dict:
    r = episode(env, controller, speed, seed, seconds, per_second=True)
    return dict(t=r["t"], mean_speed=r["v"], per_second=r["per_second"], success=r["success"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--kwargs", default="{}", help="JSON RaibertHopper kwargs (or search_raibert SPACE names)")
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--seconds", type=float, default=10.0)
    a = ap.parse_args()
    env = gym.make("kangaroo_gym/KangarooHop-v0")
    controller = RaibertHopper(env, **to_kwargs(json.loads(a.kwargs)))
    for seed in (int(s) for s in a.seeds.split(",")):
        r = profile(env, controller, a.speed, seed, a.seconds)
        print(f"{seed}: up {r['t']:.2f} s, mean {r['mean_speed']:.3f} m/s, per second",
              " ".join(f"{v:.2f}" for v in r["per_second"]), "success" if r["success"] else "")


if __name__ == "__main__":
    main()
