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

from .. import robot
from .base import PLANNING_MAX_TENSION, SWING_TORQUE_LIMIT, KangarooController
from .posture import (STANDING_POSTURE, balance_torques, cop_under_com, joint_pd, push_through_com_torques,
                      support_torques)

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


def _rate_limited(controller: KangarooController, tensions: np.ndarray, state: dict[str, Any],
                  limit: float | None) -> np.ndarray:
    """``tensions`` (10,) N with each wire's change since the last command bounded by ``limit`` N (None = as they
    are). The first command of an episode starts from the env's reset command, action 0 (the neutral tensions).

    -v1: a wire is a stiff cable on a drum whose rotor weighs 2.5 kg along the wire, a ~40 Hz mode damped at
    about 0.1 of critical: a step of the commanded tension overshoots by ~70 % in the delivered one, so a jump from
    10 to 450 N delivers ~770 N, the rated load. A bounded change per control step keeps the overshoot small."""
    if limit is None:
        return tensions
    last = state.get("last_tensions")
    if last is None:
        last = np.asarray(controller._base_env.neutral_tension, float)
    out = last + np.minimum(np.maximum(tensions - last, -limit), limit)  # np.clip's answer
    state["last_tensions"] = out
    return out


#: -v1 preset of ``ScriptedJump.land`` (on top of the -v0 one, which stays as it was for the -v0 ids). Why the -v0
#: settings fail on -v1 (0/10 on seeds 0-9: every episode falls and overloads a wire, 12 overloaded steps and a 1.3 kN
#: largest delivered tension on average): after the landing the
#: balance asks for more ankle torque than the gastrocnemius gives (it also extends the hip, and the QP's least-squares
#: fallback then co-contracts the tibialis against it), so the centre of mass creeps forward over the toes and the
#: robot falls ~1 s later; the pull-only wires on 2.5 kg rotors go slack at the 10 N pretension and snap taut; a step
#: of the command overshoots ~70 % in the delivered tension (the rotor-cable mode, ~40 Hz at 0.1 damping); and the
#: touchdown's impact adds ~300 N on top of what is commanded. The preset: a centre-of-mass servo in the balance
#: (``landing_com_kp``, ``landing_com_kd``), the feet placed in the air for a stop (Raibert's CG print, leg 0.5 m, flat
#: foot), a 30 N pretension, commands that change by at most 100 N per control step and by 15 N in the first 50 ms
#: after the touchdown, and a slightly shorter push (2 body weights for 0.13 s: a 0.12-0.14 s flight, 7 cm apex).
#: Tuned on seeds 100-135 (36/36, largest delivered tension 627 N); held out, seeds 0-9: 10/10, 598 N at most.
V1_LAND = dict(push_time=0.13, pretension=30.0, landing_kd=(3.0, 3.0, 0.6), landing_com_kp=1.0, landing_com_kd=0.5,
               foot_placement=True, landing_foot_pitch=0.0, landing_leg_length=0.5, tension_rate_limit=100.0,
               touchdown_rate_limit=15.0, touchdown_time=0.05)


