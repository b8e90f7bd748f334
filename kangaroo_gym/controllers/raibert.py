"""Raibert hopping with energy shaping for the kangaroo robot (M. H. Raibert, "Legged Robots That Balance", 1986).

Both legs move in phase as one virtual leg, from the centre of mass c to the contact point p (the mean of the feet's
contact points, ``contact_along`` m ahead of the ankle: the ankle holds a ground force only with the centre of
pressure near it). Phases: ``"launch"`` (the first ``launch_time`` s: ``launch_force`` body weights from the contact
points through the COM, plus the pitch servo), then ``"flight"`` and ``"stance"``; T_s is the last stance's duration.
Touchdown: the feet's touch force exceeds ``touchdown_force`` while the COM descends; lift-off: it drops below it
while the leg extends, or the leg reaches l0 while extending (Raibert's second rule: the rotor-heavy legs otherwise
press on the floor until straight).

Stance, a virtual spring along the leg (e the unit vector p -> c, l = |c - p|, e_perp across it):

    F = [k (l0 - l) - b dl/dt + u_E] e + (M_pitch / l) e_perp,   k = m (pi / T_s*)^2,   tau = -J_p^T F / 2 per leg
    u_E = sat(K_E (E* - E)),  E = m |dc/dt|^2 / 2 + m g c_z + k (l0 - l)^2 / 2,  E* = m g (l0 + h*) + m v_x^2 / 2
    M_pitch = -k_phi (phi - phi*) - d_phi (dphi/dt - w*),   w* = w_0 + w_v v_x

u_E and w* act while the leg extends (u_E throughout the first stance); the pitch-up that w* leaves at lift-off is
undone by the flight's swing. The axial force is capped at ``axial_force_max`` body weights. In 3D a roll servo makes
the two legs push unequally along the leg (they have no abduction joint).

Flight, the CG print: the foot target relative to the COM,

    x_f = v_x T_s / 2 + k_v (v_x - v*) + x_i + x_0,      z_f = -sqrt(l_td^2 - x_f^2)

x_i the integral term (per hop ``speed_integral_gain`` times the error of the hop's mean speed), x_0 =
``placement_offset``, l_td the touchdown length (< l0: a preloaded spring). In the last ``matching_window`` s before
touchdown the target moves back and up with the COM's velocity, so that the foot lands with less of it. Inverse
kinematics (at the torso pitch predicted for touchdown) gives joint targets, tracked by a bounded joint PD.

Tail: a pitch servo ``M = -k_tail (phi - phi*) - d_tail dphi/dt`` on the torso, made by the reaction of the tail's
base joint, ``TAIL_WIRE_ARM (f_upper - f_lower)``, on top of a co-contraction of both wires.

Tensions: per leg the QP (``min_tension`` to ``max_tension``, ``flight_max_tension`` in flight). Where the wires
cannot give the stance's torques, the QP's fallback takes the nearest ground force they can give, support first
(``base.ground_force_metric``, ``cone_weights``). On -v1 caps keep the rotors' momentum from overloading the wires:
``landing_max_tension`` early in a stance, and ``overload_guard - guard_impedance v`` for a wire reeling in. The
touch sensors tell a touchdown one control step late, so with ``prelanding_time`` a cap
(``prelanding_max_tension``, else the landing's) also acts in flight once a foot is predicted to reach the floor
within that time: the lower end of its sole (heel or toe) at height z falling at v_z < 0, z + v_z T_pre < 0. With
``slack_reel_speed`` a slack leg wire (its cable length, from the own model's path and the drum's encoder, below its
rest length) is commanded at most ``env min + slack_impedance (slack_reel_speed - v)``, v its drum's reel-in speed,
so that the drum does not run onto the line and snap it taut.

v* is the observation's ``target_speed`` (at most ``speed_command_limit``). The gains are a ``RaibertGains`` preset per
env version (``PRESETS``), made by ``python -m evaluation.tune raibert`` (docs/baseline.md); what the law achieves and
where it runs out: docs/baseline.md, docs/findings.md.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import gymnasium as gym
import numpy as np

from .. import robot
from ..model import SPOOL_STORE
from .base import KangarooController, ground_force_metric
from .raibert_gains import PRESETS, RaibertGains

__all__ = ["PRESETS", "RaibertGains", "RaibertHopper"]


class RaibertHopper(KangarooController):
    """Raibert hopper for KangarooHop (the module docstring gives the control law).

    ``RaibertHopper(env)`` takes the preset of the env's version; ``preset`` names another (``PRESETS`` key, or
    None for the -v0 gains), ``gains`` gives a ``RaibertGains`` instead, and keyword arguments (the names of
    ``RaibertGains``) override single values: ``RaibertHopper(env, launch_time=0.0, roll_kp=200.0)``. The gains in
    use are ``controller.gains``, and each is also an attribute (``controller.stance_time``)."""

    PHASES = ("flight", "stance", "launch")

    def __init__(self, env: gym.Env, preset: str | None = "auto", gains: RaibertGains | None = None, **kwargs):
        if preset == "auto":
            preset = getattr(env.unwrapped, "version", "v0")
        if preset is not None and preset not in PRESETS:
            raise ValueError(f"unknown preset {preset!r}; known: {sorted(PRESETS)} or 'auto' or None")
        base = gains if gains is not None else PRESETS[preset] if preset else RaibertGains()
        self.preset = None if gains is not None else preset  # the named preset in use, if any
        self.gains = g = base.replace(**kwargs)
        super().__init__(env, max_tension=g.max_tension, min_tension=g.min_tension)
        for name, value in g.as_dict().items():  # scalars as floats, vectors per joint of both legs
            if name in ("swing_kp", "swing_kd", "swing_torque_limit"):
                value = np.resize(np.asarray(value, float), 6)
            elif isinstance(value, (int, float)) and not isinstance(value, bool):
                value = float(value)
            if name not in ("max_tension", "min_tension"):  # the QP's bounds, as the base class resolved them
                setattr(self, name, value)
        if self.pitch_target is None:
            self.pitch_target = float(env.unwrapped.standing_pitch)
        self.stiffness = self.mass * (math.pi / self.stance_time) ** 2  # N/m, both legs together
        self.cone_weights = np.asarray(g.cone_weights, float)
        if self.cone_weights.shape != (3,) or not np.all(self.cone_weights > 0.0):
            raise ValueError(f"cone_weights must be 3 positive weights, got {g.cone_weights!r}")
        self._cone_weights = self.cone_weights.tolist()
        self._flight_allocator = None  # None: the stance's QP (max_tension)
        if (
            self.prelanding_time is not None
            and self.prelanding_max_tension is None
            and self.landing_max_tension is None
        ):
            raise ValueError("prelanding_time needs prelanding_max_tension or landing_max_tension")
        if self.flight_max_tension is not None:
            if not self.min_tension < self.flight_max_tension:
                raise ValueError(f"need min_tension < flight_max_tension: {self.min_tension} {self.flight_max_tension}")
            cap = min(self.flight_max_tension, self.max_tension)
            self._flight_allocator = self.make_allocator(self.min_tension, cap)
        self._slack_offset = None  # per leg wire: stretch = own path length at drum angle 0 - encoder - this
        if self.slack_reel_speed is not None:
            idx, km = self.kin.index, self.kin.model
            if not idx.cables:
                raise ValueError("slack_reel_speed needs wires that are cables on drums (-v1)")
            legs = idx.tendon[:8]
            rest = km.tendon_lengthspring[legs, 1] - idx.encoder_zero(km, SPOOL_STORE)[:8]
            self._slack_tendons, self._slack_offset = legs, rest.tolist()
        self._has_target = "target_speed" in self.reader.layout
        self._obs_at = {name: part.start for name, part in self.reader.layout.items()}  # where each part starts
        self._swing = list(zip(self.swing_kp.tolist(), self.swing_kd.tolist(), self.swing_torque_limit.tolist()))

    @classmethod
    def parameter_names(cls) -> list[str]:
        """The keyword arguments (gains and options) the controller takes, besides ``env``, ``preset``, ``gains``."""
        return list(RaibertGains().as_dict())

    @classmethod
    def defaults(cls, preset: str | None = None) -> dict[str, Any]:
        """Every argument's value under ``preset`` (None: the -v0 gains)."""
        return (PRESETS[preset] if preset is not None else RaibertGains()).as_dict()

    def initial_state(self) -> dict[str, Any]:
        state = super().initial_state()
        # The episode starts standing on the ground (launch, or with launch_time 0 a stance), the "last stance" the
        # desired one.
        state.update(dict(phase="launch", phase_id=2) if self.launch_time > 0.0 else dict(phase="stance", phase_id=1))
        state.update(
            stance_time=self.stance_time, hops=0, energy=0.0, placement_integral=0.0, hop_distance=0.0, hop_start=0.0
        )
        return state

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> list[float]:
        kin = self.kin
        kin.pose(obs)
        o = obs.tolist()  # the observation's scalars as floats (each numpy read costs more)
        v_target = o[self._obs_at["target_speed"]] if self._has_target else self.target_speed
        if self.speed_command_limit is not None:
            v_target = min(v_target, self.speed_command_limit)
        com, com_vel = kin.com_list(), kin.com_velocity()
        velocity = com_vel.tolist()
        pitch, pitch_rate = o[self._obs_at["torso_pitch"]], o[self._obs_at["torso_pitch_rate"]]
        state["hop_distance"] += velocity[0] * self.dt  # the COM's advance since the last lift-off
        p0, p1 = kin.foot_point_list(0, self.contact_along), kin.foot_point_list(1, self.contact_along)
        points = [np.array(p0), np.array(p1)]
        # com - (p0 + p1) / 2 across the sagittal plane (y = 0), element by element
        leg = np.array([com[0] - 0.5 * (p0[0] + p1[0]), 0.0, com[2] - 0.5 * (p0[2] + p1[2])])
        length = math.sqrt(leg @ leg)  # np.linalg.norm's answer
        e = leg / max(length, 1e-6)
        if state["phase"] == "flight":  # the contact points' velocities (off flight with their leg Jacobians)
            p_vel, jacobians = 0.5 * (kin.point_velocity(0, points[0]) + kin.point_velocity(1, points[1])), None
        else:
            (v0, j0), (v1, j1) = kin.point_motion(0, points[0]), kin.point_motion(1, points[1])
            p_vel, jacobians = 0.5 * (v0 + v1), [j0, j1]
        length_rate = float(e @ (com_vel - p_vel))
        self._update_phase(o, state, velocity, length, length_rate, v_target)
        state["prelanding"] = (  # not at lift-off, where a sole end can still descend into the floor
            self.prelanding_time is not None
            and state["phase"] == "flight"
            and state["phase_time"] >= self.min_flight_time - 1e-9
            and self._landing_near()
        )

        pitch_moment = -self.pitch_kp * (pitch - self.pitch_target) - self.pitch_kd * pitch_rate
        metrics = None
        if state["phase"] == "launch":
            tau = self._launch(points, e, length, pitch_moment, jacobians)
        elif state["phase"] == "stance":
            tau, jacobians, e_perp = self._stance(
                obs, state, com, com_vel, points, e, length, length_rate, pitch_moment, jacobians
            )
            # A leg beyond the wires takes the answer of the fallback with the cone metric, built only for it (most
            # stance steps are within the wires; a leg within them gets the exact answer whatever the metric).
            metrics = [functools.partial(self._cone_metric, J, e, e_perp) for J in jacobians]
        else:
            tau = self._flight(state, com, velocity, pitch_rate, v_target)
        tensions = self._tensions(o, state, tau, pitch, pitch_rate, metrics)
        state.update(
            leg_length=length,
            length_rate=length_rate,
            torques=np.asarray(tau),  # diagnostics
            tensions=np.array(tensions),
        )
        self._advance(state)
        return self.action_list(tensions)

    def _update_phase(
        self,
        o: list[float],
        state: dict[str, Any],
        com_vel: list[float],
        length: float,
        length_rate: float,
        v_target: float,
    ) -> None:
        """Launch -> flight after ``launch_time``; flight -> stance at touchdown; stance -> flight at lift-off, where
        the integral term of the foot placement is updated once per hop (``o``: the observation as floats)."""
        foot_force = float(sum(o[self.reader.layout["foot_contact"]]))  # np.sum's answer, without its cost
        if state["phase"] == "launch" and state["phase_time"] >= self.launch_time - 1e-9:
            self._set_phase(state, "flight")
        if state["phase"] == "flight":
            descending = com_vel[2] < 0.0 or not self.touchdown_descending
            if foot_force > self.touchdown_force and state["phase_time"] > self.min_flight_time and descending:
                self._set_phase(state, "stance")
            return
        # Lift-off only when the feet leave the ground (a swing command while they still touch would drag them), and
        # only while the leg extends (the touch signal also drops in the landing bounce); or at l0 while extending.
        extending = (length_rate > 0.0 and state["phase"] == "stance") or not self.liftoff_extending
        at_rest = (
            self.liftoff_at_rest_length
            and state["phase"] == "stance"
            and length_rate > 0.0
            and length >= self.rest_length
        )
        if state["phase_time"] < self.min_stance_time or not (
            (foot_force < self.touchdown_force and extending) or at_rest
        ):
            return
        state["stance_time"] = state["phase_time"]
        state["hops"] += 1
        if self.speed_integral_gain and state["phase"] == "stance":
            v_hop = float(com_vel[0])
            if self.speed_integral_hop_mean and state["hops"] > 1:  # hop 1 includes the launch from rest
                # over the steps since the hop's first (hop_start), this one included
                v_hop = state["hop_distance"] / (state["t"] + self.dt - state["hop_start"])
            state["placement_integral"] = float(
                np.clip(
                    state["placement_integral"] + self.speed_integral_gain * (v_hop - v_target),
                    -self.speed_integral_limit,
                    self.speed_integral_limit,
                )
            )
        state["hop_distance"], state["hop_start"] = 0.0, state["t"] + self.dt
        self._set_phase(state, "flight")

    def _landing_near(self) -> bool:
        """In flight: whether a foot reaches the floor within ``prelanding_time`` s at its current descent (the lower
        end of each sole, z + v_z T_pre < 0 with v_z < 0; the own model as posed)."""
        kin = self.kin
        for side in (0, 1):
            point = min((kin.foot_point_list(side, along) for along in robot.SOLE_ENDS), key=lambda p: p[2])
            vz = float(kin.point_velocity(side, np.array(point))[2])
            if vz < 0.0 and point[2] + vz * self.prelanding_time < 0.0:
                return True
        return False

    def _launch(self, points, e: np.ndarray, length: float, pitch_moment: float, jacobians=None) -> np.ndarray:
        """A push of ``launch_force`` body weights from the contact points through the COM, plus the pitch servo
        across the leg (as the cycle hopper's and jump-land's push; ``jacobians``: the points', if at hand)."""
        e0, _, e2 = e.tolist()
        e_perp = np.array([e2, 0.0, -e0])
        force = 0.5 * (self.launch_force * self.mass * self.gravity * e + (pitch_moment / max(length, 0.2)) * e_perp)
        jacobians = jacobians or [self.kin.point_jacobian(s, points[s]) for s in range(2)]
        tau = np.zeros(6)
        for s in range(2):
            tau[3 * s : 3 * s + 3] = -jacobians[s].T @ force
        return tau

    def _stance(
        self,
        obs: np.ndarray,
        state: dict[str, Any],
        com: list[float],
        com_vel: np.ndarray,
        points,
        e: np.ndarray,
        length: float,
        length_rate: float,
        pitch_moment: float,
        jacobians=None,
    ):
        """The virtual spring with energy shaping, the pitch servo across the leg and (3D) the roll servo: joint
        torques (6,), the legs' contact Jacobians (``jacobians``, if at hand) and e_perp (for the cone metric)."""
        vx = float(com_vel[0])
        compression = self.rest_length - length
        energy = (
            0.5 * self.mass * float(com_vel @ com_vel)
            + self.mass * self.gravity * com[2]
            + 0.5 * self.stiffness * compression * compression
        )
        apex = self.apex_height + self.apex_height_speed * max(vx - self.speed_reference, 0.0)
        energy_target = self.mass * self.gravity * (self.rest_length + apex) + 0.5 * self.mass * vx * vx
        state["energy"] = energy
        u_energy = 0.0
        decompressing = length_rate > 0.0
        if decompressing or state["hops"] == 0:  # the first stance launches from standing
            u_energy = min(max(self.energy_gain * (energy_target - energy), 0.0), self.energy_force_max)
        if decompressing and (self.liftoff_pitch_rate or self.liftoff_pitch_rate_speed):
            # Servo the pitch rate to w*: the stride, the flight's hip excursion and so its nose-down reaction grow
            # with the speed, and the flight's leg swing undoes the pitch-up.
            pitch_moment += self.pitch_kd * (self.liftoff_pitch_rate + self.liftoff_pitch_rate_speed * vx)
        axial = max(self.stiffness * compression - self.damping * length_rate + u_energy, 0.0)  # the ground pushes
        if self.axial_force_max is not None:
            axial = min(axial, self.axial_force_max * self.mass * self.gravity)
        e0, _, e2 = e.tolist()
        e_perp = np.array([e2, 0.0, -e0])  # e turned by -90 deg about y: a force along it pitches nose-up
        jacobians = jacobians or [self.kin.point_jacobian(s, points[s]) for s in range(2)]
        tau_axial, tau_pitch = np.zeros(6), np.zeros(6)
        half_e, pitch_force = 0.5 * e, 0.5 * (pitch_moment / max(length, 0.2)) * e_perp  # per leg
        for s in range(2):
            tau_axial[3 * s : 3 * s + 3] = -jacobians[s].T @ half_e
            tau_pitch[3 * s : 3 * s + 3] = -jacobians[s].T @ pitch_force
        delta = self.roll_forces(obs, points, e, self.roll_kp, self.roll_kd)  # 3D roll servo; 0 on the planar model
        if delta:
            for s in range(2):
                tau_pitch[3 * s : 3 * s + 3] += -jacobians[s].T @ ((delta if s == 0 else -delta) * e)
        state["axial"], state["u_energy"], state["energy_target"] = axial, u_energy, energy_target
        return axial * tau_axial + tau_pitch, jacobians, e_perp

    def _flight(
        self, state: dict[str, Any], com: list[float], com_vel: list[float], pitch_rate: float, v_target: float
    ) -> list[float]:
        """The CG-print foot target, velocity matching before touchdown, inverse kinematics and the swing PD."""
        kin = self.kin
        if state["phase_time"] == 0.0:
            state["swing_target"] = None
        v = float(com_vel[0])
        x_f = v * state["stance_time"] / 2.0 + self.speed_gain * (v - v_target) + state["placement_integral"]
        x_f += self.placement_offset
        x_f = min(max(x_f, -0.6 * self.rest_length), 0.6 * self.rest_length)  # np.clip's, on floats
        leg_target = self.touchdown_length
        if self.touchdown_length_speed:
            leg_target += self.touchdown_length_speed * (v - self.speed_reference)
            leg_target = min(leg_target, 0.98 * self.rest_length)
        z_f = -math.sqrt(max(leg_target**2 - x_f**2, 0.01))
        state["foot_target"] = (x_f, z_f)
        # Time left until the foot target reaches the floor (ballistic COM).
        vz = float(com_vel[2])
        clearance = float(com[2]) + z_f
        t_left = (vz + math.sqrt(max(vz * vz + 2.0 * self.gravity * clearance, 0.0))) / self.gravity
        foot_rate = None
        if self.touchdown_speed_matching or self.touchdown_descent_matching:
            # Velocity matching: in the last matching_window s the target moves back and up relative to the COM, so
            # the foot meets the floor with less of its velocity (the rotor-heavy legs' landing impact takes speed).
            tau_left = min(t_left, self.matching_window)
            vz_td = vz - self.gravity * t_left  # COM vertical velocity at touchdown (< 0)
            dx = self.touchdown_speed_matching * v
            dz = self.touchdown_descent_matching * vz_td
            x_f += dx * tau_left
            z_f += dz * tau_left
            if t_left < self.matching_window:
                foot_rate = (-dx, -dz, 0.0)  # foot velocity relative to the COM (x, z, foot pitch)
            reach = 0.98 * self.rest_length
            if x_f * x_f + z_f * z_f > reach * reach:  # keep the target within reach
                scale = reach / math.hypot(x_f, z_f)
                x_f, z_f = x_f * scale, z_f * scale
        ik_com, pitched = com, bool(self.touchdown_pitch_prediction)
        if pitched:  # inverse kinematics at the torso pitch predicted for touchdown (pitch + gain x rate x time left)
            ik_com = kin.pitch_scratch(self.touchdown_pitch_prediction * pitch_rate * t_left)
        target = kin.legs_ik_list(
            (ik_com[0] + x_f, ik_com[2] + z_f), self.contact_along, self.touchdown_foot_pitch, pitched=pitched
        )
        if self.swing_lead:
            # Lead the PD's lag: extrapolate the (moving) joint target by swing_lead seconds.
            previous = state.get("swing_target")
            state["swing_target"] = target
            if previous is not None:
                lead = self.swing_lead / self.dt
                target = [t + lead * (t - p) for t, p in zip(target, previous)]
        target_rate = [0.0] * 6  # joint rates of foot_rate (contact point x, z and foot pitch held), at the posture
        if foot_rate is not None:
            target_rate = [rate for s in (0, 1) for rate in kin.leg_rate_list(s, self.contact_along, foot_rate)]
        # The joint PD, bounded so that the QP stays feasible: beyond it the least-squares answer gives up the ankle
        # first (the numpy operations swing_kp * (target - q) - swing_kd * (dq - target_rate), clipped, on floats).
        tau = []
        for (kp, kd, limit), t, q, dq, rate in zip(
            self._swing, target, kin.leg_angle_list(), kin.leg_velocity_list(), target_rate
        ):
            u = kp * (t - q) - kd * (dq - rate)
            tau.append(-limit if u < -limit else limit if u > limit else u)
        return tau

    def _tensions(
        self, o: list[float], state: dict[str, Any], tau, pitch: float, pitch_rate: float, metrics
    ) -> list[float]:
        """Leg wires by the QP (with the cone metric in stance), the -v1 caps, the tail servo's wires (10 floats;
        the numpy operations they replace in comments; ``o``: the observation as floats)."""
        allocator = self._flight_allocator if state["phase"] == "flight" else None
        legs, state["qp_feasible"] = self.leg_tension_list(tau, allocator, metrics)
        cap = None
        if (
            self.landing_max_tension is not None
            and state["phase"] == "stance"
            and state["phase_time"] < self.landing_time - 1e-9
        ):
            # The landing impact yanks the wires out against the resting drums: less tension before it.
            cap = self.landing_max_tension
        elif state["prelanding"]:  # ... and from the step before it, which the touch sensors do not see
            cap = self.prelanding_max_tension if self.prelanding_max_tension is not None else self.landing_max_tension
        if cap is not None:
            cap = max(cap, self.min_tension)
            legs = [cap if t > cap else t for t in legs]  # np.minimum(legs, cap)
        if self.overload_guard is not None:
            # A wire reeling in at speed v carries the rotor's momentum; when the joint stops it the cable's tension
            # peaks near T + Z v (Z = sqrt(cable stiffness x rotor mass)): cap T at guard - Z v.
            guard, impedance, floor = self.overload_guard, self.guard_impedance, self.min_tension
            capped = []
            for t, v in zip(legs, o[self.reader.layout["wire_velocity"]][:8]):
                cap = guard - impedance * (-v if -v > 0.0 else 0.0)  # reel = np.maximum(-v, 0.0)
                cap = cap if cap > floor else floor  # np.maximum(..., min_tension)
                capped.append(cap if t > cap else t)  # np.minimum(legs, cap)
            legs = capped
        if self._slack_offset is not None:
            legs = self._slack_limit(o, legs)
        # the tail's pitch servo: N m on the torso, nose-up
        moment = -self.tail_kp * (pitch - self.pitch_target) - self.tail_kd * pitch_rate
        return legs + self.tail_tension_list(moment, self.tail_cocontraction)

    def _slack_limit(self, o: list[float], legs: list[float]) -> list[float]:
        """A slack leg wire's command capped at ``env min + slack_impedance (slack_reel_speed - v)``, v its drum's
        reel-in speed, so that the drum takes the slack up at most that fast. The wire is slack where its stretch,
        the own model's cable length (the path at the posed joints plus the wire the encoder says the drum has reeled
        in) less the cable's rest length, is below 0: it delivers nothing, a command accelerates the rotor (2.5 kg
        along the wire) and the line snaps taut at about T + v sqrt(k m) (docs/baseline.md)."""
        paths = self.kin.data.ten_length[self._slack_tendons].tolist()
        lengths = o[self.reader.layout["wire_length"]][:8]
        speeds = o[self.reader.layout["wire_velocity"]][:8]
        lo, top, impedance = self.env_min_tension, self.slack_reel_speed, self.slack_impedance
        out = []
        for t, path, length, offset, v in zip(legs, paths, lengths, self._slack_offset, speeds):
            if path - length - offset < 0.0:  # slack
                cap = lo + impedance * (top + v if top + v > 0.0 else 0.0)  # v < 0: reeling in
                t = cap if t > cap else t
            out.append(t)
        return out

    def _cone_metric(self, jacobian: np.ndarray, e: np.ndarray, e_perp: np.ndarray) -> np.ndarray:
        """Metric of one leg's joint-torque error for the stance's fallback (``base.ground_force_metric``)."""
        return ground_force_metric(jacobian, e, e_perp, self._cone_weights)
