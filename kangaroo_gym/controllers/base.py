"""The policy interface shared by the analytic controllers: stable-baselines3's ``predict`` on one or many envs.

A controller is built from an env (only its model variant, observation layout, control period, tension range and
neutral tensions are read, at construction) and then maps observations to actions like a trained policy:

    action, state = controller.predict(obs, state=None, episode_start=None, deterministic=True)

``obs`` is one observation (``(n_obs,)``) or a batch (``(n_envs, n_obs)``, e.g. from a vector env). The internal
state of a controller (phase, time in the episode, last stance duration...) lives in ``state``: one dict per env,
a list of them for a batch. Pass back the returned ``state`` on the next call; ``state=None`` or
``episode_start[i] = True`` starts env ``i`` afresh. ``state[i]["phase"]`` names the current phase (a string) and
``state[i]["phase_id"]`` its index in ``controller.PHASES`` so that plots can show it.
"""

from __future__ import annotations

import math
from typing import Any

import gymnasium as gym
import numpy as np

from .. import robot
from ..allocation import TensionAllocator
from .kinematics import Kinematics, ObservationReader

#: N, the leg-wire tension cap the controllers plan with by default: the paper's simulation cap, below the
#: module's 500 N (what the QP may ask of a wire; the rotors' momentum can deliver more).
PLANNING_MAX_TENSION = 450.0

#: N m (hip, knee, ankle), the bound of the flight joint PD torques: within what the wires give in the swing
#: postures, so that the tension QP stays feasible (beyond it the least-squares answer gives up the ankle first).
SWING_TORQUE_LIMIT = (30.0, 30.0, 8.0)

#: m, the arm of both tail wires at every tail joint (envs_assets/parts/tail.xml): the torso feels the reaction of
#: the tail base joint's torque, ``TAIL_WIRE_ARM * (f_upper - f_lower)``, nose-up for the upper wire (measured in
#: free fall: pulling the upper wire swings the tail up and pitches the torso nose-up).
TAIL_WIRE_ARM = 0.035


