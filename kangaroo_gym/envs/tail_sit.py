"""KangarooTailSit: settle softly from standing into three-point support on both feet and the tail, and hold it."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from gymnasium import utils

from ..robot import STANDING_PITCH, STANDING_TORSO_HEIGHT
from . import checks
from .base import KangarooEnv

#: -v1: s the robot stands under the neutral command before an episode starts. From the keyframe (noise on the
#: joints, the lowest sole on the floor) the robot drops a few mm onto the hard floor and its wires ring: 230-490 N
#: of contact in the first 0.1 s with action 0 (seeds 0-9), over the 400 N bound on some seeds whatever the policy
#: does. 0.1 s lets that transient die out. CHOSEN.
SETTLE_TIME = 0.1

#: -v1: the tail clearance (m, lowest point of its links above the floor) at and above which `approach` pays 0.
#: The home posture holds the tail 0.10 m up, hanging at rest (seeds 0-9 of the reset noise, after the settle:
#: 0.094-0.101 m); 0.10 m puts every start at or near 0. CHOSEN.
TAIL_CLEARANCE_REF = 0.10


class KangarooTailSitEnv(KangarooEnv, utils.EzPickle):
    r"""
    ## Description
    The paper's motion with legs and tail ([P] §VI-C: the robot "lands and sits down softly on the elastic tail"):
    from standing, the kangaroo robot lowers itself onto its tail and holds a still three-point posture on both feet
    and the tail, the tail carrying a real share of its weight, without hard impacts. `variant="planar"`:
    `kangaroo_gym/KangarooTailSit-v1`; `variant="3d"`: `kangaroo_gym/KangarooTailSit3D-v1`. The -v0 ids are
    superseded (see `KangarooHopEnv`, Version History) and stay registered, unchanged.

    ## Action Space
    `Box(-1, 1, (10,), float32)`, one commanded tension per wire in `env.unwrapped.wire_names` order: -1 ->
    `min_tension`, 0 -> the standing tensions (`neutral_tension`), +1 -> `max_tension` (default 10 and 500 N; -v0
    linear); out-of-range values are clipped, NaN, inf or a wrong shape raise `ValueError`. Details: see
    `KangarooHopEnv`.

    ## Observation Space
    `Box(-inf, inf, (76,), float32)` planar, `(84,)` 3D: the layout of `KangarooHopEnv` without `target_speed`,
    by name through `env.unwrapped.obs_index(name)` / `observation_layout`.

    ## Rewards
    `reward = support + still + approach + impact + healthy + ctrl + action_rate + overload` (-v0:
    `support + still + impact + healthy + ctrl`), each returned signed in `info` as `reward_<term>`:
    - `support = support_reward_weight * (feet on the floor / 2) * min(tail_load_fraction / tail_load_target, 1)`:
      grows with the weight the tail carries while the feet stay down;
    - `still = still_reward_weight * exp(-(|v_com| / still_speed_scale)^2)` while in three-point support, else 0;
    - -v0: both are paid only while `peak_contact_force` since reset is at most `max_contact_force` (while success
      is still possible): a hard sit earns no support for the rest of the episode. (Without this PPO learnt to drop
      onto the tail at 3.6 body weights and hold the sit, for more return than the soft scripted sit that
      succeeds: docs/training.md.) -v1 scales both by `1 / (1 + E)^2` instead, `E = max(0, peak_contact_force -
      max_contact_force) / (m g)` (the running peak's excess over the bound in body weights): a fresh policy's
      exploration passes 400 N within the first 0-37 control steps of nearly every episode (PPO's initial std 0.6,
      seeds 0-9), after which the -v0 gate left it no signal for sitting at all. A hard sit (3.6 body weights,
      E = 1.4) keeps 17 % of the pay, less than a soft sit earns even if it takes twice as long; a cost instead of
      the factor (tried: 100 per body weight of E) made PPO's episodes end in a fall within 0.2 s, which avoids it;
    - `approach = approach_reward_weight * (feet on the floor / 2) * (1 - min(c, c_ref) / c_ref)` (-v1), `c` the
      tail's clearance (lowest point of its links above the floor, m, at least 0), `c_ref` 0.10 m (the home posture
      holds the tail 0.10 m up): it pays the way down to the floor, a crouch that brings the tail near it, which
      nothing else does before the tail touches, and no more than `healthy_reward` by default, so that sitting
      (which adds `support` and `still`) pays most. (A potential-based form, 20 per metre of clearance, left PPO
      standing tall with the tail raised to 0.52 m after 7e5 steps: the credit of the way down was small against
      the risk of a fall.)
    - `impact = -impact_cost_weight * (max(0, F_peak - soft_contact_force) / (m g))^2`, F_peak the total ground
      contact force (feet + tail touch sensors) of this control step (-v1: its mean, -v0: its largest): standing and a
      soft settle (up to 1.5 body weights by default) cost nothing, a hard landing a lot (3.7 body weights: 1.2);
    - `healthy = healthy_reward` on every step that does not end in a fall (0 on the falling step);
    - `ctrl = -ctrl_cost_weight * sum_i (commanded tension_i / 500 N)^2`;
    - `action_rate = -action_rate_cost_weight * sum_i ((f_i - f_i,prev) / 500 N)^2` (-v1, see `KangarooHopEnv`);
    - `overload = -overload_cost_weight * sum_i max(0, F_i / wire_rated_load - 1)` (-v1, see `KangarooHopEnv`).

    `tail_load_fraction` = tail contact force / body weight (m g = 181.5 N for the 18.5 kg robot, [P] table
    "Physical parameters of the kangaroo robot").

    ## Starting State
    Standing on flat feet in the `home` keyframe (torso 20 deg nose-up, the tail hanging at rest 0.10 m off the floor; -v0: straight, 0.23 m), every
    wire at its neutral tension (action 0; -v0: `min_tension`); uniform noise of half-width `reset_noise_scale` on the leg and tail joint angles and on
    every velocity, root height corrected so that the soles just touch the floor. -v1: then `settle_time` (0.1 s)
    of physics under that command before the episode starts, so that it starts from rest on the floor (from the
    keyframe the robot drops a few mm onto the hard floor and its wires ring, 230-490 N of contact).

    ## Episode End
    - Termination (a fall): torso centre below `min_torso_height`, pitch outside `pitch_range`, |roll| above
      `max_roll` (3D), or a robot body other than the feet and the tail touching the floor.
    - Truncation: 5 s (`max_episode_steps=500` at 100 Hz), or a physics divergence (`info["physics_diverged"]`).

    ## Success (`info["is_success"]`)
    Three-point support (both feet touching and `tail_load_fraction >= min_tail_load_fraction`, 20 % of the body
    weight by default) held still (centre-of-mass speed below `still_speed`) without interruption for at least
    `hold_time` (1 s) up to the current step, and `peak_contact_force` since reset at most `max_contact_force`
    (400 N = 2.2 body weights by default; standing still is 1 body weight). -v1: the contact force of a control step
    is the mean over its 20 physics steps (what a force sensor read at 100 Hz reports: on the hard floor a light
    link's tap peaks for one 0.5 ms step at several hundred N with 0.1-0.3 N s, which measures the contact's time
    constant, not how hard the robot sat); and no wire overload in the episode. -v0: the largest over its physics
    steps.

    ## Info
    The common entries (see `KangarooHopEnv`), plus `tail_load_fraction` (tail contact force / m g),
    `peak_contact_force` (N, largest total ground contact force of a control step since reset), `hold_time` (s,
    current uninterrupted still three-point support) and `three_point_support` (bool, now).

    ## Arguments
    | Parameter                | Type  | Default     | Description                                          |
    |--------------------------|-------|-------------|------------------------------------------------------|
    | `variant`                | str   | "planar"    | "planar" or "3d"                                     |
    | `support_reward_weight`  | float | 1.0         | weight of `support`                                  |
    | `tail_load_target`       | float | 0.3         | tail load fraction at which `support` saturates      |
    | `still_reward_weight`    | float | 1.0         | weight of `still`                                    |
    | `still_speed_scale`      | float | 0.1         | speed scale of `still` (m/s)                         |
    | `approach_reward_weight` | float | 0.5         | weight of `approach` (-v1; per step with the tail on the floor) |
    | `impact_cost_weight`     | float | 0.25        | weight of `impact`                                   |
    | `soft_contact_force`     | float | 270.0       | total contact force (N) below which `impact` is 0 (1.5 body weights) |
    | `healthy_reward`         | float | 0.5         | reward per step without a fall (larger than the costs random tensions incur, so that falling early never pays) |
    | `ctrl_cost_weight`       | float | 0.01        | weight of the tension cost                           |
    | `min_tail_load_fraction` | float | 0.2         | tail share of the body weight for three-point support |
    | `still_speed`            | float | 0.05        | largest centre-of-mass speed that counts as still (m/s) |
    | `hold_time`              | float | 1.0         | how long the still three-point support must last (s) |
    | `max_contact_force`      | float | 400.0       | bound on `peak_contact_force` for success (N)        |
    | `settle_time`            | float | None        | s under the reset command before the episode (None: 0.1 on -v1, 0 on -v0) |
    | `min_torso_height`       | float | 0.15        | fall below this torso height (m)                     |
    | `pitch_range`            | tuple | (-0.4, 1.4) | allowed torso pitch (rad)                            |
    | `max_roll`               | float | 0.6         | allowed |roll| in 3D (rad)                            |
    | common arguments         |       |             | `version`, `frame_skip` (None: 100 Hz), `physics_timestep`, `min_tension`, `max_tension`, `neutral_tension`, `action_rate_cost_weight`, `overload_cost_weight`, `reset_noise_scale`, `command_delay`, `tension_noise_std`, `contact_threshold`, `slack_wires` (-v0), `randomize`, `start_states`, `start_state_probability`, rendering: see `KangarooHopEnv` |

    ## Version History
    - v1: the faithful robot (pull-only wires, rated load, hard stops and floor, action 0 standing: see
      `KangarooHopEnv`); reward terms `action_rate` and `overload`; success needs no overload; the contact force
      of a control step is the mean over its physics steps (was: their maximum); the episode starts after 0.1 s of
      settling. Learnability (success unchanged): `support` and `still` no longer stop at the first contact over
      `max_contact_force` but shrink with how far the running peak passed it; `approach` pays the way down to
      the floor.
    - v0: initial release (kangaroo_gym 0.1). Before the release `support` and `still` were made conditional on
      a soft sit (peak contact force within `max_contact_force`).
    """

    _reward_names_by_version = {
        "v0": ("support", "still", "impact", "healthy", "ctrl"),
        "v1": ("support", "still", "approach", "impact", "healthy", "ctrl", "action_rate", "overload"),
    }
    _track_substep_contact_peak = True

    def __init__(
        self,
        *,
        support_reward_weight: float = 1.0,
        tail_load_target: float = 0.3,
        still_reward_weight: float = 1.0,
        still_speed_scale: float = 0.1,
        approach_reward_weight: float = 0.5,
        impact_cost_weight: float = 0.25,
        soft_contact_force: float = 270.0,
        healthy_reward: float = 0.5,
        ctrl_cost_weight: float = 0.01,
        min_tail_load_fraction: float = 0.2,
        still_speed: float = 0.05,
        hold_time: float = 1.0,
        max_contact_force: float = 400.0,
        settle_time: float | None = None,
        min_torso_height: float = 0.15,
        pitch_range: tuple[float, float] = (-0.4, 1.4),
        max_roll: float = 0.6,
        **kwargs,
    ):
        utils.EzPickle.__init__(
            self,
            support_reward_weight=support_reward_weight,
            tail_load_target=tail_load_target,
            still_reward_weight=still_reward_weight,
            still_speed_scale=still_speed_scale,
            approach_reward_weight=approach_reward_weight,
            impact_cost_weight=impact_cost_weight,
            soft_contact_force=soft_contact_force,
            healthy_reward=healthy_reward,
            ctrl_cost_weight=ctrl_cost_weight,
            min_tail_load_fraction=min_tail_load_fraction,
            still_speed=still_speed,
            hold_time=hold_time,
            max_contact_force=max_contact_force,
            settle_time=settle_time,
            min_torso_height=min_torso_height,
            pitch_range=pitch_range,
            max_roll=max_roll,
            **kwargs,
        )
        self._support_reward_weight = checks.number("support_reward_weight", support_reward_weight)
        self._tail_load_target = checks.number("tail_load_target", tail_load_target, 0.0, 1.0, lo_open=True)
        self._still_reward_weight = checks.number("still_reward_weight", still_reward_weight)
        self._still_speed_scale = checks.number("still_speed_scale", still_speed_scale, 0.0, lo_open=True)  # m/s
        self._approach_reward_weight = checks.number("approach_reward_weight", approach_reward_weight, 0.0)
        self._impact_cost_weight = checks.number("impact_cost_weight", impact_cost_weight, 0.0)
        self._soft_contact_force = checks.number("soft_contact_force", soft_contact_force, 0.0, lo_open=True)  # N
        self._healthy_reward = checks.number("healthy_reward", healthy_reward)
        self._ctrl_cost_weight = checks.number("ctrl_cost_weight", ctrl_cost_weight, 0.0)
        self._min_tail_load_fraction = checks.number("min_tail_load_fraction", min_tail_load_fraction, 0.0, 1.0)
        self._still_speed = checks.number("still_speed", still_speed, 0.0)  # m/s
        self._hold_time = checks.number("hold_time", hold_time, 0.0, 5.0)  # s (the episode is 5 s)
        self._max_contact_force = checks.number("max_contact_force", max_contact_force, 0.0, lo_open=True)  # N
        if settle_time is None:  # -v1: the episode starts from rest on the hard floor; -v0 unchanged
            settle_time = 0.0 if kwargs.get("version", "v1") == "v0" else SETTLE_TIME
        self._settle_time = checks.number("settle_time", settle_time, 0.0, 1.0)  # s
        self._min_torso_height = checks.number(
            "min_torso_height", min_torso_height, 0.0, STANDING_TORSO_HEIGHT, hi_open=True
        )
        self._pitch_range = checks.interval("pitch_range", pitch_range, -math.pi, math.pi, contains=STANDING_PITCH)
        self._max_roll = checks.number("max_roll", max_roll, 0.0, math.pi / 2, lo_open=True)
        super().__init__(**kwargs)
        # The tail's links (capsules) for its clearance: lowest point = centre z - half-length |axis z| - radius.
        self._tail_geoms = self.robot_index.tail_geoms
        self._tail_half_length = self.model.geom_size[self._tail_geoms, 1].copy()
        self._tail_radius = self.model.geom_size[self._tail_geoms, 0].copy()

    def tail_clearance(self) -> float:
        """Height (m) of the tail's lowest point above the floor (0 or a little below when it touches)."""
        ids = self._tail_geoms
        d = self.data
        low = d.geom_xpos[ids, 2] - self._tail_half_length * np.abs(d.geom_xmat[ids, 8]) - self._tail_radius
        return float(low.min())

    def _task_reset(self, options: dict[str, Any]) -> None:
        self.peak_contact_force = self.step_contact_peak
        self.tail_load_fraction = self.tail_force / self.body_weight
        self.hold_elapsed = 0.0
        self.three_point = False
        self.fallen = False

    def _task_step(self, com_x_before: float) -> tuple[dict[str, float], bool]:
        weight = self.body_weight
        peak = self.step_contact_peak
        if peak > self.peak_contact_force:
            self.peak_contact_force = peak
        fraction = self.tail_force / weight
        self.tail_load_fraction = fraction
        feet = self._feet_in_contact()
        fallen = (
            self.fallen_contact
            or self.torso_height < self._min_torso_height
            or self._upright_fail(self._pitch_range, self._max_roll)
        )
        self.fallen = fallen
        three_point = feet == 2 and fraction >= self._min_tail_load_fraction and not fallen
        self.three_point = three_point
        speed = math.sqrt(float(self._com_velocity @ self._com_velocity))
        if three_point and speed < self._still_speed:
            self.hold_elapsed += self.dt
        else:
            self.hold_elapsed = 0.0
        excess = max(0.0, peak - self._soft_contact_force) / weight
        if self.version == "v0":  # support and still stop for good at the first contact over the bound
            paid = 1.0 if self.peak_contact_force <= self._max_contact_force else 0.0
        else:  # they shrink with how far the running peak passed it (in body weights)
            over = max(0.0, self.peak_contact_force - self._max_contact_force) / weight
            paid = 1.0 / ((1.0 + over) * (1.0 + over))
        terms = {
            "support": paid * self._support_reward_weight * 0.5 * feet * min(fraction / self._tail_load_target, 1.0),
            "still": (
                paid * self._still_reward_weight * math.exp(-((speed / self._still_speed_scale) ** 2))
                if three_point
                else 0.0
            ),
        }
        if self.version != "v0":
            near = 1.0 - min(max(self.tail_clearance(), 0.0), TAIL_CLEARANCE_REF) / TAIL_CLEARANCE_REF
            terms["approach"] = 0.0 if fallen else self._approach_reward_weight * 0.5 * feet * near
        terms["impact"] = -self._impact_cost_weight * excess * excess
        terms["healthy"] = 0.0 if fallen else self._healthy_reward
        terms["ctrl"] = -self._ctrl_cost_weight * self._ctrl_cost()
        return self._v1_costs(terms), fallen

    def _task_success(self) -> bool:
        return (
            self.hold_elapsed >= self._hold_time - 1e-9
            and not self.wire_overloaded
            and self.peak_contact_force <= self._max_contact_force
        )

    def _task_info(self, info: dict[str, Any]) -> None:
        info["tail_load_fraction"] = self.tail_load_fraction
        info["peak_contact_force"] = self.peak_contact_force
        info["hold_time"] = self.hold_elapsed
        info["three_point_support"] = self.three_point
