"""The observation of every kangaroo task: its layout (parts by name, ``obs_index``) and how a step writes it.

The layout is built once (``_build_observation_layout``); each step fills the float64 work buffer ``_obs`` from
MjData and the sensor buffers of ``_read_sensors`` (``_write_observation``, on the hot path: every group of
entries is one copy, and the 3D torso angles are computed in Python floats). Units and the order of the parts
are in each task's docstring.
"""

from __future__ import annotations

import math

import numpy as np

from .. import robot


class ObservationMixin:
    """The observation of ``KangarooEnv`` (it reads ``wire_names``, ``is_planar``, ``_command_names``, the index
    arrays of ``_resolve_indices`` and the sensor buffers of ``SteppingMixin``)."""

    def _observation_parts(self) -> list[tuple[str, tuple[str, ...]]]:
        """(name, element labels) of every observation part, in order."""
        wires = self.wire_names
        # Angles, then velocities, each legs then tail, and torso height, pitch, velocity, pitch rate: the planar
        # root's qpos[1:3] and qvel[0:3] in that order, so that each group is one copy in the hot path.
        parts = [
            ("leg_joint_angle", robot.LEG_JOINT_NAMES),
            ("tail_joint_angle", robot.TAIL_JOINTS),
            ("leg_joint_velocity", robot.LEG_JOINT_NAMES),
            ("tail_joint_velocity", robot.TAIL_JOINTS),
            ("torso_height", ("z",)),
            ("torso_pitch", ("pitch",)),
            ("torso_velocity", ("forward", "up") if self.is_planar else ("forward", "left", "up")),
            ("torso_pitch_rate", ("pitch_rate",)),
        ]
        if not self.is_planar:
            parts += [("torso_orientation", ("w", "x", "y", "z")), ("torso_angular_velocity", ("x", "y", "z"))]
        parts += [
            ("wire_length", wires),
            ("wire_velocity", wires),
            ("wire_tension_measured", wires),
            ("foot_contact", robot.SIDES),
            ("tail_contact", ("total",)),
        ]
        parts += [(name, ("value",)) for name in self._command_names]
        parts.append(("previous_action", wires))
        return parts

    def _build_observation_layout(self) -> None:
        """The layout (name -> slice), its labels, the work buffers and the slices ``_write_observation`` fills."""
        layout, labels, start = {}, [], 0
        for name, elements in self._observation_parts():
            layout[name] = slice(start, start + len(elements))
            labels += [f"{name}[{e}]" for e in elements]
            start += len(elements)
        self._obs_layout = layout
        self.observation_labels = tuple(labels)
        self._obs_size = start
        self._obs = np.zeros(start)  # float64 work buffer; every call returns a float32 copy
        self._obs_prev = np.zeros(start)  # the last finite observation, returned if the physics diverges
        L = layout
        self._s_angles = slice(L["leg_joint_angle"].start, L["tail_joint_angle"].stop)
        self._s_rates = slice(L["leg_joint_velocity"].start, L["tail_joint_velocity"].stop)
        self._angle_qpos = np.concatenate([self._leg_qpos, self._tail_qpos])
        self._rate_dof = np.concatenate([self._leg_dof, self._tail_dof])
        self._i_height, self._i_pitch = L["torso_height"].start, L["torso_pitch"].start
        self._i_pitch_rate = L["torso_pitch_rate"].start
        self._s_vel = L["torso_velocity"]
        self._s_planar_q = slice(self._i_height, self._i_pitch + 1)  # <- qpos[1:3] (root_z, root_pitch)
        self._s_planar_v = slice(self._s_vel.start, self._i_pitch_rate + 1)  # <- qvel[0:3] (x, z, pitch rates)
        self._s_len, self._s_wvel = L["wire_length"], L["wire_velocity"]
        self._s_meas = L["wire_tension_measured"]
        self._s_foot, self._i_tail = L["foot_contact"], L["tail_contact"].start
        self._s_prev = L["previous_action"]
        self._s_command = [L[name] for name in self._command_names]
        if not self.is_planar:
            self._s_quat, self._s_gyro = L["torso_orientation"], L["torso_angular_velocity"]

    @property
    def observation_layout(self) -> dict[str, slice]:
        """Name -> slice of the observation vector (a copy); see the class docstring for units."""
        return dict(self._obs_layout)

    def obs_index(self, name: str) -> slice:
        """Slice of observation part ``name`` (e.g. ``"torso_pitch"``) in the observation vector."""
        try:
            return self._obs_layout[name]
        except KeyError:
            raise KeyError(f"no observation part {name!r}; parts: {list(self._obs_layout)}") from None

    def _write_observation(self) -> None:
        """Fill self._obs (float64) from MjData and the sensor buffers."""
        o, qpos, qvel = self._obs, self._qpos, self._qvel
        o[self._s_angles] = qpos[self._angle_qpos]
        o[self._s_rates] = qvel[self._rate_dof]
        if self.is_planar:
            # root_z, root_pitch (+ = nose up: the hinge turns about -y); root x, z, pitch velocities (world).
            o[self._s_planar_q] = qpos[1:3]
            o[self._s_planar_v] = qvel[0:3]
            self.torso_pitch = float(qpos[2])
        else:
            o[self._i_height] = self.torso_height
            # Python floats: scalar arithmetic on numpy scalars costs several times more.
            w, x, y, z = qpos[3:7].tolist()
            # Rotation matrix of the torso quaternion (w, x, y, z): columns are the torso axes in the world.
            r00, r10, r20 = 1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y + w * z), 2.0 * (x * z - w * y)
            r01, r11 = 2.0 * (x * y - w * z), 1.0 - 2.0 * (x * x + z * z)
            r02, r12 = 2.0 * (x * z + w * y), 2.0 * (y * z - w * x)
            r21, r22 = 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)
            horizontal = math.hypot(r00, r10)  # the forward (x) axis (r00, r10, r20), projected on the floor
            pitch = math.atan2(r20, horizontal)
            self.torso_pitch = pitch
            self.torso_roll = math.atan2(r21, r22)
            self.torso_yaw = math.atan2(r10, r00)
            self._sin_roll = r21  # z of the torso's left axis
            o[self._i_pitch] = pitch
            # Linear velocity in the heading frame (world frame turned by the torso's yaw).
            c, s = (r00 / horizontal, r10 / horizontal) if horizontal > 1e-9 else (1.0, 0.0)
            vx, vy, vz = qvel[0:3].tolist()
            i = self._s_vel.start
            o[i] = c * vx + s * vy
            o[i + 1] = -s * vx + c * vy
            o[i + 2] = vz
            # The free joint's angular velocity qvel[3:6] is in the torso frame: what the IMU gyro reads. The
            # pitch rate is d/dt asin(a_z) = (w_world x a)_z / cos(pitch), a the forward axis, w_world = R w.
            wx, wy, wz = qvel[3:6].tolist()
            wwx = r00 * wx + r01 * wy + r02 * wz
            wwy = r10 * wx + r11 * wy + r12 * wz
            o[self._i_pitch_rate] = (wwx * r10 - wwy * r00) / max(horizontal, 1e-9)
            o[self._s_quat] = qpos[3:7]
            o[self._s_gyro] = qvel[3:6]
        if self._spool is not None:  # spools: the module encoder's paid-out length and its rate
            if self._cable:  # drums: radius x angle
                np.multiply(qpos[self._spool[0]], self._spool_arm, out=o[self._s_len])
                np.subtract(self._paid_out_at_zero, o[self._s_len], out=o[self._s_len])
                np.multiply(qvel[self._spool[1]], self._neg_spool_arm, out=o[self._s_wvel])
            else:
                np.subtract(self._paid_out_at_zero, qpos[self._spool[0]], out=o[self._s_len])
                np.negative(qvel[self._spool[1]], out=o[self._s_wvel])
        elif self._wire_tendon is None:
            o[self._s_len] = self._ten_length
            o[self._s_wvel] = self._ten_velocity
        else:
            o[self._s_len] = self.data.ten_length[self._wire_tendon]
            o[self._s_wvel] = self._ten_velocity[self._wire_tendon]
        o[self._s_meas] = self._measured
        o[self._s_foot] = self._foot_force
        o[self._i_tail] = self.tail_force
