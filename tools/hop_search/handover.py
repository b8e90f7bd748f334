"""A learned policy hops up to speed, then the RaibertHopper takes over in flight: can a Raibert gait hold it?

    MUJOCO_GL=egl OMP_NUM_THREADS=1 PYTHONPATH=. .venv/bin/python -m tools.hop_search.handover \
        --policy results/sac-inphaselegs/KangarooHop-v0/seed2/final_model.zip --speed 2.0 --at 3.0 \
        [--kwargs '{"speed_command_limit": null}'] [--seeds 0,1,2] [--env-kwargs '{"slack_wires": true}'] [--trace]

The SB3 model drives the env (inside the wrapper it was trained with) until ``--at`` s, then at the first step
with both feet off the floor the RaibertHopper (``--kwargs``) takes over in its flight phase (``hops`` > 0, so no
launch). One line per seed: time up, the handover time, the mean speed before and after it. ``--trace`` prints every
step after the handover (phase, COM velocity, pitch and rate, virtual leg length and rate, the stance's axial force,
QP feasibility, the ground reaction, leg angles, joint torques and the commanded leg tensions).
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.trace_raibert import ground_reaction


def run(model: str, speed: float, at: float, seed: int, kwargs: dict, env_kwargs: dict, trace: bool,
        max_after: float | None = None) -> dict:
    """One episode (``max_after``: stop this many seconds after the handover)."""
    from evaluation.evaluate import load_policy, wrap_for_model

    env = gym.make("kangaroo_gym/KangarooHop-v0", **env_kwargs)
    wrapped = wrap_for_model(env, model)
    learned = load_policy(model, wrapped)
    raibert = RaibertHopper(env, **kwargs)
    base = env.unwrapped
    obs, info = wrapped.reset(seed=seed, options={"target_speed": speed})
    t, state, x0, handover = 0.0, None, base.com_x, None
    while True:
        if handover is None:
            action, _ = learned.predict(obs, deterministic=True)
            obs, _, terminated, truncated, info = wrapped.step(action)
            if t >= at and float(np.sum(info["foot_contact"])) < 1.0:
                handover = (t + base.dt, base.com_x)
                state = raibert.initial_state()
                state.update(phase="flight", phase_id=0, phase_time=0.0, hops=1, t=t + base.dt,
                             hop_start=t + base.dt)
        else:
            action, state = raibert.predict(obs, state)
            obs, _, terminated, truncated, info = env.step(action)
            if trace:
                force, _ = ground_reaction(base)
                axial = state.get("axial", 0.0) if state["phase"] == "stance" else 0.0
                print(f"  {t + base.dt:5.2f} {state['phase']:6s} v ({base._com_velocity[0]:+.2f},"
                      f"{base._com_velocity[2]:+.2f}) pitch {info['torso_pitch']:+.3f} "
                      f"rate {float(obs[base.obs_index('torso_pitch_rate')][0]):+.2f} l {state['leg_length']:.3f} "
                      f"dl {state['length_rate']:+.2f} axial {axial:4.0f} qp {'ok' if state['qp_feasible'] else 'NO'} "
                      f"F ({force[0]:+5.0f},{force[2]:5.0f}) q {np.round(obs[:3], 2)} "
                      f"tau {np.round(state['torques'][:3], 1)} T {np.round(state['tensions'][:4]).astype(int)}")
        t += base.dt
        if terminated or truncated or (max_after is not None and handover is not None
                                       and t >= handover[0] + max_after - 1e-9):
            break
    out = dict(t=round(t, 2), fell=bool(terminated), success=bool(info.get("is_success", False)))
    if handover is not None:
        out.update(handover=round(handover[0], 2), speed_before=(handover[1] - x0) / handover[0],
                   speed_after=(base.com_x - handover[1]) / max(t - handover[0], 1e-9))
    env.close()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", required=True, help="SB3 .zip that hops up to speed")
    ap.add_argument("--speed", type=float, default=2.0)
    ap.add_argument("--at", type=float, default=3.0, help="handover time (s): the first flight step after it")
    ap.add_argument("--seeds", default="0,1,2")
    ap.add_argument("--kwargs", default="{}", help="JSON RaibertHopper kwargs")
    ap.add_argument("--env-kwargs", default="{}", help='JSON: KangarooHop-v0 kwargs, e.g. \'{"slack_wires": true}\'')
    ap.add_argument("--trace", action="store_true")
    a = ap.parse_args()
    for seed in (int(s) for s in a.seeds.split(",")):
        r = run(a.policy, a.speed, a.at, seed, json.loads(a.kwargs), json.loads(a.env_kwargs), a.trace)
        if "handover" in r:
            print(f"seed {seed}: up {r['t']:.2f} s (fell {r['fell']}), handover at {r['handover']:.2f} s, mean speed "
                  f"{r['speed_before']:.3f} m/s before, {r['speed_after']:.3f} m/s after")
        else:
            print(f"seed {seed}: up {r['t']:.2f} s, no handover")


if __name__ == "__main__":
    main()
