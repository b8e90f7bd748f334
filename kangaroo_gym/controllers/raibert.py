"""Raibert hopping with energy shaping for the kangaroo robot (physics.md §5; [P] §III-C).

Both legs in phase, one virtual leg from the centre of mass c to the contact point p of each foot (a point on the
sole ``contact_along`` m ahead of the ankle: with the 0.034 m heel arm the ankle cannot hold the ground force at
the toe, so the centre of pressure is kept near the ankle, docs/analysis.md).

- Launch (``"launch"``, the episode's first ``launch_time`` s): constant joint torques from standing plus the hip
  pitch servo; the robot cannot stand in its start posture (docs/baseline.md), so it starts with a jump.
- Phases: ``"flight"`` -> ``"stance"`` when the summed foot touch force exceeds ``touchdown_force``;
  ``"stance"`` -> ``"flight"`` when it drops below it again after ``min_stance_time`` (not on the leg length alone:
  a swing command while the feet still touch drags them). ``state["stance_time"]`` = T_s, the duration of the last
  stance.
- Stance: ground force per leg ``F = ([k (l0 - l) - b dl/dt + u_E] e + F_pitch e_perp) / 2``, e the unit vector
  p -> c, ``k = m (pi / T_s*)^2``; energy shaping ``u_E = sat(K_E (E* - E))`` during decompression only (in the
  first stance, hops = 0, throughout), with
  ``E = m|dc/dt|^2/2 + m g c_z + k (l0 - l)^2/2`` and ``E* = m g h* + m v*^2/2`` (h* = ``apex_height`` + l0);
  pitch servo ``M = -k_phi (phi - phi*) - d_phi dphi/dt`` as a force perpendicular to the leg, ``F_pitch = M / l``
  (the moment about the COM), plus the tail. Joint torques ``tau = -J_p^T F``.
- Flight (CG-print): foot target relative to the COM ``x_f = v T_s / 2 + k_v (v - v*)``,
  ``z_f = -sqrt(l_td^2 - x_f^2)``, foot at ``touchdown_foot_pitch``; inverse kinematics on the own model gives the
  joint targets, tracked by a joint PD bounded by ``swing_torque_limit``.
- Tail: the paper's tail wrench ``J_tail^T f_tail`` reduced to its moment on the torso, which is the torque of the
  tail's base joint, ``0.035 m x (f_lower - f_upper)`` (both wires pass every joint at 0.035 m, tail.xml):
  ``M_tail = -k_tail (phi - phi*) - d_tail dphi/dt``, on top of a co-contraction of both wires.
- Tensions: the QP per leg (``max_tension``, 450 N by default, the paper's simulation cap).
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from .base import KangarooController


class RaibertHopper(KangarooController):
    """Raibert hopper for KangarooHop (see the module docstring for the control law).

    The defaults come from cross-entropy searches over 24 of these arguments (30 iterations of 24 candidates scored
    on time up and hops over two seeds at 1.0 m/s, last run on the model with the standable home posture of
    robot.STANDING_POSTURE), started from hand-tuned values; docs/baseline.md gives what they achieve (under 1 s up,
    not the 10 s target).

    Args:
        env: a KangarooHop env (reads ``target_speed`` from the observation; other envs: ``target_speed`` arg).
        target_speed: forward speed (m/s) used when the observation has no ``target_speed`` part.
        stance_time: T_s* (s), the desired stance duration that sets the leg stiffness k = m (pi / T_s*)^2.
        rest_length: l0 (m), virtual leg length at touchdown and lift-off.
        damping: b (N s/m) of the virtual leg.
        apex_height: h* - l0 (m), the COM height above the rest leg length at the flight apex.
        energy_gain: K_E (1/m, N per J), with saturation ``energy_force_max`` (N).
        pitch_target: phi* (rad), None = the env's standing pitch (20 deg); pitch_kp (N m/rad), pitch_kd (N m s/rad).
        speed_gain: k_v (s) of the foot placement.
        swing_kp, swing_kd: joint PD gains (hip, knee, ankle; N m/rad, N m s/rad) tracking, in flight, the inverse
            kinematics of the foot target (contact point at (x_f, z_f) from the COM, foot flat).
        touchdown_length: l_td (m), virtual leg length at touchdown (shorter than l0: the spring is preloaded).
        touchdown_foot_pitch: foot angle (rad, + = toe up) held in flight. Toe-down by default: the shank's capsule
            ends 10 mm above the sole, so a flat-footed impact that sinks 1 cm into the floor touches it with the
            shank, which the envs count as a fall.
        launch_torques, launch_time: the first stance from standing is a push of constant joint torques (N m, hip,
            knee, ankle) for launch_time (s): the virtual spring alone, starting near rest length, cannot lift the
            robot off (0 disables the launch).
        launch_force: if given, the launch is instead a ground force of this many body weights from the contact
            points through the COM, plus the pitch servo across the leg (launch_torques unused).
        touchdown_descending: count a touchdown only while the COM descends (the touch signal bounces after
            lift-off). liftoff_extending: end the stance only while the virtual leg extends (the touch signal
            also drops in the landing bounce).
        tail_kp, tail_kd: pitch gains of the tail wrench (N m/rad, N m s/rad); tail_cocontraction (N): base
            tension of both tail wires.
        contact_along: centre of pressure on the sole (m ahead of the ankle).
        touchdown_force: summed foot touch force (N) of touchdown / lift-off.
        min_stance_time, min_flight_time: shortest stance / flight (s) before the phase can end (the touch signal
            flickers at lift-off).
        swing_torque_limit: bound (N m) of the flight joint torques (hip, knee, ankle), within what the wires give.
        max_tension: QP cap (N) of the leg wires.
    """

    PHASES = ("flight", "stance", "launch")

    def __init__(self, env: gym.Env, target_speed: float = 1.0, stance_time: float = 0.29, rest_length: float = 0.578,
                 damping: float = 25.0, apex_height: float = 0.062, energy_gain: float = 45.0,
                 energy_force_max: float = 300.0, pitch_target: float | None = 0.28, pitch_kp: float = 112.0,
                 pitch_kd: float = 17.0, speed_gain: float = 0.021,
                 swing_kp=(43.5, 100.7, 24.5), swing_kd=(3.5, 2.4, 0.25), touchdown_length: float = 0.573,
                 tail_kp: float = 18.4, tail_kd: float = 0.78, tail_cocontraction: float = 30.0,
                 contact_along: float = 0.022, touchdown_force: float = 20.0, min_stance_time: float = 0.051,
                 min_flight_time: float = 0.05, swing_torque_limit=(30.0, 30.0, 8.0),
                 launch_torques=(16.1, 32.2, 2.35), launch_time: float = 0.196, touchdown_foot_pitch: float = -0.115,
                 launch_pitch_gain: float = 0.3, max_tension: float = 450.0, launch_force: float | None = None,
                 touchdown_descending: bool = False, liftoff_extending: bool = False):
        super().__init__(env, max_tension=max_tension)
        base = env.unwrapped
        self.default_target_speed = float(target_speed)
        self.stance_time = float(stance_time)
        self.stiffness = self.mass * (math.pi / self.stance_time) ** 2  # N/m, both legs together
        self.rest_length = float(rest_length)
        self.damping = float(damping)
        self.apex_height = float(apex_height)
        self.energy_gain = float(energy_gain)
        self.energy_force_max = float(energy_force_max)
        self.pitch_target = float(base.standing_pitch if pitch_target is None else pitch_target)
        self.pitch_kp, self.pitch_kd = float(pitch_kp), float(pitch_kd)
        self.speed_gain = float(speed_gain)
        self.swing_kp = np.resize(np.asarray(swing_kp, float), 6)
        self.swing_kd = np.resize(np.asarray(swing_kd, float), 6)
        self.touchdown_length = float(touchdown_length)
        self.tail_kp, self.tail_kd = float(tail_kp), float(tail_kd)
        self.tail_cocontraction = float(tail_cocontraction)
        self.contact_along = float(contact_along)
        self.touchdown_force = float(touchdown_force)
        self.min_stance_time = float(min_stance_time)
        self.min_flight_time = float(min_flight_time)
        self.swing_torque_limit = np.resize(np.asarray(swing_torque_limit, float), 6)
        self.launch_torques = np.resize(np.asarray(launch_torques, float), 6)
        self.launch_time = float(launch_time)
        self.touchdown_foot_pitch = float(touchdown_foot_pitch)
        self.launch_pitch_gain = float(launch_pitch_gain)
        self.launch_force = None if launch_force is None else float(launch_force)
        self.touchdown_descending = bool(touchdown_descending)
        self.liftoff_extending = bool(liftoff_extending)
        self._has_target = "target_speed" in self.reader.layout

    def initial_state(self) -> dict[str, Any]:
        state = super().initial_state()
        # The episode starts standing on the ground: a stance whose "last stance" is the desired one.
        if self.launch_time > 0.0:
            state.update(phase="launch", phase_id=2)
        else:
            state.update(phase="stance", phase_id=1)
        state.update(stance_time=self.stance_time, hops=0, energy=0.0)
        return state

    # -- control law ---------------------------------------------------------------------------------------------------

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        kin, r = self.kin, self.reader
        kin.pose(obs)
        v_target = r.scalar(obs, "target_speed") if self._has_target else self.default_target_speed
        com = kin.com()
        com_vel = kin.com_velocity()
        pitch = r.scalar(obs, "torso_pitch")
        pitch_rate = r.scalar(obs, "torso_pitch_rate")
        foot_force = float(np.sum(r(obs, "foot_contact")))
        points = [kin.foot_point(s, self.contact_along) for s in range(2)]
        p = 0.5 * (points[0] + points[1])
        leg = com - p
        leg[1] = 0.0
        length = float(np.linalg.norm(leg))
        e = leg / max(length, 1e-6)
        p_vel = 0.5 * (kin.point_velocity(0, points[0]) + kin.point_velocity(1, points[1]))
        length_rate = float(e @ (com_vel - p_vel))

        # Phase logic.
        if state["phase"] == "launch" and state["phase_time"] >= self.launch_time - 1e-9:
            self._set_phase(state, "flight")
        if state["phase"] == "flight":
            descending = com_vel[2] < 0.0 or not self.touchdown_descending
            if foot_force > self.touchdown_force and state["phase_time"] > self.min_flight_time and descending:
                self._set_phase(state, "stance")
        else:
            # Lift-off only when the feet leave the ground: a swing command while they still touch would drag them.
            # With liftoff_extending, only while the leg extends (the touch signal also drops in the landing bounce).
            extending = (length_rate > 0.0 and state["phase"] == "stance") or not self.liftoff_extending
            if state["phase_time"] >= self.min_stance_time and foot_force < self.touchdown_force and extending:
                state["stance_time"] = state["phase_time"]
                state["hops"] += 1
                self._set_phase(state, "flight")

        pitch_moment = -self.pitch_kp * (pitch - self.pitch_target) - self.pitch_kd * pitch_rate
        if state["phase"] == "launch" and self.launch_force is not None:
            # A push of launch_force body weights from the contact points through the COM (no pitching moment but
            # the pitch servo's, across the leg), as the cycle hopper's and jump-land's push.
            e_perp = np.array([e[2], 0.0, -e[0]])
            force = self.launch_force * self.mass * self.gravity * e + (pitch_moment / max(length, 0.2)) * e_perp
            tau = np.zeros(6)
            for s in range(2):
                tau[3 * s:3 * s + 3] = -kin.point_jacobian(s, points[s]).T @ (0.5 * force)
        elif state["phase"] == "launch":
            # Hip servo on top of the push: the push's ground force passes behind the COM and pitches the nose down.
            tau = self.launch_torques.copy()
            tau[[0, 3]] += self.launch_pitch_gain * pitch_moment
        elif state["phase"] == "stance":
            compression = self.rest_length - length
            energy = (0.5 * self.mass * float(com_vel @ com_vel) + self.mass * self.gravity * com[2]
                      + 0.5 * self.stiffness * compression * compression)
            energy_target = (self.mass * self.gravity * (self.rest_length + self.apex_height)
                             + 0.5 * self.mass * v_target * v_target)
            state["energy"] = energy
            u_energy = 0.0
            if length_rate > 0.0 or state["hops"] == 0:  # decompression; the first stance launches from standing
                u_energy = float(np.clip(self.energy_gain * (energy_target - energy), 0.0, self.energy_force_max))
            axial = self.stiffness * compression - self.damping * length_rate + u_energy
            axial = max(axial, 0.0)  # the ground only pushes
            e_perp = np.array([e[2], 0.0, -e[0]])  # e turned by -90 deg about y: a force along it pitches nose-up
            force = axial * e + (pitch_moment / max(length, 0.2)) * e_perp
            tau = np.zeros(6)
            for s in range(2):
                J = kin.point_jacobian(s, points[s])
                tau[3 * s:3 * s + 3] = -J.T @ (0.5 * force)
        else:
            v = float(com_vel[0])
            x_f = v * state["stance_time"] / 2.0 + self.speed_gain * (v - v_target)
            x_f = float(np.clip(x_f, -0.6 * self.rest_length, 0.6 * self.rest_length))
            z_f = -math.sqrt(max(self.touchdown_length ** 2 - x_f ** 2, 0.01))
            state["foot_target"] = (x_f, z_f)
            target = np.zeros(6)
            for s in range(2):
                target[3 * s:3 * s + 3] = kin.foot_ik(s, com + np.array([x_f, 0.0, z_f]), self.contact_along,
                                                          self.touchdown_foot_pitch)
            tau = self.swing_kp * (target - kin.leg_angles()) - self.swing_kd * kin.leg_velocities()
            # Bounded so that the QP stays feasible: beyond it the least-squares answer gives up the ankle first.
            tau = np.clip(tau, -self.swing_torque_limit, self.swing_torque_limit)

        tensions = np.zeros(10)
        tensions[:8], state["qp_feasible"] = self.leg_tensions(tau)
        tensions[8:] = self._tail_tensions(pitch, pitch_rate)
        self._advance(state)
        return self.tension_to_action(tensions)

    def _tail_tensions(self, pitch: float, pitch_rate: float) -> np.ndarray:
        """Tail (upper, lower) tensions (N) for the pitch moment of the tail wrench."""
        moment = -self.tail_kp * (pitch - self.pitch_target) - self.tail_kd * pitch_rate  # N m on the torso, nose-up
        # Pulling the lower wire swings the tail down, which pitches the torso nose-up; the torso feels the base
        # joint's torque, 0.035 m (the relay arm at every tail joint) times the tension difference.
        difference = moment / 0.035
        upper = self.tail_cocontraction + max(-difference, 0.0)
        lower = self.tail_cocontraction + max(difference, 0.0)
        return np.clip([upper, lower], self.env_min_tension, self.max_tension)
