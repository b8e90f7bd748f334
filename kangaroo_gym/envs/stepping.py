"""The hot path of ``KangarooEnv.step``: an action to the wire modules' control, ``frame_skip`` physics steps, the
sensors read back (the observation is written by ``observation.py``, the delivered tension by ``tension.py``).

    action (10,) in [-1, 1] -> commanded tension (N) -> dcmotor control (N m) -> ``mj_step`` x frame_skip
    -> sensor buffers (``_read_sensors``)

Everything here runs once per control step, so it works on views into MjData bound once (``_bind_data_views``)
and on constants cached at construction; nothing looks anything up by name.

Timing: quantities MuJoCo computes inside ``mj_step`` (touch sensors, wire lengths and velocities, motor current,
contacts, centre of mass) are those of the start of the last physics step (-v1: 0.5 ms, -v0: 1 ms) before the joint angles and
velocities, which are the integrated state. That is what a sensor sampled at the last physics tick reads, and it
avoids an extra ``mj_forward`` per control step (which would cost about a tenth of the physics time).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from .. import wire_module

#: Sensors (the torso IMU, the touch sensors) are read once per control step, after its last physics step; the
#: others run with them off (bit-identical physics: sensors only read the state). The accelerometer needs a second
#: RNE pass (mj_rnePostConstraint) on every step it is computed: 7 % of a -v1 mj_step (envs_assets/README.md, step 9).
_SENSORS_OFF = int(mujoco.mjtDisableBit.mjDSBL_SENSOR)
STANDING_PRETENSION = wire_module.STANDING_PRETENSION  # N, the least tension of any wire at action 0 (-v1)


class SteppingMixin:
    """Actions, physics steps and sensor readings of ``KangarooEnv``."""

    #: Track the largest ground contact force of every physics step (costs a Python loop over the substeps).
    _track_substep_contact_peak = False

    def _bind_data_views(self) -> None:
        """Views into MjData's fixed-size arrays (they never move for the life of self.data) and the constants the
        hot path multiplies by."""
        m, d = self.model, self.data
        self._qpos, self._qvel, self._ctrl = d.qpos, d.qvel, d.ctrl
        self._sensordata = d.sensordata
        self._act_force, self._act_velocity = d.actuator_force, d.actuator_velocity
        self._com_view = d.subtree_com[self._torso]
        self._linvel_view = d.subtree_linvel[self._torso]
        self._warning_count = d.warning.number  # live view: MuJoCo counts a warning here when it resets bad state
        if self._cable:  # -v1: each cable's tension is -(its drum dof's spring + damper force) / radius (model.py)
            self._spool_spring = d.qfrc_spring[self._spool[1]]
            self._spool_damper = d.qfrc_damper[self._spool[1]]
            # The drum dofs have no joint spring, damping, gravity compensation or fluid force: their passive force
            # is the cable's spring + damper alone (checked here), one view for the per-physics-step peak.
            self._spool_passive = d.qfrc_passive[self._spool[1]]
            if (
                m.dof_damping[self._spool[1]].any()
                or m.jnt_stiffness[m.dof_jntid[self._spool[1]]].any()
                or m.body_gravcomp[m.dof_bodyid[self._spool[1]]].any()
            ):
                raise ValueError("the spool drums must carry no joint spring, damping or gravity compensation")
            self._spool_force_low = np.zeros(m.nu)  # its minimum over the physics steps of a control step
            self._neg_spool_arm = -self._spool_arm
            self._neg_inv_spool_arm = -1.0 / self._spool_arm  # spring + damper force -> tension
        # Wires in tendon order 0..9 (true for the shipped models) read tendon arrays without fancy indexing.
        identity = np.array_equal(self._tendon, np.arange(m.ntendon))
        self._ten_length = d.ten_length if identity else None
        self._ten_velocity = d.ten_velocity
        self._wire_tendon = None if identity else self._tendon
        self._inv_kt = 1.0 / self._kt
        self._r_over_kt2 = self._resistance / self._kt**2
        self._ctrl_cost_scale = float((self._gear[0] / wire_module.MAX_TENSION) ** 2)
        self._tail_weight = np.zeros(m.nsensordata)
        self._tail_weight[self._tail_touch] = 1.0

    def _init_step_state(self) -> None:
        """The per-step state, written by ``_read_sensors`` and read by the observation, the task and info."""
        m = self.model
        # The arrays are new every step (they go into info as they are; allocation costs what an in-place copy
        # would).
        # The clipped action of the last step lives in the observation's previous_action slot (a view): clipping
        # into it is the copy.
        self._action = self._obs[self._s_prev]
        self._measured = np.zeros(m.nu)  # N
        self._current = np.zeros(m.nu)  # A
        self._com_velocity = np.zeros(3)  # m/s
        self._foot_force = np.zeros(2)  # N
        self.com_x = 0.0  # m, forward position of the centre of mass
        self.torso_height = 0.0
        self.torso_pitch = 0.0  # rad, + = nose up
        self.torso_roll = 0.0  # rad, 3D only (z-y-x Euler angles of the torso)
        self.torso_yaw = 0.0  # rad, 3D only
        self._sin_roll = 0.0
        self.tail_force = 0.0
        self.electrical_power = 0.0
        self.fallen = False
        self.fallen_contact = False
        self.ncon = 0
        self.step_contact_peak = 0.0  # N, total ground force of the last control step (-v1 mean, -v0 largest)

    # -- actions ---------------------------------------------------------------------------------------------------

    def _neutral_tensions(self, choice: str) -> np.ndarray:
        """(10,) N commanded at action 0: on -v0 the midpoint of [min_tension, max_tension]; on -v1 ``"standing"``
        (the default) the tensions that hold the home posture, each foot carrying half the weight under the
        centre of mass (the paper's QP, min ||f||^2, every wire at least ``STANDING_PRETENSION`` so that action 0
        lies inside each wire's range; the tail wires at that pretension), or ``"midpoint"``."""
        if choice not in ("standing", "midpoint"):
            raise ValueError(f"neutral_tension must be 'standing' or 'midpoint', got {choice!r}")
        midpoint = np.full(self.model.nu, 0.5 * (self.min_tension + self.max_tension))
        if self.version == "v0" or choice == "midpoint":
            return midpoint
        from ..physics import KangarooPhysics  # the robot layer's named readings and its QP

        phys = KangarooPhysics(self.model)
        phys.reset("home")
        floor = min(max(self.min_tension, STANDING_PRETENSION), self.max_tension)
        return phys.standing_tensions(floor, self.max_tension)

    def _set_ctrl(self, action: np.ndarray) -> None:
        """ctrl (motor torque, N m) of a clipped action (the env's mapping, see ``action_to_tension``)."""
        ctrl = self._ctrl
        if self._piecewise:
            up, down = self._action_up, self._action_down
            np.maximum(action, 0.0, out=up)
            np.minimum(action, 0.0, out=down)
            np.multiply(up, self._ctrl_up, out=ctrl)
            ctrl += self._ctrl_mid
            np.multiply(down, self._ctrl_down, out=up)
            ctrl += up
        else:
            np.multiply(action, self._ctrl_scale, out=ctrl)
            ctrl += self._ctrl_offset

    def action_to_tension(self, action) -> np.ndarray:
        """(10,) commanded tensions (N) of an action: -1 -> min_tension, 0 -> ``neutral_tension``, +1 ->
        max_tension, linear in between (values outside [-1, 1] clipped)."""
        a = np.clip(np.asarray(action, float), -1.0, 1.0)
        f0 = self.neutral_tension
        return f0 + np.maximum(a, 0.0) * (self.max_tension - f0) + np.minimum(a, 0.0) * (f0 - self.min_tension)

    def tension_to_action(self, tension) -> np.ndarray:
        """The action (in [-1, 1]) that commands ``tension`` (N, clipped to [min_tension, max_tension]): the inverse
        of ``action_to_tension``."""
        f = np.clip(np.asarray(tension, float), self.min_tension, self.max_tension)
        f0 = self.neutral_tension
        up = np.where(self.max_tension > f0, (f - f0) / np.maximum(self.max_tension - f0, 1e-12), 0.0)
        down = np.where(f0 > self.min_tension, (f - f0) / np.maximum(f0 - self.min_tension, 1e-12), 0.0)
        return np.clip(np.where(f >= f0, up, down), -1.0, 1.0)

    # -- the hot path ---------------------------------------------------------------------------------------------

    def _check_action(self, action) -> np.ndarray:
        if self._last_info is None:  # a fresh env (or one unpickled before its first reset)
            raise RuntimeError(f"{type(self).__name__}: call reset() before step()")
        try:
            a = np.asarray(action, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise TypeError(
                f"action must be {self._action.size} numbers (one per wire, env.unwrapped.wire_names), got {action!r}"
            ) from exc
        if a.shape != self._action.shape:
            raise ValueError(
                f"action must have shape {self._action.shape} (one entry per wire, "
                f"env.unwrapped.wire_names), got " + ("None" if action is None else f"shape {a.shape}")
            )
        if not math.isfinite(a.sum()):  # cheap test first; the sum of huge finite values may overflow too
            bad = np.flatnonzero(~np.isfinite(a))
            if bad.size:
                names = ", ".join(f"{self.wire_names[i]}={a[i]}" for i in bad)
                raise ValueError(f"action contains NaN or inf: {names}")
        return a

    def _simulate(self) -> None:
        """frame_skip physics steps; on -v1 with each wire's largest delivered tension over them."""
        m, d, n = self.model, self.data, self.frame_skip
        cable = self._cable
        if cable:
            # A snap-taut wire's tension peaks within a few physics steps: the overload check needs every one.
            passive, low = self._spool_passive, self._spool_force_low
            low.fill(0.0)
        if self._track_substep_contact_peak:  # TailSit: every physics step's contact force, sensors on throughout
            sensordata, weight = self._sensordata, self._touch_weight
            total = peak = 0.0
            for _ in range(n):
                mujoco.mj_step(m, d)
                force = sensordata @ weight
                total += force
                if force > peak:
                    peak = force
                if cable:
                    np.minimum(low, passive, out=low)
            # -v1: the control step's contact force is the mean over its physics steps, what a force sensor read at
            # the control rate (with its anti-alias filter) reports. On the hard -v1 floor a light link that taps it
            # peaks for one 0.5 ms step at several hundred N with 0.1-0.3 N s: that peak measures the contact's time
            # constant, not how hard the robot sat (-v0: the per-step maximum).
            self.step_contact_peak = float(total) / n if cable else float(peak)
            return
        # Sensors off on every physics step but the last, whose readings are the ones observed (_SENSORS_OFF).
        opt = m.opt
        flags = opt.disableflags
        opt.disableflags = flags | _SENSORS_OFF
        try:
            if cable:
                step, minimum = mujoco.mj_step, np.minimum
                for _ in range(n - 1):
                    step(m, d)
                    minimum(low, passive, out=low)
            elif n > 1:
                mujoco.mj_step(m, d, n - 1)
        finally:
            opt.disableflags = flags
        mujoco.mj_step(m, d)
        if cable:
            np.minimum(low, passive, out=low)

    def _read_sensors(self) -> None:
        """Read the robot's sensors and the state the tasks need from MjData (see the module docstring: timing)."""
        m, d = self.model, self.data
        force = self._act_force  # dcmotor force = motor torque (N m)
        measured = force * self._gear  # Kt I / r: what the robot measures ([P] §V-A)
        if self._tension_noise_std > 0.0:
            measured += self.np_random.normal(0.0, self._tension_noise_std, m.nu)
        self._measured = measured
        self._current = force * self._inv_kt
        if self._cable:  # -v1: each wire's largest delivered tension over the physics steps just simulated
            peak = self._spool_force_low * self._neg_inv_spool_arm  # a new array, safe to hand to info
            self.wire_tension_peak = peak
            self._peak_over_rated = float(peak.max()) / self.wire_rated_load
            self.wire_overload = self._peak_over_rated > 1.0
            self.wire_overloaded |= self.wire_overload
        # Electrical power of all modules (W): sum of I^2 R + Ke I w = F (F R / Kt^2 + w), F the motor torque.
        self.electrical_power = float(force @ (force * self._r_over_kt2 + self._act_velocity))
        self.com_x = float(self._com_view[0])
        mujoco.mj_subtreeVel(m, d)
        self._com_velocity = self._linvel_view.copy()
        sensordata = self._sensordata
        self._foot_force = sensordata[self._foot_touch]  # fancy indexing: a new array, safe to hand to info
        self.tail_force = float(sensordata @ self._tail_weight)
        self.torso_height = float(self._qpos[self._z_qpos])
        # Fall: any robot geom other than feet and tail on the floor (the robot has no self-collision, so every
        # contact is robot-floor).
        ncon = d.ncon
        self.ncon = ncon
        self.fallen_contact = bool(ncon and self._forbidden_geom[d.contact.geom[:ncon]].any())
