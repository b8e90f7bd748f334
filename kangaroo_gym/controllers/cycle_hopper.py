"""Hopping as a cycle of small jumps: balance on both feet, push through the COM, fly, land, repeat.

Not Raibert's spring-mass hopper (``raibert.py``): this robot's legs land like rigid rods (2.5-4 kg of rotor inertia
reflected along every wire) and its ankle holds a ground force only with the centre of pressure near the ankle, so
a stance that compresses and rebounds like a spring bounces off the floor (docs/baseline.md). This controller
instead comes to a (short: 68-93 ms with the searched defaults) standing balance after each landing and launches
again from it with a force-controlled push, as ``ScriptedJump.land`` does once:

- ``"balance"`` (at least ``balance_time`` s after touchdown, and then until the torso pitch is within
  ``launch_pitch_window`` of ``pitch_target`` and its rate within ``launch_rate_window``, at most
  ``max_balance_time`` s): ``posture.balance_torques`` (weight support with the centre of pressure under the COM,
  joint PD to the standing posture, hip pitch servo ``balance_pitch_kp``, ``balance_pitch_kd``);
- ``"push"`` (``push_time`` s, and then while the feet still touch, at most ``push_max_time`` s): a ground force of ``push_force`` body weights from each foot's centre of pressure
  (under the COM, at most ``cop_limit`` m ahead of the ankle) towards the COM, tilted forward by
  ``push_lean + lean_speed_gain (v* - v)`` (the tangent of the tilt, v the COM's forward speed, clipped to
  ``[0, max_lean]``), plus a force across the leg ``M / l`` that gives the pitch moment
  ``M = push_pitch_kp (phi* - phi) - push_pitch_kd dphi/dt`` about the COM (as raibert.py's stance);
- ``"flight"`` until the feet touch again: CG-print foot placement ``x_f = placement_time v +
  placement_gain (v - v*) + placement_offset`` ahead of the COM at leg length ``leg_length``, by inverse kinematics
  and joint PD.

Tail, in every phase: both wires at ``tail_tension`` plus a pitch servo ``tail_kp``, ``tail_kd`` (raibert.py's
tail moment). Tensions: the QP per leg with ``max_tension``.

3D (KangarooHop3D): while the feet are down, a roll servo, the two feet carrying unequal shares of the force
(``roll_kp``, ``roll_kd``; the legs have no abduction joint).

The target speed v* is the observation's ``target_speed``, capped at ``speed_command_limit``. Parameters may
depend on it: ``speed_schedule = {name: (speeds, values)}`` replaces the argument ``name`` by the linear
interpolation of ``values`` over ``speeds`` (m/s) at v*, clamped at the ends.
"""

from __future__ import annotations

import inspect
import math
from typing import Any

import gymnasium as gym
import numpy as np

from .. import robot
from .base import SWING_TORQUE_LIMIT, KangarooController
from .posture import STANDING_POSTURE, balance_torques, cop_under_com, support_torques

#: Parameters that ``speed_schedule`` may set.
SCHEDULABLE = (
    "push_force",
    "push_time",
    "push_max_time",
    "push_lean",
    "lean_speed_gain",
    "max_lean",
    "balance_time",
    "max_balance_time",
    "placement_time",
    "placement_gain",
    "placement_offset",
    "leg_length",
    "push_pitch_kp",
    "push_pitch_kd",
    "balance_pitch_kp",
    "balance_pitch_kd",
    "pitch_target",
    "launch_pitch_window",
    "launch_rate_window",
    "tail_tension",
    "tail_kp",
    "tail_kd",
    "cop_limit",
)

#: Schedule over the target speed (``speed_schedule``); empty: the searches found no faster gait that survives
#: (docs/findings.md), so the constructor's defaults hold at every target up to ``speed_command_limit``.
DEFAULT_SPEED_SCHEDULE: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {}


