"""How close a Hop policy runs to its wire modules' limits (round 6 of README.md).

    MUJOCO_GL=egl OMP_NUM_THREADS=1 PYTHONPATH=. .venv/bin/python -m tools.hop_search.wire_limits \
        --policy raibert --speed 1.5 --kwargs '{"speed_command_limit": null}' [--seeds 200,201,202]
    ... --policy results/sac-inphaselegs/KangarooHop-v0/seed2/final_model.zip --speed 2.0 [--env-kwargs ...]

For every policy, from ``info["wire_tension"]`` (the tension the leg wires deliver): the share of the leg wires'
tension impulse delivered above the motors' 500 N (``wire_module.MAX_TENSION``; only the rotors' momentum, 4.0 kg
along the wire, gives more) and the peak. For the RaibertHopper also, after its first lift-off, the share of flight and stance
control steps whose joint torques the wires cannot give (the tension QP infeasible: the least-squares answer is
used) and the share of flight steps with the hip's swing torque at ``swing_torque_limit``.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym import wire_module
from kangaroo_gym.controllers import RaibertHopper


def measure(policy: str, speed: float, seeds, kwargs: dict, env_kwargs: dict) -> dict:
    from evaluation.evaluate import load_policy, wrap_for_model

    env = gym.make("kangaroo_gym/KangarooHop-v0", **env_kwargs)
    raibert = policy == "raibert"
    if raibert:
        controller = RaibertHopper(env, **kwargs)
    else:
        env = wrap_for_model(env, policy)
        controller = load_policy(policy, env)
    dt = env.unwrapped.dt
    above = total = peak = 0.0
    count = dict(flight=0, flight_infeasible=0, stance=0, stance_infeasible=0, hip_at_limit=0)
    times = []
    for seed in seeds:
        obs, info = env.reset(seed=seed, options={"target_speed": speed})
        state, t = None, 0.0
        while True:
            action, state = controller.predict(obs, state, deterministic=True)
            obs, _, terminated, truncated, info = env.step(action)
            t += dt
            tension = np.asarray(info["wire_tension"])[:8]  # the leg wires
            above += float(np.sum(np.clip(tension - wire_module.MAX_TENSION, 0.0, None))) * dt
            total += float(np.sum(np.clip(tension, 0.0, None))) * dt
            peak = max(peak, float(tension.max()))
            if raibert and state["hops"] > 0 and state["phase"] in ("flight", "stance"):
                phase = state["phase"]
                count[phase] += 1
                count[phase + "_infeasible"] += not state["qp_feasible"]
                if phase == "flight":
                    count["hip_at_limit"] += abs(state["torques"][0]) >= controller.swing_torque_limit[0] - 1e-6
            if terminated or truncated:
                break
        times.append(round(t, 2))
    out = dict(time_up=times, impulse_Ns=total, above_limit_percent=100.0 * above / max(total, 1e-9), peak_N=peak)
    if raibert:
        out.update(flight_infeasible_percent=100.0 * count["flight_infeasible"] / max(count["flight"], 1),
                   stance_infeasible_percent=100.0 * count["stance_infeasible"] / max(count["stance"], 1),
                   hip_at_limit_percent=100.0 * count["hip_at_limit"] / max(count["flight"], 1))
    env.close()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--policy", default="raibert", help="raibert or an SB3 .zip")
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--seeds", default="200,201,202")
    ap.add_argument("--kwargs", default="{}", help="JSON RaibertHopper kwargs (raibert only)")
    ap.add_argument("--env-kwargs", default="{}", help='JSON: KangarooHop-v0 kwargs, e.g. \'{"slack_wires": true}\'')
    a = ap.parse_args()
    r = measure(a.policy, a.speed, [int(s) for s in a.seeds.split(",")], json.loads(a.kwargs), json.loads(a.env_kwargs))
    print(f"{a.policy} at {a.speed} m/s {a.env_kwargs}: up {r['time_up']} s; leg-wire impulse {r['impulse_Ns']:.0f} N s, "
          f"{r['above_limit_percent']:.1f} % of it above {wire_module.MAX_TENSION:.0f} N, peak {r['peak_N']:.0f} N")
    if "flight_infeasible_percent" in r:
        print(f"  tension QP infeasible: flight {r['flight_infeasible_percent']:.0f} %, stance "
              f"{r['stance_infeasible_percent']:.0f} % of the steps; hip swing torque at its bound "
              f"{r['hip_at_limit_percent']:.0f} % of the flight steps")


if __name__ == "__main__":
    main()
