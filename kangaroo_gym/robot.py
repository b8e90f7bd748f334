"""The kangaroo robot's names, reference postures and dimensions (envs_assets/), and where each named part sits in a
compiled model (``RobotIndex``): the one place of the package that looks a robot part up by name.

The wire order below is the action layout of every environment and controller: left leg four, right leg four,
tail upper, tail lower. The wire modules' numbers (gear, spool radius, limits) are in ``wire_module``.
"""

from __future__ import annotations

import mujoco
import numpy as np

SIDES = ("left", "right")
LEG_JOINTS = ("hip", "knee", "ankle")  # + = extension (envs_assets/parts/leg.xml)
#: The four wires of a leg, named after their anatomical analogue (envs_assets/parts/leg.xml).
LEG_WIRES = ("gluteal_vastus", "rectus_femoris", "gastrocnemius", "iliopsoas_tibialis")
TAIL_WIRES = ("tail_upper", "tail_lower")
N_TAIL_JOINTS = 8  # [P] table "Physical parameters used in tail simulation"
TAIL_JOINTS = tuple(f"tail_joint{i}" for i in range(1, N_TAIL_JOINTS + 1))

WIRE_NAMES = tuple(f"{side}_{wire}" for side in SIDES for wire in LEG_WIRES) + TAIL_WIRES
LEG_JOINT_NAMES = tuple(f"{side}_{joint}" for side in SIDES for joint in LEG_JOINTS)

#: Standing posture (hip, knee, ankle) in rad: thigh 1.0 rad forward of vertical, shank 0.4 rad behind it, foot
#: flat, with the torso pitched 20 deg nose-up ([P] §VI: "torso about 20 deg from horizontal"). PROPOSED, chosen
#: so that the robot can hold itself: the whole-body COM stands 5 cm ahead of the ankles (inside the feet, 15 cm
#: behind the toes) and the QP holds the pose with 10-130 N per wire (envs_assets/README.md, step 5).
STANDING_PITCH = np.deg2rad(20.0)
STANDING_POSTURE = np.array([STANDING_PITCH - 1.0, -1.4, -0.4])
#: Height (m) of the torso's frame above the floor in that posture with the soles on the floor: the envs' start
#: state, an upper bound for a ``min_torso_height`` (tests/test_envs.py checks it against the model).
STANDING_TORSO_HEIGHT = 0.556

#: Working range of leg postures (rad) over which every joint torque must be reachable by pulling: the stance
#: and flight postures of jumping, hopping and sitting. PROPOSED; checked by tests/test_model.py.
WORKING_RANGE = {"hip": (-1.1, 0.1), "knee": (-2.1, -0.6), "ankle": (-0.8, 0.6)}

#: Depth (m) of the sole's bottom line below the ankle frame: the sole capsule's axis at z = -0.02 m and its radius
#: 0.015 m (envs_assets/parts/leg.xml). The controllers' foot points lie on that line.
SOLE_DEPTH = 0.035
#: Ends of that line (m along the foot from the ankle): the heel end of the sole capsule and the toe sphere's centre
#: (envs_assets/parts/leg.xml). The line is straight, so its lowest point is one of them.
SOLE_ENDS = (-0.05, 0.20)
#: Moment arm (m) of both tail wires about every tail joint: their relay sites sit 0.035 m above and below each
#: link's axis (envs_assets/parts/tail.xml; [P] table "Physical parameters used in tail simulation").
TAIL_WIRE_ARM = 0.035
#: Name of the standing keyframe of every model (envs_assets/): the envs' start state.
HOME_KEY = "home"


# -- Names -> indices of a compiled model -----------------------------------------------------------------------------
# Every lookup of a robot part by name in the package goes through these functions or ``RobotIndex``; the spool
# knowledge (which joints the drums are, their radius, the module gear, whether a wire is a cable) lives here once.


def has_name(model: mujoco.MjModel, objtype: mujoco.mjtObj, name: str) -> bool:
    """Whether ``model`` has an object of type ``objtype`` called ``name``."""
    return mujoco.mj_name2id(model, objtype, name) >= 0


def joint_addresses(model: mujoco.MjModel, names) -> tuple[np.ndarray, np.ndarray]:
    """(qpos addresses, dof addresses) of 1-dof joints by name."""
    ids = [model.joint(n).id for n in names]
    return np.array([model.jnt_qposadr[j] for j in ids]), np.array([model.jnt_dofadr[j] for j in ids])


def sensor_addresses(model: mujoco.MjModel, names) -> np.ndarray:
    """sensordata addresses of 1-value sensors by name."""
    return np.array([model.sensor_adr[model.sensor(n).id] for n in names])


def wire_tendons(model: mujoco.MjModel) -> np.ndarray:
    """(10,) tendon ids of the wires, ``WIRE_NAMES`` order."""
    return np.array([model.tendon(n).id for n in WIRE_NAMES])