class CycleHopper(KangarooController):
    """Hop by repeated small jumps (see the module docstring); every parameter an argument.

    Args:
        env: a kangaroo env; the target speed is read from the observation (Hop) or ``target_speed``.
        push_force: total push (body weights); push_time: its duration (s), extended while the feet touch up to
            push_max_time (s; None = push_time); push_lean: forward tilt (tan);
            lean_speed_gain (s/m): extra tilt per m/s below the target (the COM's speed v at each step, or, with
            latch_push_speed, v as the push starts); max_lean: bound of the tilt.
        push_pitch_kp, push_pitch_kd: pitch servo of the push (N m/rad, N m s/rad), as a force across the leg.
        cop_limit: foremost centre of pressure of the push (m ahead of the ankle; the ankle holds the force only
            near the ankle).
        balance_time: shortest standing balance after each touchdown (s); max_balance_time: longest (s), the
            launch waits within it for |phi - phi*| < launch_pitch_window (rad) and |dphi/dt| <
            launch_rate_window (rad/s). balance_pitch_kp, balance_pitch_kd: hip pitch servo of the balance.
        pitch_target: phi* (rad), None = the env's standing pitch.
        placement_time, placement_gain, placement_offset: foot placement terms (s, s, m).
        leg_length: COM-to-contact distance (m) of the flight target; swing_kp, swing_kd: flight joint PD.
        tail_tension: both tail wires (N); tail_kp, tail_kd: tail pitch servo (N m/rad, N m s/rad). The searched
            tail_kd is slightly negative: the tail's rate term adds a little anti-damping that the push's pitch
            servo outweighs.
        contact_threshold: summed foot force (N) of touchdown.
        min_flight_time: shortest flight (s) before a touchdown counts. max_tension: QP cap (N).
        speed_schedule: per-target-speed values of some of these parameters (module docstring); None = the
            searched ``DEFAULT_SPEED_SCHEDULE`` for the parameters left at their defaults, {} = none.
        speed_command_limit: the fastest target speed (m/s) the controller follows; faster targets are run as
            this one. 1.0 by default: the gait was searched at 1.0 m/s and falls within a few seconds when it
            follows 1.5 m/s (docs/baseline.md, docs/findings.md).
        roll_kp, roll_kd: (N m/rad, N m s/rad) 3D only: roll servo while the feet are down (balance, push), the
            two feet carrying unequal shares of the force (``KangarooController.roll_forces``). Without it
            KangarooHop3D falls at about 2 s; on seeds 0-9 at 1.0 m/s 400 / 40 gave the env's success on 1 of 5,
            1000 / 100 5/10, 2000 / 200 8/10 (seeds 10-29: 11/20), 4000 / 400 6/10 (docs/findings.md).
    """

    PHASES = ("balance", "push", "flight")

    # Defaults: five successive cross-entropy searches at the 1.0 m/s target, each started from the previous best:
    # the last one's best, unrounded (the gait is sensitive), with push_lean 0.091 from a hand sweep chosen on
    # held-out seeds 200-219 (success 11/20, against 8/20 at 0.079).
    def __init__(
        self,
        env: gym.Env,
        target_speed: float = 1.0,
        push_force: float = 2.2098,
        push_time: float = 0.1215,
        push_lean: float = 0.091,
        lean_speed_gain: float = 0.0019,
        max_lean: float = 0.5,
        push_pitch_kp: float = 18.5558,
        push_pitch_kd: float = 4.0257,
        cop_limit: float = 0.1566,
        balance_time: float = 0.0684,
        max_balance_time: float | None = 0.0932,
        launch_pitch_window: float = 0.3174,
        launch_rate_window: float = 3.174,
        balance_pitch_kp: float = 83.1204,
        balance_pitch_kd: float = 12.1126,
        pitch_target: float | None = 0.3436,
        placement_time: float = 0.0551,
        placement_gain: float = 0.0549,
        placement_offset: float = 0.0161,
        leg_length: float = 0.477,
        swing_kp=(57.0492, 37.9969, 6.4584),
        swing_kd=(2.8525, 1.9052, 0.3229),
        tail_tension: float = 19.9943,
        tail_kp: float = 7.1181,
        tail_kd: float = -0.2577,
        contact_threshold: float = 30.0,
        min_flight_time: float = 0.05,
        max_tension: float = 500.0,
        speed_schedule: dict | None = None,
        speed_command_limit: float = 1.0,
        push_max_time: float | None = 0.1271,
        latch_push_speed: bool = False,
        roll_kp: float = 2000.0,
        roll_kd: float = 200.0,
    ):
        super().__init__(env, max_tension=max_tension)
        self.roll_kp, self.roll_kd = float(roll_kp), float(roll_kd)
        self.default_target_speed = float(target_speed)
        self.params = dict(
            push_force=push_force,
            push_time=push_time,
            push_lean=push_lean,
            lean_speed_gain=lean_speed_gain,
            push_max_time=push_time if push_max_time is None else push_max_time,
            max_lean=max_lean,
            push_pitch_kp=push_pitch_kp,
            push_pitch_kd=push_pitch_kd,
            cop_limit=cop_limit,
            balance_time=balance_time,
            max_balance_time=balance_time if max_balance_time is None else max_balance_time,
            launch_pitch_window=launch_pitch_window,
            launch_rate_window=launch_rate_window,
            balance_pitch_kp=balance_pitch_kp,
            balance_pitch_kd=balance_pitch_kd,
            pitch_target=float(robot.STANDING_PITCH) if pitch_target is None else pitch_target,
            placement_time=placement_time,
            placement_gain=placement_gain,
            placement_offset=placement_offset,
            leg_length=leg_length,
            tail_tension=tail_tension,
            tail_kp=tail_kp,
            tail_kd=tail_kd,
        )
        self.params = {k: float(v) for k, v in self.params.items()}
        if speed_schedule is None:  # the default schedule, for the parameters left at their defaults
            defaults = {k: v.default for k, v in inspect.signature(CycleHopper.__init__).parameters.items()}
            given = locals()
            speed_schedule = {k: v for k, v in DEFAULT_SPEED_SCHEDULE.items() if given[k] == defaults[k]}
        self.speed_schedule = dict(speed_schedule)
        unknown = set(self.speed_schedule) - set(SCHEDULABLE)
        if unknown:
            raise ValueError(f"cannot schedule {sorted(unknown)}; schedulable: {SCHEDULABLE}")
        self.swing_kp, self.swing_kd = np.asarray(swing_kp, float), np.asarray(swing_kd, float)
        self.contact_threshold, self.min_flight_time = float(contact_threshold), float(min_flight_time)
        self._has_target = "target_speed" in self.reader.layout
        self.speed_command_limit = float(speed_command_limit)
        self.latch_push_speed = bool(latch_push_speed)
        self._swing_limit = np.tile(SWING_TORQUE_LIMIT, 2)  # N m, within what the wires give
        # the flight's joint PD per joint as floats: (kp, kd, limit) of joint_pd and the clip
        self._swing = list(
            zip(np.resize(self.swing_kp, 6).tolist(), np.resize(self.swing_kd, 6).tolist(), self._swing_limit.tolist())
        )
        self._cache: tuple[float, dict[str, float]] | None = None

    def __getattr__(self, name: str):  # push_force, balance_time, ... at the constructor's values
        params = self.__dict__.get("params")
        if params is not None and name in params:
            return params[name]
        raise AttributeError(name)

    def parameters_at(self, target_speed: float) -> dict[str, float]:
        """The parameters in effect at a target speed (the constructor's, with ``speed_schedule`` applied)."""
        if self._cache is not None and self._cache[0] == target_speed:
            return self._cache[1]
        p = dict(self.params)
        for name, (speeds, values) in self.speed_schedule.items():
            p[name] = float(np.interp(target_speed, np.asarray(speeds, float), np.asarray(values, float)))
        self._cache = (target_speed, p)
        return p

    def initial_state(self) -> dict[str, Any]:
        state = super().initial_state()
        state["hops"] = 0
        return state

    def _push_torques(self, p: dict[str, float], lean: float, pitch: float, rate: float) -> np.ndarray:
        kin = self.kin
        com = kin.com()
        moment = p["push_pitch_kp"] * (p["pitch_target"] - pitch) - p["push_pitch_kd"] * rate  # N m, nose-up
        tau = np.zeros(6)
        for side in range(2):
            along = min(cop_under_com(kin, side), p["cop_limit"])
            point = kin.foot_point(side, along)
            leg = com - point
            leg[1] = 0.0
            length = math.sqrt(leg @ leg)  # np.linalg.norm's answer, as below
            e = leg / max(length, 1e-6)
            if lean:
                e[0] += lean
                e /= math.sqrt(e @ e)
            e_perp = np.array([e[2], 0.0, -e[0]])  # a force along it pitches nose-up (raibert.py)
            force = 0.5 * (p["push_force"] * self.mass * self.gravity * e + moment / max(length, 0.2) * e_perp)
            tau[3 * side : 3 * side + 3] = -kin.point_jacobian(side, point).T @ force
        return tau

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        kin, r = self.kin, self.reader
        kin.pose(obs)
        o, at = obs.tolist(), r.layout  # the observation's scalars as floats
        v_target = o[at["target_speed"].start] if self._has_target else self.default_target_speed
        v_target = min(v_target, self.speed_command_limit)
        p = self.parameters_at(v_target)
        feet = float(sum(o[at["foot_contact"]]))  # np.sum's answer for two
        pitch, rate = o[at["torso_pitch"].start], o[at["torso_pitch_rate"].start]
        phase, elapsed = state["phase"], state["phase_time"]
        if phase == "balance" and elapsed >= p["balance_time"] - 1e-9:
            settled = abs(pitch - p["pitch_target"]) < p["launch_pitch_window"] and abs(rate) < p["launch_rate_window"]
            if settled or elapsed >= p["max_balance_time"] - 1e-9:
                self._set_phase(state, "push")
        elif phase == "push" and elapsed >= p["push_time"] - 1e-9:
            if feet < self.contact_threshold or elapsed >= p["push_max_time"] - 1e-9:
                self._set_phase(state, "flight")
        elif phase == "flight" and feet > self.contact_threshold and elapsed > self.min_flight_time:
            state["hops"] += 1
            self._set_phase(state, "balance")

        com_v = kin.com_velocity()
        v = float(com_v[0])
        if state["phase"] == "push":
            if state["phase_time"] == 0.0 or "push_speed" not in state:
                state["push_speed"] = v  # the COM's forward speed as the push starts
            v_lean = state["push_speed"] if self.latch_push_speed else v
            lean = min(max(p["push_lean"] + p["lean_speed_gain"] * (v_target - v_lean), 0.0), p["max_lean"])
            tau = self._push_torques(p, lean, pitch, rate)
        elif state["phase"] == "flight":
            com = kin.com_list()
            x_f = p["placement_time"] * v + p["placement_gain"] * (v - v_target) + p["placement_offset"]
            x_f = min(max(x_f, -0.3), 0.3)
            z_f = -math.sqrt(max(p["leg_length"] ** 2 - x_f**2, 0.01))  # np.sqrt's answer (both IEEE)
            target = kin.legs_ik_list((com[0] + x_f, com[2] + z_f), 0.03, 0.0)
            tau = []  # joint_pd's kp (target - q) - kd dq within the swing limit (np.minimum / np.maximum), on floats
            for (kp, kd, limit), t, q, dq in zip(self._swing, target, kin.leg_angle_list(), kin.leg_velocity_list()):
                u = kp * (t - q) - kd * dq
                tau.append(-limit if u < -limit else limit if u > limit else u)
        else:
            tau = balance_torques(
                kin,
                pitch,
                rate,
                STANDING_POSTURE,
                pitch_target=p["pitch_target"],
                pitch_kp=p["balance_pitch_kp"],
                pitch_kd=p["balance_pitch_kd"],
            )
        if state["phase"] != "flight" and not kin.is_planar:
            # 3D: roll servo, the feet carrying unequal shares of the force
            along = [cop_under_com(kin, side) for side in range(2)]
            delta = self.roll_forces(
                obs,
                [kin.foot_point(side, along[side]) for side in range(2)],
                np.array([0.0, 0.0, 1.0]),
                self.roll_kp,
                self.roll_kd,
            )
            if delta:
                tau = tau + support_torques(kin, [[0.0, 0.0, delta], [0.0, 0.0, -delta]], along)
        state["torques"] = np.asarray(tau)  # diagnostics, as the Raibert hopper's
        legs, state["qp_feasible"] = self.leg_tension_list(tau)
        self._advance(state)
        return self.action_list(legs + self._tail_tensions(p, pitch, rate))

    def _tail_tensions(self, p: dict[str, float], pitch: float, rate: float) -> list[float]:
        """Tail (upper, lower) tensions (N): co-contraction plus the pitch moment (``KangarooController.tail_tensions``,
        the upper wire pitching the torso nose-up)."""
        moment = p["tail_kp"] * (p["pitch_target"] - pitch) - p["tail_kd"] * rate  # N m on the torso, nose-up
        return self.tail_tension_list(moment, p["tail_tension"])
