"""Derive the relay-site coordinates of the leg wires (derivation step 4 of envs_assets/README.md).

The paper gives no routing ([P] §III-C: "all four muscles extend from the torso, at least two polyarticular").
The moment arm of a wire about a joint depends only on the two relay points that straddle that joint (the last one
on the proximal body, the first on the distal body): the wire runs straight between them, and its arm is the
distance of that segment from the joint axis. So every (wire, joint) crossing is designed on its own, in 2D:
  * at the standing posture its arm is the PROPOSED one of TARGET_ARMS (a feasible design: hip and knee arms of 7-8 cm
    are needed for the 145 N experiments), and
  * over the joint's working range (robot.WORKING_RANGE) the arm stays as close to that value as point relays
    allow (least squares over the range), never changing sign.
The result is checked in MuJoCo on the compiled model: the 4 x 3 moment-arm matrix must positively span joint
torque space (rank 3, strictly positive null vector) over the whole working range (tests/test_model.py repeats it).

Run: python envs_assets/tools/route_wires.py [--write]     (needs scipy: pip install -e ".[dev]")
It prints the site coordinates; --write puts them into envs_assets/parts/leg.xml.
"""

from __future__ import annotations

import itertools
import re
import sys
from pathlib import Path

import mujoco
import numpy as np
from scipy.optimize import least_squares
from sweep_arms import leg_arms  # the arms from MuJoCo (this folder; scipy-free)

from kangaroo_gym.assets import model_path
from kangaroo_gym.robot import LEG_JOINTS, LEG_WIRES, STANDING_POSTURE, WORKING_RANGE

# m, + = extension; PROPOSED (envs_assets/README.md, step 4). Rows: wires (LEG_WIRES order), columns hip, knee, ankle.
TARGET_ARMS = np.array([[0.075, 0.075, 0.0], [-0.020, 0.060, 0.0], [0.050, 0.025, 0.035], [-0.065, -0.070, -0.040]])
JOINT_SIGN = {"hip": 1.0, "knee": -1.0, "ankle": 1.0}  # joint axis = sign * (+y)
JOINT_ORIGIN_IN_PARENT = {"hip": (0.0, 0.0), "knee": (0.0, -0.18), "ankle": (0.0, -0.30)}  # (x, z), m
# Where relay points may sit, relative to the joint (x, z) in the proximal / distal body frame (zero pose): on
# pulley brackets within ~12 cm of the bone, on the correct body. A proximal bracket may reach a few cm past the
# joint (as the patella does at the knee): without it no point relay keeps a knee extensor's arm over 1.8 rad.
PROXIMAL_BOX = {
    "hip": ((-0.12, 0.12), (-0.03, 0.09)),
    "knee": ((-0.11, 0.11), (-0.06, 0.15)),
    "ankle": ((-0.08, 0.08), (-0.03, 0.28)),
}
DISTAL_BOX = {
    "hip": ((-0.10, 0.10), (-0.17, -0.02)),
    "knee": ((-0.10, 0.10), (-0.28, -0.02)),
    "ankle": ((-0.06, 0.19), (-0.01, 0.04)),
}
# Site names: (proximal, distal) for every crossing (wire, joint).
CROSSING_SITES = {
    ("gluteal_vastus", "hip"): ("hip_relay", "thigh_proximal"),
    ("gluteal_vastus", "knee"): ("thigh_distal", "shank_insertion"),
    ("rectus_femoris", "hip"): ("hip_relay", "thigh_proximal"),
    ("rectus_femoris", "knee"): ("thigh_distal", "shank_insertion"),
    ("gastrocnemius", "hip"): ("hip_relay", "thigh_proximal"),
    ("gastrocnemius", "knee"): ("thigh_distal", "shank_proximal"),
    ("gastrocnemius", "ankle"): ("shank_distal", "heel_insertion"),
    ("iliopsoas_tibialis", "hip"): ("hip_relay", "thigh_proximal"),
    ("iliopsoas_tibialis", "knee"): ("thigh_distal", "shank_proximal"),
    ("iliopsoas_tibialis", "ankle"): ("shank_distal", "foot_insertion"),
}
# The heel insertion is fixed at the tip of the calcaneus (0.05 m behind the ankle, PROPOSED: envs_assets/README.md).
FIXED_DISTAL = {("gastrocnemius", "ankle"): np.array([-0.05, 0.01])}