class KangarooController:
    """Base class: observation bookkeeping, own kinematics, the QP, and tension -> action.

    Args:
        env: a kangaroo env (any wrapper around a ``KangarooEnv``); read at construction only.
        max_tension: upper bound (N) of the QP for the leg wires.
        min_tension: lower bound (N) of the QP; None = the env's ``min_tension`` (the pretension, 10 N).
    """

    PHASES: tuple[str, ...] = ()

    def __init__(self, env: gym.Env, max_tension: float = PLANNING_MAX_TENSION, min_tension: float | None = None):
        base = env.unwrapped
        self._base_env = base
        self.variant = base.variant
        self.dt = float(base.dt)  # s, control period
        self.env_min_tension = float(base.min_tension)
        self.env_max_tension = float(base.max_tension)
        self.reader = ObservationReader(base.observation_layout)
        self.kin = Kinematics(self.variant, self.reader, getattr(base, "version", "v1"))
        lo = self.env_min_tension if min_tension is None else float(min_tension)
        hi = min(float(max_tension), self.env_max_tension)
        if not lo < hi:
            raise ValueError(
                f"need min_tension < max_tension (after the env's cap {self.env_max_tension} N), got {lo} and {hi}"
            )
        self.min_tension, self.max_tension = lo, hi
        self.allocator = self.make_allocator(lo, hi)
        self.mass = self.kin.mass
        self.gravity = self.kin.gravity
        # tension_to_action: the env's mapping (KangarooEnv.tension_to_action) from its constants, read here
        f0 = np.asarray(base.neutral_tension, float)
        self._neutral = f0
        self._range_up = np.maximum(self.env_max_tension - f0, 1e-12)  # N per unit of action above 0
        self._range_down = np.maximum(f0 - self.env_min_tension, 1e-12)  # ... below 0
        # the env's np.where: a wire whose neutral tension is at a bound maps that side to 0 (None: no such wire)
        up_ok, down_ok = self.env_max_tension > f0, f0 > self.env_min_tension
        self._live_sides = None if up_ok.all() and down_ok.all() else (up_ok, down_ok)
        # ... and per wire as floats (action_list)
        self._action_map = list(
            zip(f0.tolist(), self._range_up.tolist(), self._range_down.tolist(), up_ok.tolist(), down_ok.tolist())
        )

    # -- SB3 interface ------------------------------------------------------------------------------------------------

    def predict(self, obs, state=None, episode_start=None, deterministic: bool = True):
        """Action(s) for observation(s); see the module docstring. ``deterministic`` is accepted and ignored."""
        obs = np.asarray(obs, dtype=np.float64)
        if obs.ndim == 1:
            st = state[0] if isinstance(state, (list, tuple)) else state
            start = bool(np.asarray(episode_start).reshape(-1)[0]) if episode_start is not None else False
            if st is None or start:
                st = self.initial_state()
            return np.asarray(self._act(obs, st), dtype=np.float32), st
        if obs.ndim != 2:
            raise ValueError(f"obs must be (n_obs,) or (n_envs, n_obs), got shape {obs.shape}")
        n = obs.shape[0]
        states = list(state) if state is not None else [None] * n
        if len(states) != n:
            raise ValueError(f"got {len(states)} states for {n} observations")
        starts = np.zeros(n, bool) if episode_start is None else np.asarray(episode_start, bool).reshape(n)
        actions = np.zeros((n, len(robot.WIRE_NAMES)), np.float32)
        for i in range(n):
            if states[i] is None or starts[i]:
                states[i] = self.initial_state()
            actions[i] = self._act(obs[i], states[i])
        return actions, states

    def initial_state(self) -> dict[str, Any]:
        """A fresh per-episode state."""
        phase = self.PHASES[0] if self.PHASES else ""
        return {"t": 0.0, "phase": phase, "phase_id": 0, "phase_time": 0.0, "qp_feasible": True}

    def _act(self, obs: np.ndarray, state: dict[str, Any]) -> np.ndarray:
        """Action (10,) for one observation (an array or a list of floats); updates ``state`` in place."""
        raise NotImplementedError

    # -- helpers -------------------------------------------------------------------------------------------------------

    @staticmethod
    def make_allocator(min_tension: float, max_tension: float) -> TensionAllocator:
        """One leg's QP (4 wires, 3 joints) as the controllers solve it: in closed form (``solver="closed-form"``,
        ~4 us against daqp's ~10 us per call, twice or more per control step; the same answers to ~1e-10 N)."""
        return TensionAllocator(len(robot.LEG_WIRES), min_tension, max_tension, solver="closed-form")

    def _set_phase(self, state: dict[str, Any], phase: str) -> None:
        if state["phase"] != phase:
            state["phase"] = phase
            state["phase_id"] = self.PHASES.index(phase)
            state["phase_time"] = 0.0

    def _advance(self, state: dict[str, Any]) -> None:
        state["t"] += self.dt
        state["phase_time"] += self.dt

    def roll(self, obs: np.ndarray) -> tuple[float, float]:
        """(roll rad, roll rate rad/s) of the torso about its forward axis (+ = the left side up), from a 3D
        observation (orientation quaternion, body angular velocity); (0, 0) on the planar model."""
        if self.kin.is_planar:
            return 0.0, 0.0
        w, x, y, z = self.reader(obs, "torso_orientation").tolist()
        roll = math.atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y))
        return roll, float(self.reader(obs, "torso_angular_velocity")[0])

    def roll_forces(self, obs: np.ndarray, points, direction: np.ndarray, kp: float, kd: float) -> float:
        """Roll servo by the two feet pushing unequally (the legs have no abduction joint): the force ``delta``
        (N) to add along ``direction`` on the left foot and subtract on the right, whose moment about the forward
        axis, ``delta direction_z (y_left - y_right)``, is ``-kp roll - kd roll_rate``; 0 on the planar model."""
        if self.kin.is_planar or not (kp or kd):
            return 0.0
        roll, rate = self.roll(obs)
        width = float(points[0][1] - points[1][1])
        lever = float(direction[2]) * width
        if abs(lever) < 1e-3:
            return 0.0
        return (-kp * roll - kd * rate) / lever

    def leg_tensions(
        self, torques: np.ndarray, allocator: TensionAllocator | None = None, metrics=None
    ) -> tuple[np.ndarray, bool]:
        """Wire tensions (8,) N for the six leg joint torques (N m, ``robot.LEG_JOINT_NAMES``) at the posed state;
        ``metrics``: per leg, the metric of the allocator's least-squares fallback (``TensionAllocator.solve``), or
        a function building it, called only when that leg's torques are beyond the wires."""
        tensions, feasible = self.leg_tension_list(torques, allocator, metrics)
        return np.array(tensions), feasible

    def leg_tension_list(
        self, torques, allocator: TensionAllocator | None = None, metrics=None
    ) -> tuple[list[float], bool]:
        """``leg_tensions`` as 8 floats: each leg's G read as floats (``Kinematics.leg_moment_arm_rows``) and
        solved by ``TensionAllocator.solve_lists`` (the same tensions, without the arrays)."""
        allocator = allocator or self.allocator
        kin = self.kin
        tau = torques if type(torques) is list else np.asarray(torques, dtype=float).tolist()
        left, left_ok = allocator.solve_lists(
            kin.leg_moment_arm_rows(0), tau[0:3], None if metrics is None else metrics[0]
        )
        right, right_ok = allocator.solve_lists(
            kin.leg_moment_arm_rows(1), tau[3:6], None if metrics is None else metrics[1]
        )
        return left + right, bool(left_ok and right_ok)

    def rate_limited(self, tensions: np.ndarray, state: dict[str, Any], limit: float | None) -> np.ndarray:
        """``tensions`` (10,) N with each wire's change since the last command bounded by ``limit`` N (None = as they
        are). The first command of an episode starts from the env's reset command, action 0 (the neutral tensions).

        -v1: a wire is a stiff cable on a drum whose rotor weighs 2.5 kg along the wire, a ~40 Hz mode damped at
        about 0.1 of critical: a step of the commanded tension overshoots by ~70 % in the delivered one, so a jump from
        10 to 450 N delivers ~770 N, the rated load. A bounded change per control step keeps the overshoot small."""
        if limit is None:
            return tensions
        last = state.get("last_tensions")
        if last is None:
            last = np.asarray(self._base_env.neutral_tension, float)
        out = last + np.minimum(np.maximum(tensions - last, -limit), limit)  # np.clip's answer
        state["last_tensions"] = out
        return out

    def tail_tensions(self, moment: float, cocontraction: float) -> np.ndarray:
        """Tail (upper, lower) tensions (N) for a pitch moment on the torso (N m, + = nose-up), the reaction of the
        tail base joint's torque ``TAIL_WIRE_ARM * (upper - lower)``, on top of ``cocontraction`` N in both wires;
        within the env's least tension and the QP's cap."""
        return np.array(self.tail_tension_list(moment, cocontraction))

    def tail_tension_list(self, moment: float, cocontraction: float) -> list[float]:
        """``tail_tensions`` as two floats."""
        difference = moment / TAIL_WIRE_ARM
        upper = cocontraction + max(difference, 0.0)
        lower = cocontraction + max(-difference, 0.0)
        lo, hi = self.env_min_tension, self.max_tension
        return [min(max(upper, lo), hi), min(max(lower, lo), hi)]  # np.clip's answer, on floats

    def tension_to_action(self, tensions: np.ndarray) -> np.ndarray:
        """Commanded tensions (10,) N -> env action in [-1, 1]: the env's own mapping (``tension_to_action``, the
        same floats: tests/test_controllers.py), from the constants read at construction (``action_list``)."""
        return np.array(self.action_list(np.asarray(tensions, dtype=float).tolist()))

    def action_list(self, tensions: list[float]) -> list[float]:
        """``tension_to_action`` on floats: per wire, the tension clipped to the env's range, its offset from the
        neutral tension over the range on its side (0 on a side with none: the env's np.where), clipped to
        [-1, 1]; the env's numpy operations, element by element (a tenth of the Raibert hopper's ``predict`` in
        numpy calls on 10-vectors)."""
        lo, hi = self.env_min_tension, self.env_max_tension
        actions = []
        for t, (f0, range_up, range_down, up_ok, down_ok) in zip(tensions, self._action_map):
            offset = (lo if t < lo else hi if t > hi else t) - f0  # np.clip's answer
            if offset >= 0.0:
                a = offset / range_up if up_ok else 0.0
            else:
                a = offset / range_down if down_ok else 0.0
            actions.append(-1.0 if a < -1.0 else 1.0 if a > 1.0 else a)
        return actions