def spool_indices(model: mujoco.MjModel) -> tuple[np.ndarray, np.ndarray] | None:
    """(qpos addresses, dof addresses) of the wires' spool joints (``WIRE_NAMES`` order), None without them."""
    if not has_name(model, mujoco.mjtObj.mjOBJ_JOINT, f"{WIRE_NAMES[0]}_spool"):
        return None
    joints = [model.joint(f"{name}_spool").id for name in WIRE_NAMES]
    return model.jnt_qposadr[joints].copy(), model.jnt_dofadr[joints].copy()


def spool_arm(model: mujoco.MjModel) -> np.ndarray:
    """(10,) the wire wound in per unit of each spool's coordinate, d length / d spool (``WIRE_NAMES`` order): the
    drum radius (m/rad) of a -v1 drum, 1 for a -v0 slack-wire spool slide (and for a model without spools)."""
    arms = np.ones(len(WIRE_NAMES))
    for i, name in enumerate(WIRE_NAMES):
        geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"{name}_spool")
        if geom >= 0:
            arms[i] = model.geom_size[geom, 0]
    return arms


def module_gear(model: mujoco.MjModel) -> np.ndarray:
    """(10,) tension per unit of motor torque of each wire module (1/m): 1 / spool radius = 124.4, whether the
    module drives its wire's tendon (-v0), a slack-wire spool slide (-v0 option) or a drum (-v1)."""
    return np.abs(model.actuator_gear[:, 0]) / spool_arm(model)


def is_cable(model: mujoco.MjModel, tendon: int) -> bool:
    """Whether a tendon is a MuJoCo cable (``springlength="0 L"``, L > 0, stiffness > 0): a pull-only wire."""
    return bool(
        model.tendon_lengthspring[tendon, 0] == 0.0
        and model.tendon_lengthspring[tendon, 1] > 0.0
        and model.tendon_stiffness[tendon] > 0.0
    )


def wire_free_path_sites(model: mujoco.MjModel) -> list[list[int]]:
    """Per wire (``WIRE_NAMES`` order), the site ids of its free path: from its module's exit pulley (the site
    named ``*_exit``; the first site without one) to its insertion, after the spool (-v1: the anchor and the drum)."""
    out = []
    for name in WIRE_NAMES:
        t = model.tendon(name).id
        adr, num = model.tendon_adr[t], model.tendon_num[t]
        sites = [
            int(model.wrap_objid[adr + k]) for k in range(num) if model.wrap_type[adr + k] == mujoco.mjtWrap.mjWRAP_SITE
        ]
        first = next((k for k, s in enumerate(sites) if model.site(s).name.endswith("_exit")), 0)
        out.append(sites[first:])
    return out


def wire_free_length(model: mujoco.MjModel, data: mujoco.MjData, path_sites=None) -> np.ndarray:
    """(10,) m: each wire's path from its module's exit pulley to its insertion, as posed in ``data`` (positions
    computed): the sum of its straight runs between sites (``wire_free_path_sites``, looked up when None)."""
    if path_sites is None:
        path_sites = wire_free_path_sites(model)
    out = np.zeros(len(WIRE_NAMES))
    for i, sites in enumerate(path_sites):
        points = data.site_xpos[sites]
        out[i] = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
    return out


def _as_slice(indices: np.ndarray) -> slice | None:
    """Consecutive indices as a slice, else None."""
    if len(indices) and np.array_equal(np.diff(indices), np.ones(len(indices) - 1)):
        return slice(int(indices[0]), int(indices[-1]) + 1)
    return None


