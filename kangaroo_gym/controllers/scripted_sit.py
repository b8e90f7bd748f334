"""Scripted tail sit: the paper's legs-and-tail schedule ([P] §VI-C) and the adapted crouch onto the tail that
succeeds on the model (``ScriptedTailSit.paper`` / ``.adapted``), with their -v0 and -v1 presets."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from ..wire_module import PRETENSION
from .base import PLANNING_MAX_TENSION, KangarooController
from .posture import (
    STANDING_POSTURE,
    cop_under_com,
    joint_pd,
    support_torques,
)
from .scripted import PAPER_JUMP_CAP, PAPER_PUSH_TIME

PAPER_SIT_TORQUES = (9.0, 18.0, 2.0)  # N m, [P] §VI-C
PAPER_SIT_TAIL_LEAN = (40.0, 30.0)  # N upper, lower, [P] §VI-C "leaning on it"
PAPER_SIT_TAIL_LEAP = (25.0, 25.0)  # N, [P] §VI-C
PAPER_SIT_TAIL_SIT = (15.0, 15.0)  # N, [P] §VI-C, 1 s after the leap

#: The adapted sit ([P] §VI-C's schedule does not work on a robot that is not hung in belts, docs/baseline.md): a
#: slow crouch onto the tail through three keyframes (time s, hip/knee/ankle rad, tail upper/lower N), found by a
#: cross-entropy search on KangarooTailSit-v0 (docs/baseline.md). Between keyframes the targets move by a smoothstep.
SIT_KEYFRAME_TIMES = (0.15, 0.4, 1.0)
SIT_KEYFRAMES = (
    (-0.753, -1.594, -0.199, 39.8, 192.4),  # 0.15 s: hip and knee flex, ankle towards flat; tail pulled down hard
    (-0.533, -1.908, -0.052, 38.0, 52.1),  # 0.40 s: deeper knee, hip back; tail relaxed onto the floor
    (-0.558, -1.695, 0.112, 52.0, 88.0),  # 1.00 s and after: the sitting posture, tail stiffened by co-contraction
)
#: -v1 preset of ``ScriptedTailSit.adapted`` (the -v0 one, above, stays as it was for the -v0 ids). Why the -v0 crouch
#: fails on -v1 (0/10 on seeds 0-9, 22 overloaded steps per episode, peak contact 2.2 kN): the first keyframe pulls
#: the tail down with 192 N, so it lies on its lower stops, rigid, when its tip meets the floor at 0.43 s as the torso
#: pitches up (a one-physics-step 2.1 kN tail strike, 1.6 N s); at 1.0 s the torso sits onto that rigid tail (1.2-1.3 kN
#: over 4 ms, tail joints 2-4 driven into their stops); then it rocks back onto the tail, both feet in the air for
#: half a second, the legs' wires go slack and snap taut (1.0-1.5 kN, overloads) and the feet slam down (1.2-1.7
#: kN). The preset: the same three-keyframe crouch, re-searched on -v1 (cross-entropy, tuning seeds 100-119) with a
#: softer tail pull (131 N) reached later, a slower second phase (1.1 s and 2.2 s), softer joint PD, a 30 N
#: pretension and commands changing by at most ~80 N per control step. It overloads no wire (largest delivered
#: tension ~500 N) and holds the sit, but its peak contact stays above the task's 400 N on every seed: the reset's
#: own settle onto the hard floor (the first 20 ms, with any action) and 0.5 ms tail-tip taps against the hard stops
#: (docs/baseline.md).
V1_SIT = dict(
    keyframes=(
        (-0.856, -1.864, -0.389, 30.0, 131.0),
        (-0.675, -2.027, 0.002, 31.249, 124.117),
        (-0.66, -1.652, -0.418, 55.769, 99.344),
    ),
    keyframe_times=(0.15, 1.1, 2.2),
    pretension=30.0,
    crouch_kp=(50.71, 50.71, 9.51),
    crouch_kd=(3.344, 3.344, 0.418),
    tension_rate_limit=80.6,
)
SIT_PITCH_TARGET = 0.2  # rad
SIT_PITCH_KP = 110.6  # N m/rad, with 0.1 x that in N m s/rad


class ScriptedTailSit(KangarooController):
    """The paper's legs-and-tail schedule ([P] §VI-C), every step an argument.

    Phases: ``"lean"`` (tail ``tail_lean`` N, legs at the pretension, for ``lean_time``), ``"leap"`` (legs
    ``leg_torques`` through the QP at ``max_tension``, tail ``tail_leap``, for ``leap_time``), ``"sit"`` (legs
    ``sit_mode``, tail ``tail_leap``) until ``sit_delay`` after the leap began, then ``"settle"`` (tail
    ``tail_sit``).

    ``sit_mode``: ``"pretension"`` (the paper: the wires go back to 10 N) or ``"hold"`` (joint PD towards
    ``sit_posture`` plus weight support, the adaptation for a robot that is not hung in belts).

    ``roll_kp``, ``roll_kd`` (N m/rad, N m s/rad; the keyframe crouch, 3D only): a roll servo, the two feet
    carrying unequal shares of the weight (``KangarooController.roll_forces``). Without it KangarooTailSit3D sits
    and then falls sideways at 1.7-1.9 s (0/10); the gains are high because the tail carries ~60 % of the weight, so
    the servo acts through what is left on the feet: 400 / 40 held 2 of 3 seeds, 1500 / 150 7/10, 4000 / 400
    9/10 on seeds 0-9 and 20/30 on seeds 0-29 (the failures sit still on one foot and the tail, the other foot
    lifted, its ankle driven to its -1.2 rad stop; bounding the force difference at 0.25 or 0.4 body weights makes
    every seed fall, and so does dropping the servo while a foot is off the floor: 9-10/30).

    ``tension_rate_limit``: largest change (N) of any commanded tension per control step (None = unbounded, -v0);
    ``adapted`` on a -v1 env uses ``V1_SIT``.
    """

    PHASES = ("lean", "leap", "sit", "settle", "crouch", "hold")

    def __init__(
        self,
        env: gym.Env,
        leg_torques=PAPER_SIT_TORQUES,
        max_tension: float = PAPER_JUMP_CAP,
        tail_lean=PAPER_SIT_TAIL_LEAN,
        tail_leap=PAPER_SIT_TAIL_LEAP,
        tail_sit=PAPER_SIT_TAIL_SIT,
        lean_time: float = 0.0,
        leap_time: float = PAPER_PUSH_TIME,
        sit_delay: float = 1.0,
        pretension: float = PRETENSION,
        sit_mode: str = "pretension",
        sit_posture=tuple(STANDING_POSTURE),
        sit_kp=(60.0, 60.0, 8.0),
        sit_kd=(3.0, 3.0, 0.3),
        sit_support: float = 0.6,
        keyframes=None,
        keyframe_times=SIT_KEYFRAME_TIMES,
        crouch_kp=(80.0, 80.0, 15.0),
        crouch_kd=(4.0, 4.0, 0.5),
        crouch_pitch_target: float = SIT_PITCH_TARGET,
        crouch_pitch_kp: float = SIT_PITCH_KP,
        cop_range=(-0.03, 0.06),
        roll_kp: float = 4000.0,
        roll_kd: float = 400.0,
        tension_rate_limit: float | None = None,
    ):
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
        self._hold_allocator = self.make_allocator(pretension, self.env_max_tension)
        self.keyframes = None if keyframes is None else np.asarray(keyframes, float).reshape(-1, 5)
        self.keyframe_times = np.asarray(keyframe_times, float)
        if self.keyframes is not None and len(self.keyframes) != len(self.keyframe_times):
            raise ValueError("need one keyframe time per keyframe")
        self.crouch_kp, self.crouch_kd = np.asarray(crouch_kp, float), np.asarray(crouch_kd, float)
        self.crouch_pitch_target, self.crouch_pitch_kp = float(crouch_pitch_target), float(crouch_pitch_kp)
        self.cop_range = (float(cop_range[0]), float(cop_range[1]))
        self.roll_kp, self.roll_kd = float(roll_kp), float(roll_kd)
        self.tension_rate_limit = None if tension_rate_limit is None else float(tension_rate_limit)
        self._start = np.r_[STANDING_POSTURE, pretension, pretension]

    @classmethod
    def adapted(cls, env: gym.Env, **kwargs) -> ScriptedTailSit:
        """The crouch onto the tail that meets TailSit's success rule on -v0 (``SIT_KEYFRAMES``, docs/baseline.md);
        on -v1 the ``V1_SIT`` preset (which does not meet it: see there)."""
        options = dict(keyframes=SIT_KEYFRAMES, max_tension=PLANNING_MAX_TENSION)
        if getattr(env.unwrapped, "version", "v0") != "v0":
            options.update(V1_SIT)
        options.update(kwargs)
        return cls(env, **options)

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        if self.keyframes is not None:
            return self._crouch(obs, state)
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

    def _crouch(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        """Keyframe crouch: joint PD to the interpolated targets, weight support with the centre of pressure under
        the COM (within ``cop_range`` of the ankle, what the ankle can hold), hip pitch servo, keyframe tail."""
        t = state["t"]
        kin = self.kin
        kin.pose(obs)
        times, frames = self.keyframe_times, self.keyframes
        j = int(np.searchsorted(times, t))
        if j == 0:
            a, prev, cur = t / times[0], self._start, frames[0]
        elif j >= len(times):
            a, prev, cur = 1.0, frames[-1], frames[-1]
        else:
            a, prev, cur = (t - times[j - 1]) / (times[j] - times[j - 1]), frames[j - 1], frames[j]
        a = a * a * (3.0 - 2.0 * a)
        x = prev + (cur - prev) * a
        self._set_phase(state, "crouch" if t < times[-1] else "hold")
        along = [min(max(cop_under_com(kin, side), self.cop_range[0]), self.cop_range[1]) for side in range(2)]
        support = np.zeros((2, 3))
        support[:, 2] = 0.5 * self.mass * self.gravity
        if not kin.is_planar:
            # 3D: roll servo, the feet carrying unequal shares of the weight
            points = [kin.foot_point(side, along[side]) for side in range(2)]
            delta = self.roll_forces(obs, points, np.array([0.0, 0.0, 1.0]), self.roll_kp, self.roll_kd)
            support[0, 2] += delta
            support[1, 2] -= delta
        tau = support_torques(kin, support, along)
        tau += joint_pd(kin, x[:3], self.crouch_kp, self.crouch_kd)
        pitch, rate = self.reader.scalar(obs, "torso_pitch"), self.reader.scalar(obs, "torso_pitch_rate")
        tau[[0, 3]] += self.crouch_pitch_kp * (self.crouch_pitch_target - pitch) - 0.1 * self.crouch_pitch_kp * rate
        tensions = np.empty(10)
        tensions[:8], state["qp_feasible"] = self.leg_tensions(tau)
        tensions[8:] = x[3:5]
        tensions = self.rate_limited(tensions, state, self.tension_rate_limit)
        self._advance(state)
        return self.tension_to_action(tensions)