def ground_force_metric(jacobian: np.ndarray, e: np.ndarray, e_perp: np.ndarray, weights) -> np.ndarray:
    """Metric (3 x 3) of one leg's joint-torque error as the ground force it costs, for the tension QP's
    least-squares fallback (``TensionAllocator.solve``): the error written in the basis of the torques of a unit
    ground force along the leg (``e``), across it (``e_perp``) and of a unit moment at the contact (the torque
    direction of neither), weighted by ``weights`` (N, N, N m). With it the fallback gives the nearest ground force
    the wires can give, the heavily weighted components first.

    The inverse of the basis [u, v, w] (u, v the two force torques, w their unit normal) is its reciprocal basis,
    rows (v x w, w x u, u x v) / det, in floats; at a (nearly) singular posture (a straight leg: u, v parallel) the
    pseudo-inverse."""
    (j00, j01, j02), (j10, j11, j12), (j20, j21, j22) = jacobian.tolist()
    e0, e1, e2 = e.tolist()
    p0, p1, p2 = e_perp.tolist()
    u = (-(j00 * e0 + j10 * e1 + j20 * e2), -(j01 * e0 + j11 * e1 + j21 * e2), -(j02 * e0 + j12 * e1 + j22 * e2))
    v = (-(j00 * p0 + j10 * p1 + j20 * p2), -(j01 * p0 + j11 * p1 + j21 * p2), -(j02 * p0 + j12 * p1 + j22 * p2))
    w = _cross(u, v)
    size = math.sqrt(_dot(w, w))
    if size <= 1e-6 * math.sqrt(_dot(u, u) * _dot(v, v)):
        t_moment = np.array(w) / max(size, 1e-9)
        basis = np.column_stack([u, v, t_moment])
        return np.asarray(weights, float)[:, None] * np.linalg.pinv(basis)
    w = (w[0] / size, w[1] / size, w[2] / size)
    rows = (_cross(v, w), _cross(w, u), _cross(u, v))
    det = _dot(u, rows[0])
    return np.array([[weight * x / det for x in row] for weight, row in zip(weights, rows)])


def _cross(u, v) -> tuple[float, float, float]:
    return (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])


def _dot(u, v) -> float:
    return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]
