"""Per-step trace of the RaibertHopper's running gait (``gait="run"``) on KangarooHop-v0: phase and stance side,
both foot touch forces, COM height and forward speed, pitch and rate, virtual leg length and rate, commanded axial
force, QP feasibility, both legs' angles, the flight foot target, the stance-side contact point's x from the COM, the joint torques.

    PYTHONPATH=. .venv/bin/python tools/hop_search/trace_run.py --speed 2.0 --seed 0 --seconds 1.5 --kwargs '{...}'

Needs the prototype's options in raibert.py (``git apply tools/hop_search/run_prototype.patch``; kwargs are
RaibertHopper's or search_raibert's SPACE names).
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.search_raibert import to_kwargs


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--seconds", type=float, default=1.5)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--kwargs", default="{}")
    a = ap.parse_args()
    env = gym.make("kangaroo_gym/KangarooHop-v0")
    base = env.unwrapped
    c = RaibertHopper(env, **to_kwargs(json.loads(a.kwargs)))
    obs, info = env.reset(seed=a.seed, options={"target_speed": a.speed})
    foot = base.obs_index("foot_contact")
    state = None
    print("    t phase  side  L    R     h     vx    pitch  rate   l     dl   axial qp  qL(hip,knee,ankle) qR  tgt")
    for k in range(int(round(a.seconds / base.dt))):
        action, state = c.predict(obs, state)
        if k % a.every == 0:
            kin = c.kin
            side = state.get("stance_side", 0)
            px = kin.foot_point(side, c.contact_along)[0] - kin.com()[0]
            tgt = state.get("foot_target", (np.nan, np.nan)) if state["phase"] == "flight" else (np.nan, np.nan)
            print(f"{k * base.dt:5.2f} {state['phase']:6s} {state.get('stance_side', 0)} {obs[foot][0]:4.0f} "
                  f"{obs[foot][1]:4.0f}  {kin.com()[2]:.3f} {kin.com_velocity()[0]:+.2f} {obs[base.obs_index('torso_pitch')][0]:+.3f} "
                  f"{obs[base.obs_index('torso_pitch_rate')][0]:+5.2f} {state['leg_length']:.3f} {state['length_rate']:+.2f} "
                  f"{state.get('axial', 0.0) if state['phase'] == 'stance' else 0.0:5.0f} "
                  f"{'ok' if state['qp_feasible'] else 'NO'} {np.round(obs[:3], 2)} {np.round(obs[3:6], 2)} "
                  f"{tgt[0]:+.3f} {tgt[1]:+.3f} px{px:+.3f} tau{np.round(state['torques'], 1)}")
        obs, reward, term, trunc, info = env.step(action)
        if term or trunc:
            print("end", "fell" if term else "truncated", f"t={(k + 1) * base.dt:.2f}")
            break
    env.close()


if __name__ == "__main__":
    main()
