"""Hopping as a cycle of small jumps: balance on both feet, push through the COM, fly, land, repeat.

Not Raibert's spring-mass hopper (``raibert.py``): this robot's legs land like rigid rods (4 kg of rotor inertia
reflected along every wire) and its ankle holds a ground force only with the centre of pressure near the ankle, so
a stance that compresses and rebounds like a spring bounces off the floor (docs/baseline.md). This controller
instead comes to a short standing balance after each landing and launches again from it, as ``ScriptedJump.land``
does once:

- ``"balance"`` (``balance_time`` s after touchdown): ``posture.balance_torques`` (weight support with the centre
  of pressure under the COM, joint PD to the standing posture, hip pitch servo);
- ``"push"`` (``push_time`` s): a ground force of ``push_force`` body weights from each foot's centre of pressure
  towards the COM, tilted forward by ``push_lean`` (the tangent of the tilt) to gain speed;
- ``"flight"`` until the feet touch again: CG-print foot placement ``x_f = placement_time v +
  placement_gain (v - v*) + placement_offset`` ahead of the COM at leg length ``leg_length``, by inverse kinematics
  and joint PD.

Tensions: the QP per leg with ``max_tension``.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from .base import KangarooController
from .posture import STANDING_POSTURE, balance_torques, joint_pd, push_through_com_torques


class CycleHopper(KangarooController):
    """Hop by repeated small jumps (see the module docstring); every parameter an argument.

    The defaults come from a cross-entropy search (12 iterations of 16 candidates, one 5 s episode each at 1.0 m/s,
    scored on time up and forward speed), started from ``ScriptedJump.land``'s push; docs/baseline.md.

    Args:
        env: a kangaroo env; the target speed is read from the observation (Hop) or ``target_speed``.
        push_force: total push (body weights); push_time: its duration (s); push_lean: forward tilt (tan).
        balance_time: standing balance after each touchdown (s).
        placement_time, placement_gain, placement_offset: foot placement terms (s, s, m).
        leg_length: COM-to-contact distance (m) of the flight target; swing_kp, swing_kd: flight joint PD.
        tail_tension: both tail wires (N). contact_threshold: summed foot force (N) of touchdown.
        min_flight_time: shortest flight (s) before a touchdown counts. max_tension: QP cap (N).
    """

    PHASES = ("balance", "push", "flight")

    def __init__(self, env: gym.Env, target_speed: float = 1.0, push_force: float = 2.17, push_time: float = 0.149,
                 push_lean: float = 0.018, balance_time: float = 0.198, placement_time: float = 0.080,
                 placement_gain: float = 0.078, placement_offset: float = 0.049, leg_length: float = 0.52,
                 swing_kp=(53.0, 35.3, 6.0), swing_kd=(2.65, 1.77, 0.3), tail_tension: float = 28.5,
                 contact_threshold: float = 30.0, min_flight_time: float = 0.05, max_tension: float = 500.0):
        super().__init__(env, max_tension=max_tension)
        self.default_target_speed = float(target_speed)
        self.push_force, self.push_time, self.push_lean = float(push_force), float(push_time), float(push_lean)
        self.balance_time = float(balance_time)
        self.placement_time, self.placement_gain = float(placement_time), float(placement_gain)
        self.placement_offset, self.leg_length = float(placement_offset), float(leg_length)
        self.swing_kp, self.swing_kd = np.asarray(swing_kp, float), np.asarray(swing_kd, float)
        self.tail_tension = float(tail_tension)
        self.contact_threshold, self.min_flight_time = float(contact_threshold), float(min_flight_time)
        self._has_target = "target_speed" in self.reader.layout
        self._swing_limit = np.tile([30.0, 30.0, 8.0], 2)  # N m, within what the wires give (raibert.py)

    def initial_state(self) -> dict[str, Any]:
        state = super().initial_state()
        state["hops"] = 0
        return state

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        kin, r = self.kin, self.reader
        kin.pose(obs)
        feet = float(np.sum(r(obs, "foot_contact")))
        pitch, rate = r.scalar(obs, "torso_pitch"), r.scalar(obs, "torso_pitch_rate")
        phase, elapsed = state["phase"], state["phase_time"]
        if phase == "balance" and elapsed >= self.balance_time - 1e-9:
            self._set_phase(state, "push")
        elif phase == "push" and elapsed >= self.push_time - 1e-9:
            self._set_phase(state, "flight")
        elif phase == "flight" and feet > self.contact_threshold and elapsed > self.min_flight_time:
            state["hops"] += 1
            self._set_phase(state, "balance")

        if state["phase"] == "push":
            tau = push_through_com_torques(kin, self.push_force * self.mass * self.gravity, self.push_lean)
        elif state["phase"] == "flight":
            v_target = r.scalar(obs, "target_speed") if self._has_target else self.default_target_speed
            com, v = kin.com(), float(kin.com_velocity()[0])
            x_f = self.placement_time * v + self.placement_gain * (v - v_target) + self.placement_offset
            x_f = float(np.clip(x_f, -0.3, 0.3))
            z_f = -float(np.sqrt(max(self.leg_length ** 2 - x_f ** 2, 0.01)))
            target = np.concatenate([kin.foot_ik(s, com + np.array([x_f, 0.0, z_f]), 0.03, 0.0) for s in range(2)])
            tau = np.clip(joint_pd(kin, target, self.swing_kp, self.swing_kd), -self._swing_limit, self._swing_limit)
        else:
            tau = balance_torques(kin, pitch, rate, STANDING_POSTURE)
        tensions = np.empty(10)
        tensions[:8], state["qp_feasible"] = self.leg_tensions(tau)
        tensions[8:] = self.tail_tension
        self._advance(state)
        return self.tension_to_action(tensions)
