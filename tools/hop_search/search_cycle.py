"""Cross-entropy search over CycleHopper (hop-cycle) or RaibertHopper (``--policy raibert``) parameters on
KangarooHop-v0; ONE process, no pool.

Each candidate runs ``--seconds`` s episodes at one target speed over ``--seeds`` seeds (seeds 100.. so that the
harness's seeds 0-9 stay out of the search) and is scored per episode as

    score = f^p * (1 + w * max(0, 1 - |v_mean - v*| / v*)),   f = time up / episode length,

(v_mean the mean forward speed of the COM over the time up, w = ``--speed-weight``, 2, p = ``--survival-power``, 1), averaged over the seeds: survival first, then speed.
The sampling distribution is a diagonal Gaussian in the box of ``SPACE`` (normalised to [0, 1]); the elite
fraction refits it; the best candidate seen is printed with its kwargs as JSON.

    MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python -m tools.hop_search.search_cycle --speed 1.0 \
        --iterations 12 --population 20 --seeds 3 --seconds 5 --out tools/hop_search/results/cycle_v1.0.json

``--eval '{"push_force": 2.0}'`` scores one parameter set instead (and prints the per-seed results).
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import CycleHopper, RaibertHopper

#: name -> (low, high) of the search box (hop-cycle).
SPACE = {
    "push_force": (1.6, 3.0),
    "push_time": (0.08, 0.25),
    "push_lean": (0.0, 0.4),
    "lean_speed_gain": (0.0, 0.5),
    "push_pitch_kp": (0.0, 200.0),
    "push_pitch_kd": (0.0, 25.0),
    "cop_limit": (0.02, 0.17),
    "balance_time": (0.0, 0.2),
    "extra_balance_time": (0.0, 0.4),  # max_balance_time = balance_time + this
    "launch_pitch_window": (0.02, 0.5),
    "balance_pitch_kp": (20.0, 200.0),
    "balance_pitch_kd": (0.0, 30.0),
    "pitch_target": (0.15, 0.5),
    "placement_time": (0.0, 0.2),
    "placement_gain": (0.0, 0.3),
    "placement_offset": (-0.05, 0.15),
    "leg_length": (0.45, 0.58),
    "tail_kp": (-30.0, 30.0),
    "tail_kd": (-4.0, 4.0),
    "tail_tension": (10.0, 60.0),
    "extra_push_time": (0.0, 0.1),  # push_max_time = push_time + this
    "swing_scale": (0.5, 2.0),  # swing_kp, swing_kd = this x (53, 35.3, 6), (2.65, 1.77, 0.3)
}


#: The search box of the Raibert hopper (``launch_force`` set: the launch pushes through the COM).
RAIBERT_SPACE = {
    "stance_time": (0.12, 0.4),
    "rest_length": (0.5, 0.62),
    "damping": (0.0, 80.0),
    "apex_height": (0.0, 0.15),
    "energy_gain": (0.0, 100.0),
    "pitch_kp": (0.0, 200.0),
    "pitch_kd": (0.0, 30.0),
    "pitch_target": (0.15, 0.5),
    "speed_gain": (0.0, 0.15),
    "touchdown_length": (0.48, 0.6),
    "tail_kp": (-30.0, 30.0),
    "tail_kd": (-4.0, 4.0),
    "contact_along": (0.0, 0.06),
    "touchdown_force": (10.0, 80.0),
    "min_stance_time": (0.03, 0.15),
    "min_flight_time": (0.03, 0.12),
    "launch_time": (0.08, 0.2),
    "launch_force": (1.5, 3.0),
    "touchdown_foot_pitch": (-0.3, 0.1),
}
CLASSES = {"hop-cycle": (CycleHopper, SPACE), "raibert": (RaibertHopper, RAIBERT_SPACE)}


def to_kwargs(x: dict[str, float]) -> dict[str, float]:
    kw = dict(x)
    if "extra_balance_time" in kw:
        kw["max_balance_time"] = kw.get("balance_time", 0.198) + kw.pop("extra_balance_time")
    if "swing_scale" in kw:
        k = kw.pop("swing_scale")
        kw["swing_kp"] = tuple(k * g for g in (53.0, 35.3, 6.0))
        kw["swing_kd"] = tuple(k * g for g in (2.65, 1.77, 0.3))
    if "extra_push_time" in kw:
        kw["push_max_time"] = kw.get("push_time", 0.1512) + kw.pop("extra_push_time")
    if "launch_pitch_window" in kw:
        kw.setdefault("launch_rate_window", 10.0 * kw["launch_pitch_window"])
    return kw


def episode(env, controller, speed: float, seed: int, seconds: float, per_second: bool = False) -> dict:
    """One seeded episode: time up ``t``, mean speed ``v`` since reset (the task's), hops, fell, the env's success;
    with ``per_second``, also the COM's advance (m) in each whole second (``per_second``, speed_profile.py)."""
    obs, _ = env.reset(seed=seed, options={"target_speed": speed})
    base = env.unwrapped
    steps_per_second = int(round(1.0 / base.dt))
    x0, state, t, info, fell, marks = base.com_x, None, 0.0, {}, False, [base.com_x]
    for step in range(1, int(round(seconds / base.dt)) + 1):
        action, state = controller.predict(obs, state)
        obs, _, term, trunc, info = env.step(action)
        t += base.dt
        if per_second and step % steps_per_second == 0:
            marks.append(base.com_x)
        if term or trunc:
            fell = bool(term)
            break
    out = dict(t=t, v=(base.com_x - x0) / max(t, 1e-9), hops=int(info.get("hop_count", 0)), fell=fell,
               success=bool(info.get("is_success", False)))
    if per_second:
        out["per_second"] = [b - a for a, b in zip(marks, marks[1:])]
    return out


def score(env, kwargs: dict, speed: float, seeds, seconds: float, detail: bool = False, cls=CycleHopper,
          speed_weight: float = 2.0, survival_power: float = 1.0):
    c = cls(env, **kwargs)
    runs = [episode(env, c, speed, s, seconds) for s in seeds]
    total = 0.0
    for r in runs:
        f = r["t"] / seconds
        err = abs(r["v"] - speed) / max(speed, 0.1)
        total += f ** survival_power * (1.0 + speed_weight * max(0.0, 1.0 - err))
    total /= len(runs)
    return (total, runs) if detail else total


def cross_entropy(objective, space: dict[str, tuple[float, float]], init: dict[str, float], a, batch=None) -> None:
    """Cross-entropy search (diagonal Gaussian over the box ``space``, elite fraction ``a.elite``) maximizing
    ``objective(params)``; prints progress and writes ``a.out`` (JSON) when given, after every iteration (with
    ``"complete": false``) and at the end. Shared by search_raibert.py.
    ``batch``: instead of ``objective``, a function scoring a list of parameter dicts at once (a process pool)."""
    if batch is None:
        def batch(list_of_params):
            return [objective(p) for p in list_of_params]
    names = list(space)
    lo = np.array([space[n][0] for n in names])
    hi = np.array([space[n][1] for n in names])
    mean = np.clip([(init.get(n, 0.5 * (l + h)) - l) / (h - l) for n, l, h in zip(names, lo, hi)], 0.0, 1.0)
    std = np.full(len(names), a.sigma)
    rng = np.random.default_rng(a.rng)
    best = (-math.inf, None)
    n_elite = max(2, int(round(a.elite * a.population)))
    history = []
    t0 = time.time()
    for it in range(a.iterations):
        xs = np.clip(mean + std * rng.standard_normal((a.population, len(names))), 0.0, 1.0)
        if it == 0:
            xs[0] = mean  # the start point itself
        candidates = [{n: float(v) for n, v in zip(names, lo + x * (hi - lo))} for x in xs]
        scores = batch(candidates)
        for s, params in zip(scores, candidates):
            if s > best[0]:
                best = (s, params)
        scores = np.array(scores)
        elite = xs[np.argsort(scores)[-n_elite:]]
        mean = elite.mean(axis=0)
        std = np.maximum(elite.std(axis=0), 0.02)
        history.append(dict(iteration=it, best=float(scores.max()), mean=float(scores.mean())))
        print(f"it {it:2d} best {scores.max():.3f} mean {scores.mean():.3f} overall {best[0]:.3f} "
              f"({time.time() - t0:.0f} s)", flush=True)
        print("  best so far", json.dumps({k: round(v, 4) for k, v in best[1].items()}), flush=True)
        if a.out:  # after every iteration, so that an interrupted search keeps what it found
            _write(a, dict(args=vars(a), complete=False, best_score=best[0], best=best[1], history=history,
                           mean={n: float(v) for n, v in zip(names, lo + mean * (hi - lo))}))
    mean_params = {n: float(v) for n, v in zip(names, lo + mean * (hi - lo))}
    s_mean = batch([mean_params])[0]
    print(f"final mean score {s_mean:.3f}", json.dumps({k: round(v, 4) for k, v in mean_params.items()}))
    if a.out:
        _write(a, dict(args=vars(a), best_score=best[0], best=best[1], final_mean_score=s_mean,
                       final_mean=mean_params, history=history))


def _write(a, result: dict) -> None:
    """Write ``result`` to ``a.out`` atomically (a temporary file renamed over it)."""
    path = Path(a.out)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(result, indent=1))
    tmp.replace(path)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--policy", default="hop-cycle", choices=sorted(CLASSES))
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--iterations", type=int, default=12)
    ap.add_argument("--population", type=int, default=20)
    ap.add_argument("--elite", type=float, default=0.25)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--seed-offset", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--init", default="{}", help="JSON: start mean (parameters of SPACE), else the box centre")
    ap.add_argument("--fixed", default="{}", help="JSON: CycleHopper kwargs held fixed")
    ap.add_argument("--sigma", type=float, default=0.25, help="initial std (fraction of the box)")
    ap.add_argument("--rng", type=int, default=0)
    ap.add_argument("--speed-weight", type=float, default=2.0)
    ap.add_argument("--survival-power", type=float, default=1.0, help="f ** this in the score")
    ap.add_argument("--eval", default=None)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    env = gym.make("kangaroo_gym/KangarooHop-v0")
    seeds = list(range(a.seed_offset, a.seed_offset + a.seeds))
    fixed = json.loads(a.fixed)
    cls, space = CLASSES[a.policy]
    if a.eval is not None:
        kw = {**fixed, **to_kwargs(json.loads(a.eval))}
        s, runs = score(env, kw, a.speed, seeds, a.seconds, detail=True, cls=cls)
        print(f"score {s:.3f}")
        for seed, r in zip(seeds, runs):
            print(seed, r)
        return
    cross_entropy(lambda params: score(env, {**fixed, **to_kwargs(params)}, a.speed, seeds, a.seconds, cls=cls,
                                       speed_weight=a.speed_weight, survival_power=a.survival_power),
                  {n: space[n] for n in space}, json.loads(a.init), a)


if __name__ == "__main__":
    main()
