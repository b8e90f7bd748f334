"""Cross-entropy search over RaibertHopper parameters on KangarooHop-v0, scored on hopping (ONE process, no pool).

Differs from ``search_cycle.py --policy raibert`` (runs e, f of README.md, which learned to stand still) in the
score, which counts only time spent hopping:

    score = f^p * h * (1 + w * max(0, 1 - |v_mean - v*| / v*)),   f = time up / episode length,
    h = min(1, hops / (min_hop_rate * time up))

(hops = the env's count; ``--min-hop-rate`` 1.5 /s by default, above the env's success rate of 1 /s), and in its
box (``SPACE``), which covers the options added for hopping (axial force cap, force priority, the swing gains as
one scale of the cycle hopper's). Seeds 100.. (``--seed-offset``), so the harness's seeds 0-9 stay held out.

    MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python -m tools.hop_search.search_raibert --speed 1.0 \
        --iterations 10 --population 16 --seeds 3 --seconds 5 --out tools/hop_search/results/raibert_g.json

``--free a,b`` searches only those SPACE names (the others held at ``--init`` or the defaults); ``--box
'{"stance_time": [0.07, 0.35]}'`` widens (or narrows) the box of searched names for one run.
``--eval '{...}'`` scores one parameter set (a dict of SPACE names, or any RaibertHopper kwargs) and prints the
per-seed results.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.search_cycle import cross_entropy, episode

#: name -> (low, high) of the search box.
SPACE = {
    "stance_time": (0.12, 0.35),
    "rest_length": (0.48, 0.58),
    "touchdown_length": (0.42, 0.56),
    "damping": (0.0, 150.0),
    "apex_height": (0.0, 0.1),
    "energy_gain": (0.0, 100.0),
    "energy_force_max": (50.0, 400.0),
    "axial_force_max": (1.5, 3.5),
    "pitch_target": (0.3, 0.6),
    "pitch_kp": (0.0, 150.0),
    "pitch_kd": (0.0, 20.0),
    "speed_gain": (0.0, 0.15),
    "tail_kp": (0.0, 60.0),
    "tail_kd": (0.0, 6.0),
    "contact_along": (0.0, 0.06),
    "touchdown_foot_pitch": (-0.2, 0.15),
    "swing_scale": (0.5, 2.0),
    "launch_force": (1.8, 2.6),
    "launch_time": (0.08, 0.18),
    "liftoff_pitch_rate": (-1.0, 3.0),
    "retraction_length": (0.32, 0.48),
    "retraction_time": (0.0, 0.15),
    "tail_stance_tension": (-60.0, 60.0),
    "tail_swing_feedforward": (-0.1, 0.1),
    "placement_pitch_gain": (-0.3, 0.3),
    "touchdown_pitch_prediction": (0.0, 1.0),
    "swing_lead": (0.0, 0.04),
    "liftoff_pitch_rate_speed": (-1.0, 2.0),
    "touchdown_speed_matching": (0.0, 1.0),
    "touchdown_descent_matching": (0.0, 0.8),
    "matching_window": (0.02, 0.15),
    "speed_integral_gain": (0.0, 0.03),
    "speed_integral_limit": (0.0, 0.08),
    "tail_cocontraction": (30.0, 150.0),
    "touchdown_length_speed": (-0.1, 0.05),
    "speed_command_limit": (1.0, 1.7),
    "apex_height_speed": (0.0, 0.08),
    "placement_offset": (-0.08, 0.04),
}

#: The flight joint PD that ``swing_scale`` multiplies (the cycle hopper's swing gains, cycle_hopper.py).
SWING_KP = (57.0, 38.0, 6.5)
SWING_KD = (2.85, 1.9, 0.32)


def to_kwargs(x: dict[str, float]) -> dict:
    kw = dict(x)
    if "swing_scale" in kw:
        k = kw.pop("swing_scale")
        kw["swing_kp"] = tuple(k * g for g in SWING_KP)
        kw["swing_kd"] = tuple(k * g for g in SWING_KD)
    return kw


def score(env, kwargs: dict, speed: float, seeds, seconds: float, speed_weight: float = 2.0,
          survival_power: float = 1.0, min_hop_rate: float = 1.5, hop_floor: float = 0.0, success_weight: float = 0.0,
          detail: bool = False):
    c = RaibertHopper(env, **kwargs)
    runs = [episode(env, c, speed, s, seconds) for s in seeds]
    total = 0.0
    for r in runs:
        f = r["t"] / seconds
        h = min(1.0, r["hops"] / max(min_hop_rate * r["t"], 1e-9))
        err = abs(r["v"] - speed) / max(speed, 0.1)
        hop_credit = hop_floor + (1.0 - hop_floor) * h  # hop_floor 0: no credit without hops
        total += f ** survival_power * hop_credit * (1.0 + speed_weight * max(0.0, 1.0 - err))
        total += success_weight * r["success"]  # the env's is_success at the episode's end
    total /= len(runs)
    return (total, runs) if detail else total


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--iterations", type=int, default=10)
    ap.add_argument("--population", type=int, default=16)
    ap.add_argument("--elite", type=float, default=0.25)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--seed-offset", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--init", default="{}", help="JSON: start mean (names of SPACE), else the box centre")
    ap.add_argument("--fixed", default="{}", help="JSON: RaibertHopper kwargs held fixed")
    ap.add_argument("--sigma", type=float, default=0.25, help="initial std (fraction of the box)")
    ap.add_argument("--rng", type=int, default=0)
    ap.add_argument("--speed-weight", type=float, default=2.0)
    ap.add_argument("--survival-power", type=float, default=1.0)
    ap.add_argument("--min-hop-rate", type=float, default=1.5)
    ap.add_argument("--success-weight", type=float, default=0.0,
                    help="added per episode that ends in the env's success (up the whole time, speed within 10 %%)")
    ap.add_argument("--free", default=None,
                    help="comma-separated SPACE names searched; the others are held at --init (or the defaults)")
    ap.add_argument("--eval", default=None)
    ap.add_argument("--out", default=None)
    ap.add_argument("--env-kwargs", default="{}", help='JSON: KangarooHop-v0 kwargs, e.g. \'{"slack_wires": true}\'')
    ap.add_argument("--box", default="{}",
                    help='JSON: {name: [low, high]} replacing SPACE bounds for this run (e.g. a shorter stance_time)')
    a = ap.parse_args()
    env = gym.make("kangaroo_gym/KangarooHop-v0", **json.loads(a.env_kwargs))
    seeds = list(range(a.seed_offset, a.seed_offset + a.seeds))
    fixed = json.loads(a.fixed)
    opts = dict(speed_weight=a.speed_weight, survival_power=a.survival_power, min_hop_rate=a.min_hop_rate,
                success_weight=a.success_weight)
    if a.eval is not None:
        s, runs = score(env, {**fixed, **to_kwargs(json.loads(a.eval))}, a.speed, seeds, a.seconds, detail=True,
                        **opts)
        print(f"score {s:.3f}")
        for seed, r in zip(seeds, runs):
            print(seed, r)
        return
    names = a.free.split(",") if a.free else list(SPACE)
    unknown = [n for n in names if n not in SPACE]
    if unknown:
        raise SystemExit(f"--free: not SPACE names: {unknown}")
    space = {n: SPACE[n] for n in names}
    for name, box in json.loads(a.box).items():
        if name not in space or len(box) != 2 or not box[0] < box[1]:
            raise SystemExit(f"--box: {name!r} must be a searched name with [low, high], low < high; got {box!r}")
        space[name] = (float(box[0]), float(box[1]))
    init = json.loads(a.init)
    if a.free:
        fixed = {**to_kwargs({n: v for n, v in init.items() if n not in names}), **fixed}
    cross_entropy(lambda params: score(env, {**fixed, **to_kwargs(params)}, a.speed, seeds, a.seconds, **opts),
                  space, init, a)


if __name__ == "__main__":
    main()
