"""Cross-entropy search of RaibertHopper parameters that HOLD a fast hop: each episode starts from the learned
in-phase hop (the SB3 policy drives the env until ``--at`` s, as in handover.py), then the RaibertHopper takes over
in flight; scored on the time up after the handover and the mean speed after it (two worker processes).

    MUJOCO_GL=egl OMP_NUM_THREADS=1 PYTHONPATH=. .venv/bin/python -m tools.hop_search.search_handover \
        --speed 2.0 --seconds 4 --seeds 3 --iterations 12 --population 16 --init '{...}' --fixed '{...}' \
        --out tools/hop_search/results/handover_a.json

    score = mean over seeds of  f^2 (1 + w max(0, 1 - |v_after - v*| / (0.2 v*))),   f = time up after / --seconds

(``--speed-weight`` w, 4 by default). ``--eval '{...}'`` prints one parameter set's per-seed results.

The runs of tools/hop_search/README.md round 8 searched the prototype's options too (``thrust_lead``,
``thrust_force``, ``thrust_height_gain``: a push along the leg in the last part of the flight). They are not in
raibert.py: ``git apply tools/hop_search/tall_prototype.patch`` first, and add them to the box with
``--box '{"thrust_lead": [0, 0.06], "thrust_force": [0, 8], "thrust_height_gain": [0, 200]}'``.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp

from tools.hop_search.search_cycle import cross_entropy
from tools.hop_search.search_raibert import to_kwargs

POLICY = "results/sac-inphaselegs/KangarooHop-v0/seed2/final_model.zip"

#: name -> (low, high): a tall, short-stance gait like the learned hop's (tools/hop_search/README.md round 8); the
#: swing's PD as search_raibert's ``swing_scale``.
SPACE = {
    "touchdown_length": (0.50, 0.58),
    "rest_length": (0.55, 0.61),
    "stance_time": (0.04, 0.12),
    "damping": (0.0, 150.0),
    "apex_height": (0.0, 0.06),
    "energy_gain": (0.0, 100.0),
    "axial_force_max": (2.0, 8.0),
    "pitch_target": (0.2, 0.5),
    "pitch_kp": (0.0, 150.0),
    "pitch_kd": (0.0, 20.0),
    "speed_gain": (0.0, 0.15),
    "placement_offset": (-0.12, 0.04),
    "touchdown_foot_pitch": (0.0, 1.0),
    "contact_along": (0.0, 0.06),
    "swing_scale": (0.5, 3.0),
    "retraction_length": (0.40, 0.53),
    "retraction_time": (0.0, 0.1),
    "tail_kp": (0.0, 60.0),
    "tail_kd": (0.0, 6.0),
    "tail_cocontraction": (30.0, 300.0),
    "liftoff_pitch_rate": (-1.0, 3.0),
    "tail_stance_tension": (-100.0, 400.0),
    "speed_integral_gain": (0.0, 0.03),
    "speed_integral_limit": (0.0, 0.08),
}

_ARGS = {}


def _init(args: dict) -> None:
    _ARGS.update(args)


def evaluate(kwargs: dict, speed: float, seeds, seconds: float, at: float) -> list[dict]:
    from tools.hop_search.handover import run

    out = []
    for s in seeds:
        r = run(POLICY, speed, at, s, dict(kwargs), {}, False, max_after=seconds)
        out.append(dict(seed=s, up=r["t"] - r.get("handover", r["t"]), v=r.get("speed_after", 0.0)))
    return out


def _score(params: dict) -> float:
    a = _ARGS
    kw = dict(a["fixed"])
    kw.update(to_kwargs(params))
    runs = evaluate(kw, a["speed"], a["seeds"], a["seconds"], a["at"])
    total = 0.0
    for r in runs:
        f = min(r["up"] / a["seconds"], 1.0)
        err = abs(r["v"] - a["speed"]) / (0.2 * a["speed"])
        total += f * f * (1.0 + a["speed_weight"] * max(0.0, 1.0 - err))
    return total / len(runs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speed", type=float, default=2.0)
    ap.add_argument("--at", type=float, default=3.0)
    ap.add_argument("--seconds", type=float, default=4.0, help="time scored after the handover (s)")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--seed-offset", type=int, default=0)
    ap.add_argument("--iterations", type=int, default=12)
    ap.add_argument("--population", type=int, default=16)
    ap.add_argument("--elite", type=float, default=0.25)
    ap.add_argument("--sigma", type=float, default=0.1)
    ap.add_argument("--rng", type=int, default=0)
    ap.add_argument("--speed-weight", type=float, default=4.0)
    ap.add_argument("--init", default="{}")
    ap.add_argument("--fixed", default="{}")
    ap.add_argument("--box", default="{}")
    ap.add_argument("--eval", default=None)
    ap.add_argument("--out", default=None)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()
    fixed = json.loads(a.fixed)
    seeds = list(range(a.seed_offset, a.seed_offset + a.seeds))
    if a.eval is not None:
        kw = dict(fixed)
        kw.update(to_kwargs(json.loads(a.eval)))
        for r in evaluate(kw, a.speed, seeds, a.seconds, a.at):
            print(f"seed {r['seed']}: up {r['up']:.2f} s after the handover at {r['v']:.3f} m/s")
        return
    space = dict(SPACE)
    space.update({k: tuple(v) for k, v in json.loads(a.box).items()})
    args = dict(fixed=fixed, speed=a.speed, seeds=seeds, seconds=a.seconds, at=a.at, speed_weight=a.speed_weight)
    with mp.get_context("fork").Pool(a.workers, initializer=_init, initargs=(args,)) as pool:
        def batch(list_of_params):
            return pool.map(_score, list_of_params)
        cross_entropy(None, space, json.loads(a.init), a, batch=batch)


if __name__ == "__main__":
    main()
