"""Build a compiled kangaroo model, with the options the envs and experiments need, through MjSpec.

The MJCF files in ``envs_assets/`` are the model. The options below only add to them (a command delay on every
wire module, the belts of the hung experiments, a torso fixed in space) so that no variant is a copy of a file.
"""

from __future__ import annotations

import mujoco
import numpy as np

from .assets import model_path
from .robot import LEG_JOINT_NAMES, SIDES, STANDING_PITCH, STANDING_POSTURE, WIRE_NAMES

#: Belt anchors on the torso (envs_assets/parts/torso.xml) for the hung experiments ([P] §VI).
BELT_SITES = ("belt_waist", "belt_chest")


def standing_qpos(model: mujoco.MjModel, posture=STANDING_POSTURE, pitch: float = STANDING_PITCH) -> np.ndarray:
    """qpos standing on flat-ish feet: both legs at ``posture`` (hip, knee, ankle; rad), the torso pitched
    ``pitch`` nose-up, the tail at rest, the root height such that the lowest sole or toe point touches z = 0."""
    data = mujoco.MjData(model)
    if _has_joint(model, "root"):  # 3D: free joint
        data.joint("root").qpos[3:] = [np.cos(pitch / 2), 0.0, -np.sin(pitch / 2), 0.0]  # nose-up: about -y
        z_index = 2
    else:
        data.joint("root_pitch").qpos = pitch
        z_index = model.jnt_qposadr[model.joint("root_z").id]
    for name, angle in zip(LEG_JOINT_NAMES, np.tile(np.asarray(posture, dtype=float), 2)):
        data.joint(name).qpos = angle
    mujoco.mj_kinematics(model, data)
    lowest = np.inf
    for side in SIDES:
        toe = model.geom(f"{side}_toe").id
        lowest = min(lowest, data.geom_xpos[toe][2] - model.geom_size[toe][0])
        sole = model.geom(f"{side}_sole").id
        axis_z = data.geom_xmat[sole].reshape(3, 3)[2, 2]  # the capsule's lowest point is at an end cap
        lowest = min(lowest, data.geom_xpos[sole][2] - abs(axis_z) * model.geom_size[sole][1]
                     - model.geom_size[sole][0])
    data.qpos[z_index] -= lowest
    return data.qpos.copy()


def _has_joint(model: mujoco.MjModel, name: str) -> bool:
    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name) >= 0


def build_spec(variant: str = "planar", *, command_delay: float = 0.0, belts: float | None = None,
               fixed_torso: bool = False, timestep: float | None = None,
               start_posture=None) -> mujoco.MjSpec:
    """The MjSpec of a model variant with options applied.

    Args:
        variant: ``"planar"`` or ``"3d"``.
        command_delay: transport delay (s) between a tension command and its module, as the hardware showed at
            take-off ([P] §VI-A); 0 disables it. Uses MuJoCo's native actuator delay (a ring buffer of controls).
        belts: None for a free robot; else the slack (m) of two belts that hang the torso from anchors 1 m above
            its waist and chest belt sites in the home posture. A belt is a tendon with an upper length limit: it
            holds like a rope and goes slack when the robot rises ([P] §VI: "hung by belts").
        fixed_torso: remove the root joints, so that the torso is welded to the world in its home pose
            ([P] §VI-B: tail experiments with the torso fixed).
        timestep: physics step (s); None keeps the model's 1 ms.
        start_posture: (hip, knee, ankle) rad of both legs for the "home" keyframe (and the belt anchors), the
            torso 20 deg nose-up and the soles on the floor; None keeps the model's keyframe.
    """
    spec = mujoco.MjSpec.from_file(model_path(variant))
    if timestep is not None:
        if not (np.isfinite(timestep) and 0.0 < timestep <= 0.002):
            raise ValueError(f"timestep must be in (0, 0.002] s, got {timestep}")
        spec.option.timestep = float(timestep)
    if command_delay < 0.0 or not np.isfinite(command_delay):
        raise ValueError(f"command_delay must be a finite number >= 0 s, got {command_delay}")
    if command_delay > 0.0:
        dt = spec.option.timestep
        nsample = int(np.ceil(command_delay / dt)) + 2
        for name in WIRE_NAMES:
            act = spec.actuator(f"{name}_module")
            act.nsample = nsample
            act.delay = float(command_delay)
    if start_posture is not None:
        qpos = standing_qpos(mujoco.MjModel.from_xml_path(model_path(variant)), start_posture)
        spec.key("home").qpos = qpos
    if belts is not None or fixed_torso:
        home = _home_site_positions(variant, None if start_posture is None else qpos)
    if belts is not None:
        if belts < 0.0:
            raise ValueError(f"belt slack must be >= 0 m, got {belts}")
        for site in BELT_SITES:
            anchor = home[site] + np.array([0.0, 0.0, 1.0])
            spec.worldbody.add_site(name=f"{site}_anchor", pos=anchor, size=[0.01])
            belt = spec.add_tendon(name=site, limited=True, range=[0.0, 1.0 + belts], width=0.006,
                                   rgba=[0.2, 0.2, 0.8, 1])
            belt.wrap_site(f"{site}_anchor")
            belt.wrap_site(site)
    if fixed_torso:
        torso = spec.body("torso")
        for joint in list(torso.joints):
            spec.delete(joint)
        torso.pos = home["torso_pos"]
        torso.quat = home["torso_quat"]
        for key in list(spec.keys):
            spec.delete(key)
    return spec


def build_model(variant: str = "planar", **options) -> mujoco.MjModel:
    """Compiled model of a variant with options (see ``build_spec``)."""
    return build_spec(variant, **options).compile()


def _home_site_positions(variant: str, qpos: np.ndarray | None = None) -> dict[str, np.ndarray]:
    model = mujoco.MjModel.from_xml_path(model_path(variant))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    if qpos is not None:
        data.qpos[:] = qpos
    mujoco.mj_kinematics(model, data)
    out = {site: data.site(site).xpos.copy() for site in BELT_SITES}
    out["torso_pos"] = data.body("torso").xpos.copy()
    out["torso_quat"] = data.body("torso").xquat.copy()
    return out
