"""Drawing the wires fast: straight capsules along each wire's path instead of MuJoCo's tendon drawing.

Why: on -v1 each wire is wound 60 turns on its module's drum (envs_assets/parts/wires.xml), and MuJoCo draws a wound
tendon turn by turn: 5,209 scene geoms for the ten wires, 7.2 s per 640x480 frame with software OpenGL (EGL on a
CPU) against 0.17 s with the tendons hidden (2026-12-21). The turns on a drum are inside the torso and hidden by it
anyway; what shows is the wire from the drum's exit through its relays to its insertion, which is the straight
segments between the path points MuJoCo already computed (``mjData.wrap_xpos``: sites and the tangent points on
wrapping geoms). So the renderers here hide MuJoCo's tendons and draw those segments as capsules, in the tendon's
own colour and width.
"""

from __future__ import annotations

from collections.abc import Iterator

import mujoco
import numpy as np

#: Scene option flags that hide MuJoCo's own tendon drawing (Gymnasium's ``visual_options`` form).
HIDE_TENDONS = {int(mujoco.mjtVisFlag.mjVIS_TENDON): False}


def has_drums(model: mujoco.MjModel) -> bool:
    """True when a tendon winds on a spool (MuJoCo 4.1's ``turns``; the -v1 models), whose turns MuJoCo draws one
    by one."""
    return bool(np.any(model.wrap_type == mujoco.mjtWrap.mjWRAP_SPOOL))


def wire_segments(
    model: mujoco.MjModel, data: mujoco.MjData, min_length: float = 1e-6
) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """(pos, mat (9,), size (3,), rgba) of one capsule per straight piece of every tendon's current path."""
    points = data.wrap_xpos.reshape(-1, 3)
    for t in range(model.ntendon):
        start, count = int(data.ten_wrapadr[t]), int(data.ten_wrapnum[t])
        radius = float(model.tendon_width[t])
        rgba = model.tendon_rgba[t]
        for a, b in zip(points[start : start + count - 1], points[start + 1 : start + count]):
            axis = b - a
            length = float(np.linalg.norm(axis))
            if length < min_length:  # the two tangent points of a wire leaving a drum, a site on a site
                continue
            mat = np.zeros(9)
            mujoco.mju_quat2Mat(mat, _quat_z_to(axis / length))
            yield (a + b) / 2.0, mat, np.array([radius, length / 2.0, 0.0]), rgba


def draw_wires(scene: mujoco.MjvScene, model: mujoco.MjModel, data: mujoco.MjData) -> None:
    """Add the wires' capsules to ``scene`` (after ``mjv_updateScene`` with the tendons hidden)."""
    for pos, mat, size, rgba in wire_segments(model, data):
        if scene.ngeom >= scene.maxgeom:
            return
        mujoco.mjv_initGeom(scene.geoms[scene.ngeom], mujoco.mjtGeom.mjGEOM_CAPSULE, size, pos, mat, rgba)
        scene.ngeom += 1


def scene_option(model: mujoco.MjModel) -> mujoco.MjvOption:
    """A scene option for ``mujoco.Renderer.update_scene``: MuJoCo's tendons hidden on models with drums."""
    option = mujoco.MjvOption()
    if has_drums(model):
        for flag, value in HIDE_TENDONS.items():
            option.flags[flag] = value
    return option


def _quat_z_to(direction: np.ndarray) -> np.ndarray:
    """The unit quaternion turning the z axis onto the unit vector ``direction``."""
    quat = np.zeros(4)
    mujoco.mju_quatZ2Vec(quat, direction)
    return quat
