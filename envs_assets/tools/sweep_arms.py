"""Sweep every leg joint over its whole range and print each wire's moment arm about it: its range and where it
changes sign (envs_assets/README.md, step 4).

    PYTHONPATH=. python envs_assets/tools/sweep_arms.py [--variant planar] [--points 521]

The arm of a wire about a joint depends only on that joint's angle (the two relay sites that straddle it), so each
joint is swept alone, the others at the standing posture (robot.STANDING_POSTURE), on the compiled model's left
leg: a = -dL/dq (m, + = extension), from MuJoCo's tendon Jacobian. route_wires.py designs the arms over
robot.WORKING_RANGE only; this shows what they do beyond it.
"""

from __future__ import annotations

import argparse

import mujoco
import numpy as np

from kangaroo_gym import robot
from kangaroo_gym.model import build_model


def leg_arms(model: mujoco.MjModel, data: mujoco.MjData, q) -> np.ndarray:
    """4 x 3 moment arms a = -dL/dq of the left leg at joint angles q (hip, knee, ankle), from MuJoCo."""
    for name, angle in zip(robot.LEG_JOINTS, q):
        data.joint(f"left_{name}").qpos = angle
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
    rows = [model.tendon(f"left_{w}").id for w in robot.LEG_WIRES]
    cols = [model.jnt_dofadr[model.joint(f"left_{j}").id] for j in robot.LEG_JOINTS]
    return -dense[np.ix_(rows, cols)]


def sweep(variant: str = "planar", points: int = 521) -> dict[tuple[str, str], tuple[np.ndarray, np.ndarray]]:
    """(wire, joint) -> (angles (rad), arms (m)) over the joint's whole range, the other joints standing."""
    model = build_model(variant)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    out = {}
    for j, joint in enumerate(robot.LEG_JOINTS):
        angles = np.linspace(*model.jnt_range[model.joint(f"left_{joint}").id], points)
        arms = np.zeros((points, len(robot.LEG_WIRES)))
        for k, angle in enumerate(angles):
            q = robot.STANDING_POSTURE.copy()
            q[j] = angle
            arms[k] = leg_arms(model, data, q)[:, j]
        for w, wire in enumerate(robot.LEG_WIRES):
            out[(wire, joint)] = (angles, arms[:, w])
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--variant", default="planar")
    ap.add_argument("--points", type=int, default=521)
    a = ap.parse_args()
    print("wire                joint   arm min..max (mm)   sign changes (rad)   working range")
    for (wire, joint), (angles, arms) in sweep(a.variant, a.points).items():
        if np.all(np.abs(arms) < 1e-6):
            continue  # the wire does not cross this joint
        flips = [f"{0.5 * (angles[i] + angles[i + 1]):+.2f}" for i in np.where(np.diff(np.sign(arms)) != 0)[0]]
        lo, hi = robot.WORKING_RANGE[joint]
        print(
            f"{wire:19s} {joint:6s} {1000 * arms.min():+6.1f} .. {1000 * arms.max():+6.1f}   "
            f"{', '.join(flips) or 'none':19s}  [{lo:+.1f}, {hi:+.1f}]"
        )


if __name__ == "__main__":
    main()
