"""Compute the "home" keyframe of both models: standing on flat feet, torso 20 deg nose-up, tail relaxed.

Prints the <keyframe> blocks that kangaroo_planar.xml and kangaroo_3d.xml carry (derivation step 5 of
envs_assets/README.md). The height is the one at which the lowest point of the soles just touches the floor
(z = 0), so that the standing robot starts without penetration; the tail is at its spring rest angle (0).

Run: python envs_assets/tools/make_keyframes.py
"""

import mujoco
import numpy as np

from kangaroo_gym.assets import model_path
from kangaroo_gym.robot import LEG_JOINT_NAMES, STANDING_PITCH, STANDING_POSTURE


def home_qpos(variant: str) -> np.ndarray:
    model = mujoco.MjModel.from_xml_path(model_path(variant))
    data = mujoco.MjData(model)
    if variant == "planar":
        data.joint("root_pitch").qpos = STANDING_PITCH
    else:  # nose-up pitch = rotation about -y
        data.joint("root").qpos[3:] = [np.cos(STANDING_PITCH / 2), 0.0, -np.sin(STANDING_PITCH / 2), 0.0]
    for name, angle in zip(LEG_JOINT_NAMES, np.tile(STANDING_POSTURE, 2)):
        data.joint(name).qpos = angle
    mujoco.mj_kinematics(model, data)
    lowest = min(
        data.geom_xpos[model.geom(f"{side}_{g}").id][2] - model.geom_size[model.geom(f"{side}_{g}").id][0]
        for side in ("left", "right") for g in ("sole", "toe")
    )
    # Capsule ends: check the sole's two end caps too (the lowest point of a tilted capsule is at an end).
    for side in ("left", "right"):
        gid = model.geom(f"{side}_sole").id
        half = model.geom_size[gid][1]
        axis = data.geom_xmat[gid].reshape(3, 3)[:, 2]
        for s in (-1, 1):
            lowest = min(lowest, data.geom_xpos[gid][2] + s * half * axis[2] - model.geom_size[gid][0])
    z_index = 1 if variant == "planar" else 2
    data.qpos[z_index] -= lowest
    return data.qpos.copy()


if __name__ == "__main__":
    for variant in ("planar", "3d"):
        q = home_qpos(variant)
        print(f"{variant}:\n  <keyframe>\n    <key name=\"home\" qpos=\"{' '.join(f'{v:.6g}' for v in q)}\"/>\n  </keyframe>")
