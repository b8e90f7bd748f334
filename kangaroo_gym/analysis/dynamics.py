"""Step 3: inverse dynamics with a zero toe torque and the tail's moment on the body ([P] §III-B, eq. 1).

    M(θ) θ̈ + b(θ, θ̇) = [0; τ′] + J_tailᵀ f_tail

θ = (toe, ankle, knee, hip) is the analysis chain (``model.py``), rooted at the fixed toe. The left side comes from
MuJoCo: ``mj_inverse`` with the planned θ, θ̇, θ̈ gives ``qfrc_inverse`` = M θ̈ + b (the chain has no damping,
springs or contacts). The unknowns are the three joint torques τ′ and the tail's action on the body.

The paper's f_tail is "the torque and force received by the body from the tail". We take it as a pure pitch moment
(PROPOSED): then the system is square (4 equations: the toe row and three joints; 4 unknowns) and has exactly one
solution, which is the paper's "simultaneous linear equation ... and the torque can be calculated". A tail force
would add two unknowns the equations cannot fix (it only trades off against the ground force, which the pinned toe
already supplies), and the tail, a light appendage, mostly acts on the body through a moment. J_tail is then the
torso's angular-velocity Jacobian about y.

``forward_check`` applies the result in MuJoCo, the torques at the joints (``qfrc_applied``) and the tail moment as
a torque on the torso body (``xfrc_applied``, so MuJoCo maps it with its own Jacobian), nothing at the toe, and
integrates from the planned initial state: it must reproduce the planned stance.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from .kinematics import StanceKinematics
from .model import AnalysisModel


@dataclass(frozen=True)
class StanceDynamics:
    """Joint torques and tail moment over the stance samples.

    ``torque`` (N+1, 3) N m, hip, knee, ankle (+ = extension, the robot model's joint convention);
    ``tail_moment`` (N+1,) N m on the body about world +y (``tail_pitch_moment`` = its nose-up value, its
    negative); ``toe_residual`` (N+1,) N m, the toe row of the solved system (zero to rounding);
    ``ground_force`` (N+1, 2) N, the (x, z) force of the ground on the toe (``m (a_cog - g)`` when the IK and the
    differentiation are right);
    ``generalized_force`` (N+1, 4) the right-hand side applied in chain coordinates.
    """

    torque: np.ndarray
    tail_moment: np.ndarray
    toe_residual: np.ndarray
    ground_force: np.ndarray
    generalized_force: np.ndarray

    @property
    def tail_pitch_moment(self) -> np.ndarray:
        return -self.tail_moment


def inverse_dynamics(model: AnalysisModel, kin: StanceKinematics) -> StanceDynamics:
    """Solve eq. 1 at every sample of the stance phase."""
    m, d = model.model, model.data
    n = len(kin.time)
    torque = np.zeros((n, 3))
    tail = np.zeros(n)
    residual = np.zeros(n)
    applied = np.zeros((n, 4))
    ground = np.zeros((n, 2))
    selector = np.zeros((4, 3))  # [0; τ'] with τ' ordered (ankle, knee, hip) as the chain
    selector[1:, :] = np.eye(3)
    for i in range(n):
        d.qpos[:] = kin.chain[i]
        d.qvel[:] = kin.chain_vel[i]
        d.qacc[:] = kin.chain_acc[i]
        mujoco.mj_inverse(m, d)
        lhs = d.qfrc_inverse.copy()
        j_tail = model.tail_jacobian()
        system = np.column_stack([selector, j_tail])
        x = np.linalg.solve(system, lhs)
        torque[i] = x[[2, 1, 0]]  # (ankle, knee, hip) -> (hip, knee, ankle)
        tail[i] = x[3]
        applied[i] = system @ x
        residual[i] = lhs[0] - applied[i, 0]
        # Ground force on the toe = the chain's interaction force with the world (MuJoCo's RNE; gravity enters
        # as an upward acceleration of the world, so this is m (a_cog - g)).
        mujoco.mj_rnePostConstraint(m, d)
        ground[i] = d.cfrc_int[1][[3, 5]]
    return StanceDynamics(torque, tail, residual, ground, applied)


@dataclass(frozen=True)
class ForwardCheck:
    """Planned vs simulated stance when the computed torques and tail moment drive the model open loop."""

    max_joint_error: float  #: rad, largest |θ_sim - θ_plan| over the stance, any joint (toe included)
    max_cog_error: float  #: m, largest COG distance between simulation and plan
    max_pitch_error: float  #: rad, largest torso pitch error
    substeps: int  #: MuJoCo RK4 steps per division


def cubic_interpolation(t: np.ndarray, samples: np.ndarray, query: np.ndarray) -> np.ndarray:
    """Four-point Lagrange interpolation of (M, ...) ``samples`` on the uniform grid ``t`` at times ``query``.

    Fourth-order accurate like the differentiation, so that the forward check sees the inverse dynamics'
    own error, not the interpolation's.
    """
    h = t[1] - t[0]
    u = (np.asarray(query, dtype=float) - t[0]) / h
    i = np.clip(np.floor(u).astype(int) - 1, 0, len(t) - 4)
    s = u - i  # position within the 4 nodes i .. i+3, at 0, 1, 2, 3
    nodes = np.arange(4)
    w = np.ones((len(s), 4))
    for a in range(4):
        for b in range(4):
            if a != b:
                w[:, a] *= (s - nodes[b]) / (nodes[a] - nodes[b])
    picked = samples[i[:, None] + nodes[None, :]]  # (Q, 4, ...)
    return np.einsum("qa,qa...->q...", w, picked)


def forward_check(model: AnalysisModel, kin: StanceKinematics, dyn: StanceDynamics, substeps: int = 20) -> ForwardCheck:
    """Integrate the analysis model (RK4) over the stance from the planned initial state.

    The joint torques go in at the hip, knee and ankle (``qfrc_applied``), the tail moment as a world torque on the
    torso (``xfrc_applied``), the toe gets nothing; each is interpolated (``cubic_interpolation``) at the midpoint
    of every integration step. Open loop, so the internal (buckling) mode of the compressed leg amplifies any
    error: the joint error is the stringent measure, the COG and pitch errors the task-level one.
    """
    m, d = model.model, model.data
    h = kin.step / substeps
    saved_timestep = m.opt.timestep
    m.opt.timestep = h
    n_steps = kin.divisions * substeps
    mid = (np.arange(n_steps) + 0.5) * h
    torque = cubic_interpolation(kin.time, dyn.torque, mid)
    tail = cubic_interpolation(kin.time, dyn.tail_moment, mid)
    joint_dofs = [m.jnt_dofadr[m.joint(name).id] for name in ("hip", "knee", "ankle")]
    mujoco.mj_resetData(m, d)
    d.qpos[:] = kin.chain[0]
    d.qvel[:] = kin.chain_vel[0]
    max_joint = max_cog = max_pitch = 0.0
    try:
        for k in range(n_steps):
            d.qfrc_applied[:] = 0.0
            d.qfrc_applied[joint_dofs] = torque[k]
            d.xfrc_applied[:] = 0.0
            d.xfrc_applied[model.torso, 4] = tail[k]
            mujoco.mj_step(m, d)
            if (k + 1) % substeps == 0:
                i = (k + 1) // substeps
                max_joint = max(max_joint, float(np.abs(d.qpos - kin.chain[i]).max()))
                mujoco.mj_kinematics(m, d)
                mujoco.mj_comPos(m, d)
                max_cog = max(max_cog, float(np.linalg.norm(model.cog() - kin.cog_pos[i])))
                max_pitch = max(max_pitch, abs(model.torso_pitch() - kin.pitch))
    finally:
        m.opt.timestep = saved_timestep
    return ForwardCheck(max_joint, max_cog, max_pitch, substeps)