class RobotIndex:
    """Every name -> index lookup of a compiled kangaroo model, resolved once: the envs, ``KangarooPhysics``, the
    controllers' ``Kinematics``, the paper experiments, the analysis and the evaluation's physics probe all read
    their indices here (tests/test_model.py checks that no other file looks a part up by name). Holds ids only (no
    reference to the model), so it pickles small and stays valid when a randomization draw changes the model's
    parameters.

    Attributes (numpy int arrays in the order of the names in this module):
        is_planar: the model's root is the planar one (slides x, z and the pitch hinge), not a free joint.
        torso: body id of the torso; hip_mount_body, thigh_body, shank_body, foot_body: per side (``SIDES``);
        tail_mount: body id of the tail's mount on the torso; tail_body: the tail links' bodies, base to tip.
        leg_qpos, leg_dof: qpos / dof addresses of ``LEG_JOINT_NAMES``; tail_qpos, tail_dof: of ``TAIL_JOINTS``;
        leg_joint, tail_joint: their joint ids.
        tendon: wire tendon ids (``WIRE_NAMES``); actuator: the wire modules' actuator ids (checked to be 0..9).
        foot_touch, tail_touch: sensordata addresses of the sole and tail-link touch sensors.
        link_bodies: every body but the world and the spool drums.
        toe_site, sole_geom: per side; foot_geoms: sole, toe, heel of each side; tail_geoms: the tail links'
        capsules; floor_bodies: the bodies allowed on the floor (feet and tail links).
        home_key: id of the ``home`` keyframe (-1 without it).
        spool_qpos, spool_dof: addresses of the spool joints (None without spools), spool_qpos_slice and
        spool_dof_slice the same as slices (None where not contiguous).
        spool_arm: (10,) wire wound in per unit of spool coordinate (m/rad on a drum, 1 on a slide or no spool);
        gear: (10,) module tension per motor torque (1/m); cables: the wires are -v1 cables (pull-only springs).
    """

    def __init__(self, model: mujoco.MjModel):
        m = model
        self.is_planar = has_name(m, mujoco.mjtObj.mjOBJ_JOINT, "root_x")
        self.torso = m.body("torso").id
        self.hip_mount_body = [m.body(f"{s}_hip_mount").id for s in SIDES]
        self.thigh_body = [m.body(f"{s}_thigh").id for s in SIDES]
        self.shank_body = [m.body(f"{s}_shank").id for s in SIDES]
        self.foot_body = [m.body(f"{s}_foot").id for s in SIDES]
        self.tail_mount = m.body("tail_mount").id
        self.tail_body = np.array([m.body(f"tail_link{i}").id for i in range(1, N_TAIL_JOINTS + 1)])
        self.leg_joint = np.array([m.joint(n).id for n in LEG_JOINT_NAMES])
        self.tail_joint = np.array([m.joint(n).id for n in TAIL_JOINTS])
        self.leg_qpos, self.leg_dof = joint_addresses(m, LEG_JOINT_NAMES)
        self.tail_qpos, self.tail_dof = joint_addresses(m, TAIL_JOINTS)
        self.tendon = wire_tendons(m)
        self.actuator = np.array([m.actuator(f"{n}_module").id for n in WIRE_NAMES])
        if not np.array_equal(self.actuator, np.arange(m.nu)):
            raise ValueError("the model's actuators are not the 10 wire modules in robot.WIRE_NAMES order")
        self.foot_touch = sensor_addresses(m, [f"{s}_foot_touch" for s in SIDES])
        self.tail_touch = sensor_addresses(m, [f"tail_link{i}_touch" for i in range(1, N_TAIL_JOINTS + 1)])
        self.toe_site = [m.site(f"{s}_toe").id for s in SIDES]
        self.sole_geom = [m.geom(f"{s}_sole").id for s in SIDES]
        self.foot_geoms = np.array([m.geom(f"{s}_{g}").id for s in SIDES for g in ("sole", "toe", "heel")])
        self.tail_geoms = np.array([m.geom(f"tail_link{i}").id for i in range(1, N_TAIL_JOINTS + 1)])
        #: every body but the world and the -v1 spool drums (named ``*_spool``): the links a randomization scales
        self.link_bodies = np.array([b for b in range(1, m.nbody) if not m.body(b).name.endswith("_spool")])
        self.floor_bodies = set(self.foot_body) | {int(b) for b in self.tail_body}
        self.home_key = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, HOME_KEY)
        spools = spool_indices(m)
        self.spool_qpos, self.spool_dof = spools if spools is not None else (None, None)
        self.spool_qpos_slice = None if spools is None else _as_slice(spools[0])
        self.spool_dof_slice = None if spools is None else _as_slice(spools[1])
        self.spool_arm = spool_arm(m)
        self.gear = module_gear(m)
        self.cables = spools is not None and is_cable(m, int(self.tendon[0]))
        self.wire_path_sites = wire_free_path_sites(m)

    @staticmethod
    def side_columns(side: str) -> tuple[slice, slice]:
        """(joints, wires): where ``side``'s three joints sit in ``leg_qpos``, ``leg_dof`` and ``leg_joint``
        (``LEG_JOINT_NAMES`` order) and its four wires in ``tendon`` and ``actuator`` (``WIRE_NAMES`` order)."""
        k, joints, wires = SIDES.index(side), len(LEG_JOINTS), len(LEG_WIRES)
        return slice(joints * k, joints * (k + 1)), slice(wires * k, wires * (k + 1))

    @property
    def spools(self) -> bool:
        """Each wire has a spool joint (-v1 drums, or -v0 with slack wires)."""
        return self.spool_qpos is not None

    def wire_free_length(self, model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
        """``wire_free_length`` with the paths looked up once."""
        return wire_free_length(model, data, self.wire_path_sites)

    def encoder_zero(self, model: mujoco.MjModel, spool_store: float) -> np.ndarray | None:
        """(10,) m, what each module's encoder reads (wire paid out) at spool coordinate 0: on -v1 drums the free
        path at home, where each wire is just taut; on -v0 slack-wire slides the rope's limit length less the
        store ``spool_store`` (m); None without spools. Encoder = this - arm x spool coordinate."""
        if not self.spools:
            return None
        if not self.cables:
            return model.tendon_range[self.tendon, 1] - spool_store
        home = mujoco.MjData(model)
        if model.nkey:
            mujoco.mj_resetDataKeyframe(model, home, self.home_key if self.home_key >= 0 else 0)
        mujoco.mj_kinematics(model, home)
        return self.wire_free_length(model, home)
