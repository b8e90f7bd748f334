"""KangarooHop: continuous hopping at a commanded forward speed."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import utils

from ..robot import STANDING_PITCH, STANDING_TORSO_HEIGHT
from . import checks
from .base import KangarooEnv
from .gait import MIN_IN_PHASE_FRACTION, StanceTracker

#: Target speeds (m/s) the task accepts: from hopping in place up to 1.5 x the paper's 2 m/s design gait.
TARGET_SPEED_RANGE = (0.0, 3.0)
DEFAULT_TARGET_SPEED = 2.0  # m/s, [P] §III-B: the design gait's constant horizontal speed
#: -v1: single support (one foot down, the other up) costs GAIT_COST_WEIGHT per step (docstring "Rewards"). CHOSEN:
#: 0.6 of the healthy reward, so that a gait on one foot at a time pays less than the in-phase hop at the same speed.
GAIT_COST_WEIGHT = 0.3


class KangarooHopEnv(KangarooEnv, utils.EzPickle):
    r"""
    ## Description
    The wire-driven kangaroo robot of Yoshimura et al. ([P]) hops continuously at a commanded forward
    speed, the task the paper designed its legs for (2 m/s, stance 0.2 s, flight 0.3 s, [P] §III-B). Both hind
    legs (three joints, four wires each) and the eight-joint elastic tail (two wires) are driven by ten direct-drive
    wire modules. `variant="planar"` keeps the robot in the sagittal plane (`kangaroo_gym/KangarooHop-v1`);
    `variant="3d"` frees it (`kangaroo_gym/KangarooHop3D-v1`), where it must also keep its heading and balance.
    The -v0 ids (`version="v0"`) are superseded: their wires could push and their stops and floor were soft
    (Version History); they stay registered, unchanged, to reproduce published results.

    ## Action Space
    `Box(-1, 1, (10,), float32)`: one commanded tension per wire, `env.unwrapped.action_to_tension(a)` newtons:
    -1 -> `min_tension`, 0 -> `env.unwrapped.neutral_tension`, +1 -> `max_tension` (default 10 and 500 N), linear
    on each side of 0. The neutral tensions (`neutral_tension="standing"`, the default) are those that hold the
    standing posture (each foot carrying half the weight, the paper's QP with every wire at 30 N or more: about
    30, 55, 244 and 91 N on each leg's four wires, 30 N on the tail's, under which the tail of the `home` keyframe
    hangs at rest), so an untrained policy's mean action stands (0.9-1.9 s, seeds 0-9, before the open-loop
    stance tips over: tension commands give the joints no stiffness) instead of pulling 255 N on every wire; `neutral_tension="midpoint"` maps linearly, as -v0 does.
    `env.unwrapped.tension_to_action(f)` is the inverse. Values outside [-1, 1] are clipped; NaN, inf or a wrong
    shape raise `ValueError`. The command goes through the wire module (MuJoCo `dcmotor` on a drum: 40 A, 50 V
    back-EMF, rotor inertia, relay friction) and the wire (a pull-only cable of Dyneema line, stiffness 1.5e5 N per
    unit strain), so the tension the leg receives is what the motor and the line deliver (`info["wire_tension"]`,
    never below 0 N).

    | Num | Wire (`env.unwrapped.wire_names`) | MJCF actuator               | Min          | Max          | Unit |
    |-----|-----------------------------------|-----------------------------|--------------|--------------|------|
    | 0-3 | left_gluteal_vastus, left_rectus_femoris, left_gastrocnemius, left_iliopsoas_tibialis | `<wire>_module` | min_tension | max_tension | N |
    | 4-7 | the same four, right leg          | `<wire>_module`             | min_tension  | max_tension  | N    |
    | 8   | tail_upper (bends the tail up)    | `tail_upper_module`         | min_tension  | max_tension  | N    |
    | 9   | tail_lower (bends the tail down)  | `tail_lower_module`         | min_tension  | max_tension  | N    |

    ## Observation Space
    `Box(-inf, inf, (77,), float32)` planar, `(85,)` 3D; every part by name through
    `env.unwrapped.obs_index(name)` (a slice) or `env.unwrapped.observation_layout`, per-element labels in
    `env.unwrapped.observation_labels`. Only what the robot senses, or what a state estimator gives it (torso
    height and velocity, as in Gymnasium's Hopper): no horizontal world position, no delivered (actual) tension, no
    contact force but the touch sensors'.

    | Index planar | Index 3D | Part                     | Content                                               | Unit  |
    |--------------|----------|--------------------------|-------------------------------------------------------|-------|
    | 0-5          | 0-5      | `leg_joint_angle`        | left hip, knee, ankle, right hip, knee, ankle; + = extension | rad |
    | 6-13         | 6-13     | `tail_joint_angle`       | base to tip; + = up                                   | rad   |
    | 14-19        | 14-19    | `leg_joint_velocity`     | same order as the angles                              | rad/s |
    | 20-27        | 20-27    | `tail_joint_velocity`    | base to tip                                           | rad/s |
    | 28           | 28       | `torso_height`           | torso centre above the floor                          | m     |
    | 29           | 29       | `torso_pitch`            | long axis above the horizontal, + = nose up           | rad   |
    | 30-31        | 30-32    | `torso_velocity`         | torso centre: forward, (left,) up, heading frame      | m/s   |
    | 32           | 33       | `torso_pitch_rate`       | d(torso_pitch)/dt                                     | rad/s |
    | -            | 34-37    | `torso_orientation`      | IMU quaternion (w, x, y, z), world frame              |       |
    | -            | 38-40    | `torso_angular_velocity` | IMU gyro, torso frame                                 | rad/s |
    | 33-42        | 41-50    | `wire_length`            | spool to insertion, `wire_names` order                | m     |
    | 43-52        | 51-60    | `wire_velocity`          | + = the wire lengthens                                | m/s   |
    | 53-62        | 61-70    | `wire_tension_measured`  | Kt I / r from the motor current (+ noise if enabled)  | N     |
    | 63-64        | 71-72    | `foot_contact`           | left, right sole touch sensor (normal force)          | N     |
    | 65           | 73       | `tail_contact`           | sum of the eight tail-link touch sensors              | N     |
    | 66           | 74       | `target_speed`           | the commanded forward speed (constant in an episode)  | m/s   |
    | 67-76        | 75-84    | `previous_action`        | the last (clipped) action; 0 after reset (-v0: -1)    |       |

    Jump and TailSit have the same layout without `target_speed` (the parts after it move down by one).
    Touch, wire and current readings are those of the last physics step's start (0.5 ms old on -v1), as a sensor
    sampled at that tick; joint and torso states are the integrated state. `wire_length` is the wire's path from
    its drum exit to its insertion; `wire_tension_measured` never exceeds the module's 500 N, however hard the
    line is pulled from outside (the delivered tension, `info["wire_tension"]`, can: see `wire_overload`).

    ## Rewards
    `reward = forward + healthy + ctrl + attitude + lateral + gait + action_rate + overload` (-v0: the first
    five), each returned signed in `info` as `reward_<term>`:
    - `forward = forward_reward_weight * exp(-((v - v*) / speed_tolerance)^2)`, v the forward speed of the centre
      of mass over the control step (`info["forward_speed"]`), v* the target speed;
    - `healthy = healthy_reward` on every step that does not end in a fall (0 on the falling step);
    - `ctrl = -ctrl_cost_weight * sum_i (commanded tension_i / 500 N)^2`;
    - `attitude = -attitude_cost_weight * ((pitch - standing pitch)^2 + roll^2 + yaw^2)` (roll and yaw are 0 in
      the planar variant; standing pitch = 20 deg, [P] §VI);
    - `lateral = -lateral_cost_weight * v_left^2`, the sideways centre-of-mass speed (0 in the planar variant);
    - `gait = -gait_cost_weight` on a step in single support (one foot touching, the other not), else 0: the
      kangaroo hops with its legs in phase;
    - `action_rate = -action_rate_cost_weight * sum_i ((f_i - f_i,prev) / 500 N)^2`, the change of each
      commanded tension since the last control step (chatter);
    - `overload = -overload_cost_weight * sum_i max(0, F_i / wire_rated_load - 1)`, F_i the wire's peak
      delivered tension over the physics steps of this control step (`info["wire_tension_peak"]`).

    ## Starting State
    Standing on flat feet in the `home` keyframe (torso 20 deg nose-up, the tail hanging at rest; -v0: straight), every wire commanded at
    its neutral tension (action 0; -v0: `min_tension`, action -1) and its drum wound in so that it holds it. Uniform noise in [-reset_noise_scale, reset_noise_scale] is added to the leg and tail joint
    angles and to every velocity, then the root height is corrected so the soles still just touch the floor.
    `reset(options={"target_speed": v})` sets the target speed of that episode (range `TARGET_SPEED_RANGE` =
    [0, 3] m/s); without it the constructor's `target_speed` is used, or with `target_speed_range=(lo, hi)` one
    drawn uniformly per episode from the env's seed (a speed-command curriculum for training; success is judged
    against the episode's own target). With `start_states=PATH` (a training option, off by default) a share
    `start_state_probability` of the resets instead restore a recorded state of a hop (e.g. the Raibert hopper's,
    `python -m training.start_states`), without reset noise; the episode's elapsed time, hop count and distance
    start there.

    ## Episode End
    - Termination (a fall): torso centre below `min_torso_height`, pitch outside `pitch_range`, |roll| above
      `max_roll` (3D), or any robot body other than the feet and the tail touching the floor.
    - Truncation: 10 s (`max_episode_steps=1000` at the default 100 Hz control), or a physics divergence (MuJoCo
      warning or non-finite state: `info["physics_diverged"] = True`, the last finite observation is returned).

    ## Success (`info["is_success"]`)
    At the current step: no fall, at least 1 s elapsed, the mean forward speed since reset within
    `success_speed_tolerance` x target (at least 0.1 m/s) of the target, and at least `min_hop_rate` hops per
    second so far. A hop is a flight phase (no robot-floor contact, checked at every control step) of at least
    `min_flight_time` ending in a touchdown. -v1 also needs: no wire overload in the episode, and (`gait=
    "in-phase"`, the default) both feet landing and leaving together: of the stances so far (a stance lasts from
    the first foot's touchdown to the last foot's lift-off) at least 90 % have the two feet's ground contacts
    overlapping by half the stance or more (`info["in_phase_fraction"]`); `gait="any"` drops this.

    ## Info
    The common entries (`wire_tension` N actual, `wire_tension_measured` N, `motor_current` A, `electrical_power`
    W total, `torso_height` m, `torso_pitch` rad, `com_velocity` m/s world, `foot_contact` N, `tail_contact` N,
    `is_success`, `physics_diverged`, `reward_<term>`), plus `hop_count`, `forward_speed` (m/s, centre of mass over
    the last control step), `target_speed` (m/s) and `cost_of_transport` = electrical energy drawn since reset
    (power sampled once per control step, regeneration not credited) / (m g x |forward distance since reset|);
    `inf` until the robot has moved 1 cm. -v1 adds `wire_tension_peak` (10,) N (largest delivered tension of each
    wire over this control step's physics steps), `wire_overload` (bool: one of them exceeded
    `env.unwrapped.wire_rated_load`, 780 N), `stance_count` and `in_phase_fraction`.

    ## Arguments
    | Parameter                 | Type  | Default  | Description                                                |
    |---------------------------|-------|----------|------------------------------------------------------------|
    | `variant`                 | str   | "planar" | "planar" or "3d"                                           |
    | `target_speed`            | float | 2.0      | forward speed to hold (m/s), in [0, 3]                     |
    | `target_speed_range`      | tuple | None     | (lo, hi) in [0, 3]: a target drawn per episode instead     |
    | `forward_reward_weight`   | float | 1.0      | weight of `forward`                                        |
    | `speed_tolerance`         | float | 1.0      | width of the speed kernel (m/s)                            |
    | `healthy_reward`          | float | 0.5      | reward per step without a fall                             |
    | `ctrl_cost_weight`        | float | 0.01     | weight of the tension cost                                 |
    | `attitude_cost_weight`    | float | 0.5      | weight of the attitude cost (1/rad^2)                      |
    | `lateral_cost_weight`     | float | 0.5      | weight of the sideways-speed cost (s^2/m^2)                |
    | `gait_cost_weight`        | float | 0.3      | -v1: cost per step of single support                       |
    | `gait`                    | str   | None     | -v1: "in-phase" (default) or "any": what success asks of the gait |
    | `action_rate_cost_weight` | float | 0.1      | -v1: weight of the tension-change cost                     |
    | `overload_cost_weight`    | float | 1.0      | -v1: weight of the overload cost                           |
    | `min_torso_height`        | float | 0.30     | fall below this torso height (m); standing is 0.55 m       |
    | `pitch_range`             | tuple | (-0.4, 1.2) | allowed torso pitch (rad)                               |
    | `max_roll`                | float | 0.6      | allowed |roll| in 3D (rad)                                  |
    | `min_flight_time`         | float | 0.05     | shortest flight that counts as a hop (s)                   |
    | `success_speed_tolerance` | float | 0.1      | relative speed tolerance of success                        |
    | `min_hop_rate`            | float | 1.0      | hops per second needed for success                         |
    | `version`                 | str   | "v1"     | "v1" (the faithful robot) or "v0" (superseded)             |
    | `frame_skip`              | int   | None     | physics steps per control step; None = 100 Hz control (-v1: 20 of 0.5 ms, -v0: 10 of 1 ms) |
    | `physics_timestep`        | float | None     | MuJoCo step (s); None = the model's (-v1 0.5 ms, -v0 1 ms) |
    | `min_tension`, `max_tension` | float | 10, 500 | tension (N) of action -1 and +1 (the paper used 145 and 450 N caps) |
    | `neutral_tension`         | str   | "standing" | -v1: what action 0 commands, "standing" or "midpoint"    |
    | `reset_noise_scale`       | float | 0.01     | reset noise half-width (rad, rad/s, m/s)                   |
    | `command_delay`           | float | 0.0      | transport delay of the tension commands (s)                |
    | `tension_noise_std`       | float | 0.0      | std of the measured-tension noise (N)                      |
    | `contact_threshold`       | float | 5.0      | touch force (N) that counts as contact                     |
    | `slack_wires`             | bool  | False    | -v0 only: rotors as spool joints, wires as ropes           |
    | `randomize`               | bool, dict | False | domain randomization (`kangaroo_gym.envs.randomization`)  |
    | `start_states`            | path  | None     | training option: a bank of recorded states some episodes start in (`kangaroo_gym.envs.start_states`; `python -m training.start_states`) |
    | `start_state_probability` | float | 0.5      | share of resets that start from `start_states` (the others stand) |
    | `render_mode`, `width`, `height`, `camera_name`, `default_camera_config` | | | rendering (camera "track" follows the robot) |

    ## Version History
    - v1: the faithful robot (envs_assets/README.md). Each wire is a pull-only cable (Dyneema SK78, 2 mm, EA
      1.5e5 N) wound on its module's drum (the rotor's inertia on the drum, not on the wire), so it never pushes;
      a rated load of 780 N per wire (breaking load 3.9 kN / safety factor 5) with `info["wire_overload"]` and an
      `overload` cost; joint stops and the floor hard (constraint time constant 0.5 ms, a 0.5 ms step, MuJoCo's
      discrete integrator; 20 physics steps per 10 ms control step); action 0 = the standing tensions and the
      robot starts there, its tail hanging at rest (-v0: straight, which swung onto its stop); reward terms
      `gait`, `action_rate`, `overload`; success needs no overload and the
      in-phase gait. Learned -v0 results do not carry over.
    - v0: initial release (kangaroo_gym 0.1); superseded by v1: its wires could push (the rotor's inertia, down
      to -3.4 kN under adversarial actions) and its joint stops and floor were soft (0.7 rad past a stop, toes
      4-5 cm into the floor).
    """

    _command_names = ("target_speed",)
    _reward_names_by_version = {
        "v0": ("forward", "healthy", "ctrl", "attitude", "lateral"),
        "v1": ("forward", "healthy", "ctrl", "attitude", "lateral", "gait", "action_rate", "overload"),
    }

    def __init__(
        self,
        *,
        target_speed: float = DEFAULT_TARGET_SPEED,
        target_speed_range: tuple[float, float] | None = None,
        forward_reward_weight: float = 1.0,
        speed_tolerance: float = 1.0,
        healthy_reward: float = 0.5,
        ctrl_cost_weight: float = 0.01,
        attitude_cost_weight: float = 0.5,
        lateral_cost_weight: float = 0.5,
        gait_cost_weight: float = GAIT_COST_WEIGHT,
        gait: str | None = None,
        min_torso_height: float = 0.30,
        pitch_range: tuple[float, float] = (-0.4, 1.2),
        max_roll: float = 0.6,
        min_flight_time: float = 0.05,
        success_speed_tolerance: float = 0.1,
        min_hop_rate: float = 1.0,
        **kwargs,
    ):
        utils.EzPickle.__init__(
            self,
            target_speed=target_speed,
            target_speed_range=target_speed_range,
            forward_reward_weight=forward_reward_weight,
            speed_tolerance=speed_tolerance,
            healthy_reward=healthy_reward,
            ctrl_cost_weight=ctrl_cost_weight,
            attitude_cost_weight=attitude_cost_weight,
            lateral_cost_weight=lateral_cost_weight,
            gait_cost_weight=gait_cost_weight,
            gait=gait,
            min_torso_height=min_torso_height,
            pitch_range=pitch_range,
            max_roll=max_roll,
            min_flight_time=min_flight_time,
            success_speed_tolerance=success_speed_tolerance,
            min_hop_rate=min_hop_rate,
            **kwargs,
        )
        self._default_target_speed = _check_target_speed(target_speed)
        self._target_speed_range = (
            None
            if target_speed_range is None
            else checks.interval("target_speed_range", target_speed_range, *TARGET_SPEED_RANGE)
        )
        self._forward_reward_weight = checks.number("forward_reward_weight", forward_reward_weight)
        self._speed_tolerance = checks.number("speed_tolerance", speed_tolerance, 0.0, lo_open=True)  # m/s
        self._healthy_reward = checks.number("healthy_reward", healthy_reward)
        self._ctrl_cost_weight = checks.number("ctrl_cost_weight", ctrl_cost_weight, 0.0)
        self._attitude_cost_weight = checks.number("attitude_cost_weight", attitude_cost_weight, 0.0)
        self._lateral_cost_weight = checks.number("lateral_cost_weight", lateral_cost_weight, 0.0)
        self._gait_cost_weight = checks.number("gait_cost_weight", gait_cost_weight, 0.0)
        if gait is None:  # -v1 counts only the kangaroo's in-phase hop; -v0 any gait
            gait = "any" if kwargs.get("version", "v1") == "v0" else "in-phase"
        self._gait = checks.choice("gait", gait, ("in-phase", "any"))
        self._stances = StanceTracker()
        self._min_torso_height = checks.number(
            "min_torso_height", min_torso_height, 0.0, STANDING_TORSO_HEIGHT, hi_open=True
        )
        self._pitch_range = checks.interval("pitch_range", pitch_range, -math.pi, math.pi, contains=STANDING_PITCH)
        self._max_roll = checks.number("max_roll", max_roll, 0.0, math.pi / 2, lo_open=True)
        self._min_flight_time = checks.number("min_flight_time", min_flight_time, 0.0, 1.0)  # s
        self._success_speed_tolerance = checks.number(
            "success_speed_tolerance", success_speed_tolerance, 0.0, 1.0, lo_open=True
        )  # fraction of the target
        self._min_hop_rate = checks.number("min_hop_rate", min_hop_rate, 0.0, 10.0)  # hops/s
        super().__init__(**kwargs)
        self.target_speed = self._default_target_speed

    _reset_option_names = ("target_speed",)

    def _task_options(self, options: dict[str, Any]) -> dict[str, Any]:
        return {"target_speed": _check_target_speed(options.pop("target_speed"))} if "target_speed" in options else {}

    def _task_reset(self, options: dict[str, Any]) -> None:
        if "target_speed" in options:
            self.target_speed = options["target_speed"]
        elif self._target_speed_range is not None:  # a command per episode, from the env's seed (after the reset noise)
            self.target_speed = float(self.np_random.uniform(*self._target_speed_range))
        else:
            self.target_speed = self._default_target_speed
        self.hop_count = 0
        self.forward_speed = 0.0
        self.energy = 0.0  # J drawn from the supply since reset
        self.elapsed = 0.0  # s since reset
        self._airborne_time = 0.0
        self._start_x = self.com_x
        self.fallen = False
        self._stances.reset()

    def _command(self) -> tuple[float, ...]:
        return (self.target_speed,)

    def _task_step(self, com_x_before: float) -> tuple[dict[str, float], bool]:
        dt = self.dt
        self.elapsed += dt
        v = (self.com_x - com_x_before) / dt
        self.forward_speed = v
        if self.ncon == 0:
            self._airborne_time += dt
        else:
            if self._airborne_time >= self._min_flight_time:
                self.hop_count += 1
            self._airborne_time = 0.0
        if self.electrical_power > 0.0:
            self.energy += self.electrical_power * dt

        fallen = (
            self.fallen_contact
            or self.torso_height < self._min_torso_height
            or self._upright_fail(self._pitch_range, self._max_roll)
        )
        self.fallen = fallen
        pitch_error = self.torso_pitch - self.standing_pitch
        attitude = pitch_error * pitch_error
        lateral = 0.0
        if not self.is_planar:
            roll, yaw = self.torso_roll, self.torso_yaw
            attitude += roll * roll + yaw * yaw
            vx, vy = self._com_velocity[:2].tolist()
            sideways = -math.sin(yaw) * vx + math.cos(yaw) * vy  # centre of mass, heading frame
            lateral = sideways * sideways
        speed_error = (v - self.target_speed) / self._speed_tolerance
        terms = {
            "forward": self._forward_reward_weight * math.exp(-speed_error * speed_error),
            "healthy": 0.0 if fallen else self._healthy_reward,
            "ctrl": -self._ctrl_cost_weight * self._ctrl_cost(),
            "attitude": -self._attitude_cost_weight * attitude,
            "lateral": -self._lateral_cost_weight * lateral,
        }
        if self.version != "v0":
            left, right = self._foot_force > self._contact_threshold
            self._stances.update(bool(left), bool(right))
            terms["gait"] = -self._gait_cost_weight * float(left != right)  # one foot down, the other up
        return self._v1_costs(terms), fallen

    def _task_success(self) -> bool:
        if self.fallen or self.elapsed < 1.0 - 1e-9:
            return False
        if self.version != "v0":
            if self.wire_overloaded:
                return False
            if self._gait == "in-phase" and self._stances.in_phase_fraction < MIN_IN_PHASE_FRACTION:
                return False
        mean_speed = (self.com_x - self._start_x) / self.elapsed
        tolerance = max(self._success_speed_tolerance * self.target_speed, 0.1)
        return abs(mean_speed - self.target_speed) <= tolerance and self.hop_count >= self._min_hop_rate * self.elapsed

    def _task_info(self, info: dict[str, Any]) -> None:
        distance = abs(self.com_x - self._start_x)
        info["hop_count"] = self.hop_count
        info["forward_speed"] = self.forward_speed
        info["target_speed"] = self.target_speed
        # inf, not NaN, while undefined: NaN != NaN would make equal episodes compare unequal.
        info["cost_of_transport"] = self.energy / (self.body_weight * distance) if distance >= 0.01 else math.inf
        if self.version != "v0":
            info["stance_count"] = self._stances.stances
            info["in_phase_fraction"] = self._stances.in_phase_fraction


def _check_target_speed(value) -> float:
    lo, hi = TARGET_SPEED_RANGE
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"target_speed must be a number in [{lo}, {hi}] m/s, got {value!r}")
    v = float(value)
    if not (np.isfinite(v) and lo <= v <= hi):
        raise ValueError(f"target_speed must be in [{lo}, {hi}] m/s, got {value!r}")
    return v
