"""Axial force capacity of the stance leg in a policy's stance (KangarooHop-v0): can the wires hold, quasi-statically,
the ground force the policy's stances show?

    PYTHONPATH=. .venv/bin/python tools/hop_search/stance_capacity.py [--policy ZIP|raibert] [--speed 2.0] [--seed 0]
        [--cap 500] [--knee-stop] [--save-states F.npz | --states F.npz]

At every control step with a foot on the floor (touch > 5 N): the measured ground force Fz on that foot (body
weights), and the largest force (body weights) along the line from its contact point (the centre of pressure
measured in the env, else ``--along``) to the COM that the leg's four wires give through the QP (tensions 10 ..
``--cap`` N, the RaibertHopper's allocator, no pitch moment), by bisection: one leg for a single-foot stance, both
(the force split in two) when both feet touch. Prints the medians over the stance steps and the fraction of the
stance impulse (integral of Fz) delivered at steps where Fz exceeded that capacity; then the same with the
measured ground force's own direction (and its split between the feet) instead of the line to the COM.

``--save-states F.npz`` keeps the recorded stance steps; ``--states F.npz`` evaluates them again, without running
the policy, on the model the import path gives (round 9: the same postures on a trial routing, from a worktree).

``--knee-stop``: a knee within 0.03 rad of its 0 stop counts the stop as carrying load: the stop adds any flexing
torque, so the knee's row of ``tau = -G^T f`` becomes ``-G_knee^T f >= tau_knee`` (tools/hop_search/README.md,
round 9).
"""

from __future__ import annotations

import argparse
from ctypes import c_int

import daqp
import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym import robot
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.gait_compare import make_policy


def foot_forces(base) -> tuple[np.ndarray, np.ndarray]:
    """(2,) Fz (N) of the floor on each foot body and (2,) its centre of pressure, m along the sole from the ankle."""
    m, d = base.model, base.data
    feet = [m.body(f"{s}_foot").id for s in robot.SIDES]
    fz, fx, mx, f6 = np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(6)
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = m.geom_bodyid[c.geom1], m.geom_bodyid[c.geom2]
        body = b1 if b2 == 0 else b2 if b1 == 0 else None
        if body not in feet:
            continue
        mujoco.mj_contactForce(m, d, i, f6)
        f = c.frame.reshape(3, 3).T @ f6[:3]
        f = -f if b2 == 0 else f
        s = feet.index(body)
        fz[s] += f[2]
        fx[s] += f[0]
        mx[s] += f[2] * c.pos[0]
    cop = np.where(fz > 1e-6, mx / np.maximum(fz, 1e-6), np.nan)
    # As a distance along the sole from the ankle (the foot's x axis), so that the own model can place it.
    along = np.full(2, np.nan)
    for s in range(2):
        if np.isfinite(cop[s]):
            x_axis = d.xmat[feet[s]].reshape(3, 3)[:, 0]
            along[s] = (cop[s] - d.xpos[feet[s]][0]) / max(abs(x_axis[0]), 0.2)
    return fz, fx, along


KNEE_STOP_BAND = 0.03  # rad: a knee this close to its 0 stop (or past it) leans on the stop


def feasible_with_knee_stop(c: RaibertHopper, tau: np.ndarray) -> bool:
    """Can the wires give ``tau`` (both legs) when a knee at its stop lets the stop add any flexing torque?"""
    kin, alloc = c.kin, c.allocator
    q = kin.data.qpos[kin._leg_qpos]
    n = alloc.n_wires
    for side in range(2):
        G, t = kin.leg_moment_arm_matrix(side), tau[3 * side:3 * side + 3]
        upper = np.concatenate([alloc.f_max, t])
        lower = np.concatenate([alloc.f_min, t])
        sense = np.concatenate([np.zeros(n, dtype=c_int), np.full(3, 5, dtype=c_int)])
        on_stop = q[3 * side + 1] > -KNEE_STOP_BAND
        if on_stop:  # the knee row: -G_knee^T f >= tau_knee (the stop gives tau_knee - (-G_knee^T f) <= 0)
            upper[n + 1], sense[n + 1] = 1e30, 0
        f, _, flag, _ = daqp.solve(np.eye(n), np.zeros(n), -G.T, upper, lower, sense)
        if flag <= 0:
            return False
        r = -G.T @ f - t
        tol = 1e-6 * max(1.0, float(np.linalg.norm(t)))
        if abs(r[0]) > tol or abs(r[2]) > tol or (r[1] < -tol if on_stop else abs(r[1]) > tol):
            return False
    return True