class ScriptedJump(KangarooController):
    """Constant joint torques through the QP for ``push_time``, then a landing (or the paper's 10 N release).

    Phases (``state["phase"]``): ``"wait"`` (every leg wire at the pretension, for ``start_time``), ``"push"``
    (constant ``torques`` on both legs, QP re-solved each step with the ``max_tension`` cap), then either
    ``"release"`` (``landing=False``: every wire back to the pretension, the paper's protocol, [P] §VI-A) or
    ``"flight"`` / ``"landing"`` (``landing=True``: joint PD towards ``landing_posture`` in the air, then
    ``posture.balance_torques`` once the feet touch: weight support with the centre of pressure under the COM, the
    PD and a hip pitch servo).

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
        push_force: None = push with the constant joint ``torques``; a number = push with a ground force of that many
            body weights (both feet together), directed from each foot's centre of pressure (under the COM, clipped
            to the sole) to the COM, so that it accelerates the COM without pitching the robot (``torques`` unused).
        tail_tension: tension (N) of both tail wires throughout; None = the pretension.
        foot_placement: in flight, place the feet by Raibert's CG-print for a stop (``x_f = v T/2 + k v`` ahead of
            the COM, ``landing_time`` T s, ``landing_speed_gain`` k s, virtual leg ``landing_leg_length`` m, foot at
            ``landing_foot_pitch`` rad) instead of the fixed ``landing_posture``: the push leaves the robot moving
            forward at 0.7-0.9 m/s.
        landing_com_kp, landing_com_kd: centre-of-mass servo of the balance after touchdown (1, s; 0 = off, the -v0
            balance): the centre of pressure goes ``kp (x - x_ref) + kd v`` beyond the point under the COM, x_ref
            ``landing_cop`` m ahead of the ankles (``_com_balance``).
        tension_rate_limit: largest change (N) of any commanded tension per control step, from the reset's neutral
            command on (None = unbounded, -v0); ``touchdown_rate_limit``: the same for the first ``touchdown_time``
            s of the landing phase (-v1 presets: ``V1_LAND``).
    """

    PHASES = ("wait", "push", "release", "flight", "landing")

    def __init__(self, env: gym.Env, torques=PAPER_JUMP_TORQUES, max_tension: float = PAPER_JUMP_CAP,
                 push_time: float = PAPER_PUSH_TIME, start_time: float = 0.0, pretension: float = PRETENSION,
                 landing: bool = False, landing_posture=tuple(STANDING_POSTURE), landing_kp=(60.0, 60.0, 8.0),
                 landing_kd=(3.0, 3.0, 0.3), contact_threshold: float = 20.0, foot_placement: bool = True,
                 landing_time: float = 0.25, landing_speed_gain: float = 0.1, landing_leg_length: float = 0.55,
                 landing_foot_pitch: float = -0.2, push_force: float | None = None, tail_tension: float | None = None,
                 landing_com_kp: float = 0.0, landing_com_kd: float = 0.0, landing_cop: float = 0.05,
                 tension_rate_limit: float | None = None, touchdown_rate_limit: float | None = None,
                 touchdown_time: float = 0.1):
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
        self.foot_placement = bool(foot_placement)
        self.push_force = None if push_force is None else float(push_force)
        self.tail_tension = self.pretension if tail_tension is None else float(tail_tension)
        self.landing_time = float(landing_time)
        self.landing_speed_gain = float(landing_speed_gain)
        self.landing_leg_length = float(landing_leg_length)
        self.landing_foot_pitch = float(landing_foot_pitch)
        self.landing_com_kp, self.landing_com_kd = float(landing_com_kp), float(landing_com_kd)
        self.landing_cop = float(landing_cop)
        self.tension_rate_limit = None if tension_rate_limit is None else float(tension_rate_limit)
        self.touchdown_rate_limit = None if touchdown_rate_limit is None else float(touchdown_rate_limit)
        self.touchdown_time = float(touchdown_time)
        self._swing_limit = np.tile(SWING_TORQUE_LIMIT, 2)  # N m, within what the wires give
        # Outside the push the landing controller may use the whole module range.
        self._landing_allocator = self.make_allocator(pretension, self.env_max_tension)

    @classmethod
    def paper(cls, env: gym.Env, **kwargs) -> "ScriptedJump":
        """The paper's single jump: 9.6 / 19.2 / 1.4 N m, 145 N cap, 0.3 s, then back to 10 N ([P] §VI-A)."""
        return cls(env, **kwargs)

    @classmethod
    def land(cls, env: gym.Env, **kwargs) -> "ScriptedJump":
        """A low jump that lands and comes to rest (the Jump task's success): 2 body weights through the COM for
        0.15 s, then joint PD to the standing posture in the air and standing balance after touchdown; on a -v1 env
        with the ``V1_LAND`` preset on top."""
        options = dict(push_force=2.0, push_time=0.15, max_tension=500.0, landing=True, foot_placement=False,
                       landing_kd=(3.0, 3.0, 0.5), contact_threshold=30.0, tail_tension=20.0)
        if getattr(env.unwrapped, "version", "v0") != "v0":
            options.update(V1_LAND)
        options.update(kwargs)
        return cls(env, **options)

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
        tensions[8:] = self.tail_tension
        if t < self.start_time - 1e-9:
            self._set_phase(state, "wait")
        elif t < self.start_time + self.push_time - 1e-9:
            self._set_phase(state, "push")
            if self.push_force is None:
                torques = self.torques
            else:
                torques = push_through_com_torques(kin, self.push_force * self.mass * self.gravity)
            tensions[:8], state["qp_feasible"] = self.leg_tensions(torques)
        elif not self.landing:
            self._set_phase(state, "release")
        else:
            touching = float(sum(self.reader(obs, "foot_contact").tolist())) > self.contact_threshold
            if state["phase"] == "push":
                self._set_phase(state, "flight")
            if state["phase"] == "flight" and touching and state["phase_time"] > 0.05:
                self._set_phase(state, "landing")
            if state["phase"] == "landing":
                pitch, rate = self.reader.scalar(obs, "torso_pitch"), self.reader.scalar(obs, "torso_pitch_rate")
                if self.landing_com_kp or self.landing_com_kd:
                    tau = self._com_balance(pitch, rate)
                else:
                    tau = balance_torques(kin, pitch, rate, self.landing_posture, self.landing_kp, self.landing_kd)
            elif self.foot_placement:
                # Raibert's CG-print with target speed 0: feet ahead of the COM by v T / 2 + k v, to stop on landing.
                com, v = kin.com(), kin.com_velocity()[0]
                x_f = float(min(max(v * self.landing_time / 2.0 + self.landing_speed_gain * v, -0.3), 0.3))
                z_f = -float(np.sqrt(max(self.landing_leg_length ** 2 - x_f ** 2, 0.01)))
                target = kin.legs_ik((com[0] + x_f, com[2] + z_f), 0.03, self.landing_foot_pitch)
                tau = np.minimum(np.maximum(joint_pd(kin, target, self.landing_kp, self.landing_kd),
                                            -self._swing_limit), self._swing_limit)
            else:
                tau = joint_pd(kin, self.landing_posture, self.landing_kp, self.landing_kd)
            tensions[:8], state["qp_feasible"] = self.leg_tensions(tau, self._landing_allocator)
        limit = self.tension_rate_limit
        if (self.touchdown_rate_limit is not None and state["phase"] == "landing"
                and state["phase_time"] < self.touchdown_time - 1e-9):
            limit = self.touchdown_rate_limit
        tensions = _rate_limited(self, tensions, state, limit)
        self._advance(state)
        return self.tension_to_action(tensions)

    def _com_balance(self, pitch: float, rate: float) -> np.ndarray:
        """``posture.balance_torques`` with a centre-of-mass servo: each foot's centre of pressure is placed
        ``landing_com_kp (x - x_ref) + landing_com_kd v`` beyond the point under the COM (x, v: the COM's forward
        position and speed; x_ref: ``landing_cop`` m ahead of the mean ankle), so that the ground force pushes the
        COM back over the feet instead of only following it (a linear inverted pendulum's CoP feedback)."""
        kin = self.kin
        ankle = 0.5 * (kin.foot_point(0, 0.0)[0] + kin.foot_point(1, 0.0)[0])
        x, v = float(kin.com()[0]), float(kin.com_velocity()[0])
        offset = self.landing_com_kp * (x - ankle - self.landing_cop) + self.landing_com_kd * v
        along = [cop_under_com(kin, side, offset) for side in range(2)]
        tau = support_torques(kin, [0.0, 0.0, 0.5 * self.mass * self.gravity], along)
        tau += joint_pd(kin, self.landing_posture, self.landing_kp, self.landing_kd)
        tau[[0, 3]] += 100.0 * (float(robot.STANDING_PITCH) - pitch) - 10.0 * rate  # balance_torques' hip servo
        return tau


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
V1_SIT = dict(keyframes=((-0.856, -1.864, -0.389, 30.0, 131.0), (-0.675, -2.027, 0.002, 31.249, 124.117),
                         (-0.66, -1.652, -0.418, 55.769, 99.344)),
              keyframe_times=(0.15, 1.1, 2.2), pretension=30.0, crouch_kp=(50.71, 50.71, 9.51),
              crouch_kd=(3.344, 3.344, 0.418), tension_rate_limit=80.6)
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

    def __init__(self, env: gym.Env, leg_torques=PAPER_SIT_TORQUES, max_tension: float = PAPER_JUMP_CAP,
                 tail_lean=PAPER_SIT_TAIL_LEAN, tail_leap=PAPER_SIT_TAIL_LEAP, tail_sit=PAPER_SIT_TAIL_SIT,
                 lean_time: float = 0.0, leap_time: float = PAPER_PUSH_TIME, sit_delay: float = 1.0,
                 pretension: float = PRETENSION, sit_mode: str = "pretension", sit_posture=tuple(STANDING_POSTURE),
                 sit_kp=(60.0, 60.0, 8.0), sit_kd=(3.0, 3.0, 0.3), sit_support: float = 0.6,
                 keyframes=None, keyframe_times=SIT_KEYFRAME_TIMES, crouch_kp=(80.0, 80.0, 15.0),
                 crouch_kd=(4.0, 4.0, 0.5), crouch_pitch_target: float = SIT_PITCH_TARGET,
                 crouch_pitch_kp: float = SIT_PITCH_KP, cop_range=(-0.03, 0.06), roll_kp: float = 4000.0,
                 roll_kd: float = 400.0, tension_rate_limit: float | None = None):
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
    def adapted(cls, env: gym.Env, **kwargs) -> "ScriptedTailSit":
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
        tensions = _rate_limited(self, tensions, state, self.tension_rate_limit)
        self._advance(state)
        return self.tension_to_action(tensions)
