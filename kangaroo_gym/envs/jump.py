"""KangarooJump: one jump as high as possible from standing, landing upright and coming to rest."""

from __future__ import annotations

import math
from typing import Any

from gymnasium import utils

from ..robot import STANDING_PITCH, STANDING_TORSO_HEIGHT
from . import checks
from .base import KangarooEnv

#: -v1 default of `rest_reward_weight`: after a landing (~0.7 s into the 3 s episode) rest pays up to ~22, about half
#: of what a 0.43 m jump earns (`jump` + `lift`). CHOSEN: with -v0's 0.02 (at most ~4) PPO on -v1 learnt to jump
#: 0.43 m, land and stay up the 3 s, but ended the episodes still moving or on one foot (0/10 at 1e6 steps).
REST_REWARD_WEIGHT = 0.1
REST_REWARD_WEIGHT_V0 = 0.02

#: -v1 `lift` forms (``lift_mode``): the potential-based shaping, or the record of the ballistic apex.
LIFT_MODES = ("potential", "record")


class KangarooJumpEnv(KangarooEnv, utils.EzPickle):
    r"""
    ## Description
    The wire-driven kangaroo robot ([P]) stands at rest, jumps once as high as it can, lands upright on
    its feet and comes to rest: the paper's single-jump experiment ([P] §VI-A, where 145 N wires lifted the hip
    about 10 cm) without its belts and with the whole tension range of the modules. `variant="planar"`:
    `kangaroo_gym/KangarooJump-v1`; `variant="3d"`: `kangaroo_gym/KangarooJump3D-v1`. The -v0 ids are superseded
    (see `KangarooHopEnv`, Version History) and stay registered, unchanged.

    ## Action Space
    `Box(-1, 1, (10,), float32)`, one commanded tension per wire in `env.unwrapped.wire_names` order (left leg
    gluteal_vastus, rectus_femoris, gastrocnemius, iliopsoas_tibialis; the same for the right leg; tail_upper,
    tail_lower): -1 -> `min_tension`, 0 -> the standing tensions (`neutral_tension`), +1 -> `max_tension` (default
    10 and 500 N; -v0 linear from `min_tension` to `max_tension`); out-of-range values are clipped, NaN, inf or a
    wrong shape raise `ValueError`. The command passes through the wire modules (MuJoCo `dcmotor` on a drum: 40 A,
    50 V back-EMF limit, rotor inertia, relay friction) and pull-only wires. Details: see `KangarooHopEnv`.

    ## Observation Space
    `Box(-inf, inf, (76,), float32)` planar, `(84,)` 3D: the layout of `KangarooHopEnv` without `target_speed`
    (leg and tail joint angles and velocities, torso height, pitch, pitch rate, velocity, 3D IMU quaternion and
    gyro, wire lengths, velocities and measured tensions, foot and tail contact forces, previous action), by name
    through `env.unwrapped.obs_index(name)` / `observation_layout`.

    ## Rewards
    `reward = jump + lift + rest + healthy + ctrl + action_rate + overload` (-v0: `jump + rest + healthy + ctrl`),
    each returned signed in `info` as `reward_<term>`:
    - `jump = jump_reward_weight * (apex_height - apex already paid)`, paid on the touchdown step that ends a clear
      flight without a fall, where `apex_height` is the highest rise of the torso centre above its standing height
      reached while airborne (no robot-floor contact); on the step of a fall after such a landing it takes back all
      it paid (`-jump_reward_weight * apex paid`); 0 on every other step. So a jump that ends in a fall, in the air,
      at touchdown or later, earns nothing: over an episode the term sums to `jump_reward_weight * apex_height` when
      the robot lands and stays up, else 0, and standing tall on the toes earns nothing. (Paying at the touchdown
      keeps the height's credit close to the push; the take-back makes staying up after a high jump worth its
      height. Without it PPO learnt to jump 0.40 m, land and fall soon after, for more return than the
      scripted landing jump that succeeds: docs/training.md);
    - `lift = lift_reward_weight * max(0, Phi - best Phi so far)` (-v1, `lift_mode="record"`, the default), with
      `Phi = z_com - z_com,standing + max(0, v_z)^2 / (2 g)` the height the centre of mass would reach if it flew
      from here: it pays each new record of that ballistic apex as it is set (the episode's start the first
      record), and takes all of it back on the step of a fall: over an episode `lift_reward_weight` x the highest ballistic
      apex reached if the robot stays up, else 0. It is not returned when the centre of mass comes down, so a
      harder push keeps paying more, the way towards a clear flight (PPO, 4e5 steps: a 0.43 m jump).
      `lift_mode="potential"` is potential-based shaping (Ng, Harada and Russell 1999) instead,
      `gamma * lift_reward_weight * Phi(s') - lift_reward_weight * Phi(s)` with `gamma = lift_discount` and
      `Phi = 0` on the falling step: it pays a push upwards as it happens and takes it back as the centre of mass
      comes down, so over an episode it sums to about the final minus the first potential, and leaves the optimal
      policy unchanged (exactly so for a learner whose discount is `lift_discount`); PPO on it learnt to stand
      still (4e5 steps: the credit of a push is returned before the `jump` term pays, docs/training.md). (Without
      any `lift`, PPO on -v1 also stood still: `jump` is 0 until a clear flight, which random tensions around the
      standing ones never produce.);
    - -v1, the overload forfeit: `jump` and `lift` each pay in total their credit above (what they pay without
      overloads) times `1 / (1 + overload_forfeit * E)`, E the episode's overload excess so far (the sum over its
      steps of `sum_i max(0, F_i / wire_rated_load - 1)`, the `overload` cost's measure): the step of an overload
      takes back part of the height already paid. A jump with overloads cannot succeed; the `overload` cost alone
      (0.07 for a wire at 835 N) left PPO's 0.43 m jump overloading its wires at the push and the landing, while a
      fresh policy's chatter (E of several per episode) still keeps part of the pay for pushing up;
    - `rest = rest_reward_weight * exp(-(|v_com| / rest_speed_scale)^2)` on steps after the landing that follows a
      clear flight, with both feet on the floor; 0 before;
    - `healthy = healthy_reward` on every step that does not end in a fall (0 on the falling step);
    - `ctrl = -ctrl_cost_weight * sum_i (commanded tension_i / 500 N)^2`;
    - `action_rate = -action_rate_cost_weight * sum_i ((f_i - f_i,prev) / 500 N)^2` (-v1, see `KangarooHopEnv`);
    - `overload = -overload_cost_weight * sum_i max(0, F_i / wire_rated_load - 1)` (-v1, see `KangarooHopEnv`).

    ## Starting State
    Standing on flat feet in the `home` keyframe (torso 20 deg nose-up), every wire at its neutral tension (action
    0; -v0: `min_tension`); uniform
    noise of half-width `reset_noise_scale` on the leg and tail joint angles and on every velocity, root height
    corrected so that the soles just touch the floor.

    ## Episode End
    - Termination (a fall): torso centre below `min_torso_height`, pitch outside `pitch_range`, |roll| above
      `max_roll` (3D), or a robot body other than the feet and the tail touching the floor.
    - Truncation: 3 s (`max_episode_steps=300` at 100 Hz), or a physics divergence (`info["physics_diverged"]`).

    ## Success (`info["is_success"]`)
    A clear flight (no robot-floor contact for at least `min_flight_time` in a row), then a landing without a fall,
    then rest: both feet on the floor, centre-of-mass speed below `rest_speed` and |pitch rate| below
    `rest_pitch_rate`, held for the last `rest_time` seconds (so at the episode's last step: at rest now); -v1: and
    no wire overload in the episode.

    ## Info
    The common entries (see `KangarooHopEnv`), plus `apex_height` (m, torso rise over the standing height, highest
    while airborne so far), `flight_time` (s, the longest flight so far) and `landed` (a clear flight ended
    without a fall).

    ## Arguments
    | Parameter            | Type  | Default     | Description                                              |
    |----------------------|-------|-------------|----------------------------------------------------------|
    | `variant`            | str   | "planar"    | "planar" or "3d"                                         |
    | `jump_reward_weight` | float | 50.0        | reward per metre of apex height                          |
    | `rest_reward_weight` | float | None        | weight of `rest` (None: 0.1 on -v1, at most ~22 after a landing, half of what a 0.43 m jump earns; 0.02 on -v0, at most 5 over an episode: less than a 10 cm jump earns, so that height is worth more than an early landing) |
    | `rest_speed_scale`   | float | 0.2         | speed scale of `rest` (m/s)                              |
    | `healthy_reward`     | float | 0.05        | reward per step without a fall                           |
    | `ctrl_cost_weight`   | float | 0.01        | weight of the tension cost                               |
    | `lift_reward_weight` | float | 50.0        | weight of the `lift` shaping potential per metre (-v1; the `jump` term's weight) |
    | `lift_discount`      | float | 0.99        | the shaping's gamma: the learner's discount (SB3's default, training/hyperparams) |
    | `lift_mode`          | str   | "record"    | `lift`'s form (-v1): "record" (each new ballistic apex, taken back at a fall) or "potential" (shaping) |
    | `overload_forfeit`   | float | 1.0         | -v1: share of the height pay an overload takes back, per rated load of excess (pay x 1 / (1 + this x E)); 0: none |
    | `min_flight_time`    | float | 0.1         | shortest flight that counts as a clear flight (s); about 1.2 cm of sole clearance |
    | `rest_speed`         | float | 0.05        | largest centre-of-mass speed at rest (m/s)               |
    | `rest_pitch_rate`    | float | 0.2         | largest |pitch rate| at rest (rad/s)                     |
    | `rest_time`          | float | 0.2         | how long rest must last (s)                              |
    | `min_torso_height`   | float | 0.30        | fall below this torso height (m)                         |
    | `pitch_range`        | tuple | (-0.4, 1.2) | allowed torso pitch (rad)                                |
    | `max_roll`           | float | 0.6         | allowed |roll| in 3D (rad)                                |
    | common arguments     |       |             | `version`, `frame_skip` (None: 100 Hz), `physics_timestep`, `min_tension`, `max_tension`, `neutral_tension`, `action_rate_cost_weight`, `overload_cost_weight`, `reset_noise_scale`, `command_delay`, `tension_noise_std`, `contact_threshold`, `slack_wires` (-v0), `randomize`, `start_states`, `start_state_probability`, rendering: see `KangarooHopEnv` |

    ## Version History
    - v1: the faithful robot (pull-only wires, rated load, hard stops and floor, action 0 standing: see
      `KangarooHopEnv`); reward terms `lift` (the record of the ballistic apex, towards the jump; the
      potential-based form an option), `action_rate` and `overload`; `jump` and `lift` shrink with the episode's
      overloads; `rest` weighs 0.1 (-v0 0.02); success needs no overload.
    - v0: initial release (kangaroo_gym 0.1). Before the release the `jump` term was changed twice: height paid
      at an upright touchdown instead of while airborne, then taken back by a later fall.
    """

    _reward_names_by_version = {
        "v0": ("jump", "rest", "healthy", "ctrl"),
        "v1": ("jump", "lift", "rest", "healthy", "ctrl", "action_rate", "overload"),
    }

    def __init__(
        self,
        *,
        jump_reward_weight: float = 50.0,
        rest_reward_weight: float | None = None,
        rest_speed_scale: float = 0.2,
        healthy_reward: float = 0.05,
        ctrl_cost_weight: float = 0.01,
        min_flight_time: float = 0.1,
        rest_speed: float = 0.05,
        rest_pitch_rate: float = 0.2,
        rest_time: float = 0.2,
        min_torso_height: float = 0.30,
        pitch_range: tuple[float, float] = (-0.4, 1.2),
        max_roll: float = 0.6,
        lift_reward_weight: float = 50.0,
        lift_discount: float = 0.99,
        lift_mode: str = "record",
        overload_forfeit: float = 1.0,
        **kwargs,
    ):
        utils.EzPickle.__init__(
            self,
            jump_reward_weight=jump_reward_weight,
            rest_reward_weight=rest_reward_weight,
            rest_speed_scale=rest_speed_scale,
            healthy_reward=healthy_reward,
            ctrl_cost_weight=ctrl_cost_weight,
            min_flight_time=min_flight_time,
            rest_speed=rest_speed,
            rest_pitch_rate=rest_pitch_rate,
            rest_time=rest_time,
            min_torso_height=min_torso_height,
            pitch_range=pitch_range,
            max_roll=max_roll,
            lift_reward_weight=lift_reward_weight,
            lift_discount=lift_discount,
            lift_mode=lift_mode,
            overload_forfeit=overload_forfeit,
            **kwargs,
        )
        self._jump_reward_weight = checks.number("jump_reward_weight", jump_reward_weight)
        if rest_reward_weight is None:  # -v1: rest pays enough to be sought after a landing; -v0 unchanged
            rest_reward_weight = REST_REWARD_WEIGHT_V0 if kwargs.get("version", "v1") == "v0" else REST_REWARD_WEIGHT
        self._rest_reward_weight = checks.number("rest_reward_weight", rest_reward_weight)
        self._rest_speed_scale = checks.number("rest_speed_scale", rest_speed_scale, 0.0, lo_open=True)  # m/s
        self._healthy_reward = checks.number("healthy_reward", healthy_reward)
        self._ctrl_cost_weight = checks.number("ctrl_cost_weight", ctrl_cost_weight, 0.0)
        self._min_flight_time = checks.number("min_flight_time", min_flight_time, 0.0, 2.0)  # s
        self._rest_speed = checks.number("rest_speed", rest_speed, 0.0)  # m/s
        self._rest_pitch_rate = checks.number("rest_pitch_rate", rest_pitch_rate, 0.0)  # rad/s
        self._rest_time = checks.number("rest_time", rest_time, 0.0, 3.0)  # s (the episode is 3 s)
        self._min_torso_height = checks.number(
            "min_torso_height", min_torso_height, 0.0, STANDING_TORSO_HEIGHT, hi_open=True
        )
        self._pitch_range = checks.interval("pitch_range", pitch_range, -math.pi, math.pi, contains=STANDING_PITCH)
        self._max_roll = checks.number("max_roll", max_roll, 0.0, math.pi / 2, lo_open=True)
        self._lift_reward_weight = checks.number("lift_reward_weight", lift_reward_weight, 0.0)
        self._lift_discount = checks.number("lift_discount", lift_discount, 0.0, 1.0)
        self._lift_mode = checks.choice("lift_mode", lift_mode, LIFT_MODES)
        self._overload_forfeit = checks.number("overload_forfeit", overload_forfeit, 0.0)
        super().__init__(**kwargs)
        self._half_over_g = 0.5 / float(abs(self.model.opt.gravity[2]))

    def _task_reset(self, options: dict[str, Any]) -> None:
        self.apex_height = 0.0
        self.flight_time = 0.0
        self.landed = False
        self.fallen = False
        self._airborne_time = 0.0
        self._rest_elapsed = 0.0
        self._apex_paid = 0.0
        self._lift_potential = self._lift_phi()
        self._lift_record = self._lift_potential  # "record": the best ballistic apex so far (weighted)
        self._lift_paid = 0.0
        # The height's credit (jump and lift as paid without overloads) and what the episode's overloads left of it.
        self._height_credit = [0.0, 0.0]
        self._height_paid = [0.0, 0.0]
        self._overload_total = 0.0

    def _lift_phi(self) -> float:
        """The `lift` shaping potential: the centre of mass's ballistic apex over its standing height, weighted."""
        vz = float(self._com_velocity[2])
        rise = float(self._com_view[2]) - self.standing_com_height
        return self._lift_reward_weight * (rise + (vz * vz * self._half_over_g if vz > 0.0 else 0.0))

    def _task_step(self, com_x_before: float) -> tuple[dict[str, float], bool]:
        dt = self.dt
        touchdown = False
        if self.ncon == 0:
            self._airborne_time += dt
            self.flight_time = max(self.flight_time, self._airborne_time)
            rise = self.torso_height - self.standing_torso_height
            if rise > self.apex_height:
                self.apex_height = rise
        else:
            if self._airborne_time >= self._min_flight_time - 1e-9:
                touchdown = True
                self._rest_elapsed = 0.0
            self._airborne_time = 0.0

        fallen = (
            self.fallen_contact
            or self.torso_height < self._min_torso_height
            or self._upright_fail(self._pitch_range, self._max_roll)
        )
        self.fallen = fallen
        jump = 0.0
        if touchdown and not fallen:  # a clear flight ended upright: pay the height gained
            self.landed = True
            jump = self._jump_reward_weight * (self.apex_height - self._apex_paid)
            self._apex_paid = self.apex_height
        elif fallen and self._apex_paid > 0.0:  # a fall after the landing takes the height back
            jump = -self._jump_reward_weight * self._apex_paid
            self._apex_paid = 0.0
        both_feet = self._feet_in_contact() == 2
        speed = math.sqrt(float(self._com_velocity @ self._com_velocity))
        rest = 0.0
        if self.landed and both_feet and not fallen:
            rest = self._rest_reward_weight * math.exp(-((speed / self._rest_speed_scale) ** 2))
            still = speed < self._rest_speed and abs(self._obs[self._i_pitch_rate]) < self._rest_pitch_rate
            self._rest_elapsed = self._rest_elapsed + dt if still else 0.0
        else:
            self._rest_elapsed = 0.0
        terms = {"jump": jump}
        if self.version != "v0":
            terms["jump"], terms["lift"] = self._forfeit_overloaded_height(jump, self._lift_term(fallen))
        terms.update(
            {
                "rest": rest,
                "healthy": 0.0 if fallen else self._healthy_reward,
                "ctrl": -self._ctrl_cost_weight * self._ctrl_cost(),
            }
        )
        return self._v1_costs(terms), fallen

    def _lift_term(self, fallen: bool) -> float:
        """The `lift` term of this step (see the class docstring, Rewards)."""
        if self._lift_mode == "potential":
            phi = 0.0 if fallen else self._lift_phi()
            lift = self._lift_discount * phi - self._lift_potential
            self._lift_potential = phi
            return lift
        if fallen:  # "record": a fall takes back what the episode's records paid
            lift, self._lift_paid = -self._lift_paid, 0.0
            return lift
        phi = self._lift_phi()
        if phi <= self._lift_record:
            return 0.0
        lift, self._lift_record = phi - self._lift_record, phi
        self._lift_paid += lift
        return lift

    def _forfeit_overloaded_height(self, jump: float, lift: float) -> tuple[float, float]:
        """`jump` and `lift` of this step under the overload forfeit: each term has paid, in total, its credit (what it
        pays without overloads) x ``1 / (1 + overload_forfeit x E)``, E the episode's overload excess so far."""
        excess = self._overload_excess()
        if excess == 0.0 and self._overload_total == 0.0:  # the common case: nothing forfeited yet
            self._height_credit[0] += jump
            self._height_credit[1] += lift
            self._height_paid[0] += jump
            self._height_paid[1] += lift
            return jump, lift
        self._overload_total += excess
        share = 1.0 / (1.0 + self._overload_forfeit * self._overload_total)
        out = []
        for i, raw in enumerate((jump, lift)):
            self._height_credit[i] += raw
            paid = share * self._height_credit[i]
            out.append(paid - self._height_paid[i])
            self._height_paid[i] = paid
        return out[0], out[1]

    def _task_success(self) -> bool:
        return (
            self.landed
            and not self.fallen
            and not self.wire_overloaded
            and self._rest_elapsed >= self._rest_time - 1e-9
        )

    def _task_info(self, info: dict[str, Any]) -> None:
        info["apex_height"] = self.apex_height
        info["flight_time"] = self.flight_time
        info["landed"] = self.landed