def capacity(c: RaibertHopper, sides, cops, along: float, forces=None, knee_stop: bool = False) -> float:
    kin = c.kin
    com = kin.com()
    tau = np.zeros(6)
    pts = []
    for s in sides:  # the measured centre of pressure (as a distance along the sole), else ``along``
        pts.append((s, kin.foot_point(s, float(cops[s]) if np.isfinite(cops[s]) else along)))
    for s, p in pts:
        if forces is None:  # along the line to the COM, split evenly
            e = com - p
            e[1] = 0.0
            e /= np.linalg.norm(e)
            e /= len(pts)
        else:  # the measured force on this foot, per body weight of the total
            e = forces[s] / max(sum(np.linalg.norm(forces[t]) for t in sides), 1e-9)
        tau[3 * s:3 * s + 3] = -kin.point_jacobian(s, p).T @ e
    lo, hi = 0.0, 10.0 * c.mass * c.gravity
    for _ in range(12):
        mid = 0.5 * (lo + hi)
        ok = feasible_with_knee_stop(c, mid * tau) if knee_stop else c._feasible(mid * tau)
        lo, hi = (mid, hi) if ok else (lo, mid)
    return lo / (c.mass * c.gravity)


def record(policy_name: str, speed: float, seed: int, seconds: float) -> dict[str, np.ndarray]:
    """The stance steps after 1 s of one episode: observation, per-foot centre of pressure, touch, Fz and Fx (N)."""
    env, policy = make_policy(policy_name, gym.make("kangaroo_gym/KangarooHop-v0"), {})
    base = env.unwrapped
    obs, _ = env.reset(seed=seed, options={"target_speed": speed})
    state, start = None, np.ones(1, bool)
    out = {k: [] for k in ("obs", "cop", "touch", "fz", "fx")}
    for k in range(int(round(seconds / base.dt))):
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, bool)
        obs, _, term, trunc, info = env.step(action)
        fz, fx, cop = foot_forces(base)
        touch = np.asarray(info["foot_contact"]) > 5.0
        if k * base.dt >= 1.0 and touch.any():
            for key, value in zip(out, (np.asarray(obs, float), cop, touch, fz, fx)):
                out[key].append(value)
        if term or trunc:
            break
    env.close()
    return {k: np.array(v) for k, v in out.items()}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--policy", default="results/sac/KangarooHop-v0/best/final_model.zip")
    ap.add_argument("--speed", type=float, default=2.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--cap", type=float, default=500.0)
    ap.add_argument("--along", type=float, default=0.0258)
    ap.add_argument("--knee-stop", action="store_true", help="a knee at its stop leans on it (module docstring)")
    ap.add_argument("--save-states", help="write the recorded stance steps to this .npz")
    ap.add_argument("--states", help="evaluate the stance steps of this .npz (from --save-states) instead of running "
                    "the policy: the same postures on the model the import path gives (e.g. a trial routing)")
    a = ap.parse_args()
    if a.states:
        states = dict(np.load(a.states))
    else:
        states = record(a.policy, a.speed, a.seed, a.seconds)
        if a.save_states:
            np.savez(a.save_states, **states)
    probe = RaibertHopper(gym.make("kangaroo_gym/KangarooHop-v0"), max_tension=a.cap)
    rows = []
    mg = probe.mass * probe.gravity
    for obs, cop, touch, fz, fx in zip(*(states[k] for k in ("obs", "cop", "touch", "fz", "fx"))):
        probe.kin.pose(obs)
        sides = [s for s in range(2) if touch[s]]
        forces = {s: np.array([fx[s], 0.0, fz[s]]) for s in sides}
        total = sum(np.linalg.norm(forces[s]) for s in sides) / mg
        rows.append((fz[sides].sum() / mg, capacity(probe, sides, cop, a.along, knee_stop=a.knee_stop), len(sides),
                     total, capacity(probe, sides, cop, a.along, forces, a.knee_stop)))
    r = np.array(rows)
    over = r[:, 0] > r[:, 1]
    source = a.states or f"{a.policy} at {a.speed} m/s, seed {a.seed}"
    print(f"{source}: {len(r)} stance steps after 1 s ({np.mean(r[:, 2] == 1):.0%} on one foot)")
    print(f"  Fz median {np.median(r[:, 0]):.2f} BW, p90 {np.percentile(r[:, 0], 90):.2f}; capacity median "
          f"{np.median(r[:, 1]):.2f} BW, p10 {np.percentile(r[:, 1], 10):.2f}")
    print(f"  steps with Fz above the capacity {over.mean():.0%}, carrying {r[over, 0].sum() / r[:, 0].sum():.0%} of "
          f"the stance impulse")
    over = r[:, 3] > r[:, 4]
    print(f"  along the MEASURED force direction: capacity median {np.median(r[:, 4]):.2f} BW; steps whose force the "
          f"wires cannot give statically {over.mean():.0%}, carrying {r[over, 3].sum() / r[:, 3].sum():.0%} of the "
          f"impulse")


if __name__ == "__main__":
    main()
