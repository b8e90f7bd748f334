"""Per-hop gait analysis of one policy on KangarooHop-v0: a SAC model (.zip) or the RaibertHopper at a target.

    PYTHONPATH=. MUJOCO_GL=egl OMP_NUM_THREADS=1 .venv/bin/python tools/hop_search/gait_compare.py \
        --policy results/sac/KangarooHop-v0/best/final_model.zip --speed 2.0 --seed 0 [--episodes 1] [--seconds 10]
    ... --policy raibert --speed 1.0 [--kwargs '{"speed_command_limit": null}']   # raibert (kwargs: RaibertHopper)

Phases are read from the env, the same way for every policy: a stance is a run of control steps with a summed
foot touch force above ``--contact`` N (5 N, the env's contact threshold) and a flight the steps between; a stance
of one step is merged into the flight around it. Everything else is read from the observation by name (posed on
a model copy: ``Kinematics``) and from ``info`` (delivered wire tensions, foot / tail touch forces); the ground
reaction (Fx, Fz over all robot-floor contacts) and whether the tail is on the floor come from the env's MjData
(analysis only).

Per hop (a stance and the flight after it) one line: start time; which feet carry the stance (B both, as the
Raibert hopper's in-phase hop, L / R one, a running step); stance and flight durations; COM height at
touchdown / lowest in stance / lift-off / flight apex; forward speed at touchdown, its lowest in stance and at
lift-off (lost = td - min, gained = lo - min); the contact point (``--along`` m ahead of the ankle; of the
stance foot, or the mean of both soles) relative to the COM at touchdown and lift-off (x), the leg angle there (COM -> contact point against the
vertical, + = foot ahead, deg); the stance leg's (left for B) hip / knee / ankle angles at touchdown and lift-off; torso pitch and pitch rate
at touchdown / lift-off; the ground impulses of the stance (braking = integral of Fx < 0, propulsive = of Fx > 0,
N s) and its peak Fz (body weights); the left-right touchdown lag (ms); the fraction of the stance with the tail on
the floor, its peak touch force (N) and the tail base / summed tail angles at touchdown; (summary and json only:)
the stance foot's pitch at touchdown / lift-off (rad, + = toe up) and the force-weighted centre of pressure ahead of
its ankle (m); the peak delivered
tension per leg wire (left leg, N) in the stance. Then a summary: medians over the hops after the first second.
``--json PATH`` writes the per-hop rows.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))
import kangaroo_gym  # noqa: E402,F401
from kangaroo_gym import robot  # noqa: E402
from kangaroo_gym.controllers.kinematics import Kinematics, ObservationReader  # noqa: E402
from tools.hop_search.trace_raibert import ground_reaction  # noqa: E402

ENV_ID = "kangaroo_gym/KangarooHop-v0"


def make_policy(name: str, env: gym.Env, kwargs: dict):
    """(env to step, policy with SB3 predict). Raibert kwargs apply only to the built-in controller."""
    from evaluation.evaluate import load_policy, wrap_for_model

    if name == "raibert":
        from kangaroo_gym.controllers import RaibertHopper
        return env, RaibertHopper(env, **kwargs)
    env = wrap_for_model(env, name) if name.endswith(".zip") else env
    return env, load_policy(name, env)


def record(policy_name: str, speed: float, seed: int, seconds: float, kwargs: dict, along: float,
           env_kwargs: dict | None = None) -> dict:
    """Per-step arrays of one episode (``env_kwargs``: of ``gym.make``, e.g. slack_wires)."""
    env, policy = make_policy(policy_name, gym.make(ENV_ID, **(env_kwargs or {})), kwargs)
    base = env.unwrapped
    reader = ObservationReader(base.observation_layout)
    kin = Kinematics(base.variant, reader)
    m = base.model
    tail_bodies = {i for i in range(m.nbody) if "tail" in mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, i)}
    obs, info = env.reset(seed=seed, options={"target_speed": speed})
    rows = {k: [] for k in ("t", "feet", "foot_l", "foot_r", "com", "vel", "pitch", "rate", "q", "tail_q", "p",
                            "F", "tail_force", "tail_floor", "tension", "phase",
                            "p_l", "p_r", "cop", "foot_pitch")}
    state, start, t, fell = None, np.ones(1, bool), 0.0, False
    x_start = base.com_x
    for _ in range(int(round(seconds / base.dt))):
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, bool)
        obs, _, term, trunc, info = env.step(action)
        t += base.dt
        o = np.asarray(obs, float)
        kin.pose(o)
        com = kin.com()
        pts = [kin.foot_point(s, along) for s in range(2)]
        foot = np.asarray(reader(o, "foot_contact"), float)
        d = base.data
        tail_floor = any((m.geom_bodyid[d.contact[j].geom1] in tail_bodies and m.geom_bodyid[d.contact[j].geom2] == 0)
                         or (m.geom_bodyid[d.contact[j].geom2] in tail_bodies and m.geom_bodyid[d.contact[j].geom1] == 0)
                         for j in range(d.ncon))
        rows["t"].append(t)
        rows["feet"].append(float(foot.sum()))
        rows["foot_l"].append(float(foot[0]))
        rows["foot_r"].append(float(foot[1]))
        rows["com"].append(com)
        rows["vel"].append(kin.com_velocity())
        rows["pitch"].append(reader.scalar(o, "torso_pitch"))
        rows["rate"].append(reader.scalar(o, "torso_pitch_rate"))
        rows["q"].append(np.asarray(reader(o, "leg_joint_angle"), float).copy())
        rows["tail_q"].append(np.asarray(reader(o, "tail_joint_angle"), float).copy())
        rows["p"].append(0.5 * (pts[0] + pts[1]) - com)
        rows["p_l"].append(pts[0] - com)
        rows["p_r"].append(pts[1] - com)
        F, cop = ground_reaction(base)
        rows["F"].append(F)
        ankles = [d.xpos[base.model.body(f"{side}_foot").id][0] for side in robot.SIDES]
        rows["cop"].append(cop - np.array(ankles))  # centre of pressure ahead of each ankle (m)
        rows["foot_pitch"].append([kin.foot_pitch(s) for s in range(2)])
        rows["tail_force"].append(float(reader.scalar(o, "tail_contact")))
        rows["tail_floor"].append(bool(tail_floor))
        rows["tension"].append(np.asarray(info["wire_tension"], float).copy())
        rows["phase"].append(state.get("phase", "") if isinstance(state, dict) else "")
        if term or trunc:
            fell = bool(term)
            break
    out = {k: (np.asarray(v) if k != "phase" else v) for k, v in rows.items()}
    out.update(dt=base.dt, fell=fell, t_end=t, hops_env=int(info.get("hop_count", 0)),
               mean_speed=(base.com_x - x_start) / max(t, 1e-9), mass=kin.mass, g=kin.gravity)
    env.close()
    return out


def segment(r: dict, contact: float) -> list[tuple[int, int, int]]:
    """(stance start, stance end, flight end) indices (end exclusive) of every complete stance + flight."""
    on = r["feet"] > contact
    # Merge one-step blips (a stance of 1 step in a flight, a flight of 1 step in a stance).
    for k in range(1, len(on) - 1):
        if on[k] != on[k - 1] and on[k] != on[k + 1]:
            on[k] = on[k - 1]
    edges = np.flatnonzero(np.diff(on.astype(int)))  # index k: on[k] != on[k+1]
    tds = [k + 1 for k in edges if not on[k]]
    los = [k + 1 for k in edges if on[k]]
    hops = []
    for td in tds:
        lo = next((x for x in los if x > td), None)
        if lo is None:
            break
        nxt = next((x for x in tds if x > lo), None)
        if nxt is None:
            break
        hops.append((td, lo, nxt))
    return hops


def hop_rows(r: dict, contact: float) -> list[dict]:
    dt, mg = r["dt"], r["mass"] * r["g"]
    out = []
    for td, lo, end in segment(r, contact):
        st = slice(td, lo)
        fl = slice(lo, end)
        com, vel = r["com"], r["vel"]
        # Which feet carry this stance: both (in-phase hop) or one (a running step); the contact point and the
        # joint angles are those of the stance foot / leg (left for both), "swing" the other leg's.
        n_l = int(np.sum(r["foot_l"][st] > contact))
        n_r = int(np.sum(r["foot_r"][st] > contact))
        if min(n_l, n_r) >= 0.5 * (lo - td):
            feet, p, q, q_sw = "B", r["p"], r["q"][:, :3], r["q"][:, 3:]
        elif n_l >= n_r:
            feet, p, q, q_sw = "L", r["p_l"], r["q"][:, :3], r["q"][:, 3:]
        else:
            feet, p, q, q_sw = "R", r["p_r"], r["q"][:, 3:], r["q"][:, :3]
        # Touchdown / lift-off of each foot: first / last step above the threshold in the stance.
        lag = float("nan")
        l_on = np.flatnonzero(r["foot_l"][td - 1:lo + 1] > contact)
        r_on = np.flatnonzero(r["foot_r"][td - 1:lo + 1] > contact)
        if len(l_on) and len(r_on):
            lag = (r_on[0] - l_on[0]) * dt * 1000.0
        Fx = r["F"][st, 0]
        leg_td = math.degrees(math.atan2(p[td, 0], -p[td, 2]))
        leg_lo = math.degrees(math.atan2(p[lo - 1, 0], -p[lo - 1, 2]))
        wires = slice(4, 8) if feet == "R" else slice(0, 4)
        side = 1 if feet == "R" else 0
        cop = r["cop"][st, side]
        Fz = r["F"][st, 2]
        cop_mean = float(np.nansum(cop * Fz) / max(np.sum(Fz[np.isfinite(cop)]), 1e-9))
        tension = r["tension"][st, wires].max(axis=0)
        out.append(dict(
            t=round(float(r["t"][td]), 3), feet=feet, stance=(lo - td) * dt, flight=(end - lo) * dt,
            h_td=float(com[td, 2]), h_min=float(com[st, 2].min()), h_lo=float(com[lo - 1, 2]),
            h_apex=float(com[fl, 2].max()),
            v_td=float(vel[td - 1, 0]), v_min=float(vel[st, 0].min()), v_lo=float(vel[lo, 0]),
            vz_td=float(vel[td - 1, 2]), vz_lo=float(vel[lo, 2]),
            x_td=float(p[td, 0]), x_lo=float(p[lo - 1, 0]), z_td=float(p[td, 2]),
            leg_td=leg_td, leg_lo=leg_lo,
            q_td=[float(v) for v in q[td, :3]], q_lo=[float(v) for v in q[lo - 1, :3]],
            q_min=[float(v) for v in q[st, :3].min(axis=0)],
            q_swing_td=[float(v) for v in q_sw[td]], q_swing_lo=[float(v) for v in q_sw[lo - 1]],
            foot_pitch_td=float(r["foot_pitch"][td, side]), foot_pitch_lo=float(r["foot_pitch"][lo - 1, side]),
            cop=cop_mean,
            pitch_td=float(r["pitch"][td]), rate_td=float(r["rate"][td]),
            pitch_lo=float(r["pitch"][lo - 1]), rate_lo=float(r["rate"][lo - 1]),
            pitch_min=float(np.min(r["pitch"][td:end])), pitch_max=float(np.max(r["pitch"][td:end])),
            brake=float(-Fx[Fx < 0].sum() * dt), push=float(Fx[Fx > 0].sum() * dt),
            Fz_peak=float(r["F"][st, 2].max() / mg), Fz_mean=float(r["F"][st, 2].mean() / mg),
            lr_lag_ms=lag,
            tail_floor=float(np.mean(r["tail_floor"][st])), tail_floor_flight=float(np.mean(r["tail_floor"][fl])),
            tail_force=float(r["tail_force"][st].max()),
            tail0_td=float(r["tail_q"][td, 0]), tail_sum_td=float(r["tail_q"][td].sum()),
            tail_sum_range=[float(r["tail_q"][td:end].sum(axis=1).min()), float(r["tail_q"][td:end].sum(axis=1).max())],
            tension_peak=[float(v) for v in tension],
            tension_peak_flight=[float(v) for v in r["tension"][fl, wires].max(axis=0)],
            tail_tension_peak=[float(v) for v in r["tension"][td:end, 8:].max(axis=0)],
        ))
    return out


HEADER = ("    t   f Tst   Tfl  h_td  hmin  h_lo  apex  v_td  vmin  v_lo lost gain  x_td   x_lo  leg_td leg_lo  "
          "hip/knee/ankle td    | lo                  pit_td rate  pit_lo rate  brk  push Fzpk  lag tailF% tF  "
          "tail0  peak T (gv rf gc it)")


def line(h: dict) -> str:
    q1, q2 = h["q_td"], h["q_lo"]
    return (f"{h['t']:5.2f} {h['feet']} {h['stance']:.3f} {h['flight']:.3f} {h['h_td']:.3f} {h['h_min']:.3f} {h['h_lo']:.3f} "
            f"{h['h_apex']:.3f} {h['v_td']:5.2f} {h['v_min']:5.2f} {h['v_lo']:5.2f} {h['v_td'] - h['v_min']:.2f} "
            f"{h['v_lo'] - h['v_min']:.2f} {h['x_td']:+.3f} {h['x_lo']:+.3f} {h['leg_td']:+5.1f} {h['leg_lo']:+5.1f}  "
            f"{q1[0]:+.2f} {q1[1]:+.2f} {q1[2]:+.2f} | {q2[0]:+.2f} {q2[1]:+.2f} {q2[2]:+.2f}  "
            f"{h['pitch_td']:+.2f} {h['rate_td']:+5.2f} {h['pitch_lo']:+.2f} {h['rate_lo']:+5.2f} "
            f"{h['brake']:4.1f} {h['push']:4.1f} {h['Fz_peak']:4.1f} {h['lr_lag_ms']:+3.0f} {100 * h['tail_floor']:4.0f} "
            f"{h['tail_force']:4.0f} {h['tail0_td']:+.2f} "
            + " ".join(f"{v:3.0f}" for v in h["tension_peak"]))


SUMMARY_KEYS = ("stance", "flight", "h_td", "h_min", "h_lo", "h_apex", "v_td", "v_min", "v_lo", "vz_td", "vz_lo",
                "x_td", "x_lo", "z_td", "leg_td", "leg_lo", "pitch_td", "rate_td", "pitch_lo", "rate_lo",
                "pitch_min", "pitch_max", "foot_pitch_td", "foot_pitch_lo", "cop", "brake", "push", "Fz_peak", "Fz_mean", "lr_lag_ms", "tail_floor",
                "tail_floor_flight", "tail_force", "tail0_td", "tail_sum_td")


def summary(hops: list[dict], after: float = 1.0) -> dict:
    sel = [h for h in hops if h["t"] >= after] or hops
    if not sel:
        return {"n": 0}
    s = {k: float(np.nanmedian([h[k] for h in sel])) for k in SUMMARY_KEYS}
    for k in ("q_td", "q_lo", "q_min", "q_swing_td", "q_swing_lo", "tension_peak", "tension_peak_flight", "tail_tension_peak"):
        s[k] = [float(v) for v in np.median([h[k] for h in sel], axis=0)]
    s["lost"] = float(np.median([h["v_td"] - h["v_min"] for h in sel]))
    s["gained"] = float(np.median([h["v_lo"] - h["v_min"] for h in sel]))
    s["stride_period"] = s["stance"] + s["flight"]
    s["n"] = len(sel)
    s["feet"] = {f: sum(h["feet"] == f for h in sel) for f in "BLR"}
    s["alternating"] = float(np.mean([a["feet"] != b["feet"] for a, b in zip(sel, sel[1:])])) if len(sel) > 1 else 0.0
    return s


def rounded(x, digits: int = 4):
    """``x`` (nested dicts / lists of floats) with the floats rounded, for a compact JSON file."""
    if isinstance(x, float):
        return round(x, digits) if math.isfinite(x) else None
    if isinstance(x, dict):
        return {k: rounded(v, digits) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [rounded(v, digits) for v in x]
    return x


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--policy", default="results/sac/KangarooHop-v0/best/final_model.zip")
    ap.add_argument("--speed", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--episodes", type=int, default=1)
    ap.add_argument("--seconds", type=float, default=10.0)
    ap.add_argument("--kwargs", default="{}", help="JSON RaibertHopper kwargs (raibert only)")
    ap.add_argument("--env-kwargs", default="{}", help='JSON gym.make kwargs, e.g. \'{"slack_wires": true}\'')
    ap.add_argument("--contact", type=float, default=5.0)
    ap.add_argument("--along", type=float, default=0.0258, help="contact point on the sole (m ahead of the ankle)")
    ap.add_argument("--quiet", action="store_true", help="summary only")
    ap.add_argument("--json", default=None)
    a = ap.parse_args()
    all_hops = []
    for seed in range(a.seed, a.seed + a.episodes):
        r = record(a.policy, a.speed, seed, a.seconds, json.loads(a.kwargs), a.along, json.loads(a.env_kwargs))
        hops = hop_rows(r, a.contact)
        print(f"# seed {seed}: up {r['t_end']:.2f} s ({'fell' if r['fell'] else 'no fall'}), {r['hops_env']} hops, "
              f"mean speed {r['mean_speed']:.3f} m/s")
        if not a.quiet:
            print(HEADER)
            for h in hops:
                print(line(h))
        all_hops += hops
    s = summary(all_hops)
    print(f"# summary (medians of {s['n']} hops after 1 s):")
    for k, v in s.items():
        print(f"  {k:20s} {np.round(v, 3).tolist() if isinstance(v, list) else v if isinstance(v, dict) else round(v, 3)}")
    if a.json:
        Path(a.json).write_text(json.dumps(rounded(dict(hops=all_hops, summary=s))))


if __name__ == "__main__":
    main()
