"""Raibert hopping with energy shaping for the kangaroo robot (M. H. Raibert, "Legged Robots That Balance", 1986; [P] §III-C).

Both legs in phase, one virtual leg from the centre of mass c to the contact point p of each foot (a point on the
sole ``contact_along`` m ahead of the ankle: with the 0.034 m heel arm the ankle cannot hold the ground force at
the toe, so the centre of pressure is kept near the ankle, docs/analysis.md).

- Launch (``"launch"``, the episode's first ``launch_time`` s): a ground force of ``launch_force`` body weights
  from the contact points through the COM plus the pitch servo across the leg (or, with ``launch_force=None``,
  constant joint torques ``launch_torques`` plus a hip pitch servo); the robot starts standing.
- Phases: ``"flight"`` -> ``"stance"`` when the summed foot touch force exceeds ``touchdown_force`` while the COM
  descends (``touchdown_descending``: the touch signal bounces after lift-off); ``"stance"`` -> ``"flight"`` after
  ``min_stance_time`` when the touch force drops below it while the leg extends (``liftoff_extending``: it also
  drops in the landing bounce), or when the leg reaches l0 while extending (``liftoff_at_rest_length``, the
  second lift-off rule of Raibert's hopper: the legs, 2.5 kg of rotor per wire (-v0: 4), otherwise keep pressing on the floor until they are
  straight). ``state["stance_time"]`` = T_s, the duration of the last stance.
- Stance: ground force per leg ``F = ([k (l0 - l) - b dl/dt + u_E] e + F_pitch e_perp) / 2``, e the unit vector
  p -> c, ``k = m (pi / T_s*)^2``; energy shaping ``u_E = sat(K_E (E* - E))`` during decompression only (in the
  first stance, hops = 0, throughout), with
  ``E = m|dc/dt|^2/2 + m g c_z + k (l0 - l)^2/2`` and ``E* = m g h* + m v*^2/2`` (h* = ``apex_height`` + l0);
  the axial force is capped at ``axial_force_max`` body weights; pitch servo
  ``M = -k_phi (phi - phi*) - d_phi (dphi/dt - w*)`` as a force perpendicular to the leg, ``F_pitch = M / l``
  (the moment about the COM), w* = ``liftoff_pitch_rate`` during decompression, else 0 (the torso leaves the
  ground pitching up a little, which the flight's forward leg swing undoes). Joint torques ``tau = -J_p^T F``;
  when the wires cannot give them (QP infeasible), ``force_priority="cone"`` (the default) takes the tensions of the
  nearest ground force they can give, keeping the axial force first (``"pitch"`` lowers the axial force until they
  can give the pitch servo, and drops it entirely when they cannot give even that).
- 3D (KangarooHop3D): a roll servo in stance, the left and right legs pushing unequally along the leg
  (``roll_kp``, ``roll_kd``; the legs have no abduction joint); the planar law is otherwise unchanged, in the heading
  frame.
- Flight (CG-print): foot target relative to the COM ``x_f = v T_s / 2 + k_v (v - v*)``,
  ``z_f = -sqrt(l_td^2 - x_f^2)`` (optionally a shorter leg ``retraction_length`` early in the flight), foot at
  ``touchdown_foot_pitch``; inverse kinematics on the own model gives the joint targets, tracked by a joint PD
  bounded by ``swing_torque_limit``.
- Tail: the paper's tail wrench ``J_tail^T f_tail`` reduced to its moment on the torso, the reaction of the
  tail's base joint torque, ``0.035 m x (f_upper - f_lower)`` nose-up (both wires pass every joint at 0.035 m,
  tail.xml; pulling the upper wire pitches the torso nose-up, measured in free fall):
  ``M_tail = -k_tail (phi - phi*) - d_tail dphi/dt``, on top of a co-contraction of both wires.
- Tensions: the QP per leg (``max_tension``, 450 N by default, the paper's simulation cap).
- v* is the observation's ``target_speed``, capped at ``speed_command_limit`` (1.5 m/s by default: the gait was
  searched at 1.5 m/s and falls when asked for 2.0, tools/hop_search/README.md round 6).

Why the earlier version fell at the first landing (tools/hop_search/trace_raibert.py, tools/hop_search/README.md):
it touched down on a nearly straight leg (l_td 0.573 m) toe-first (ankle extended to 0.8 rad, the swing QP
infeasible), the soft spring (T_s* 0.29 s, no preload at l0 0.578) and the ankle could not hold the force at the
toe, so the robot fell ~0.1 s onto a flattening foot and then sank into a deep crouch (1-1.5 body weights of
ground force) where the QP was infeasible, and pitched over. Its tail servo also had the wrong sign.
"""

from __future__ import annotations

import functools
import inspect
import math
from typing import Any

import gymnasium as gym
import mujoco
import numpy as np

from .base import KangarooController


