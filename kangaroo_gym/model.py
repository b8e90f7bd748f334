"""Build a compiled kangaroo model, with the options the envs and experiments need, through MjSpec.

The MJCF files in ``envs_assets/`` are the model: ``version="v1"`` (the default) the faithful robot, whose wires are
pull-only cables on spools that carry the rotor inertia; ``version="v0"`` the frozen robot of kangaroo_gym 0.1, whose
rotors are rigidly coupled to their wires (``envs_assets/v0/``). The options below only add to them (a command delay
on every wire module, the belts of the hung experiments, a torso fixed in space, and on -v0 wires that can go slack)
so that no variant is a copy of a file.
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import robot, wire_module
from .assets import model_path

# The spool lookups live in the robot layer (robot.py); importable from here too, where they always were.
from .robot import (  # noqa: F401
    LEG_JOINT_NAMES,
    SIDES,
    STANDING_PITCH,
    STANDING_POSTURE,
    WIRE_NAMES,
    RobotIndex,
    has_name,
    is_cable,
    module_gear,
    spool_arm,
    spool_indices,
    wire_free_length,
    wire_tendons,
)

#: Belt anchors on the torso (envs_assets/parts/torso.xml) for the hung experiments ([P] §VI).
BELT_SITES = ("belt_waist", "belt_chest")

#: The run of wire stored behind each module's exit site, drawn as a straight extension of the wire's first segment
#: (m): the -v1 spools (envs_assets/tools/make_wires.py) and the -v0 slack-wire option alike.
SPOOL_STORE = wire_module.SPOOL_STORE
#: Rope stiffness of a slack-able wire: MuJoCo ``solref`` (time constant s, damping ratio) of its length limit.
#: CHOSEN: the stiffest the 1 ms step integrates well (2 x 2 ms); it stretches a wire 0.6 mm at 500 N
#: (tests/test_slack_wires.py measures it). The paper gives no wire stiffness ([P] §V-A: a Dyneema-type wire).
WIRE_SOLREF = (0.004, 1.0)
#: Mass (kg) of the body that carries a wire's spool coordinate. Negligible on purpose: the module's mass is in the
#: torso's; its rotor inertia is the joint's armature (the dcmotor's, reflected through the gear: 4.0 kg).
SPOOL_BODY_MASS = 1e-4


def standing_qpos(
    model: mujoco.MjModel,
    posture=STANDING_POSTURE,
    pitch: float = STANDING_PITCH,
    tail_tension: float | None = None,
) -> np.ndarray:
    """qpos standing on flat-ish feet: both legs at ``posture`` (hip, knee, ankle; rad), the torso pitched
    ``pitch`` nose-up, the root height such that the lowest sole or toe point touches z = 0 (spools, if any, at 0).
    The tail: at its springs' rest angles (straight) if ``tail_tension`` is None (-v0), else where it rests under
    gravity with both tail wires at ``tail_tension`` N (-v1: ``tail_rest_angles``)."""
    data = mujoco.MjData(model)
    if has_name(model, mujoco.mjtObj.mjOBJ_JOINT, "root"):  # 3D: free joint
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
        lowest = min(
            lowest, data.geom_xpos[sole][2] - abs(axis_z) * model.geom_size[sole][1] - model.geom_size[sole][0]
        )
    data.qpos[z_index] -= lowest
    if tail_tension is not None:
        data.qpos[RobotIndex(model).tail_qpos] = tail_rest_angles(model, data.qpos, tail_tension)
    return data.qpos.copy()


def tail_rest_angles(model: mujoco.MjModel, qpos: np.ndarray, tension: float, tol: float = 1e-8) -> np.ndarray:
    """(8,) tail joint angles (rad) at which the tail hangs at rest, the torso held at ``qpos``: each joint's spring
    torque balances gravity and the pull of both tail wires at ``tension`` N (a bent tail under two equal wire
    tensions bends further, as a loaded column does).

    Why: a tail at its springs' rest angle (straight) is not at rest under gravity; released from there under the
    standing tensions, it swings down to its first joint's stop (-30 deg) and its reaction pitches the torso
    forward, so that the robot fell in 0.4-0.5 s under action 0 (-v1, seeds 0-9). The wire forces come from the
    tendon lengths' derivatives (their moment arms), by finite differences; the fixed-point iteration reaches 1e-8 rad in a
    few dozen steps (14 ms)."""
    idx = RobotIndex(model)
    data = mujoco.MjData(model)
    data.qpos[:] = qpos
    qa, dof = idx.tail_qpos, idx.tail_dof
    stiffness = model.jnt_stiffness[idx.tail_joint]
    rest = model.qpos_spring[qa]
    wires = idx.tendon[-len(robot.TAIL_WIRES) :]
    eps = 1e-6
    for _ in range(500):
        mujoco.mj_forward(model, data)  # qvel = 0: qfrc_bias is gravity
        gravity = data.qfrc_bias[dof].copy()
        length = data.ten_length[wires].copy()
        arms = np.empty((len(wires), len(qa)))  # d length / d joint angle
        for k, a in enumerate(qa):
            data.qpos[a] += eps
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            mujoco.mj_tendon(model, data)
            arms[:, k] = (data.ten_length[wires] - length) / eps
            data.qpos[a] -= eps
        target = rest + (-gravity - arms.T @ np.full(len(wires), float(tension))) / stiffness
        step = target - data.qpos[qa]
        data.qpos[qa] += step
        if float(np.abs(step).max()) < tol:
            return data.qpos[qa].copy()
    raise RuntimeError(f"the tail's rest angles did not converge (last step {np.abs(step).max():.2e} rad)")


def build_spec(
    variant: str = "planar",
    *,
    version: str = "v1",
    command_delay: float = 0.0,
    belts: float | None = None,
    fixed_torso: bool = False,
    timestep: float | None = None,
    start_posture=None,
    slack_wires: bool = False,
) -> mujoco.MjSpec:
    """The MjSpec of a model variant and version with options applied.

    Args:
        variant: ``"planar"`` or ``"3d"``.
        version: ``"v1"`` (the faithful robot: pull-only cables on spools, hard stops and floor, 0.5 ms) or ``"v0"``
            (the frozen robot of kangaroo_gym 0.1).
        command_delay: transport delay (s) between a tension command and its module, as the hardware showed at
            take-off ([P] §VI-A); 0 disables it. Uses MuJoCo's native actuator delay (a ring buffer of controls).
        belts: None for a free robot; else the slack (m) of two belts that hang the torso from anchors 1 m above
            its waist and chest belt sites in the home posture. A belt is a tendon with an upper length limit: it
            holds like a rope and goes slack when the robot rises ([P] §VI: "hung by belts").
        fixed_torso: remove the root joints, so that the torso is welded to the world in its home pose
            ([P] §VI-B: tail experiments with the torso fixed).
        timestep: physics step (s); None keeps the model's (-v1 0.5 ms, -v0 1 ms).
        start_posture: (hip, knee, ankle) rad of both legs for the "home" keyframe (and the belt anchors), the
            torso 20 deg nose-up and the soles on the floor; None keeps the model's keyframe.
        slack_wires: -v0 only (-v1 wires are always pull-only). Each wire's rotor is its own degree of freedom (a
            "spool" slide joint on the torso that carries the rotor inertia and the module's actuator), tied to the
            leg or tail by the wire as a rope (a tendon length limit): the wire pulls and goes slack, it cannot
            push. Without this option (the -v0 default) the rotor inertia is the actuator's armature, rigidly
            coupled to the wire: a wire that shortens faster than its rotor would follow is pushed by the rotor
            (negative delivered tension, hundreds of N in hard landings).

    Call ``tighten_wires`` after changing qpos of a model with spools (-v1, or -v0 with slack wires); the envs' and
    ``KangarooPhysics``' resets do.
    """
    if version not in ("v0", "v1"):
        raise ValueError(f"unknown model version {version!r}; choose 'v0' or 'v1'")
    if slack_wires and version != "v0":
        raise ValueError("slack_wires is a -v0 option: -v1 wires are always pull-only cables")
    spec = mujoco.MjSpec.from_file(model_path(variant, version))
    if version == "v1":
        # The driver commands winding torque only: its current never reverses. (MJCF's dcmotor takes no forcerange;
        # its saturation sets +-40 A. The drum's actuatorfrcrange already keeps the motor from pushing the robot;
        # this keeps the current, hence the measured tension and the power, from reading negative past the no-load
        # speed.)
        for name in WIRE_NAMES:
            act = spec.actuator(f"{name}_module")
            act.forcerange = [0.0, float(act.forcerange[1])]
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
        tail = None if version == "v0" else wire_module.STANDING_PRETENSION  # as the model file's keyframe
        qpos = standing_qpos(
            mujoco.MjModel.from_xml_path(model_path(variant, version)), start_posture, tail_tension=tail
        )
        spec.key("home").qpos = qpos
    if slack_wires:
        _add_spools(spec, variant, None if start_posture is None else qpos)
    if belts is not None or fixed_torso:
        home = _home_site_positions(variant, version, None if start_posture is None else qpos)
    if belts is not None:
        if belts < 0.0:
            raise ValueError(f"belt slack must be >= 0 m, got {belts}")
        for site in BELT_SITES:
            anchor = home[site] + np.array([0.0, 0.0, 1.0])
            spec.worldbody.add_site(name=f"{site}_anchor", pos=anchor, size=[0.01])
            belt = spec.add_tendon(
                name=site, limited=True, range=[0.0, 1.0 + belts], width=0.006, rgba=[0.2, 0.2, 0.8, 1]
            )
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


def _add_spools(spec: mujoco.MjSpec, variant: str, qpos: np.ndarray | None) -> None:
    """The slack-wire option of ``build_spec``: a spool slide joint per wire, the wire a rope from it.

    Each wire's path gains a first site on a new torso child body whose slide joint (axis u, the direction from the
    wire's second site to its module's exit site in the home pose) moves it along the straight extension of the
    wire's first segment, ``SPOOL_STORE`` m behind the exit site: the tendon's length is then ``store + s + path``,
    exactly linear in the spool coordinate s. Pulling the spool along +u winds the wire in; the tendon's upper
    length limit, its length at home with s = 0, is the rope: it holds any tension and none in compression. The
    module's dcmotor moves from the tendon to the spool joint (gear +1/r: + torque winds in, as before), and the
    relay friction from the tendon (whose length no longer changes while the wire is taut) to the spool joint (the
    wire's travel through the relays). New joints come after all others in qpos, so the keyframes only grow.
    """
    model, data = _home_data(variant, "v0", qpos)
    torso = model.body("torso").id
    R_torso, p_torso = data.xmat[torso].reshape(3, 3), data.xpos[torso]
    torso_spec = spec.body("torso")
    for name in WIRE_NAMES:
        t = model.tendon(name).id
        adr, num = model.tendon_adr[t], model.tendon_num[t]
        sites = [int(model.wrap_objid[adr + k]) for k in range(num)]
        if any(model.wrap_type[adr + k] != mujoco.mjtWrap.mjWRAP_SITE for k in range(num)):
            raise ValueError(f"wire {name}: slack_wires needs a path of sites only")
        exit_site, second = sites[0], sites[1]
        if model.body_weldid[model.site_bodyid[exit_site]] != torso:
            raise ValueError(f"wire {name}: its first site must be on the torso")
        u = data.site_xpos[exit_site] - data.site_xpos[second]
        u /= np.linalg.norm(u)
        u_local = R_torso.T @ u
        pos_local = R_torso.T @ (data.site_xpos[exit_site] - p_torso) + SPOOL_STORE * u_local
        body = torso_spec.add_body(
            name=f"{name}_spool_carrier",
            pos=pos_local,
            mass=SPOOL_BODY_MASS,
            inertia=[1e-8, 1e-8, 1e-8],
            explicitinertial=True,
        )
        joint = body.add_joint(
            name=f"{name}_spool",
            type=mujoco.mjtJoint.mjJNT_SLIDE,
            axis=u_local,
            actfrclimited=mujoco.mjtLimited.mjLIMITED_TRUE,
            actfrcrange=[0.0, wire_module.MAX_TENSION + 1e-3],
        )
        joint.frictionloss = float(model.tendon_frictionloss[t])
        body.add_site(name=f"{name}_spool_point", pos=[0.0, 0.0, 0.0], size=[0.004])
        # The tendon again, the spool point first, as a rope: limited to its length at home (s = 0).
        old = spec.tendon(name)
        width, rgba = float(old.width), np.array(old.rgba)
        spec.delete(old)
        rope = spec.add_tendon(
            name=name,
            limited=mujoco.mjtLimited.mjLIMITED_TRUE,
            range=[0.0, float(data.ten_length[t]) + SPOOL_STORE],
            width=width,
            rgba=rgba,
            frictionloss=0.0,
            solref_limit=list(WIRE_SOLREF),
        )
        rope.wrap_site(f"{name}_spool_point")
        for site in sites:
            rope.wrap_site(model.site(site).name)
        act = spec.actuator(f"{name}_module")
        act.trntype = mujoco.mjtTrn.mjTRN_JOINT
        act.target = f"{name}_spool"
        act.gear[0] = abs(float(act.gear[0]))
    for key in spec.keys:
        key.qpos = np.concatenate([np.asarray(key.qpos, float), np.zeros(len(WIRE_NAMES))])
        if len(key.qvel):
            key.qvel = np.concatenate([np.asarray(key.qvel, float), np.zeros(len(WIRE_NAMES))])


def set_relay_friction(model: mujoco.MjModel, friction: float, wires=WIRE_NAMES) -> None:
    """Set the relay pulleys' friction (N along the wire) of ``wires``: on their spools (-v1, -v0 slack wires: the
    spool joint's frictionloss, x the drum radius) or their tendons (-v0)."""
    spools = spool_indices(model)
    index = [WIRE_NAMES.index(w) for w in wires]
    if spools is None:
        model.tendon_frictionloss[wire_tendons(model)[index]] = friction
    else:
        model.dof_frictionloss[spools[1][index]] = friction * spool_arm(model)[index]


def tighten_wires(model: mujoco.MjModel, data: mujoco.MjData, tension=0.0, index: RobotIndex | None = None) -> None:
    """Set every spool so that its wire is taut and not stretching, for the current qpos and qvel of everything else:
    after a reset or any change of the joint state. No-op without spools.

    -v1 cables are wound in to hold ``tension`` (N, a scalar or one value per wire in ``WIRE_NAMES`` order: the
    pretension the modules are commanded, at which the robot is in equilibrium); a -v0 rope is brought to its
    length limit. Only qpos and qvel are set: call ``mj_forward`` afterwards, as the envs' and ``KangarooPhysics``'
    resets do. ``index``: the model's ``RobotIndex`` if the caller has one (else the spools are looked up)."""
    if index is None:
        spools = spool_indices(model)
        if spools is None:
            return
        (qadr, dadr), tendons = spools, wire_tendons(model)
        cable, arm = is_cable(model, int(tendons[0])), spool_arm(model)
    elif not index.spools:
        return
    else:
        qadr, dadr, tendons, cable, arm = index.spool_qpos, index.spool_dof, index.tendon, index.cables, index.spool_arm
    data.qpos[qadr] = 0.0
    data.qvel[dadr] = 0.0
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)
    # Each wire's length is linear in its spool's coordinate (d length / d spool = spool_arm: a drum's radius, or 1
    # for a slide): the coordinate that brings each wire to its taut length, and the rate that keeps it there.
    if cable:
        stretch = np.broadcast_to(np.asarray(tension, float), tendons.shape) / model.tendon_stiffness[tendons]
        taut = model.tendon_lengthspring[tendons, 1] + stretch
    else:
        taut = model.tendon_range[tendons, 1]
    data.qpos[qadr] = (taut - data.ten_length[tendons]) / arm
    G = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(G, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind)
    data.qvel[dadr] = -(G[tendons] @ data.qvel) / arm  # the spool follows the wire: its length stays put