def crossing_arm(p: np.ndarray, c: np.ndarray, q: np.ndarray, sign: float) -> np.ndarray:
    """Extension moment arm (m) of a wire from distal point c (child frame) to proximal point p (parent frame)
    about a joint at the origin with axis sign*(+y), at joint angles q."""
    a = sign * q
    cx = c[0] * np.cos(a) + c[1] * np.sin(a)  # rotation about +y by a, in (x, z)
    cz = -c[0] * np.sin(a) + c[1] * np.cos(a)
    ux, uz = p[0] - cx, p[1] - cz
    norm = np.hypot(ux, uz)
    torque_y = (cz * ux - cx * uz) / norm
    return sign * torque_y


MIN_SEGMENT = 0.04  # m: the two relays of a crossing stay this far apart, or the wire direction swings wildly


def too_close(p: np.ndarray, c: np.ndarray, q: np.ndarray, sign: float) -> np.ndarray:
    """How much closer than MIN_SEGMENT (m) the two relay points of a crossing come at joint angles q."""
    a = sign * q
    cx = c[0] * np.cos(a) + c[1] * np.sin(a)
    cz = -c[0] * np.sin(a) + c[1] * np.cos(a)
    return np.maximum(0.0, MIN_SEGMENT - np.hypot(p[0] - cx, p[1] - cz))