#: Gain presets by env version (``env.unwrapped.version``): argument -> value, over ``RaibertHopper._setup``'s
#: signature defaults (which are the -v0 gains, so "v0" is empty and -v0 stays bit-identical). The -v1 set is the
#: output of ``evaluation.tune`` (docs/baseline.md, "-v1": the command that produced it).
PRESETS: dict[str, dict[str, Any]] = {
    "v0": {},
    # python -m evaluation.tune raibert --env kangaroo_gym/KangarooHop-v1 --target-speed 1.0 1.5 --seeds 100-102
    #     --seconds 10 --iterations 27 --population 10 --sigma 0.08 --rng 5 --init '{"min_tension": 40,
    #     "overload_guard": 700, "guard_impedance": 400, "flight_max_tension": 450, "landing_max_tension": 450,
    #     "landing_time": 0.03}' --out raibert_v1.json: its "params" (the final mean), unrounded
    "v1": {
        "min_tension": 51.06021642775115,
        "max_tension": 462.93457405050276,
        "flight_max_tension": 459.3722968979496,
        "swing_kp": (109.11049321058317, 72.74032880705543, 12.442424664364747),
        "swing_kd": (4.613617754876388, 3.075745169917592, 0.5180202391440155),
        "swing_torque_limit": (29.03274535181263, 29.03274535181263, 7.742065427150035),
        "stance_time": 0.11045770868907011,
        "rest_length": 0.4982177971362941,
        "touchdown_length": 0.46726519872572864,
        "damping": 141.46820197249122,
        "apex_height": 0.07236393357885858,
        "energy_gain": 40.6465172139245,
        "energy_force_max": 353.7204992726475,
        "axial_force_max": 4.04512470927861,
        "pitch_target": 0.5395795701762771,
        "pitch_kp": 1.7372683012271801,
        "pitch_kd": 8.050455619103378,
        "speed_gain": 0.056025043616509236,
        "tail_kp": 2.286986459862969,
        "tail_kd": 0.1683130150324608,
        "tail_cocontraction": 123.15136465663134,
        "contact_along": 0.01922852707656755,
        "touchdown_foot_pitch": 0.020504867262151547,
        "launch_force": 2.463770652769925,
        "launch_time": 0.1430552412355771,
        "liftoff_pitch_rate": 1.8136616298833075,
        "liftoff_pitch_rate_speed": 1.5090389260398789,
        "speed_integral_gain": 0.0170091059165826,
        "speed_integral_limit": 0.053232662353687094,
        "placement_offset": -0.009166641976443332,
        "touchdown_speed_matching": 0.10759364562743018,
        "touchdown_descent_matching": 0.07135883229460745,
        "matching_window": 0.06849927894778103,
        "touchdown_length_speed": -0.03499620177407097,
        "apex_height_speed": 0.001503058950491953,
        "overload_guard": 696.1280387259653,
        "guard_impedance": 379.24032181618657,
        "landing_max_tension": 450.0,
        "landing_time": 0.024858766741524672,
    },
}


