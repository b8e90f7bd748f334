"""Derive the relay-site coordinates of the leg wires (derivation step 4 of envs_assets/README.md).

The paper gives no routing ([P] §III-C: "all four muscles extend from the torso, at least two polyarticular").
We choose the relay points so that
  1. at the standing posture the moment arms are those of physics.md §2 (a feasible design: hip and knee arms of
     7-8 cm are needed for the 145 N experiments), and
  2. over the whole working range of postures the 4 x 3 moment-arm matrix positively spans joint-torque space
     (rank 3, strictly positive null vector): every joint torque can be produced by pulling.
The optimiser moves the sites of the left leg of the compiled planar model and prints their coordinates, which
are then written into envs_assets/parts/leg.xml by hand (the right leg is the same definition).

Run: python envs_assets/tools/route_wires.py     (needs scipy: pip install -e ".[dev]")
"""

import itertools

import mujoco
import numpy as np
from scipy.optimize import minimize

from kangaroo_gym.assets import model_path
from kangaroo_gym.robot import LEG_JOINTS, LEG_WIRES, STANDING_POSTURE, WORKING_RANGE

TARGET_ARMS = np.array(  # m, + = extension; rows gluteal_vastus, rectus_femoris, gastrocnemius, iliopsoas_tibialis
    [[0.075, 0.075, 0.0], [-0.020, 0.060, 0.0], [0.050, 0.025, 0.035], [-0.065, -0.070, -0.040]]
)
MIN_MARGIN = 0.12  # smallest null-vector component / norm required over the working range
MAX_OFFSET = 0.11  # m, a relay point lies within 11 cm of its bone (pulley brackets)


def leg_arms(model, data, q):
    """4 x 3 moment arms a = -dL/dq of the left leg at joint angles q (hip, knee, ankle)."""
    for name, angle in zip(LEG_JOINTS, q):
        data.joint(f"left_{name}").qpos = angle
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
    rows = [model.tendon(f"left_{w}").id for w in LEG_WIRES]
    cols = [model.jnt_dofadr[model.joint(f"left_{j}").id] for j in LEG_JOINTS]
    return -dense[np.ix_(rows, cols)]


def spanning_margin(arms):
    """Smallest component of the unit null vector of arms.T (sign fixed so it sums positive); < 0: not spanning."""
    _, s, vt = np.linalg.svd(arms.T)
    null = vt[-1]
    null = null * np.sign(null.sum())
    return null.min() / np.linalg.norm(null), s[-1]


def main():
    model = mujoco.MjModel.from_xml_path(model_path("planar"))
    data = mujoco.MjData(model)
    sites = [
        i
        for i in range(model.nsite)
        if model.site(i).name.startswith("left_") and "spool" not in model.site(i).name
        and any(w in model.site(i).name for w in LEG_WIRES)
    ]
    x0 = model.site_pos[sites][:, [0, 2]].ravel().copy()
    grid = list(itertools.product(*(np.linspace(lo, hi, 5) for lo, hi in WORKING_RANGE.values())))

    def unpack(x):
        model.site_pos[sites, 0] = x[0::2]
        model.site_pos[sites, 2] = x[1::2]

    def cost(x):
        unpack(x)
        err = (leg_arms(model, data, STANDING_POSTURE) - TARGET_ARMS) / 0.01
        c = float((err**2).sum())
        for q in grid:
            margin, smin = spanning_margin(leg_arms(model, data, q))
            c += 200.0 * max(0.0, MIN_MARGIN - margin) ** 2 / 0.01 + 100.0 * max(0.0, 0.02 - smin) ** 2 / 1e-4
        # Keep relay points near their bones: distance from the body's bone axis (x for leg links in zero pose).
        c += 100.0 * (np.maximum(0.0, np.abs(x[0::2]) - MAX_OFFSET) ** 2).sum() / 1e-4
        return c

    res = minimize(cost, x0, method="Powell", options={"maxiter": 20000, "xtol": 1e-4, "ftol": 1e-6})
    unpack(res.x)
    print(f"cost {res.fun:.4f} ({res.message})")
    print("standing arms (m):\n", np.round(leg_arms(model, data, STANDING_POSTURE), 4))
    margins = [spanning_margin(leg_arms(model, data, q)) for q in grid]
    print(f"worst margin over the working grid {min(m for m, _ in margins):.3f}, worst sigma_min "
          f"{min(s for _, s in margins):.4f} m")
    for i in sites:
        x, _, z = model.site_pos[i]
        print(f'{model.site(i).name[5:]:40s} pos="{x:.3f} 0 {z:.3f}"')


if __name__ == "__main__":
    main()
