"""Map of the force the wires give along the virtual leg, over leg length and leg direction, at a torso pitch.

    MUJOCO_GL=egl PYTHONPATH=. .venv/bin/python -m tools.hop_search.capacity_map [--pitch 0.5659] [--foot-pitch 0]

For each virtual-leg length l (COM to the contact point, 0.40-0.58 m) and direction theta (rad, + = the foot ahead
of the COM), both feet are put at ``COM + l (sin theta, 0, -cos theta)`` by the RaibertHopper's own inverse
kinematics (foot at ``--foot-pitch``, torso at ``--pitch``, the contact point ``contact_along`` ahead of the ankle),
and the largest force along the leg the tension QP gives (450 N cap, no pitch moment; trace_raibert.axial_capacity)
is printed in body weights; "nan" where the inverse kinematics misses the point by more than 5 mm.
"""

from __future__ import annotations

import argparse
import math

import gymnasium as gym
import mujoco
import numpy as np

import kangaroo_gym  # noqa: F401
from kangaroo_gym.controllers import RaibertHopper
from tools.hop_search.trace_raibert import axial_capacity


def pose_legs(c: RaibertHopper, pitch: float, foot_pitch: float, length: float, theta: float) -> float:
    """Pose the controller's model with both feet at (length, theta) from the COM; returns the length error (m)."""
    kin = c.kin
    m, d = kin.model, kin.data
    d.qpos[:] = kin._home.qpos
    d.qpos[2] = pitch  # planar root pitch
    mujoco.mj_kinematics(m, d)
    mujoco.mj_comPos(m, d)
    for _ in range(4):  # the COM moves with the legs: a few rounds
        target = kin.com() + np.array([length * math.sin(theta), 0.0, -length * math.cos(theta)])
        for side in range(2):
            d.qpos[kin._leg_qpos[3 * side:3 * side + 3]] = kin.foot_ik(side, target, c.contact_along, foot_pitch)
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
    mujoco.mj_tendon(m, d)
    leg = kin.com() - kin.foot_point(0, c.contact_along)
    return float(math.hypot(leg[0], leg[2]) - length)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pitch", type=float, default=0.5659, help="torso pitch (rad); the default is the gait's target")
    ap.add_argument("--foot-pitch", type=float, default=0.0)
    a = ap.parse_args()
    env = gym.make("kangaroo_gym/KangarooHop-v0")
    c = RaibertHopper(env)
    thetas = np.round(np.arange(-0.4, 0.41, 0.1), 2)
    print(f"torso pitch {a.pitch} rad; rows: leg length (m), columns: leg direction theta (rad, + = foot ahead)")
    print("l     " + " ".join(f"{t:+5.1f}" for t in thetas))
    for length in np.arange(0.40, 0.581, 0.02):
        row = []
        for theta in thetas:
            err = pose_legs(c, a.pitch, a.foot_pitch, float(length), float(theta))
            row.append(axial_capacity(c) if abs(err) < 0.005 else float("nan"))
        print(f"{length:.2f}  " + " ".join(f"{x:5.1f}" for x in row))
    env.close()


if __name__ == "__main__":
    main()
