"""Named access to the compiled kangaroo model, in the spirit of dm_control's ``Physics``.

Every quantity is read by name, never by a magic index: the indices are resolved once, at construction.
Frames: world x forward, z up, y to the robot's left. Signs: joint angles + = extension (legs) / up (tail);
torso pitch + = nose up; wire length velocity + = the wire lengthens; tension + = the wire pulls.

The wire modules (``dcmotor`` actuators, see ``wire_module.py``) give, per wire:
  commanded tension   what the controller asked for (N)
  motor current       after the 40 A and the 50 V back-EMF limits (A)
  measured tension    Kt I / r: what the robot "measures" from the current ([P] §V-A); it does not see the rotor
                      inertia nor the relay friction
  actual tension      the tension delivered to the leg or tail: on -v1 the wire's own (cable) tension, >= 0; on -v0
                      the measured tension minus the force spent accelerating the rotor (J / r^2 x wire
                      acceleration) minus the relay friction
  electrical power    I^2 R + Ke I w (W), w the motor speed
"""

from __future__ import annotations

import mujoco
import numpy as np

from . import robot, wire_module
from .model import SPOOL_STORE, build_model, cable_tension, rope_tension, tighten_wires


class KangarooPhysics:
    """A compiled kangaroo model and its data, with named accessors.

    Args:
        model: the compiled ``MjModel`` (from ``envs_assets/``), or None to load ``variant`` and ``version``.
        data: its ``MjData``; a new one when None.
        variant: ``"planar"`` or ``"3d"`` when ``model`` is None.
        version: ``"v1"`` or ``"v0"`` when ``model`` is None.
    """

    def __init__(
        self,
        model: mujoco.MjModel | None = None,
        data: mujoco.MjData | None = None,
        variant: str = "planar",
        version: str = "v1",
    ):
        self.model = model if model is not None else build_model(variant, version=version)
        self.data = data if data is not None else mujoco.MjData(self.model)
        m = self.model
        #: Every index of the robot's parts, looked up once by name (``robot.RobotIndex``).
        self.index = idx = robot.RobotIndex(m)
        self.is_planar = idx.is_planar
        self.wire_names = robot.WIRE_NAMES
        self._tendon = idx.tendon
        self._actuator = idx.actuator
        self._torso = idx.torso
        self._joint_names = tuple(m.joint(i).name for i in range(m.njnt))
        self._leg_qpos, self._leg_dof = idx.leg_qpos, idx.leg_dof
        self._tail_qpos, self._tail_dof = idx.tail_qpos, idx.tail_dof
        self._foot_touch = idx.foot_touch
        self._tail_touch = idx.tail_touch
        self._toe_sites = np.array(idx.toe_site)
        self._gear = idx.gear  # tension per motor torque (1/m)
        self._kt = m.actuator_gainprm[:, 1].copy()  # dcmotor gainprm = (R, K, ...)
        self._resistance = m.actuator_gainprm[:, 0].copy()
        self._reflected_mass = m.actuator_armature * self._gear**2
        self._G = np.zeros((m.ntendon, m.nv))
        self._friction_rows = int(mujoco.mjtConstraint.mjCNSTR_FRICTION_TENDON)
        self.spools = idx.spools  # -v1, or -v0 with slack wires: each rotor its own spool dof
        self.slack_wires = self.spools  # the -v0 name of the same
        self.cables = idx.cables  # -v1: pull-only elastic wires
        if self.spools:
            self._spool_qpos, self._spool_dof = idx.spool_qpos, idx.spool_dof
            self._spool_arm = idx.spool_arm
            if self.cables:  # what each encoder reads at drum angle 0: the free path at home
                self._paid_out_at_zero = idx.encoder_zero(m, SPOOL_STORE)

    # -- stepping ------------------------------------------------------------------------------------------------

    def step(self, nstep: int = 1) -> None:
        """Advance ``nstep`` physics steps."""
        mujoco.mj_step(self.model, self.data, nstep)

    def forward(self) -> None:
        mujoco.mj_forward(self.model, self.data)

    def reset(self, keyframe: str | None = "home") -> None:
        """Reset to a keyframe (``None``: the model's reference configuration) and recompute derived quantities."""
        if keyframe is None:
            mujoco.mj_resetData(self.model, self.data)
        else:
            mujoco.mj_resetDataKeyframe(self.model, self.data, self.model.key(keyframe).id)
        tighten_wires(self.model, self.data, index=self.index)  # spools: every wire just taut at 0 N (no-op otherwise)
        self.forward()

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    # -- joints --------------------------------------------------------------------------------------------------

    def joint_angle(self, name: str) -> float:
        """Angle (rad) or position (m) of a 1-dof joint by name."""
        return float(self.data.joint(name).qpos[0])

    def joint_velocity(self, name: str) -> float:
        """Velocity (rad/s or m/s) of a 1-dof joint by name."""
        return float(self.data.joint(name).qvel[0])

    def leg_joint_angles(self) -> np.ndarray:
        """(6,) rad: left hip, knee, ankle, right hip, knee, ankle (+ = extension)."""
        return self.data.qpos[self._leg_qpos].copy()

    def leg_joint_velocities(self) -> np.ndarray:
        return self.data.qvel[self._leg_dof].copy()

    def tail_joint_angles(self) -> np.ndarray:
        """(8,) rad, base to tip, + = up."""
        return self.data.qpos[self._tail_qpos].copy()

    def tail_joint_velocities(self) -> np.ndarray:
        return self.data.qvel[self._tail_dof].copy()

    # -- torso and whole body ------------------------------------------------------------------------------------

    def torso_position(self) -> np.ndarray:
        """(3,) m, torso centre in the world frame."""
        return self.data.xpos[self._torso].copy()

    def torso_height(self) -> float:
        """Height of the torso centre above the floor (m)."""
        return float(self.data.xpos[self._torso, 2])

    def torso_orientation(self) -> np.ndarray:
        """(4,) unit quaternion (w, x, y, z) of the torso in the world frame."""
        return self.data.xquat[self._torso].copy()

    def torso_pitch(self) -> float:
        """Pitch of the torso's long axis above the horizontal (rad, + = nose up)."""
        x_axis = self.data.xmat[self._torso].reshape(3, 3)[:, 0]
        return float(np.arctan2(x_axis[2], np.hypot(x_axis[0], x_axis[1])))

    def torso_velocity(self) -> np.ndarray:
        """(6,) torso velocity in the world frame: linear (m/s) then angular (rad/s), at the torso centre."""
        vel = np.zeros(6)
        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self._torso, vel, 0)
        return np.concatenate([vel[3:], vel[:3]])

    def torso_pitch_rate(self) -> float:
        """Nose-up pitch rate (rad/s): minus the world-y angular velocity."""
        return float(-self.torso_velocity()[4])

    def mass(self) -> float:
        """Total mass of the robot (kg)."""
        return float(self.model.body_subtreemass[self._torso])

    def com(self) -> np.ndarray:
        """(3,) m, centre of mass of the whole robot."""
        return self.data.subtree_com[self._torso].copy()

    def com_velocity(self) -> np.ndarray:
        """(3,) m/s, velocity of the whole robot's centre of mass."""
        mujoco.mj_subtreeVel(self.model, self.data)
        return self.data.subtree_linvel[self._torso].copy()

    # -- contacts ------------------------------------------------------------------------------------------------

    def foot_contact_force(self) -> np.ndarray:
        """(2,) N, normal contact force on the left and right foot (touch sensors on the soles)."""
        return self.data.sensordata[self._foot_touch].copy()

    def tail_contact_force(self) -> np.ndarray:
        """(8,) N, normal contact force on every tail link, base to tip."""
        return self.data.sensordata[self._tail_touch].copy()

    def toe_positions(self) -> np.ndarray:
        """(2, 3) m, left and right toe in the world frame."""
        return self.data.site_xpos[self._toe_sites].copy()

    # -- wires and modules ---------------------------------------------------------------------------------------

    def wire_lengths(self) -> np.ndarray:
        """(10,) m, wire lengths in ``wire_names`` order: from the module's exit pulley to the insertion (-v1), or
        the whole tendon (-v0)."""
        if self.cables:
            return self.index.wire_free_length(self.model, self.data)
        return self.data.ten_length[self._tendon].copy()

    def wire_paid_out(self) -> np.ndarray:
        """(10,) m, what each module's encoder reads: the wire paid out from its drum (free length at home less
        radius x drum angle), equal to ``wire_lengths()`` while the wire is taut and unstretched (-v1); the
        observation's ``wire_length``. Without drums (-v0): ``wire_lengths()``."""
        if self.cables:
            return self._paid_out_at_zero - self._spool_arm * self.data.qpos[self._spool_qpos]
        return self.wire_lengths()

    def wire_velocities(self) -> np.ndarray:
        """(10,) m/s, + = the wire lengthens (is pulled out): the tendon's rate less what its spool winds in."""
        velocity = self.data.ten_velocity[self._tendon].copy()
        if self.spools:
            velocity -= self._spool_arm * self.data.qvel[self._spool_dof]
        return velocity

    def moment_arm_matrix(self) -> np.ndarray:
        """``G = dL/dq`` (10 x nv): rows wires in ``wire_names`` order, columns the model's dofs.

        Dense copy of MuJoCo's sparse tendon Jacobian. A tension vector f >= 0 produces the generalized force
        ``-G.T @ f``; the moment arm of wire i about joint j (+ = extension) is ``-G[i, j]``.
        """
        mujoco.mju_sparse2dense(
            self._G, self.data.ten_J, self.model.ten_J_rownnz, self.model.ten_J_rowadr, self.model.ten_J_colind
        )
        return self._G[self._tendon].copy()

    def leg_moment_arm_matrix(self) -> np.ndarray:
        """G restricted to the six leg joints (10 x 6), columns ``robot.LEG_JOINT_NAMES``."""
        return self.moment_arm_matrix()[:, self._leg_dof]

    def set_tension_command(self, tension: np.ndarray) -> None:
        """Command wire tensions (10,) N; the module delivers what its limits allow (commanded >= 0)."""
        self.data.ctrl[:] = np.asarray(tension, float) / self._gear

    def commanded_tension(self) -> np.ndarray:
        """(10,) N, the tension the modules are asked for."""
        return self.data.ctrl * self._gear

    def motor_current(self) -> np.ndarray:
        """(10,) A, winding current after the driver's 40 A and 50 V limits."""
        return self.data.actuator_force / self._kt

    def measured_tension(self) -> np.ndarray:
        """(10,) N, tension computed from the motor current, Kt I / r, as the robot measures it."""
        return self.data.actuator_force * self._gear

    def relay_friction(self) -> np.ndarray:
        """(10,) N, friction force of the relay pulleys along each wire (+ = resists lengthening). On a spool model
        it acts on the spool (the wire's travel through the relays while taut): its dof friction over the arm."""
        d = self.data
        if self.spools:
            out = np.zeros(self.model.nv)
            rows = np.flatnonzero(d.efc_type[: d.nefc] == mujoco.mjtConstraint.mjCNSTR_FRICTION_DOF)
            if rows.size:
                out[d.efc_id[rows]] = d.efc_force[rows]
            return -out[self._spool_dof] / self._spool_arm
        out = np.zeros(self.model.ntendon)
        rows = np.flatnonzero(d.efc_type[: d.nefc] == self._friction_rows)
        if rows.size:
            out[d.efc_id[rows]] = d.efc_force[rows]
        return out[self._tendon]

    def actual_tension(self) -> np.ndarray:
        """(10,) N, tension the wire delivers to the leg or tail.

        Measured (motor) tension, less the force spent accelerating the rotor, less the relay friction. The rotor
        term is exactly the one in MuJoCo's dynamics: the actuator armature adds ``m_r G^T G`` to the mass matrix,
        so the rotor takes ``m_r * (G @ qacc)`` along the wire, with ``qacc`` and ``G`` of the last step. Because
        that armature couples the rotor rigidly to the wire, a wire whose spool overruns can show a small negative
        value here: the real wire would go slack for that instant. With slack wires (``build_model(...,
        slack_wires=True)``) it is the rope's constraint force instead: >= 0, and 0 while the wire is slack.
        """
        if self.cables:
            return cable_tension(self.model, self.data)
        if self.slack_wires:
            return rope_tension(self.model, self.data)[self._tendon]
        wire_acceleration = self.moment_arm_matrix() @ self.data.qacc
        return self.measured_tension() + self._reflected_mass * wire_acceleration - self.relay_friction()

    def standing_tensions(
        self, min_tension: float = wire_module.PRETENSION, max_tension: float = wire_module.PAPER_MAX_TENSION
    ) -> np.ndarray:
        """(10,) N that hold the current (standing) posture at rest: each foot carries half the weight under the
        centre of mass, and each leg's joint torques against gravity and that support come from the paper's QP
        (min ||f||^2, ``min_tension`` <= f <= ``max_tension``; the least-squares answer where out of reach); the tail
        wires at ``min_tension``. Positions and COM must be computed (``forward``)."""
        from .allocation import TensionAllocator

        m, d = self.model, self.data
        saved = d.qvel.copy()
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)  # qfrc_bias at rest: gravity only
        com, weight = self.com(), self.mass() * float(np.linalg.norm(m.opt.gravity))
        support = np.zeros(m.nv)
        jac = np.zeros((3, m.nv))
        for foot in self.index.foot_body:
            mujoco.mj_jac(m, d, jac, None, np.array([com[0], d.xpos[foot][1], 0.0]), foot)
            support += jac.T @ np.array([0.0, 0.0, weight / 2.0])
        needed = (d.qfrc_bias - support)[self._leg_dof]
        G = self.leg_moment_arm_matrix()
        allocator = TensionAllocator(len(robot.LEG_WIRES), min_tension, max_tension)
        tension = np.full(len(self.wire_names), float(min_tension))
        n = len(robot.LEG_WIRES)
        for k in range(len(robot.SIDES)):
            rows = slice(n * k, n * (k + 1))
            tension[rows] = allocator.solve(G[rows, 3 * k : 3 * k + 3], needed[3 * k : 3 * k + 3]).tensions
        d.qvel[:] = saved
        mujoco.mj_forward(m, d)
        return tension

    def motor_speed(self) -> np.ndarray:
        """(10,) rad/s, + = winding in (the wire shortens)."""
        return self.data.actuator_velocity.copy()

    def electrical_power(self) -> np.ndarray:
        """(10,) W, electrical power drawn by each module: I^2 R + Ke I w (negative when regenerating)."""
        current = self.motor_current()
        return current**2 * self._resistance + self._kt * current * self.data.actuator_velocity
