"""Per-step diagnostics of one RaibertHopper episode on KangarooHop-v0 (what fails at a landing).

    MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python -m tools.hop_search.trace_raibert --speed 1.0 --seed 100 \
        [--seconds 2] [--kwargs '{"stance_time": 0.2}'] [--env-kwargs '{"slack_wires": true}']

Per control step: phase, COM height and forward speed, torso pitch, virtual leg length l and its rate, the
stance's commanded axial force (spring + damping + u_E) and u_E, the mechanical energy E against E*, QP
feasibility, the largest commanded and delivered leg-wire tension, the ground reaction measured in the env
(sum over the foot contacts: Fx, Fz) and its centre of pressure relative to the mean ankle (x), the leg angles
(left), and the lowest non-foot robot geom's height above the floor.
"""

from __future__ import annotations

import argparse
import json

import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper


def ground_reaction(base) -> tuple[np.ndarray, float]:
    """Total contact force on the robot from the floor (world, N) and the x of its centre of pressure."""
    m, d = base.model, base.data
    total = np.zeros(3)
    moment_x = 0.0
    f6 = np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        if b1 != 0 and b2 != 0:
            continue
        mujoco.mj_contactForce(m, d, i, f6)
        frame = c.frame.reshape(3, 3)
        f = frame.T @ f6[:3]  # force of geom1 on geom2, world frame
        if b2 == 0:  # floor is geom2: the force on the robot is the opposite
            f = -f
        total += f
        moment_x += f[2] * c.pos[0]
    cop = moment_x / total[2] if total[2] > 1e-6 else float("nan")
    return total, cop


def axial_capacity(c: RaibertHopper) -> float:
    """Largest force along the virtual leg (body weights, no pitch moment) the wires give at the posed state."""
    kin = c.kin
    points = [kin.foot_point(s, c.contact_along) for s in range(2)]
    leg = kin.com() - 0.5 * (points[0] + points[1])
    leg[1] = 0.0
    e = leg / np.linalg.norm(leg)
    ta = np.concatenate([-kin.point_jacobian(s, points[s]).T @ (0.5 * e) for s in range(2)])
    lo, hi = 0.0, 8.0 * c.mass * c.gravity
    for _ in range(10):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if c._feasible(mid * ta) else (lo, mid)
    return lo / (c.mass * c.gravity)


def run(speed: float, seed: int, kwargs: dict, seconds: float, every: int = 1, env_kwargs: dict | None = None) -> dict:
    env = gym.make("kangaroo_gym/KangarooHop-v0", **(env_kwargs or {}))
    base = env.unwrapped
    c = RaibertHopper(env, **kwargs)
    obs, info = env.reset(seed=seed, options={"target_speed": speed})
    state, x0 = None, base.com_x
    steps = int(round(seconds / base.dt))
    t = 0.0
    ankle_ids = [base.model.body(f"{s}_foot").id for s in ("left", "right")]
    print("   t phase    h_com   vx    pitch  l     dl    axial  uE   E-E*  qp  Tcmd Tact  Fx    Fz   cop  "
          "q(hip,knee,ankle) axial capacity (BW)")
    for k in range(steps):
        action, state = c.predict(obs, state)
        obs, reward, term, trunc, info = env.step(action)
        t += base.dt
        if k % every == 0 or term:
            F, cop = ground_reaction(base)
            ankle_x = float(np.mean([base.data.xpos[i][0] for i in ankle_ids]))
            st = state
            e_err = st.get("energy", 0.0) - st.get("energy_target", 0.0) if st["phase"] == "stance" else 0.0
            wt = np.asarray(info["wire_tension"])[:8]
            print(f"{t:5.2f} {st['phase']:7s} {c.kin.com()[2]:.3f} {c.kin.com_velocity()[0]:+.2f} "
                  f"{info['torso_pitch']:+.3f} {st['leg_length']:.3f} {st['length_rate']:+.2f} "
                  f"{st.get('axial', 0.0) if st['phase'] == 'stance' else 0.0:6.0f} "
                  f"{st.get('u_energy', 0.0) if st['phase'] == 'stance' else 0.0:4.0f} {e_err:+6.1f} "
                  f"{'ok' if st['qp_feasible'] else 'NO'}  {np.max(st['tensions'][:8]):4.0f} {np.max(wt):4.0f} "
                  f"{F[0]:+5.0f} {F[2]:5.0f} {cop - ankle_x if np.isfinite(cop) else float('nan'):+.3f} "
                  f"{np.round(obs[:3], 2)} cap={axial_capacity(c):.1f}")
        if term or trunc:
            break
    out = dict(t=t, hops=info["hop_count"], mean_speed=(base.com_x - x0) / t, success=bool(info["is_success"]),
               fell=bool(term), fallen_contact=bool(getattr(base, "fallen_contact", False)),
               pitch=float(info["torso_pitch"]), height=float(info["torso_height"]))
    env.close()
    return out


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--speed", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=100)
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--kwargs", default="{}")
    ap.add_argument("--env-kwargs", default="{}", help='JSON: KangarooHop-v0 kwargs, e.g. \'{"slack_wires": true}\'')
    a = ap.parse_args()
    print(run(a.speed, a.seed, json.loads(a.kwargs), a.seconds, a.every, json.loads(a.env_kwargs)))
