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

from .. import robot, wire_module
from .base import SWING_TORQUE_LIMIT, KangarooController
from .posture import (
    STANDING_POSTURE,
    balance_torques,
    cop_under_com,
    joint_pd,
    push_through_com_torques,
    support_torques,
)

PAPER_JUMP_TORQUES = (9.6, 19.2, 1.4)  # N m hip, knee, ankle extension, [P] §VI-A
PAPER_JUMP_CAP = 145.0  # N, [P] §VI-A
PAPER_HIGH_JUMP_CAP = 190.0  # N, [P] §VI-A "high jump"
PAPER_PUSH_TIME = 0.3  # s, [P] §VI-A
PRETENSION = wire_module.PRETENSION  # N, [P] §VI-A

#: Tuned "max" jump (sweep in docs/baseline.md): the paper's torque direction scaled up until the apex stops
#: growing, at the wire module's 500 N limit. From a scale of 4 the torques are beyond what the wires give in every
#: posture of the push, so the QP answers with its bounded least squares (tensions within 10..500 N, the torque
#: direction only approximated); the apex saturates at about 0.39 m from a scale of 6.
MAX_JUMP_SCALE = 6.0
MAX_JUMP_CAP = 500.0
MAX_JUMP_PUSH_TIME = 0.2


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
V1_LAND = dict(
    push_time=0.13,
    pretension=30.0,
    landing_kd=(3.0, 3.0, 0.6),
    landing_com_kp=1.0,
    landing_com_kd=0.5,
    foot_placement=True,
    landing_foot_pitch=0.0,
    landing_leg_length=0.5,
    tension_rate_limit=100.0,
    touchdown_rate_limit=15.0,
    touchdown_time=0.05,
)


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

    def __init__(
        self,
        env: gym.Env,
        torques=PAPER_JUMP_TORQUES,
        max_tension: float = PAPER_JUMP_CAP,
        push_time: float = PAPER_PUSH_TIME,
        start_time: float = 0.0,
        pretension: float = PRETENSION,
        landing: bool = False,
        landing_posture=tuple(STANDING_POSTURE),
        landing_kp=(60.0, 60.0, 8.0),
        landing_kd=(3.0, 3.0, 0.3),
        contact_threshold: float = 20.0,
        foot_placement: bool = True,
        landing_time: float = 0.25,
        landing_speed_gain: float = 0.1,
        landing_leg_length: float = 0.55,
        landing_foot_pitch: float = -0.2,
        push_force: float | None = None,
        tail_tension: float | None = None,
        landing_com_kp: float = 0.0,
        landing_com_kd: float = 0.0,
        landing_cop: float = 0.05,
        tension_rate_limit: float | None = None,
        touchdown_rate_limit: float | None = None,
        touchdown_time: float = 0.1,
    ):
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
    def paper(cls, env: gym.Env, **kwargs) -> ScriptedJump:
        """The paper's single jump: 9.6 / 19.2 / 1.4 N m, 145 N cap, 0.3 s, then back to 10 N ([P] §VI-A)."""
        return cls(env, **kwargs)

    @classmethod
    def land(cls, env: gym.Env, **kwargs) -> ScriptedJump:
        """A low jump that lands and comes to rest (the Jump task's success): 2 body weights through the COM for
        0.15 s, then joint PD to the standing posture in the air and standing balance after touchdown; on a -v1 env
        with the ``V1_LAND`` preset on top."""
        options = dict(
            push_force=2.0,
            push_time=0.15,
            max_tension=500.0,
            landing=True,
            foot_placement=False,
            landing_kd=(3.0, 3.0, 0.5),
            contact_threshold=30.0,
            tail_tension=20.0,
        )
        if getattr(env.unwrapped, "version", "v0") != "v0":
            options.update(V1_LAND)
        options.update(kwargs)
        return cls(env, **options)

    @classmethod
    def max(cls, env: gym.Env, **kwargs) -> ScriptedJump:
        """The tuned high jump: the paper's torque direction scaled by MAX_JUMP_SCALE at 500 N, with a landing."""
        options = dict(
            torques=tuple(MAX_JUMP_SCALE * np.asarray(PAPER_JUMP_TORQUES)),
            max_tension=MAX_JUMP_CAP,
            push_time=MAX_JUMP_PUSH_TIME,
            landing=True,
        )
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
                z_f = -float(np.sqrt(max(self.landing_leg_length**2 - x_f**2, 0.01)))
                target = kin.legs_ik((com[0] + x_f, com[2] + z_f), 0.03, self.landing_foot_pitch)
                tau = np.minimum(
                    np.maximum(joint_pd(kin, target, self.landing_kp, self.landing_kd), -self._swing_limit),
                    self._swing_limit,
                )
            else:
                tau = joint_pd(kin, self.landing_posture, self.landing_kp, self.landing_kd)
            tensions[:8], state["qp_feasible"] = self.leg_tensions(tau, self._landing_allocator)
        limit = self.tension_rate_limit
        if (
            self.touchdown_rate_limit is not None
            and state["phase"] == "landing"
            and state["phase_time"] < self.touchdown_time - 1e-9
        ):
            limit = self.touchdown_rate_limit
        tensions = self.rate_limited(tensions, state, limit)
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