class RaibertHopper(KangarooController):
    """Raibert hopper for KangarooHop (see the module docstring for the control law).

    The defaults come from cross-entropy searches (tools/hop_search/search_raibert.py, runs g-k and p-r of
    tools/hop_search/README.md, each from the previous best, scored on time spent hopping and speed at 1.0 m/s,
    search seeds 100-105) over these arguments, started from a hand-tuned crouched gait (touchdown at 0.46 m,
    l0 0.54 m, pitch target 0.45): run k's best (0.63 m/s), then runs p-r with the speed options (lift-off pitch
    rate growing with speed, integral foot placement, energy target on the measured speed; run q's
    ``speed_integral_limit`` hand-set), run r's final mean rounded to 4 digits (0.75 m/s); then hand probes
    (tools/hop_search/README.md, "Faster again"): a stronger, wider integral term (0.012 / 0.06 m instead of
    0.0085 / 0.044 m) made safe by ``tail_cocontraction`` 90 N (was 30) and ``touchdown_length_speed`` -0.03
    (0.80 m/s); then run v (round 4): the integral on the hop's mean speed (``speed_integral_hop_mean``) and a
    search of 15 of these arguments with a success bonus, its final mean rounded to 4 digits (0.92 m/s at a
    1.0 m/s target, the task's success on 76 of 80 held-out seeds); then round 5's searches on slack wires
    (``slack_wires=True``, where run v's gait fell within 6 s), slack a-c: 17 arguments, the integral gain held at
    0.016; slack c's best (a stiffer stance, T_s* 0.128 s, and a softer pitch servo, 14 N m/rad) is the default
    set (0.91 m/s at 1.0 m/s); then round 6: the stance tensions by the ``"cone"`` priority (the nearest ground
    force the wires give instead of bisection on the axial force) and searches at 1.5 m/s, uncapped, in a wider
    box: search g2 (without the cone priority, 1.10 m/s) and cone b from g2's final mean; cone b's best
    (4 digits) with ``placement_offset`` -0.015 m (hand-set: cone b's best stayed up at 1.34-1.36 m/s, on the
    1.35 m/s bound) is the default set: the task's success on 10/10 harness seeds at 1.5 m/s (1.37-1.39 m/s) and
    at 1.0 m/s (0.95-0.96 m/s). docs/baseline.md gives what they achieve. These are the -v0 gains; on a -v1 env
    the arguments not given default to ``PRESETS["v1"]`` instead (``preset``; the output of ``evaluation.tune``,
    docs/baseline.md "-v1": the command, and what it achieves: 9/10 at 1.0 m/s planar, 7/10 in 3D, 0/10 at 1.5).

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
        touchdown_foot_pitch: foot angle (rad, + = toe up) held in flight (nearly flat by default: the centre of
            pressure must stay near the ankle; the shank capsule now stops 4 cm above the ankle, so flat landings
            no longer touch the floor with it).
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
        axial_force_max: cap (body weights, both legs) of the stance force along the leg; None = none. The legs
            give 1-6 body weights along the leg depending on the posture (tools/hop_search/trace_raibert.py prints
            it), far less than a stiff virtual spring asks for deep in the compression.
        force_priority: what the stance gives up when the QP cannot produce the axial force and the pitch servo
            together (the least-squares fallback then gives up an arbitrary mix, mostly the ankle and the pitch
            moment): ``"pitch"`` keeps the pitch servo and lowers the axial force (bisection, 6 QP solves),
            ``"axial"`` keeps the axial force and scales the pitch servo down; ``"cone"``: the fallback's torque
            error is measured as the ground force it costs, in the basis of the torques of a unit force along the
            leg, a unit force across it and a moment at the contact, weighted by ``cone_weights`` (N, N, N m): the
            nearest force the wires give, with no cliff (with ``"pitch"``, when the pitch servo alone is beyond the
            wires, 16 % of the stance steps at 1.5 m/s, the whole axial force is dropped; tools/hop_search/README.md
            round 6); None = the fallback's answer.
        cone_weights: (axial N, across N, contact moment N m) weights of ``force_priority="cone"``: support first
            (3x the pitch servo's force), a contact moment of 1 N m costing as much as 10 N of force (the centre of
            pressure must stay on the sole, which holds little moment).
        liftoff_at_rest_length: also end the stance when the leg reaches l0 while extending (Raibert's second
            lift-off rule). Without it the legs, 2.5 kg of rotor per wire (-v0: 4), keep pressing on the floor until
            straight after the thrust has ended and the robot falls back into a stance that collapses.
        liftoff_pitch_rate: (rad/s) during decompression the pitch servo's damping acts on dphi/dt minus this
            rate: the torso leaves the ground pitching up, which the flight's forward leg swing (whose reaction
            pitches it nose-down, ~0.25 rad per flight) undoes.
        retraction_length, retraction_time: in the first retraction_time (s) of a flight the foot target is at
            retraction_length (m) from the COM instead of touchdown_length: the leg swings forward short, with
            less reaction on the torso pitch, then extends to the touchdown length. None = no retraction.
        tail_stance_tension: (N) extra tension of the lower tail wire in stance: the tail is reset to its lower
            stop while the ground takes the reaction (through the stance pitch servo), so that in flight the tail
            servo has its whole upward stroke against the leg swing's nose-down reaction (the tail hit its joint
            limits in flight, tools/hop_search/README.md). Negative: the upper wire instead. 0 = off.
        tail_swing_feedforward: (m^0, N m of tail moment per N m of summed hip torque) in flight, a tail moment
            proportional to the swing's hip torques, whose reaction pitches the torso. 0 = off.
        pitch_speed_gain, pitch_speed_limit: (rad per m/s, rad) the stance pitch target is
            phi* + clip(pitch_speed_gain (v* - v), +-pitch_speed_limit): the torso leans with the speed error (this
            gait's speed follows its pitch more than its foot placement). 0 = off.
        energy_measured_speed: E* takes the measured forward speed instead of v* (``m v_x^2 / 2``), so that the
            energy shaping regulates the vertical energy, the hop height, alone: with v* a stance that ends faster
            than v* gets no thrust, the next flight is too short to swing the leg forward and the robot falls
            (tools/hop_search/README.md). Off by default.
        placement_pitch_gain: (m/rad) the flight foot target moves ahead by this times (phi* - phi): the stance pitch
            servo pitches a nose-down torso back up by pushing the feet backwards, which speeds the robot up (the
            fall chain of tools/hop_search/README.md); a foot further ahead brakes it. 0 = off.
        speed_command_limit: the fastest target speed (m/s) followed (faster targets run as this one, as the cycle
            hopper's option); None = no limit.
        touchdown_pitch_prediction: (gain) the flight inverse kinematics is done for the torso pitch predicted at
            touchdown, ``phi + gain dphi/dt t_left`` (t_left: time until the foot target reaches the floor on the
            ballistic COM path) instead of the current pitch. 0 = off.
        swing_lead: (s) the flight joint targets are extrapolated this far ahead along their own rate of change
            (to lead the PD's lag). 0 = off.
        liftoff_pitch_rate_speed: (rad/s per m/s) the decompression's pitch rate target is
            ``liftoff_pitch_rate + this v_x``: the stride, hence the flight's hip excursion and its nose-down
            reaction, grows with the speed. 0 = off. ``liftoff_rate_touchdown_speed``: v_x is the speed latched at
            the stance's touchdown instead of the current one (a stance that speeds up then asks for no more
            pitch rate, hence no more forward push). ``liftoff_rate_speed_cap``: that speed at most v*.
        touchdown_speed_matching, touchdown_descent_matching, matching_window: touchdown velocity matching: in
            the last ``matching_window`` s before the predicted touchdown the foot target moves relative to the
            COM at ``-(touchdown_speed_matching v_x, touchdown_descent_matching v_z,td)`` (it starts ahead of /
            below the placement point and reaches it at touchdown; joint rate feedforward in the swing PD's
            damping), so that the foot meets the floor with less of the COM's velocity: every landing of the
            default gait is a ~6 body-weight impact that takes ~0.18 m/s of forward speed. 0 = off.
        decompression_after_bottom: count the stance as decompressing (energy pump, lift-off pitch rate target)
            only once the leg has compressed in this stance (it also extends briefly in the landing bounce, where
            the energy pump then fired into the impact). Off by default.
        speed_integral_gain, speed_integral_limit: (s, m) integral action of the foot placement: at every lift-off
            ``x_i += speed_integral_gain (v_x - v*)``, clipped to +-speed_integral_limit, and x_f += x_i. The stance
            brakes more than a symmetric one (the landing impact, 5-6 body weights with the foot ahead, against
            2 in the push with it behind), so the proportional term alone settles well below v* (0.73 against
            1.0 m/s), and a larger k_v makes the gait fall. 0 = off.
        speed_integral_hop_mean: the integral's speed error is the mean forward speed of the COM over the last hop
            (lift-off to lift-off, what the task's mean speed counts) instead of the speed at lift-off, which is the
            hop's fastest moment (each landing takes ~0.1-0.2 m/s, the push gives it back): on the lift-off speed
            the integral settles with the mean 0.05-0.1 m/s below v*. On by default (tools/hop_search/README.md,
            round 4).
        overspeed_placement_gain, overspeed_speed: (s, m/s) a one-sided placement gain: x_f += gain
            max(v_x - min(overspeed_speed, v*), 0), against the runaway of the faster settings (stances that keep
            speeding up past v* until the feet lift off far behind and meet the floor mid-swing). 0 = off.
        stance_push_impulse_max: (N s) the forward impulse of the stance pitch servo's force (its horizontal
            component, ``M / l`` along e_perp) is summed over each stance; once it reaches this, nose-up (forward
            pushing) pitch moments are dropped for the rest of the stance. None = off.
        placement_offset: (m) constant added to x_f (with ``speed_command_limit`` at the gait's own speed, a
            larger ``speed_gain`` about that speed instead of the saturated integral term's constant offset).
        apex_height_speed, touchdown_length_speed, speed_reference: (s^2 = m per m/s, m per m/s, m/s) the apex
            height target grows by ``apex_height_speed max(v_x - speed_reference, 0)`` (a longer flight for the
            swing when faster), the touchdown length by ``touchdown_length_speed (v_x - speed_reference)`` (at
            most 0.98 l0). 0 = off.
        roll_kp, roll_kd: (N m/rad, N m s/rad) 3D only: roll servo in stance, a moment about the forward axis
            ``-roll_kp roll - roll_kd roll_rate`` made by the two legs pushing unequally along the leg (the legs have
            no abduction joint, so nothing else acts on the roll). Without it the roll grows from 0.01 to 0.7 rad in
            1.2 s and KangarooHop3D falls at about 2 s; with 400 / 40 it hops the 10 s (tools/hop_search/README.md
            round 7, where 100 / 20 still fell and 200 / 20 held 17 of 20 seeds at 1.5 m/s against 19 of 20).
        min_tension: (N) the QP's least leg-wire tension; None = the env's ``min_tension`` (10 N). On -v1 a wire
            whose joint outruns its drum (10 N on 2.5-4 kg of rotor: 2.5-4 m/s^2) goes slack and later snaps taut,
            an overload: a higher floor keeps the drums following (docs/baseline.md, "-v1").
        flight_max_tension: (N) the QP's cap of the leg wires in flight (None: ``max_tension``). On -v1 the swing,
            whose QP is often infeasible, runs wires at the cap, reeling in at 1-1.5 m/s until a joint stop or the
            reversal stops the drum: the cap plus the rotor's momentum overload the wire (docs/baseline.md, "-v1").
        overload_guard, guard_impedance: (N, N s/m) -v1 option: each leg wire's commanded tension is capped at
            ``overload_guard - guard_impedance v`` (v its speed reeling in, from the observation's
            ``wire_velocity``; not below ``min_tension``): the peak a stop of the reeling drum would give, about
            ``T + sqrt(cable stiffness x rotor mass) v``, stays near ``overload_guard``. None = off.
        landing_max_tension, landing_time: (N, s) -v1 option: in the first ``landing_time`` of each stance the leg
            wires' tensions are capped at ``landing_max_tension``: the impact pulls the wires out against the
            resting drums, adding several hundred newtons to the commanded tension. None = off.
    """

    PHASES = ("flight", "stance", "launch")

    def __init__(self, env: gym.Env, preset: str | None = "auto", **kwargs):
        """``preset``: the gain set the arguments not given in ``kwargs`` take: ``"auto"`` (the default) the one of
        the env's version (``PRESETS[env.unwrapped.version]``: -v0 the signature defaults of ``_setup``, unchanged,
        -v1 the tuned set), or a ``PRESETS`` key, or None for the signature defaults (the -v0 gains)."""
        if preset == "auto":
            preset = getattr(env.unwrapped, "version", "v0")
        if preset is not None and preset not in PRESETS:
            raise ValueError(f"unknown preset {preset!r}; known: {sorted(PRESETS)} or 'auto' or None")
        self.preset = preset
        self._setup(env, **{**(PRESETS[preset] if preset else {}), **kwargs})

    @classmethod
    def parameter_names(cls) -> list[str]:
        """The keyword arguments (gains and options) the controller takes, besides ``env`` and ``preset``."""
        return [n for n in inspect.signature(cls._setup).parameters if n not in ("self", "env")]

    @classmethod
    def defaults(cls, preset: str | None = None) -> dict[str, Any]:
        """Every argument's value under ``preset`` (None: the signature defaults, the -v0 gains)."""
        values = {n: p.default for n, p in inspect.signature(cls._setup).parameters.items() if n not in ("self", "env")}
        if preset is not None:
            values.update(PRESETS[preset])
        return values

    def _setup(self, env: gym.Env, target_speed: float = 1.0, stance_time: float = 0.1089,
                 rest_length: float = 0.5037, damping: float = 143.5402, apex_height: float = 0.0632,
                 energy_gain: float = 41.0211, energy_force_max: float = 337.1852, pitch_target: float | None = 0.5659,
                 pitch_kp: float = 9.9691, pitch_kd: float = 11.7667, speed_gain: float = 0.051,
                 swing_kp=(104.8116, 69.8744, 11.9522), swing_kd=(5.24058, 3.49372, 0.588416),
                 touchdown_length: float = 0.4508, tail_kp: float = 2.6993, tail_kd: float = 0.133,
                 tail_cocontraction: float = 106.1327, contact_along: float = 0.0258, touchdown_force: float = 20.0,
                 min_stance_time: float = 0.051, min_flight_time: float = 0.05,
                 swing_torque_limit=(30.0, 30.0, 8.0), launch_torques=(16.1, 32.2, 2.35),
                 launch_time: float = 0.1343, touchdown_foot_pitch: float = 0.0582, launch_pitch_gain: float = 0.3,
                 max_tension: float = 450.0, launch_force: float | None = 2.393, touchdown_descending: bool = True,
                 liftoff_extending: bool = True, axial_force_max: float | None = 3.9003,
                 force_priority: str | None = "cone", cone_weights=(3.0, 1.0, 10.0),
                 liftoff_at_rest_length: bool = True,
                 liftoff_pitch_rate: float = 0.98, retraction_length: float | None = None,
                 retraction_time: float = 0.0, speed_command_limit: float | None = 1.5,
                 tail_stance_tension: float = 0.0, tail_swing_feedforward: float = 0.0,
                 pitch_speed_gain: float = 0.0, pitch_speed_limit: float = 0.15,
                 energy_measured_speed: bool = True, placement_pitch_gain: float = 0.0,
                 touchdown_pitch_prediction: float = 0.0541, swing_lead: float = 0.0017,
                 liftoff_pitch_rate_speed: float = 1.1401, touchdown_speed_matching: float = 0.0317,
                 touchdown_descent_matching: float = 0.0319, matching_window: float = 0.0753,
                 decompression_after_bottom: bool = False, speed_integral_gain: float = 0.0166,
                 speed_integral_limit: float = 0.0563, speed_integral_hop_mean: bool = True,
                 liftoff_rate_touchdown_speed: bool = False,
                 liftoff_rate_speed_cap: bool = False, overspeed_placement_gain: float = 0.0,
                 overspeed_speed: float = 0.8, stance_push_impulse_max: float | None = None,
                 placement_offset: float = -0.015, apex_height_speed: float = 0.0077,
                 touchdown_length_speed: float = -0.0229, speed_reference: float = 0.75,
                 roll_kp: float = 400.0, roll_kd: float = 40.0, min_tension: float | None = None,
                 flight_max_tension: float | None = None, overload_guard: float | None = None,
                 guard_impedance: float = 600.0, landing_max_tension: float | None = None,
                 landing_time: float = 0.03):
        super().__init__(env, max_tension=max_tension, min_tension=min_tension)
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
        self.axial_force_max = None if axial_force_max is None else float(axial_force_max)
        if force_priority not in (None, "pitch", "axial", "cone"):
            raise ValueError(f"force_priority must be None, 'pitch', 'axial' or 'cone', got {force_priority!r}")
        self.force_priority = force_priority
        self.cone_weights = np.asarray(cone_weights, float)
        if self.cone_weights.shape != (3,) or not np.all(self.cone_weights > 0.0):
            raise ValueError(f"cone_weights must be 3 positive weights, got {cone_weights!r}")
        self._cone_weights = self.cone_weights.tolist()
        self.liftoff_at_rest_length = bool(liftoff_at_rest_length)
        self.liftoff_pitch_rate = float(liftoff_pitch_rate)
        self.retraction_length = None if retraction_length is None else float(retraction_length)
        self.retraction_time = float(retraction_time)
        self.speed_command_limit = None if speed_command_limit is None else float(speed_command_limit)
        self.tail_stance_tension = float(tail_stance_tension)
        self.pitch_speed_gain = float(pitch_speed_gain)
        self.energy_measured_speed = bool(energy_measured_speed)
        self.placement_pitch_gain = float(placement_pitch_gain)
        self.pitch_speed_limit = float(pitch_speed_limit)
        self.tail_swing_feedforward = float(tail_swing_feedforward)
        self.touchdown_pitch_prediction = float(touchdown_pitch_prediction)
        self.swing_lead = float(swing_lead)
        self.liftoff_pitch_rate_speed = float(liftoff_pitch_rate_speed)
        self.touchdown_speed_matching = float(touchdown_speed_matching)
        self.touchdown_descent_matching = float(touchdown_descent_matching)
        self.matching_window = float(matching_window)
        self.decompression_after_bottom = bool(decompression_after_bottom)
        self.speed_integral_gain = float(speed_integral_gain)
        self.speed_integral_limit = float(speed_integral_limit)
        self.speed_integral_hop_mean = bool(speed_integral_hop_mean)
        self.liftoff_rate_touchdown_speed = bool(liftoff_rate_touchdown_speed)
        self.liftoff_rate_speed_cap = bool(liftoff_rate_speed_cap)
        self.overspeed_placement_gain = float(overspeed_placement_gain)
        self.overspeed_speed = float(overspeed_speed)
        self.placement_offset = float(placement_offset)
        self.apex_height_speed = float(apex_height_speed)
        self.touchdown_length_speed = float(touchdown_length_speed)
        self.speed_reference = float(speed_reference)
        self.stance_push_impulse_max = None if stance_push_impulse_max is None else float(stance_push_impulse_max)
        self.roll_kp, self.roll_kd = float(roll_kp), float(roll_kd)
        self.flight_max_tension = None if flight_max_tension is None else float(flight_max_tension)
        self.overload_guard = None if overload_guard is None else float(overload_guard)
        self.guard_impedance = float(guard_impedance)
        self.landing_max_tension = None if landing_max_tension is None else float(landing_max_tension)
        self.landing_time = float(landing_time)
        self._flight_allocator = None  # None: the stance's QP (max_tension)
        if self.flight_max_tension is not None:
            if not self.min_tension < self.flight_max_tension:
                raise ValueError(f"need min_tension < flight_max_tension, got {self.min_tension} and "
                                 f"{self.flight_max_tension}")
            self._flight_allocator = self.make_allocator(self.min_tension, min(self.flight_max_tension,
                                                                               self.max_tension))
        self._has_target = "target_speed" in self.reader.layout

    def initial_state(self) -> dict[str, Any]:
        state = super().initial_state()
        # The episode starts standing on the ground: a stance whose "last stance" is the desired one.
        if self.launch_time > 0.0:
            state.update(phase="launch", phase_id=2)
        else:
            state.update(phase="stance", phase_id=1)
        state.update(stance_time=self.stance_time, hops=0, energy=0.0, placement_integral=0.0, hop_distance=0.0,
                     hop_start=0.0)
        return state

    # -- control law ---------------------------------------------------------------------------------------------------

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        kin, r = self.kin, self.reader
        kin.pose(obs)
        cone = None  # (leg Jacobians, e, e_perp) of a stance with force_priority="cone": its fallback's metric
        v_target = r.scalar(obs, "target_speed") if self._has_target else self.default_target_speed
        if self.speed_command_limit is not None:
            v_target = min(v_target, self.speed_command_limit)
        com = kin.com()
        com_vel = kin.com_velocity()
        pitch = r.scalar(obs, "torso_pitch")
        pitch_rate = r.scalar(obs, "torso_pitch_rate")
        foot_force = float(sum(r(obs, "foot_contact").tolist()))  # np.sum's answer for two, without its cost
        state["hop_distance"] += float(com_vel[0]) * self.dt  # the COM's advance since the last lift-off
        points = [kin.foot_point(s, self.contact_along) for s in range(2)]
        p = 0.5 * (points[0] + points[1])
        leg = com - p
        leg[1] = 0.0
        length = math.sqrt(leg @ leg)  # np.linalg.norm's answer
        e = leg / max(length, 1e-6)
        p_vel = 0.5 * (kin.point_velocity(0, points[0]) + kin.point_velocity(1, points[1]))
        length_rate = float(e @ (com_vel - p_vel))

        # Phase logic.
        if state["phase"] == "launch" and state["phase_time"] >= self.launch_time - 1e-9:
            self._set_phase(state, "flight")
        if state["phase"] == "flight":
            descending = com_vel[2] < 0.0 or not self.touchdown_descending
            if foot_force > self.touchdown_force and state["phase_time"] > self.min_flight_time and descending:
                state["touchdown_speed"] = float(com_vel[0])
                self._set_phase(state, "stance")
        else:
            # Lift-off only when the feet leave the ground: a swing command while they still touch would drag them.
            # With liftoff_extending, only while the leg extends (the touch signal also drops in the landing bounce).
            extending = (length_rate > 0.0 and state["phase"] == "stance") or not self.liftoff_extending
            # Raibert's second rule: also lift off when the leg reaches l0 while extending (the heavy legs, 2.5-4 kg
            # of rotor inertia per wire, otherwise keep pressing on the floor until they are straight).
            at_rest = (self.liftoff_at_rest_length and state["phase"] == "stance" and length_rate > 0.0
                       and length >= self.rest_length)
            if state["phase_time"] >= self.min_stance_time and (
                    (foot_force < self.touchdown_force and extending) or at_rest):
                state["stance_time"] = state["phase_time"]
                state["hops"] += 1
                if self.speed_integral_gain and state["phase"] == "stance":
                    # Integral action on the foot placement, once per hop on the lift-off (or hop-mean) speed error.
                    v_hop = float(com_vel[0])
                    if self.speed_integral_hop_mean and state["hops"] > 1:  # hop 1 includes the launch from rest
                        # over the steps since the hop's first (hop_start), this one included
                        v_hop = state["hop_distance"] / (state["t"] + self.dt - state["hop_start"])
                    state["placement_integral"] = float(np.clip(
                        state["placement_integral"] + self.speed_integral_gain * (v_hop - v_target),
                        -self.speed_integral_limit, self.speed_integral_limit))
                state["hop_distance"], state["hop_start"] = 0.0, state["t"] + self.dt
                self._set_phase(state, "flight")

        pitch_target = self.pitch_target
        if self.pitch_speed_gain:
            # Lean with the speed error (the gait's speed follows the torso pitch, tools/hop_search/README.md).
            pitch_target += float(np.clip(self.pitch_speed_gain * (v_target - float(com_vel[0])),
                                          -self.pitch_speed_limit, self.pitch_speed_limit))
        pitch_moment = -self.pitch_kp * (pitch - pitch_target) - self.pitch_kd * pitch_rate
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
            v_energy = float(com_vel[0]) if self.energy_measured_speed else v_target
            apex = self.apex_height + self.apex_height_speed * max(float(com_vel[0]) - self.speed_reference, 0.0)
            energy_target = (self.mass * self.gravity * (self.rest_length + apex)
                             + 0.5 * self.mass * v_energy * v_energy)
            state["energy"] = energy
            u_energy = 0.0
            if length_rate < 0.0:
                state["compressed"] = True
            # Decompression: the leg extends (with decompression_after_bottom, only once it has compressed in this
            # stance: it also extends briefly in the landing bounce, and the energy pump then fired into the impact).
            decompressing = length_rate > 0.0 and (state.get("compressed", False) or not self.decompression_after_bottom)
            if decompressing or state["hops"] == 0:  # the first stance launches from standing
                u_energy = min(max(self.energy_gain * (energy_target - energy), 0.0), self.energy_force_max)
            if decompressing and (self.liftoff_pitch_rate or self.liftoff_pitch_rate_speed):
                # Decompression: servo the pitch rate to liftoff_pitch_rate (+ liftoff_pitch_rate_speed v: the
                # stride, the flight's hip excursion and so its nose-down reaction grow with the speed), which the
                # flight's leg swing undoes.
                rate_speed = state.get("touchdown_speed", 0.0) if self.liftoff_rate_touchdown_speed else float(com_vel[0])
                if self.liftoff_rate_speed_cap:
                    rate_speed = min(rate_speed, v_target)  # faster than v*: no more pitch rate, no more push
                rate_target = self.liftoff_pitch_rate + self.liftoff_pitch_rate_speed * rate_speed
                pitch_moment += self.pitch_kd * rate_target
            axial = self.stiffness * compression - self.damping * length_rate + u_energy
            axial = max(axial, 0.0)  # the ground only pushes
            if self.axial_force_max is not None:
                axial = min(axial, self.axial_force_max * self.mass * self.gravity)
            e_perp = np.array([e[2], 0.0, -e[0]])  # e turned by -90 deg about y: a force along it pitches nose-up
            if self.stance_push_impulse_max is not None and state["hops"] > 0:
                # Budget of the forward impulse of the pitch servo's force in one stance: once spent, no more
                # forward push (the runaway of the faster settings, tools/hop_search/README.md).
                push = state.get("push_impulse", 0.0)
                force_x = pitch_moment / max(length, 0.2) * e_perp[0]
                if force_x > 0.0 and push >= self.stance_push_impulse_max:
                    pitch_moment = 0.0
                    force_x = 0.0
                state["push_impulse"] = push + max(force_x, 0.0) * self.dt
            jacobians = [kin.point_jacobian(s, points[s]) for s in range(2)]
            tau_axial, tau_pitch = np.zeros(6), np.zeros(6)
            for s in range(2):
                tau_axial[3 * s:3 * s + 3] = -jacobians[s].T @ (0.5 * e)
                tau_pitch[3 * s:3 * s + 3] = -jacobians[s].T @ (0.5 * (pitch_moment / max(length, 0.2)) * e_perp)
            # 3D: the roll servo, the left and right legs pushing unequally along the leg (0 on the planar model)
            delta = self.roll_forces(obs, points, e, self.roll_kp, self.roll_kd)
            if delta:
                for s in range(2):
                    tau_pitch[3 * s:3 * s + 3] += -jacobians[s].T @ ((delta if s == 0 else -delta) * e)
            tau = axial * tau_axial + tau_pitch
            if self.force_priority == "pitch":
                tau, axial = self._pitch_priority(tau_axial, tau_pitch, axial, state)
            elif self.force_priority == "axial":
                tau, axial = self._axial_priority(tau_axial, tau_pitch, axial)
            elif self.force_priority == "cone":
                cone = (jacobians, e, e_perp)
            state["axial"], state["u_energy"], state["energy_target"] = axial, u_energy, energy_target
        else:
            if state["phase_time"] == 0.0:
                state["swing_target"], state["compressed"], state["push_impulse"] = None, False, 0.0
            v = float(com_vel[0])
            x_f = v * state["stance_time"] / 2.0 + self.speed_gain * (v - v_target) + state["placement_integral"]
            x_f += self.placement_offset
            # A nose-down torso at touchdown is pitched back up in stance by pushing the feet backwards, which speeds
            # the robot up: place the feet further ahead for it.
            x_f += self.placement_pitch_gain * (self.pitch_target - pitch)
            if self.overspeed_placement_gain:
                # One-sided placement gain against the stance speed runaway (tools/hop_search/README.md).
                x_f += self.overspeed_placement_gain * max(v - min(self.overspeed_speed, v_target), 0.0)
            x_f = min(max(x_f, -0.6 * self.rest_length), 0.6 * self.rest_length)  # np.clip's, on floats
            leg_target = self.touchdown_length
            if self.touchdown_length_speed:
                leg_target += self.touchdown_length_speed * (v - self.speed_reference)
                leg_target = min(leg_target, 0.98 * self.rest_length)
            if self.retraction_length is not None and state["phase_time"] < self.retraction_time:
                leg_target = self.retraction_length  # a short leg swings with less reaction on the torso pitch
            z_f = -math.sqrt(max(leg_target ** 2 - x_f ** 2, 0.01))
            state["foot_target"] = (x_f, z_f)
            # Time left until the foot target reaches the floor (ballistic COM).
            vz = float(com_vel[2])
            clearance = float(com[2]) + z_f
            t_left = (vz + math.sqrt(max(vz * vz + 2.0 * self.gravity * clearance, 0.0))) / self.gravity
            foot_rate = None
            if self.touchdown_speed_matching or self.touchdown_descent_matching:
                # Touchdown velocity matching: in the last matching_window s the foot target moves backwards and up
                # relative to the COM so that the foot meets the floor with (1 - matching) of the COM's velocity,
                # not all of it: each landing was an inelastic impact along the leg (the legs carry 2.5-4 kg of rotor
                # inertia per wire) that took ~0.18 m/s of forward speed (tools/hop_search/README.md).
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
            ik_com = com
            if self.touchdown_pitch_prediction:
                # Inverse kinematics for the torso pitch predicted at touchdown (pitch + gain x rate x time left):
                # the joint targets are those of the landing posture from early in the flight on, and the torso's
                # nose-down rotation, which moves the foot backwards, is anticipated (the foot landed ~2 cm short,
                # tools/hop_search/README.md).
                saved_root = kin.data.qpos[:7].copy()
                self._pitch_pose(self.touchdown_pitch_prediction * pitch_rate * t_left)
                ik_com = kin.com()
            target = kin.legs_ik((ik_com[0] + x_f, ik_com[2] + z_f), self.contact_along, self.touchdown_foot_pitch)
            if self.touchdown_pitch_prediction:
                kin.data.qpos[:7] = saved_root  # back to the observed torso pitch (_pitch_pose left the tendons)
                mujoco.mj_kinematics(kin.model, kin.data)
                mujoco.mj_comPos(kin.model, kin.data)
            if self.swing_lead:
                # Lead the PD's lag: extrapolate the (moving) joint target by swing_lead seconds.
                previous = state.get("swing_target")
                state["swing_target"] = target
                if previous is not None:
                    target = target + (self.swing_lead / self.dt) * (target - previous)
            target_rate = np.zeros(6)
            if foot_rate is not None:
                # Joint rates of that foot velocity (contact point x, z and foot pitch held), at the current posture.
                for s in range(2):
                    target_rate[3 * s:3 * s + 3] = kin.leg_rates(s, self.contact_along, foot_rate)
            tau = self.swing_kp * (target - kin.leg_angles()) - self.swing_kd * (kin.leg_velocities() - target_rate)
            # Bounded so that the QP stays feasible: beyond it the least-squares answer gives up the ankle first.
            tau = np.minimum(np.maximum(tau, -self.swing_torque_limit), self.swing_torque_limit)  # np.clip's

        tensions = np.zeros(10)
        allocator = self._flight_allocator if state["phase"] == "flight" else None
        metrics = None
        if cone is not None:
            # A leg beyond the wires takes the answer of the fallback with the cone metric, built only for it (most
            # stance steps are within the wires; a leg within them gets the exact answer whatever the metric).
            jacobians, e, e_perp = cone
            metrics = [functools.partial(self._cone_metric, J, e, e_perp) for J in jacobians]
        tensions[:8], state["qp_feasible"] = self.leg_tensions(tau, allocator, metrics)
        tail_moment = 0.0
        if state["phase"] == "flight" and self.tail_swing_feedforward:
            # Against the reaction of the swing's hip torques on the torso (sign and size searched).
            tail_moment = self.tail_swing_feedforward * float(tau[0] + tau[3])
        tensions[8:] = self._tail_tensions(pitch, pitch_rate, tail_moment)
        if state["phase"] == "stance" and self.tail_stance_tension:
            # Reset the tail to its lower stop in stance (the reaction goes to the ground through the stance pitch
            # servo), so that the flight's tail servo has its whole upward stroke against the swing's nose-down pitch.
            wire = 9 if self.tail_stance_tension > 0.0 else 8  # negative: the upper wire (reset to the upper stop)
            tensions[wire] = min(tensions[wire] + abs(self.tail_stance_tension), self.max_tension)
        if self.landing_max_tension is not None and state["phase"] == "stance" and \
                state["phase_time"] < self.landing_time - 1e-9:
            # -v1: the landing impact yanks the wires out against the resting drums; less tension before it.
            tensions[:8] = np.minimum(tensions[:8], max(self.landing_max_tension, self.min_tension))
        if self.overload_guard is not None:
            # -v1: a wire reeling in at speed v carries the rotor's momentum; when the joint stops it the cable's
            # tension peaks near T + Z v (Z = sqrt(cable stiffness x rotor mass)): cap T at guard - Z v.
            reel = np.maximum(-r(obs, "wire_velocity")[:8], 0.0)
            cap = np.maximum(self.overload_guard - self.guard_impedance * reel, self.min_tension)
            tensions[:8] = np.minimum(tensions[:8], cap)
        state.update(leg_length=length, length_rate=length_rate, torques=tau, tensions=tensions)  # diagnostics
        self._advance(state)
        return self.tension_to_action(tensions)

    def _pitch_pose(self, delta: float) -> None:
        """Pose the own model with the torso pitched ``delta`` rad further nose-up (positions and COM only)."""
        kin = self.kin
        if kin.is_planar:
            kin.data.qpos[2] += delta
        else:  # a rotation about the heading frame's y axis (about +y by -delta: nose-up), applied in the world frame
            q = np.zeros(4)
            mujoco.mju_mulQuat(q, np.array([math.cos(delta / 2), 0.0, -math.sin(delta / 2), 0.0]), kin.data.qpos[3:7])
            kin.data.qpos[3:7] = q
        mujoco.mj_kinematics(kin.model, kin.data)
        mujoco.mj_comPos(kin.model, kin.data)

    def _pitch_priority(self, tau_axial: np.ndarray, tau_pitch: np.ndarray, axial: float,
                        state: dict[str, Any]) -> tuple[np.ndarray, float]:
        """Largest axial force <= ``axial`` whose torques, with the pitch servo's, the wires give (QP feasible):
        bisection on the axial force (``pitch_priority``). Beyond the wires' reach the least-squares fallback
        would give up a mix of both, mostly the pitch moment; this gives up thrust instead."""
        tau = axial * tau_axial + tau_pitch
        if self._feasible(tau):
            return tau, axial
        lo, hi = 0.0, axial
        if not self._feasible(tau_pitch):
            return tau_pitch, 0.0  # not even the pitch servo alone: the QP's least squares does what it can
        for _ in range(6):
            mid = 0.5 * (lo + hi)
            if self._feasible(mid * tau_axial + tau_pitch):
                lo = mid
            else:
                hi = mid
        return lo * tau_axial + tau_pitch, lo

    def _axial_priority(self, tau_axial: np.ndarray, tau_pitch: np.ndarray,
                        axial: float) -> tuple[np.ndarray, float]:
        """The axial force and the largest fraction of the pitch servo's torques that the wires give together
        (bisection on the fraction); if the axial force alone is out of reach, the largest axial force alone."""
        tau = axial * tau_axial + tau_pitch
        if self._feasible(tau):
            return tau, axial
        if self._feasible(axial * tau_axial):
            lo, hi = 0.0, 1.0
            for _ in range(6):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if self._feasible(axial * tau_axial + mid * tau_pitch) else (lo, mid)
            return axial * tau_axial + lo * tau_pitch, axial
        lo, hi = 0.0, axial
        for _ in range(6):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if self._feasible(mid * tau_axial) else (lo, mid)
        return lo * tau_axial, lo

    def _cone_metric(self, jacobian: np.ndarray, e: np.ndarray, e_perp: np.ndarray) -> np.ndarray:
        """Metric (3 x 3) of one leg's joint-torque error for ``force_priority="cone"``: the error written in the
        basis of the torques of a unit ground force along the leg (e), across it (e_perp) and of a unit moment at
        the contact (the torque direction of neither), weighted by ``cone_weights``.

        The inverse of the basis [u, v, w] (u, v the two force torques, w their unit normal) is its reciprocal
        basis, rows (v x w, w x u, u x v) / det, in floats (np.cross, column_stack and an SVD cost ~40 us); at a
        (nearly) singular posture (a straight leg: u, v parallel) the pseudo-inverse as before."""
        (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = jacobian.tolist()
        e0, e1, e2 = e.tolist()
        p0, p1, p2 = e_perp.tolist()
        u = (-(j00 * e0 + j10 * e1 + j20 * e2), -(j01 * e0 + j11 * e1 + j21 * e2), -(j02 * e0 + j12 * e1 + j22 * e2))
        v = (-(j00 * p0 + j10 * p1 + j20 * p2), -(j01 * p0 + j11 * p1 + j21 * p2), -(j02 * p0 + j12 * p1 + j22 * p2))
        w = _cross(u, v)
        size = math.sqrt(_dot(w, w))
        if size <= 1e-6 * math.sqrt(_dot(u, u) * _dot(v, v)):
            # pinv: at a singular posture (a straight leg) the basis is degenerate; no crash, the nearest answer
            t_moment = np.array(w) / max(size, 1e-9)
            basis = np.column_stack([u, v, t_moment])
            return self.cone_weights[:, None] * np.linalg.pinv(basis)
        w = (w[0] / size, w[1] / size, w[2] / size)
        rows = (_cross(v, w), _cross(w, u), _cross(u, v))
        det = _dot(u, rows[0])
        return np.array([[weight * x / det for x in row] for weight, row in zip(self._cone_weights, rows)])

    def _feasible(self, tau: np.ndarray) -> bool:
        for side in range(2):
            if not self.allocator.solve(self.kin.leg_moment_arm_matrix(side), tau[3 * side:3 * side + 3]).feasible:
                return False
        return True

    def _tail_tensions(self, pitch: float, pitch_rate: float, feedforward: float = 0.0) -> np.ndarray:
        """Tail (upper, lower) tensions (N) for the pitch moment of the tail wrench (plus ``feedforward`` N m)."""
        moment = -self.tail_kp * (pitch - self.pitch_target) - self.tail_kd * pitch_rate  # N m on the torso, nose-up
        moment += feedforward
        # The torso feels the reaction of the base joint's torque, 0.035 m (the relay arm at every tail joint) times
        # the tension difference: pulling the upper wire swings the tail up and pitches the torso nose-up, the lower
        # wire nose-down (measured in free fall, tools/hop_search/README.md; this law had the opposite sign before,
        # which made the tail servo destabilising).
        difference = moment / 0.035
        upper = self.tail_cocontraction + max(difference, 0.0)
        lower = self.tail_cocontraction + max(-difference, 0.0)
        lo, hi = self.env_min_tension, self.max_tension
        return np.array([min(max(upper, lo), hi), min(max(lower, lo), hi)])  # np.clip's answer, on floats


def _cross(u, v) -> tuple[float, float, float]:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _dot(u, v) -> float:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
