"""Action wrappers of the kangaroo envs."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from .. import robot
from ..allocation import TensionAllocator
from . import checks
from .base import KangarooEnv

#: Default joint-torque scale (N m) of hip, knee, ankle: about what four 500 N wires on 5-9 cm moment arms give
#: at the hip and the knee, and half of it at the ankle (the arms: envs_assets/README.md, step 4). Requests beyond what the wires can
#: produce are answered by the QP's bounded least squares (``info["qp_feasible"]`` is then False).
DEFAULT_TORQUE_LIMIT = (40.0, 40.0, 20.0)


def _tension_env(env: gym.Env, wrapper: str) -> KangarooEnv:
    """The kangaroo env under ``env``, checking that ``env`` still takes its wire tensions (``Box(-1, 1, (10,))``)."""
    base = env.unwrapped
    if not isinstance(base, KangarooEnv) or env.action_space != base.action_space:
        raise TypeError(
            f"{wrapper} works on the wire tensions: it needs a kangaroo env (or a wrapper keeping its "
            f"action space {getattr(base, 'action_space', None)}), got {env.action_space}"
        )
    return base


def _checked(action, shape: tuple[int, ...]) -> np.ndarray:
    """``action`` as float64 of ``shape``; ValueError on a wrong shape, NaN or inf."""
    a = np.asarray(action, dtype=np.float64)
    if a.shape != shape:
        raise ValueError(f"action must have shape {shape}, got {a.shape}")
    if not np.isfinite(a).all():
        raise ValueError(f"action contains NaN or inf at index {np.flatnonzero(~np.isfinite(a)).tolist()}")
    return a


class JointTorqueAction(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """Take joint torques for the legs and tensions for the tail, and turn them into the ten wire tensions.

    Action (8,): the six leg joint torques (left hip, knee, ankle, right hip, knee, ankle; N m, + = extension,
    ``robot.LEG_JOINT_NAMES``), then the tail_upper and tail_lower tensions (N). Each leg's three torques become
    its four wire tensions through the paper's QP ([P] §III-B; ``kangaroo_gym.allocation.TensionAllocator``):
    ``minimize ||f||^2 s.t. tau = -G^T f, min_tension <= f <= max_tension``, with ``G`` the wire-length Jacobian of
    the current posture (read from the env's MjData, so it is the same allocation the baseline controller uses).
    When a torque cannot be produced within the bounds the QP falls back to bounded least squares and
    ``info["qp_feasible"]`` is False. The resulting tensions are passed to the env as its normal action.

    Args:
        env: a kangaroo env (any wrapper around a ``KangarooEnv``).
        normalized: True: ``Box(-1, 1, (8,))`` with torque = a x ``torque_limit`` and the tail tensions mapped like
            the env's own action; False: the action in N m and N, ``Box([-limit]*6 + [min_tension]*2,
            [limit]*6 + [max_tension]*2)``. Out-of-range values are clipped; NaN, inf or a wrong shape raise.
        torque_limit: hip, knee, ankle torque (N m) of action +-1 (also the bound of the physical action space).
        solver: qpsolvers backend of the allocator.

    info adds ``joint_torque_command`` (6,) N m, ``qp_feasible`` (bool, both legs) and ``qp_residual`` (N m, the
    larger of the two legs' unproduced torque).
    """

    def __init__(
        self,
        env: gym.Env,
        normalized: bool = True,
        torque_limit: tuple[float, float, float] = DEFAULT_TORQUE_LIMIT,
        solver: str = "daqp",
    ):
        gym.utils.RecordConstructorArgs.__init__(self, normalized=normalized, torque_limit=torque_limit, solver=solver)
        gym.Wrapper.__init__(self, env)
        base = env.unwrapped
        if not isinstance(base, KangarooEnv):
            raise TypeError(f"JointTorqueAction needs a kangaroo env, got {type(base).__name__}")
        limit = np.asarray(torque_limit, dtype=float)
        if limit.shape != (3,) or not np.all(np.isfinite(limit)) or np.any(limit <= 0.0):
            raise ValueError(f"torque_limit must be three positive numbers (hip, knee, ankle N m), got {torque_limit}")
        self._base = base
        self._normalized = bool(normalized)
        self._limit = np.tile(limit, 2)
        self._t_min, self._t_max = base.min_tension, base.max_tension
        if self._normalized:
            self.action_space = spaces.Box(-1.0, 1.0, (8,), np.float32)
        else:
            low = np.concatenate([-self._limit, [self._t_min] * 2]).astype(np.float32)
            high = np.concatenate([self._limit, [self._t_max] * 2]).astype(np.float32)
            self.action_space = spaces.Box(low, high, dtype=np.float32)
        self._low = self.action_space.low.astype(np.float64)
        self._high = self.action_space.high.astype(np.float64)
        self._allocator = TensionAllocator(len(robot.LEG_WIRES), self._t_min, self._t_max, solver=solver)
        m = base.model
        wire = {name: i for i, name in enumerate(robot.WIRE_NAMES)}
        self._leg_wires = [np.array([wire[f"{side}_{w}"] for w in robot.LEG_WIRES]) for side in robot.SIDES]
        self._leg_tendons = [base._tendon[rows] for rows in self._leg_wires]
        self._leg_dofs = [base._leg_dof[3 * k : 3 * k + 3] for k in range(len(robot.SIDES))]
        self._G = np.zeros((m.ntendon, m.nv))
        self._tension = np.zeros(len(robot.WIRE_NAMES))

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        info["joint_torque_command"] = np.zeros(6)
        info["qp_feasible"] = True
        info["qp_residual"] = 0.0
        return obs, info

    def tensions(self, action) -> tuple[np.ndarray, np.ndarray, bool, float]:
        """(wire tensions (10,) N, leg torques (6,) N m, feasible, residual) for an action of this wrapper."""
        a = np.asarray(action, dtype=np.float64)
        if a.shape != (8,):
            raise ValueError(f"action must have shape (8,) (6 leg joint torques, 2 tail tensions), got {a.shape}")
        if not np.isfinite(a).all():
            raise ValueError(f"action contains NaN or inf at index {np.flatnonzero(~np.isfinite(a)).tolist()}")
        a = np.clip(a, self._low, self._high)
        if self._normalized:
            torque = a[:6] * self._limit
            tail = self._t_min + 0.5 * (a[6:] + 1.0) * (self._t_max - self._t_min)
        else:
            torque, tail = a[:6], a[6:]
        m, d = self._base.model, self._base.data
        mujoco.mju_sparse2dense(self._G, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
        feasible, residual = True, 0.0
        for k in range(len(robot.SIDES)):
            G = self._G[np.ix_(self._leg_tendons[k], self._leg_dofs[k])]
            result = self._allocator.solve(G, torque[3 * k : 3 * k + 3])
            self._tension[self._leg_wires[k]] = result.tensions
            feasible &= result.feasible
            residual = max(residual, result.residual)
        self._tension[8:] = tail
        return self._tension.copy(), torque.copy(), bool(feasible), float(residual)

    def step(self, action) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        tension, torque, feasible, residual = self.tensions(action)
        env_action = self._base.tension_to_action(tension)  # the env's own mapping (two linear pieces on -v1)
        obs, reward, terminated, truncated, info = self.env.step(env_action)
        info["joint_torque_command"] = torque
        info["qp_feasible"] = feasible
        info["qp_residual"] = residual
        return obs, reward, terminated, truncated, info


class ActionFilter(gym.Wrapper, gym.utils.RecordConstructorArgs):
    """First-order low-pass filter on the action: ``y_t = y_{t-1} + alpha (a_t - y_{t-1})``, then ``y_t`` goes to
    the env, with ``alpha = dt / (time_constant + dt)`` (dt: the env's control period).

    Why: learned tension policies chatter. Measured on KangarooTailSit-v0 (episode seed 0): PPO's tensions change by
    50-180 N from one 10 ms step to the next on average (per wire), the scripted sit by 2-6 N; the chatter hits the
    floor through the feet and the tail (15-17 steps above 300 N against the scripted sit's 4) and never lets the
    robot be still, which TailSit's and Jump's success need. The filter takes the fast part out of the command,
    as a smoothing stage in the robot's driver would. It keeps the task Markov: the filter state ``y_{t-1}`` is the
    env's previous action, which is in the observation (``previous_action``).

    It filters the wire tensions themselves: the action space is the kangaroo env's (``Box(-1, 1, (10,))``);
    out-of-range values are clipped before filtering, NaN, inf or a wrong shape raise ``ValueError``. At reset the
    state is the env's starting action (``env.unwrapped.last_action``: ``reset_action``, 0, the standing tensions,
    on -v1, -1, every wire at ``min_tension``, on -v0; a recorded action after a start from ``start_states``). (With ``JointTorqueAction``, put the
    filter inside it: ``JointTorqueAction(ActionFilter(env))`` filters the tensions the QP chose.)

    Args:
        env: a kangaroo env, or a wrapper of one that keeps its action space.
        time_constant: filter time constant (s), >= 0; 0 passes the action through. Default 0.03 s (alpha 0.25
            at 100 Hz): a 3 dB bandwidth of 5 Hz, above the 2-3 Hz of a hop or a sit-down, below the chatter.

    info adds ``filtered_action`` (the action sent to the env).
    """

    def __init__(self, env: gym.Env, time_constant: float = 0.03):
        gym.utils.RecordConstructorArgs.__init__(self, time_constant=time_constant)
        gym.Wrapper.__init__(self, env)
        base = _tension_env(env, "ActionFilter")
        tc = float(time_constant)
        if not np.isfinite(tc) or tc < 0.0:
            raise ValueError(f"time_constant must be a finite number >= 0 (s), got {time_constant!r}")
        dt = base.dt
        self.time_constant = tc
        self.alpha = dt / (tc + dt)
        self._low = env.action_space.low.astype(np.float64)
        self._high = env.action_space.high.astype(np.float64)
        self._base = base
        self._state = np.full(self._low.shape, float(base.reset_action))

    def reset(self, **kwargs):
        obs, info = self.env.reset(**kwargs)
        self._state[:] = self._base.last_action  # the env's starting action
        info["filtered_action"] = self._state.copy()
        return obs, info

    def step(self, action) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        a = np.clip(_checked(action, self._state.shape), self._low, self._high)
        self._state += self.alpha * (a - self._state)
        obs, reward, terminated, truncated, info = self.env.step(self._state.astype(self.env.action_space.dtype))
        info["filtered_action"] = self._state.copy()
        return obs, reward, terminated, truncated, info


class TensionLimit(gym.ActionWrapper, gym.utils.RecordConstructorArgs):
    """Map the action ``Box(-1, 1, (10,))`` to ``[min_tension, max_tension]`` N with a lower ``max_tension`` than
    the env's, so that a policy's neutral output (0) asks for a moderate co-contraction.

    Why: an untrained policy's mean action is 0, which the kangaroo envs map to 255 N on every wire. Measured on
    KangarooTailSit-v0 (Gaussian actions of std 0.6 around the mean, 20 episodes): around 0 the ground force
    passes TailSit's 400 N bound within 20 ms on 20/20 episodes, so the success-gated rewards are never seen early
    in training; around -0.5 (132 N) with ``ActionFilter(time_constant=0.1)`` on 1/20 within 1 s. The scripted sit
    needs at most about 250 N. The policy sees the limit only through its action range; the env, its observation
    and its success are unchanged.

    Args:
        env: a kangaroo env or a wrapper keeping its tension action space (e.g. ``ActionFilter``).
        max_tension: tension (N) of action +1, within the env's (min_tension, max_tension].
    """

    def __init__(self, env: gym.Env, max_tension: float = 260.0):
        gym.utils.RecordConstructorArgs.__init__(self, max_tension=max_tension)
        gym.ActionWrapper.__init__(self, env)
        base = _tension_env(env, "TensionLimit")
        top = float(max_tension)
        if not (np.isfinite(top) and base.min_tension < top <= base.max_tension):
            raise ValueError(f"max_tension must lie in ({base.min_tension}, {base.max_tension}] N, got {max_tension!r}")
        self.max_tension = top
        self._base = base
        self._low_tension = base.min_tension

    def action(self, action):
        a = np.clip(_checked(action, self.action_space.shape), -1.0, 1.0)
        tension = self._low_tension + 0.5 * (a + 1.0) * (self.max_tension - self._low_tension)
        return self._base.tension_to_action(tension).astype(self.env.action_space.dtype)


class InPhaseLegs(gym.ActionWrapper, gym.utils.RecordConstructorArgs):
    """Drive both legs with one set of four wire tensions: the legs move in phase, as in a kangaroo's hop.

    Action ``Box(-1, 1, (6,))``: the four leg wires of ``robot.LEG_WIRES`` (gluteal_vastus, rectus_femoris,
    gastrocnemius, iliopsoas_tibialis; the same command to the left and the right module of each) then tail_upper
    and tail_lower, each mapped like the env's own action (-1 -> min_tension, +1 -> max_tension). Out-of-range
    values are clipped; NaN, inf or a wrong shape raise ``ValueError``.

    Why: the Hop task does not ask for a gait, and the learned policies run with the legs alternating
    (docs/findings.md, "The learned gait") while the Raibert baseline hops with them in phase. With this wrapper a
    learned policy can only hop, so the two are compared on the same gait. The legs still differ a little in
    their states (their contacts are separate), so the wrapper constrains the command, not the motion.

    With ``differential=d > 0`` the action is ``Box(-1, 1, (10,))``: the four shared commands ``c``, then four
    differences ``e``, then the two tail wires; the left leg gets ``c + d e`` and the right ``c - d e`` (clipped to
    [-1, 1]). Why: on -v1 one command for both legs leaves nothing to bring them back together once their states
    drift apart: the SAC hop through this wrapper at ``d = 0`` had 7-35 % of its stances out of phase, which Hop's
    success does not allow (docs/training.md). A small ``d`` keeps the search near the in-phase commands and lets
    the policy correct the drift.

    Args:
        env: a kangaroo env or a wrapper keeping its tension action space (e.g. ``ActionFilter``).
        differential: the largest left-right difference of a leg wire's action is ``2 d``; 0 (the default): one
            command for both legs, the 6-entry action.
    """

    def __init__(self, env: gym.Env, differential: float = 0.0):
        gym.utils.RecordConstructorArgs.__init__(self, differential=differential)
        gym.ActionWrapper.__init__(self, env)
        self.differential = d = checks.number("differential", differential, 0.0, 1.0)
        base = _tension_env(env, "InPhaseLegs")
        n_leg = len(robot.LEG_WIRES)
        names = list(base.wire_names)
        # env action index of each wire, taken from the names so that a reordering of WIRE_NAMES cannot mix them up
        self._index = np.array(
            [names.index(f"{side}_{wire}") for side in robot.SIDES for wire in robot.LEG_WIRES]
            + [names.index(w) for w in robot.TAIL_WIRES]
        )
        n_tail = len(robot.TAIL_WIRES)
        self._source = np.array(list(range(n_leg)) * len(robot.SIDES) + list(range(n_leg, n_leg + n_tail)))
        # with a differential: + d e on the left leg's four, - d e on the right's, 0 on the tail's
        self._n_leg = n_leg
        self._sign = np.array([1.0] * n_leg + [-1.0] * n_leg + [0.0] * n_tail) * d
        self._diff_source = np.array(list(range(n_leg)) * len(robot.SIDES) + [0] * n_tail)
        n = n_leg + n_tail + (n_leg if d > 0.0 else 0)
        self.action_space = spaces.Box(-1.0, 1.0, (n,), dtype=env.action_space.dtype)

    def action(self, action):
        a = np.clip(_checked(action, self.action_space.shape), -1.0, 1.0)
        out = np.empty(self.env.action_space.shape, dtype=self.env.action_space.dtype)
        if self.differential > 0.0:
            n = self._n_leg
            shared = np.concatenate([a[:n], a[2 * n :]])  # leg commands, then tail
            out[self._index] = np.clip(shared[self._source] + self._sign * a[n : 2 * n][self._diff_source], -1, 1)
        else:
            out[self._index] = a[self._source]
        return out
