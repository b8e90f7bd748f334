"""Kinematics of the kangaroo robot from an observation, on the controller's OWN model copy.

A controller never reads the env's live ``MjData``: it rebuilds the posture from the observation (joint angles,
torso height and pitch or the IMU quaternion) in an ``MjData`` of its own, compiled from the same model variant, and
computes there the quantities it needs: wire-length Jacobian ``G = dL/dq``, foot-point Jacobians, centre of mass
and its Jacobian. So the same controller can drive an env in another process, or a robot.

Frames: world x forward, z up (the horizontal position is unobserved and set to 0: only relative positions are
used). In 3D the velocities of the observation are in the heading frame; everything returned here is in the
heading frame too (the own model is posed with the yaw removed), so a planar and a 3D robot read the same.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np

from .. import robot
from ..model import build_model
from ..robot import SOLE_DEPTH
from .leg_chain import as_slice, chain_ik, damped_step, leg_chain_model


class _Leg(NamedTuple):
    """What ``leg_chain.chain_ik`` reads of one leg, looked up once."""

    xmat: np.ndarray  #: view of the foot's row of the leg-chain MjData's xmat (MjData's arrays stay where they are)
    xpos: np.ndarray  #: ... and of its xpos
    dofs: slice | np.ndarray  #: hip, knee, ankle dofs (a slice where consecutive: indexing gives a view)
    root: int  #: the root body, whose subtree COM mj_jac measures from
    angles: slice | np.ndarray  #: hip, knee, ankle qpos addresses
    qpos_adr: list[int]  #: their addresses in the leg chain's qpos, as Python ints
    lower: list[float]  #: joint ranges
    upper: list[float]
    start: tuple  #: views of the foot's xmat and xpos rows in the own MjData and in the scratch one


class ObservationReader:
    """Parts of a kangaroo observation by name (``env.unwrapped.observation_layout``)."""

    def __init__(self, layout: dict[str, slice]):
        self.layout = dict(layout)
        self.is_planar = "torso_orientation" not in self.layout
        self.size = max(s.stop for s in self.layout.values())

    def __call__(self, obs: np.ndarray, name: str) -> np.ndarray:
        return obs[self.layout[name]]

    def scalar(self, obs: np.ndarray, name: str) -> float:
        return float(obs[self.layout[name]][0])


class Kinematics:
    """Own model copy, posed from observations.

    Args:
        variant: ``"planar"`` or ``"3d"``, the env's model variant.
        reader: the observation reader of that env.
        version: the env's model version (``"v1"`` or ``"v0"``).
    """

    def __init__(self, variant: str, reader: ObservationReader, version: str = "v1"):
        self.model = build_model(variant, version=version)
        self.data = mujoco.MjData(self.model)
        self.reader = reader
        self.is_planar = variant == "planar"
        m = self.model
        #: Every index of the robot's parts, looked up once by name (``robot.RobotIndex``).
        self.index = idx = robot.RobotIndex(m)
        self._leg_qpos, self._leg_dof = idx.leg_qpos, idx.leg_dof
        self._tail_qpos, self._tail_dof = idx.tail_qpos, idx.tail_dof
        self._tendon = idx.tendon
        self._torso = idx.torso
        self._foot = idx.foot_body
        self._toe_site = idx.toe_site
        self._sole = idx.sole_geom
        leg_joints = m.dof_jntid[self._leg_dof]
        self._leg_range = (m.jnt_range[leg_joints, 0].copy(), m.jnt_range[leg_joints, 1].copy())  # foot_ik's clip
        self.mass = float(m.body_subtreemass[self._torso])
        self.gravity = float(np.linalg.norm(m.opt.gravity))
        self._G = np.zeros((m.ntendon, m.nv))
        self._jacp = np.zeros((3, m.nv))
        self._M = None
        self._jacr = np.zeros((3, m.nv))
        self.qvel = np.zeros(m.nv)
        self._home = mujoco.MjData(m)
        mujoco.mj_resetDataKeyframe(m, self._home, idx.home_key)
        self.data.qpos[:] = self._home.qpos
        # pose: the observation's entries that are copied as they are, and where to (qpos, qvel), in one indexing
        # each (a dozen slice assignments cost ~10 us a step)
        part = lambda name: np.arange(reader.layout[name].start, reader.layout[name].stop)  # noqa: E731
        if self.is_planar:  # root: x (unobserved, 0), z, pitch; velocities x, z, pitch rate
            root_q, root_q_obs = [1, 2], ["torso_height", "torso_pitch"]
            root_v, root_v_obs = [0, 1, 2], ["torso_velocity", "torso_pitch_rate"]
        else:  # free joint: position (0, 0, z), the quaternion from the orientation (pose); velocities 6
            root_q, root_q_obs = [2], ["torso_height"]
            root_v, root_v_obs = [0, 1, 2, 3, 4, 5], ["torso_velocity", "torso_angular_velocity"]
        self._qpos_to = np.concatenate([self._leg_qpos, self._tail_qpos, root_q])
        self._qpos_from = np.concatenate([part(n) for n in ["leg_joint_angle", "tail_joint_angle", *root_q_obs]])
        self._qvel_to = np.concatenate([self._leg_dof, self._tail_dof, root_v])
        self._qvel_from = np.concatenate([part(n) for n in ["leg_joint_velocity", "tail_joint_velocity", *root_v_obs]])
        # leg_moment_arm_matrix: where each leg's 4 x 3 block of G sits in the sparse d.ten_J (its layout is the
        # model's), so that the block is one indexing instead of a dense 10 x nv copy and np.ix_ (~15 us)
        self._leg_G_at, self._leg_G_from = [], []
        for side in range(2):
            at, src = [], []
            for i, tendon in enumerate(self._tendon[4 * side : 4 * side + 4]):
                adr, nnz = m.ten_J_rowadr[tendon], m.ten_J_rownnz[tendon]
                columns = list(m.ten_J_colind[adr : adr + nnz])
                for j, dof in enumerate(self._leg_dof[3 * side : 3 * side + 3]):
                    if dof in columns:
                        at.append(3 * i + j)
                        src.append(adr + columns.index(dof))
            self._leg_G_at.append(np.array(at, dtype=int))
            self._leg_G_from.append(np.array(src, dtype=int))
        # leg_moment_arm_rows: per entry of the block (row-major), its place among those values (-1: none, a 0)
        self._leg_G_gather = [
            [at.index(k) if k in at else -1 for k in range(12)] for at in (a.tolist() for a in self._leg_G_at)
        ]
        # pitch_scratch poses a scratch copy, so the posed state needs no restoring afterwards; foot_ik's Newton
        # steps run on the leg chains alone (leg_chain.leg_chain_model: the feet's frames bit for bit, ~4x cheaper)
        self._scratch = mujoco.MjData(m)
        self._chain_model, self._chain_qpos = leg_chain_model(variant, version, m)
        self._chain = mujoco.MjData(self._chain_model)
        self._bind_leg_views()

    def _bind_leg_views(self) -> None:
        """``_legs``: per leg, views into the chain's, the posed and the scratch MjData (the feet's frames), and its
        addresses. Views do not survive a pickle (they come back as copies), so ``__setstate__`` binds them again."""
        m, cm, c, s = self.model, self._chain_model, self._chain, self._scratch
        self._legs = []
        for side in range(2):
            foot, leg = self._foot[side], slice(3 * side, 3 * side + 3)
            chain_foot = cm.body(f"{robot.SIDES[side]}_foot").id
            chain_adr = [int(cm.jnt_qposadr[cm.joint(n).id]) for n in robot.LEG_JOINT_NAMES[leg]]
            self._legs.append(
                _Leg(
                    c.xmat[chain_foot],
                    c.xpos[chain_foot],
                    as_slice(self._leg_dof[leg]),
                    int(m.body_rootid[foot]),
                    as_slice(self._leg_qpos[leg]),
                    chain_adr,
                    self._leg_range[0][leg].tolist(),
                    self._leg_range[1][leg].tolist(),
                    ((self.data.xmat[foot], self.data.xpos[foot]), (s.xmat[foot], s.xpos[foot])),
                )
            )

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        del state["_legs"]
        return state

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._bind_leg_views()

    # -- posing ------------------------------------------------------------------------------------------------------

    def pose(self, obs: np.ndarray) -> None:
        """Set the own model's state from one observation and compute positions, COM and tendon Jacobians."""
        r, m, d = self.reader, self.model, self.data
        # joint angles, torso height (and planar pitch), and every velocity: copied (the 3D torso velocity is in the
        # heading frame = the un-yawed world frame, its angular velocity in the body frame, unchanged by the yaw)
        d.qpos[self._qpos_to] = obs[self._qpos_from]
        v = obs[self._qvel_from]
        self.qvel[self._qvel_to] = v  # the entries no observation sets (the spools') stay 0
        d.qvel[self._qvel_to] = v
        if self.is_planar:
            d.qpos[0] = 0.0
        else:
            quat = np.asarray(r(obs, "torso_orientation"), dtype=float)
            size = max(math.sqrt(quat @ quat), 1e-9)  # np.linalg.norm's answer
            w, x, y, z = [c / size for c in quat.tolist()]  # quat / size, on floats
            yaw = math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))
            unyaw = np.array([math.cos(-yaw / 2), 0.0, 0.0, math.sin(-yaw / 2)])
            q = np.zeros(4)
            mujoco.mju_mulQuat(q, unyaw, np.array([w, x, y, z]))
            d.qpos[0:2] = 0.0
            d.qpos[3:7] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_tendon(m, d)

    # -- quantities ------------------------------------------------------------------------------------------------

    def leg_moment_arm_matrix(self, side: int) -> np.ndarray:
        """G = dL/dq (4 x 3) of one leg's wires (``robot.LEG_WIRES``) on its hip, knee, ankle."""
        G = np.zeros((4, 3))
        G.flat[self._leg_G_at[side]] = self.data.ten_J[self._leg_G_from[side]]
        return G

    def leg_moment_arm_rows(self, side: int) -> list[list[float]]:
        """``leg_moment_arm_matrix(side)`` as 4 lists of 3 floats (the same values, without building the array)."""
        v = self.data.ten_J[self._leg_G_from[side]].tolist()
        v.append(0.0)  # what the block's structural zeros (gather index -1) read
        g0, g1, g2, g3, g4, g5, g6, g7, g8, g9, g10, g11 = self._leg_G_gather[side]
        return [[v[g0], v[g1], v[g2]], [v[g3], v[g4], v[g5]], [v[g6], v[g7], v[g8]], [v[g9], v[g10], v[g11]]]

    def tail_moment_arm_matrix(self) -> np.ndarray:
        """G (2 x 8) of the tail wires on the tail joints."""
        m, d = self.model, self.data
        mujoco.mju_sparse2dense(self._G, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
        return self._G[np.ix_(self._tendon[8:], self._tail_dof)].copy()

    def com(self) -> np.ndarray:
        """(3,) m, whole-body centre of mass (x relative to the torso root at x = 0)."""
        return self.data.subtree_com[self._torso].copy()

    def com_list(self) -> list[float]:
        """``com()`` as 3 floats."""
        return self.data.subtree_com[self._torso].tolist()

    def com_velocity(self) -> np.ndarray:
        """(3,) m/s, centre-of-mass velocity from the COM Jacobian and the observed velocities."""
        mujoco.mj_jacSubtreeCom(self.model, self.data, self._jacp, self._torso)
        return self._jacp @ self.qvel

    def foot_point(self, side: int, along: float) -> np.ndarray:
        """(3,) m, world point on the sole line of a foot, ``along`` m from the ankle towards the toe."""
        # xpos + xmat @ (along, 0, -SOLE_DEPTH), in floats (4 numpy calls otherwise)
        return np.array(self.foot_point_list(side, along))

    def foot_point_list(self, side: int, along: float) -> list[float]:
        """``foot_point`` as 3 floats."""
        d, h = self.data, SOLE_DEPTH
        body = self._foot[side]
        x, y, z = d.xpos[body].tolist()
        r00, _, r02, r10, _, r12, r20, _, r22 = d.xmat[body].tolist()
        return [x + r00 * along - h * r02, y + r10 * along - h * r12, z + r20 * along - h * r22]

    def foot_point_x(self, side: int, along: float) -> float:
        """``foot_point(side, along)[0]`` (the same float), without building the point."""
        body = self._foot[side]
        x, r00, r02 = float(self.data.xpos[body, 0]), float(self.data.xmat[body, 0]), float(self.data.xmat[body, 2])
        return x + r00 * along - SOLE_DEPTH * r02

    def point_jacobian(self, side: int, point: np.ndarray) -> np.ndarray:
        """(3 x 3) d(point)/d(hip, knee, ankle) of a point fixed in a foot (world frame)."""
        mujoco.mj_jac(self.model, self.data, self._jacp, self._jacr, point, self._foot[side])
        return self._jacp[:, self._legs[side].dofs].copy()

    def point_velocity(self, side: int, point: np.ndarray) -> np.ndarray:
        mujoco.mj_jac(self.model, self.data, self._jacp, self._jacr, point, self._foot[side])
        return self._jacp @ self.qvel

    def point_motion(self, side: int, point: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(``point_velocity``, ``point_jacobian``) of a point fixed in a foot, from one mj_jac."""
        mujoco.mj_jac(self.model, self.data, self._jacp, self._jacr, point, self._foot[side])
        return self._jacp @ self.qvel, self._jacp[:, self._legs[side].dofs].copy()

    def foot_pitch(self, side: int) -> float:
        """Angle (rad) of the foot's x axis (ankle to toe) above the horizontal; 0 = flat."""
        xm = self.data.xmat[self._foot[side]].reshape(3, 3)
        return float(math.atan2(xm[2, 0], math.hypot(xm[0, 0], xm[1, 0])))

    def hip_position(self, side: int) -> np.ndarray:
        return self.data.xpos[self.index.thigh_body[side]].copy()

    def leg_angles(self) -> np.ndarray:
        return self.data.qpos[self._leg_qpos].copy()

    def leg_velocities(self) -> np.ndarray:
        return self.qvel[self._leg_dof].copy()

    def leg_angle_list(self) -> list[float]:
        """``leg_angles()`` as 6 floats."""
        return self.data.qpos[self._leg_qpos].tolist()

    def leg_velocity_list(self) -> list[float]:
        """``leg_velocities()`` as 6 floats."""
        return self.qvel[self._leg_dof].tolist()

    def foot_ik(
        self,
        side: int,
        target: np.ndarray,
        along: float,
        foot_pitch: float = 0.0,
        iterations: int = 6,
        damping: float = 1e-3,
    ) -> np.ndarray:
        """Leg angles (hip, knee, ankle) that put the sole point ``along`` m ahead of the ankle at ``target``
        (world x, z) with the foot at ``foot_pitch`` (rad), torso as posed; damped Newton steps, clipped to the
        joint ranges. The posed state is left as it is (``legs_ik``, which this is for one leg)."""
        return np.array(chain_ik(self, (side,), target, along, foot_pitch, iterations, damping))

    def legs_ik(
        self,
        target: np.ndarray,
        along: float,
        foot_pitch: float = 0.0,
        iterations: int = 6,
        damping: float = 1e-3,
        pitched: bool = False,
    ) -> np.ndarray:
        """(6,) ``foot_ik`` of both legs for the same target (world x, z), in one pass: the legs are independent
        chains from the torso, so each leg's answer is the one ``foot_ik`` gives it, with one forward kinematics
        per Newton step for both. ``pitched``: from the torso pitch of the last ``pitch_scratch`` instead of the
        posed state's."""
        return np.array(chain_ik(self, (0, 1), target, along, foot_pitch, iterations, damping, pitched))

    def legs_ik_list(
        self,
        target,
        along: float,
        foot_pitch: float = 0.0,
        iterations: int = 6,
        damping: float = 1e-3,
        pitched: bool = False,
    ) -> list[float]:
        """``legs_ik`` as 6 floats."""
        return chain_ik(self, (0, 1), target, along, foot_pitch, iterations, damping, pitched)

    def pitch_scratch(self, delta: float) -> list[float]:
        """Pose the scratch MjData as the posed state with the torso pitched ``delta`` rad further nose-up
        (positions, cdof and COM: mj_kinematics, mj_comPos) and return its whole-body COM (3 floats); ``legs_ik(...,
        pitched=True)`` then starts from it. The posed state is left as it is (posing it pitched and back cost two
        more kinematics)."""
        m, s = self.model, self._scratch
        s.qpos[:] = self.data.qpos
        if self.is_planar:
            s.qpos[2] += delta
        else:  # a rotation about the heading frame's y axis (about +y by -delta: nose-up), applied in the world frame
            q = np.zeros(4)
            mujoco.mju_mulQuat(q, np.array([math.cos(delta / 2), 0.0, -math.sin(delta / 2), 0.0]), s.qpos[3:7])
            s.qpos[3:7] = q
        mujoco.mj_kinematics(m, s)
        mujoco.mj_comPos(m, s)
        return s.subtree_com[self._torso].tolist()

    def leg_rates(self, side: int, along: float, foot_rate, damping: float = 1e-3) -> np.ndarray:
        """(3,) rad/s, hip, knee, ankle rates that move the sole point ``along`` m ahead of the ankle at
        ``foot_rate[:2]`` (world x, z; m/s) and turn the foot at ``foot_rate[2]`` (rad/s), at the posed state: the
        damped least-squares step of ``foot_ik`` (the same Jacobian rows and damping)."""
        return np.array(self.leg_rate_list(side, along, foot_rate, damping))

    def leg_rate_list(self, side: int, along: float, foot_rate, damping: float = 1e-3) -> list[float]:
        """``leg_rates`` as 3 floats."""
        (a0, a1, a2), _, (b0, b1, b2) = self.point_jacobian(side, self.foot_point(side, along)).tolist()
        return list(damped_step((a0, a1, a2), (b0, b1, b2), *map(float, foot_rate), damping))

    def leg_mass_matrix(self, side: int) -> np.ndarray:
        """(3 x 3) joint-space inertia of one leg's hip, knee, ankle (kg m^2), including the wire modules' rotor
        inertia reflected through the wires (the actuator armature, ``m_r G^T G``): it couples the joints
        strongly (the hip-ankle term is larger than the ankle's own), so a joint PD without it cannot hold the
        ankle while the hip swings."""
        m, d = self.model, self.data
        mujoco.mj_makeM(m, d)
        if self._M is None:
            self._M = np.zeros((m.nv, m.nv))
        mujoco.mj_fullM(m, d, self._M)
        cols = self._leg_dof[3 * side : 3 * side + 3]
        return self._M[np.ix_(cols, cols)].copy()