def rope_tension(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """(ntendon,) N: the length-limit force of every tendon (a -v0 slack-able wire's rope, or a belt) at the last
    step, 0 where the tendon is slack; the tension such a wire delivers to the leg or tail."""
    tension = np.zeros(model.ntendon)
    rows = np.flatnonzero(data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON)
    tension[data.efc_id[rows]] = data.efc_force[rows]
    return tension


def cable_tension(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """(10,) N in ``WIRE_NAMES`` order: the tension each -v1 cable delivers, >= 0, 0 when slack.

    A spool's dof belongs to its wire alone (d length / d angle = the drum radius r) and carries no damping of its
    own, so the cable's spring and damper forces on it (MuJoCo's ``qfrc_spring`` and ``qfrc_damper``) are exactly
    -r x the tension. They are evaluated at the state at the start of the last step, as MuJoCo's passive forces are.
    """
    _, dadr = spool_indices(model)
    return -(data.qfrc_spring[dadr] + data.qfrc_damper[dadr]) / spool_arm(model)


def build_model(variant: str = "planar", **options) -> mujoco.MjModel:
    """Compiled model of a variant with options (see ``build_spec``; ``version="v1"`` by default)."""
    return build_spec(variant, **options).compile()


def _home_data(
    variant: str, version: str = "v1", qpos: np.ndarray | None = None
) -> tuple[mujoco.MjModel, mujoco.MjData]:
    """The variant's MJCF model (no options) and its data posed at the home keyframe (or ``qpos``), forward done."""
    model = mujoco.MjModel.from_xml_path(model_path(variant, version))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    if qpos is not None:
        data.qpos[:] = qpos
    mujoco.mj_forward(model, data)
    return model, data


def _home_site_positions(variant: str, version: str = "v1", qpos: np.ndarray | None = None) -> dict[str, np.ndarray]:
    _, data = _home_data(variant, version, qpos)
    out = {site: data.site(site).xpos.copy() for site in BELT_SITES}
    out["torso_pos"] = data.body("torso").xpos.copy()
    out["torso_quat"] = data.body("torso").xquat.copy()
    return out
