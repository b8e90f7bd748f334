"""The paper's scripted motions as policies: the single jump ([P] §VI-A) and the legs-and-tail sit ([P] §VI-C).

Both re-solve the torque-to-tension QP of [P] §III-B (``kangaroo_gym.allocation.TensionAllocator``) at every
control step on the controller's own model, posed from the observation, so that the commanded joint torques stay
constant while the posture (and with it the moment arms) changes, as in the model's single-jump replica
(``kangaroo_gym.experiments.single_jump``, ``resolve_qp=True``).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from ..allocation import TensionAllocator
from .base import KangarooController
from .posture import STANDING_POSTURE, joint_pd, support_torques

PAPER_JUMP_TORQUES = (9.6, 19.2, 1.4)  # N m hip, knee, ankle extension, [P] §VI-A
PAPER_JUMP_CAP = 145.0  # N, [P] §VI-A
PAPER_HIGH_JUMP_CAP = 190.0  # N, [P] §VI-A "high jump"
PAPER_PUSH_TIME = 0.3  # s, [P] §VI-A
PRETENSION = 10.0  # N, [P] §VI-A
PAPER_SIT_TORQUES = (9.0, 18.0, 2.0)  # N m, [P] §VI-C
PAPER_SIT_TAIL_LEAN = (40.0, 30.0)  # N upper, lower, [P] §VI-C "leaning on it"
PAPER_SIT_TAIL_LEAP = (25.0, 25.0)  # N, [P] §VI-C
PAPER_SIT_TAIL_SIT = (15.0, 15.0)  # N, [P] §VI-C, 1 s after the leap

#: Tuned "max" jump (sweep in docs/baseline.md): the paper's torque direction scaled up until the apex stops
#: growing, at the wire module's 500 N limit. From a scale of 4 the torques are beyond what the wires give in every
#: posture of the push, so the QP answers with its bounded least squares (tensions within 10..500 N, the torque
#: direction only approximated); the apex saturates at about 0.39 m from a scale of 6.
MAX_JUMP_SCALE = 6.0
MAX_JUMP_CAP = 500.0
MAX_JUMP_PUSH_TIME = 0.2


class ScriptedJump(KangarooController):
    """Constant joint torques through the QP for ``push_time``, then a landing (or the paper's 10 N release).

    Phases (``state["phase"]``): ``"wait"`` (every leg wire at the pretension, for ``start_time``), ``"push"``
    (constant ``torques`` on both legs, QP re-solved each step with the ``max_tension`` cap), then either
    ``"release"`` (``landing=False``: every wire back to the pretension, the paper's protocol, [P] §VI-A) or
    ``"flight"`` / ``"landing"`` (``landing=True``: joint PD towards ``landing_posture`` in the air, then PD plus
    weight support on the feet once they touch).

    Args:
        env: the Jump env (any kangaroo env).
        torques: hip, knee, ankle extension torques (N m) of the push, the same on both legs.
        max_tension: QP cap (N) during the push: 145 N in the paper, 190 N for its high jump.
        push_time: push duration (s).
        start_time: time (s) at the pretension before the push.
        pretension: tension (N) of every wire outside the push; also the QP's lower bound (so that no wire goes
            slack mid-push: the min-norm QP always leaves one wire at its lower bound).
        landing: False = the paper's protocol (release to the pretension); True = a landing controller.
        landing_posture, landing_kp, landing_kd: joint target (rad), gains (N m/rad, N m s/rad) of the landing.
        contact_threshold: foot touch force (N) that counts as touchdown.
    """

    PHASES = ("wait", "push", "release", "flight", "landing")

    def __init__(self, env: gym.Env, torques=PAPER_JUMP_TORQUES, max_tension: float = PAPER_JUMP_CAP,
                 push_time: float = PAPER_PUSH_TIME, start_time: float = 0.0, pretension: float = PRETENSION,
                 landing: bool = False, landing_posture=tuple(STANDING_POSTURE), landing_kp=(60.0, 60.0, 8.0),
                 landing_kd=(3.0, 3.0, 0.3), contact_threshold: float = 20.0):
        super().__init__(env, max_tension=max_tension, min_tension=pretension)
        self.torques = np.tile(np.asarray(torques, float), 2)
        self.push_time = float(push_time)
        self.start_time = float(start_time)
        self.pretension = float(pretension)
        self.landing = bool(landing)
        self.landing_posture = np.asarray(landing_posture, float)
        self.landing_kp = np.asarray(landing_kp, float)
        self.landing_kd = np.asarray(landing_kd, float)
        self.contact_threshold = float(contact_threshold)
        # Outside the push the landing controller may use the whole module range.
        self._landing_allocator = TensionAllocator(4, pretension, self.env_max_tension)

    @classmethod
    def paper(cls, env: gym.Env, **kwargs) -> "ScriptedJump":
        """The paper's single jump: 9.6 / 19.2 / 1.4 N m, 145 N cap, 0.3 s, then back to 10 N ([P] §VI-A)."""
        return cls(env, **kwargs)

    @classmethod
    def max(cls, env: gym.Env, **kwargs) -> "ScriptedJump":
        """The tuned high jump: the paper's torque direction scaled by MAX_JUMP_SCALE at 500 N, with a landing."""
        options = dict(torques=tuple(MAX_JUMP_SCALE * np.asarray(PAPER_JUMP_TORQUES)), max_tension=MAX_JUMP_CAP,
                       push_time=MAX_JUMP_PUSH_TIME, landing=True)
        options.update(kwargs)
        return cls(env, **options)

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        t = state["t"]
        kin = self.kin
        kin.pose(obs)
        tensions = np.full(10, self.pretension)
        if t < self.start_time - 1e-9:
            self._set_phase(state, "wait")
        elif t < self.start_time + self.push_time - 1e-9:
            self._set_phase(state, "push")
            tensions[:8], state["qp_feasible"] = self.leg_tensions(self.torques)
        elif not self.landing:
            self._set_phase(state, "release")
        else:
            touching = float(np.sum(self.reader(obs, "foot_contact"))) > self.contact_threshold
            if state["phase"] == "push":
                self._set_phase(state, "flight")
            if state["phase"] == "flight" and touching and state["phase_time"] > 0.05:
                self._set_phase(state, "landing")
            tau = joint_pd(kin, self.landing_posture, self.landing_kp, self.landing_kd)
            if state["phase"] == "landing":
                tau += support_torques(kin, [0.0, 0.0, 0.5 * self.mass * self.gravity], 0.0)
            tensions[:8], state["qp_feasible"] = self.leg_tensions(tau, self._landing_allocator)
        self._advance(state)
        return self.tension_to_action(tensions)


class ScriptedTailSit(KangarooController):
    """The paper's legs-and-tail schedule ([P] §VI-C), every step an argument.

    Phases: ``"lean"`` (tail ``tail_lean`` N, legs at the pretension, for ``lean_time``), ``"leap"`` (legs
    ``leg_torques`` through the QP at ``max_tension``, tail ``tail_leap``, for ``leap_time``), ``"sit"`` (legs
    ``sit_mode``, tail ``tail_leap``) until ``sit_delay`` after the leap began, then ``"settle"`` (tail
    ``tail_sit``).

    ``sit_mode``: ``"pretension"`` (the paper: the wires go back to 10 N) or ``"hold"`` (joint PD towards
    ``sit_posture`` plus weight support, the adaptation for a robot that is not hung in belts).
    """

    PHASES = ("lean", "leap", "sit", "settle")

    def __init__(self, env: gym.Env, leg_torques=PAPER_SIT_TORQUES, max_tension: float = PAPER_JUMP_CAP,
                 tail_lean=PAPER_SIT_TAIL_LEAN, tail_leap=PAPER_SIT_TAIL_LEAP, tail_sit=PAPER_SIT_TAIL_SIT,
                 lean_time: float = 0.0, leap_time: float = PAPER_PUSH_TIME, sit_delay: float = 1.0,
                 pretension: float = PRETENSION, sit_mode: str = "pretension", sit_posture=tuple(STANDING_POSTURE),
                 sit_kp=(60.0, 60.0, 8.0), sit_kd=(3.0, 3.0, 0.3), sit_support: float = 0.6):
        super().__init__(env, max_tension=max_tension, min_tension=pretension)
        if sit_mode not in ("pretension", "hold"):
            raise ValueError(f"sit_mode must be 'pretension' or 'hold', got {sit_mode!r}")
        self.leg_torques = np.tile(np.asarray(leg_torques, float), 2)
        self.tail_lean = np.asarray(tail_lean, float)
        self.tail_leap = np.asarray(tail_leap, float)
        self.tail_sit = np.asarray(tail_sit, float)
        self.lean_time, self.leap_time, self.sit_delay = float(lean_time), float(leap_time), float(sit_delay)
        self.pretension = float(pretension)
        self.sit_mode = sit_mode
        self.sit_posture = np.asarray(sit_posture, float)
        self.sit_kp, self.sit_kd = np.asarray(sit_kp, float), np.asarray(sit_kd, float)
        self.sit_support = float(sit_support)
        self._hold_allocator = TensionAllocator(4, pretension, self.env_max_tension)

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        t = state["t"]
        self.kin.pose(obs)
        tensions = np.full(10, self.pretension)
        t_leap = self.lean_time
        if t < t_leap - 1e-9:
            self._set_phase(state, "lean")
            tensions[8:] = self.tail_lean
        elif t < t_leap + self.leap_time - 1e-9:
            self._set_phase(state, "leap")
            tensions[:8], state["qp_feasible"] = self.leg_tensions(self.leg_torques)
            tensions[8:] = self.tail_leap
        else:
            settled = t >= t_leap + self.sit_delay - 1e-9
            self._set_phase(state, "settle" if settled else "sit")
            tensions[8:] = self.tail_sit if settled else self.tail_leap
            if self.sit_mode == "hold":
                tau = joint_pd(self.kin, self.sit_posture, self.sit_kp, self.sit_kd)
                tau += support_torques(self.kin, [0.0, 0.0, 0.5 * self.sit_support * self.mass * self.gravity], 0.0)
                tensions[:8], state["qp_feasible"] = self.leg_tensions(tau, self._hold_allocator)
        self._advance(state)
        return self.tension_to_action(tensions)