def design_crossing(wire: str, joint: str, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    w, j = LEG_WIRES.index(wire), LEG_JOINTS.index(joint)
    target = TARGET_ARMS[w, j]
    sign = JOINT_SIGN[joint]
    q0 = STANDING_POSTURE[j]
    lo, hi = WORKING_RANGE[joint]
    q = np.linspace(lo, hi, 61)
    fixed = FIXED_DISTAL.get((wire, joint))
    (pxl, pzl), (cxl, czl) = PROXIMAL_BOX[joint], DISTAL_BOX[joint]
    lower = [pxl[0], pzl[0]] + ([] if fixed is not None else [cxl[0], czl[0]])
    upper = [pxl[1], pzl[1]] + ([] if fixed is not None else [cxl[1], czl[1]])

    def split(x):
        return x[:2], (fixed if fixed is not None else x[2:])

    def residual(x):
        p, c = split(x)
        arms = crossing_arm(p, c, q, sign)
        at_q0 = crossing_arm(p, c, np.array([q0]), sign)[0]
        wrong_sign = np.minimum(0.0, np.sign(target) * arms)  # never change sign over the range
        return np.concatenate(
            [
                (arms - target) / 0.01,
                [3.0 * (at_q0 - target) / 0.01],
                30.0 * wrong_sign / 0.01,
                30.0 * too_close(p, c, q, sign) / 0.01,
            ]
        )

    best = None
    for _ in range(40):
        x0 = rng.uniform(lower, upper)
        sol = least_squares(residual, x0, bounds=(lower, upper))
        if best is None or sol.cost < best.cost:
            best = sol
    return split(best.x)


def site_positions(rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Site name (without side prefix) -> (x, z) in its body frame."""
    designs = refine_jointly({k: design_crossing(*k, rng) for k in CROSSING_SITES})
    out = {}
    for (wire, joint), (prox, dist) in CROSSING_SITES.items():
        p, c = designs[(wire, joint)]
        ox, oz = JOINT_ORIGIN_IN_PARENT[joint]
        out[f"{wire}_{prox}"] = np.array([ox + p[0], oz + p[1]])
        out[f"{wire}_{dist}"] = np.asarray(c)
    return out


MIN_MARGIN = 0.10  # required smallest component of the unit null vector over the working range


def refine_jointly(designs: dict, n_grid: int = 7) -> dict:
    """Second pass: move all crossings together so that the spanning margin holds over the whole working range.

    The arm of crossing (wire, joint) depends only on that joint's angle, so the 4 x 3 matrix on a grid of postures
    is assembled from the 1-D profiles by broadcasting; the cost adds a penalty wherever the null-vector margin
    drops below MIN_MARGIN to the profile and standing-posture errors of the first pass.
    """
    keys = list(designs)
    grids = {j: np.linspace(*WORKING_RANGE[j], n_grid) for j in LEG_JOINTS}
    free = [(k, part) for k in keys for part in ("p", "c") if not (part == "c" and k in FIXED_DISTAL)]
    x0 = np.concatenate([designs[k][0 if part == "p" else 1] for k, part in free])
    lower = np.concatenate(
        [
            [PROXIMAL_BOX[k[1]][0][0], PROXIMAL_BOX[k[1]][1][0]]
            if part == "p"
            else [DISTAL_BOX[k[1]][0][0], DISTAL_BOX[k[1]][1][0]]
            for k, part in free
        ]
    )
    upper = np.concatenate(
        [
            [PROXIMAL_BOX[k[1]][0][1], PROXIMAL_BOX[k[1]][1][1]]
            if part == "p"
            else [DISTAL_BOX[k[1]][0][1], DISTAL_BOX[k[1]][1][1]]
            for k, part in free
        ]
    )

    def unpack(x):
        out = {k: [None, FIXED_DISTAL.get(k)] for k in keys}
        for n, (k, part) in enumerate(free):
            out[k][0 if part == "p" else 1] = x[2 * n : 2 * n + 2]
        return out

    def residual(x):
        d = unpack(x)
        res = []
        profiles = np.zeros((4, 3, n_grid))
        for (wire, joint), (p, c) in d.items():
            w, j = LEG_WIRES.index(wire), LEG_JOINTS.index(joint)
            target = TARGET_ARMS[w, j]
            arms = crossing_arm(p, c, grids[joint], JOINT_SIGN[joint])
            profiles[w, j] = arms
            at_q0 = crossing_arm(p, c, np.array([STANDING_POSTURE[j]]), JOINT_SIGN[joint])[0]
            res += list(0.5 * (arms - target) / 0.01) + [3.0 * (at_q0 - target) / 0.01]
            res += list(30.0 * np.minimum(0.0, np.sign(target) * arms) / 0.01)
            res += list(30.0 * too_close(p, c, grids[joint], JOINT_SIGN[joint]) / 0.01)
        A = np.zeros((n_grid, n_grid, n_grid, 4, 3))
        A[..., 0] = profiles[:, 0].T[:, None, None, :]
        A[..., 1] = profiles[:, 1].T[None, :, None, :]
        A[..., 2] = profiles[:, 2].T[None, None, :, :]
        _, _, vt = np.linalg.svd(np.swapaxes(A, -1, -2).reshape(-1, 3, 4))
        null = vt[:, -1, :]
        null = null * np.sign(null.sum(axis=1, keepdims=True))
        margin = null.min(axis=1) / np.linalg.norm(null, axis=1)
        res += list(10.0 * np.maximum(0.0, MIN_MARGIN - margin) / 0.01)
        return np.asarray(res)

    sol = least_squares(residual, x0, bounds=(lower, upper), x_scale=0.01, diff_step=1e-3)
    print(f"joint refinement: cost {0.5 * np.sum(residual(x0) ** 2):.1f} -> {sol.cost:.1f}")
    return {k: (v[0], v[1]) for k, v in unpack(sol.x).items()}


def spanning_margin(arms):
    """Smallest component of the unit null vector of arms.T (sign fixed so it sums positive); < 0: not spanning."""
    _, s, vt = np.linalg.svd(arms.T)
    null = vt[-1] * np.sign(vt[-1].sum())
    return null.min() / np.linalg.norm(null), s[-1]


def main():
    sites = site_positions(np.random.default_rng(0))
    model = mujoco.MjModel.from_xml_path(model_path("planar"))
    data = mujoco.MjData(model)
    for name, (x, z) in sites.items():
        model.site_pos[model.site(f"left_{name}").id, [0, 2]] = x, z
    print("standing arms (m), rows", LEG_WIRES, ":\n", np.round(leg_arms(model, data, STANDING_POSTURE), 4))
    grid = list(itertools.product(*(np.linspace(lo, hi, 7) for lo, hi in WORKING_RANGE.values())))
    margins = [spanning_margin(leg_arms(model, data, q)) for q in grid]
    print(
        f"working range {WORKING_RANGE}: worst null-vector margin {min(m for m, _ in margins):.3f}, "
        f"worst smallest singular value {min(s for _, s in margins):.4f} m"
    )
    for name, (x, z) in sites.items():
        print(f'{name:40s} pos="{x:.3f} 0 {z:.3f}"')
    if "--write" in sys.argv:
        leg = Path(__file__).resolve().parents[1] / "parts" / "leg.xml"
        text = leg.read_text()
        for name, (x, z) in sites.items():
            text, n = re.subn(
                rf'(<site name="{name}" class="relay" pos=")[^"]*(")', rf"\g<1>{x:.3f} 0 {z:.3f}\g<2>", text
            )
            if n != 1:
                raise SystemExit(f"site {name} not found exactly once in {leg}")
        leg.write_text(text)
        print(f"wrote {leg}")


if __name__ == "__main__":
    main()
