"""Compute the "home" keyframe of both models: standing on flat feet, torso 20 deg nose-up, tail relaxed.

Prints the <keyframe> blocks that kangaroo_planar.xml and kangaroo_3d.xml carry (derivation step 5 of
envs_assets/README.md). The height is the one at which the lowest point of the soles just touches the floor
(z = 0), so that the standing robot starts without penetration; the tail where it hangs at rest under gravity
with both tail wires at the standing pretension (30 N, what action 0 commands them), its joints' springs bent
0.24 rad at the base to 0.003 rad at the tip (kangaroo_gym.model.tail_rest_angles).

Run: python envs_assets/tools/make_keyframes.py [--write]     (--write puts them into the two model files)
"""

import re
import sys
from pathlib import Path

import mujoco
import numpy as np

from kangaroo_gym.assets import model_path
from kangaroo_gym.model import standing_qpos
from kangaroo_gym.wire_module import STANDING_PRETENSION


def home_qpos(variant: str) -> np.ndarray:
    return standing_qpos(mujoco.MjModel.from_xml_path(model_path(variant)), tail_tension=STANDING_PRETENSION)


if __name__ == "__main__":
    for variant in ("planar", "3d"):
        qpos = " ".join(f"{v:.6g}" for v in home_qpos(variant))
        print(f'{variant}: <key name="home" qpos="{qpos}"/>')
        if "--write" in sys.argv:
            path = Path(model_path(variant))
            text, n = re.subn(r'(<key name="home" qpos=")[^"]*(")', rf"\g<1>{qpos}\g<2>", path.read_text())
            if n != 1:
                raise SystemExit(f"no home keyframe in {path}")
            path.write_text(text)
            print(f"wrote {path}")
