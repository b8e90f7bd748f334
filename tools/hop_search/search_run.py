"""Cross-entropy search over the RaibertHopper's running-gait parameters (``gait="run"``, ``stance_law="strut"``:
the SAC gait's structure, README.md round 3) on KangarooHop-v0. ONE process. Needs the prototype's options in
raibert.py: ``git apply tools/hop_search/run_prototype.patch`` first (not merged: the gait did not beat the hop).

    PYTHONPATH=. OMP_NUM_THREADS=1 .venv/bin/python tools/hop_search/search_run.py --speed 2.0 --iterations 10 \
        --population 20 --seeds 3 --seconds 5 --out tools/hop_search/results/run_a.json [--init '{...}']
    ... --eval '{...}'   # score one set (names of SPACE or RaibertHopper kwargs), per-seed results

Score as search_raibert.py's, but with a floor on the hop credit so that survival alone counts from the start
(the first running gaits hop 0 times): ``f^p (h0 + (1 - h0) h) (1 + w max(0, 1 - |v - v*| / v*))``, h0 =
``--hop-floor``; seeds 100.. (``--seed-offset``).
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym

import kangaroo_gym  # noqa: F401
from tools.hop_search.search_cycle import cross_entropy, episode
from tools.hop_search.search_raibert import score as raibert_score
from tools.hop_search.search_raibert import to_kwargs as raibert_kwargs

#: Held fixed: the running gait with the strut stance, no speed cap, the hop gait's speed options off.
FIXED = {"gait": "run", "stance_law": "strut", "speed_command_limit": None, "speed_integral_gain": 0.0,
         "touchdown_length_speed": 0.0, "touchdown_pitch_prediction": 0.0, "swing_lead": 0.0,
         "touchdown_speed_matching": 0.0, "touchdown_descent_matching": 0.0}

SPACE = {
    "pitch_target": (0.0, 0.5),
    "pitch_kp": (0.0, 150.0),
    "pitch_kd": (0.0, 20.0),
    "strut_pitch_scale": (0.3, 4.0),
    "strut_hip_torque": (-15.0, 15.0),
    "strut_ankle": (0.0, 0.9),
    "strut_ankle_kp": (5.0, 100.0),
    "strut_push_ankle": (0.0, 1.2),
    "strut_push_time": (0.0, 0.08),
    "max_stance_time": (0.03, 0.15),
    "min_stance_time": (0.01, 0.06),
    "min_flight_time": (0.01, 0.08),
    "speed_gain": (0.0, 0.2),
    "placement_offset": (-0.2, 0.1),
    "tail_kp": (0.0, 40.0),
    "tail_kd": (0.0, 4.0),
    "tail_moment_bias": (-15.0, 5.0),
    "tail_cocontraction": (10.0, 150.0),
    "swing_scale": (0.4, 2.0),
    "tuck_hip": (-0.8, 0.2),
    "tuck_knee": (-1.6, -0.3),
    "tuck_ankle": (-1.2, 0.4),
    "contact_along": (0.0, 0.2),
    "launch_force": (1.8, 2.6),
    "launch_time": (0.08, 0.18),
    "speed_integral_gain": (0.0, 0.03),
    "speed_integral_limit": (0.0, 0.1),
    "tuck_time": (0.0, 0.12),
}

START = {"pitch_target": 0.15, "tail_moment_bias": -10.0, "tail_kp": 20.0, "strut_pitch_scale": 3.0,
         "speed_gain": 0.08, "contact_along": 0.1, "max_stance_time": 0.08}


def to_kwargs(x: dict) -> dict:
    kw = raibert_kwargs(dict(x))
    tuck = [kw.pop(k, d) for k, d in (("tuck_hip", -0.2), ("tuck_knee", -0.9), ("tuck_ankle", -1.3))]
    kw["swing_tuck"] = tuple(tuck)
    ankle, ankle_kp = kw.pop("strut_ankle", 0.4), kw.pop("strut_ankle_kp", 30.0)
    kw["strut_angles"] = (0.05, ankle)
    kw["strut_kp"] = (150.0, ankle_kp)
    kw["strut_kd"] = (5.0, ankle_kp / 30.0)
    return {**FIXED, **kw}


def score(env, kwargs: dict, speed: float, seeds, seconds: float, min_hop_rate: float = 1.0,
          hop_floor: float = 0.3, **options):
    """search_raibert.score with this search's defaults: a floor on the hop credit, one hop per second."""
    return raibert_score(env, kwargs, speed, seeds, seconds, min_hop_rate=min_hop_rate, hop_floor=hop_floor,
                         **options)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed", type=float, default=2.0)
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--population", type=int, default=20)
    ap.add_argument("--elite", type=float, default=0.25)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--seed-offset", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--init", default=None, help="JSON start mean (SPACE names); default START")
    ap.add_argument("--sigma", type=float, default=0.2)
    ap.add_argument("--rng", type=int, default=0)
    ap.add_argument("--speed-weight", type=float, default=2.0)
    ap.add_argument("--survival-power", type=float, default=1.0)
    ap.add_argument("--min-hop-rate", type=float, default=1.0)
    ap.add_argument("--hop-floor", type=float, default=0.3)
    ap.add_argument("--eval", default=None)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    env = gym.make("kangaroo_gym/KangarooHop-v0")
    seeds = list(range(a.seed_offset, a.seed_offset + a.seeds))
    opts = dict(speed_weight=a.speed_weight, survival_power=a.survival_power, min_hop_rate=a.min_hop_rate, hop_floor=a.hop_floor)
    if a.eval is not None:
        s, runs = score(env, to_kwargs(json.loads(a.eval)), a.speed, seeds, a.seconds, detail=True, **opts)
        print(f"score {s:.3f}")
        for seed, r in zip(seeds, runs):
            print(seed, r)
        return
    init = START if a.init is None else json.loads(a.init)
    cross_entropy(lambda p: score(env, to_kwargs(p), a.speed, seeds, a.seconds, **opts), SPACE, init, a)


if __name__ == "__main__":
    main()
