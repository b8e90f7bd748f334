"""Start states: episodes that begin in a recorded state of the robot instead of standing (a training option).

Reference state initialisation, as in DeepMimic (Peng et al. 2018): a policy that must find a hop from standing
spends most of its budget before its first hop, and then has little left to learn how to land. Started in the
states of a controller that already hops, it sees hopping from its first episodes. It is a curriculum, so it is an
option only (``start_states=PATH``): the tasks, their default start and their success are unchanged, and a run's
evaluation env should start standing (``python -m training.train ... --eval-env-kwargs start_states:None``).

A bank holds MuJoCo's whole integration state (``mujoco.mjtState.mjSTATE_INTEGRATION``: time, positions,
velocities, actuator activations, the command-delay history, controls, warm start) of every recorded step, the
action that produced it (the env's ``previous_action`` at that step) and what it was recorded on. It is written by
``python -m training.start_states`` (``record``); an env loads it once at construction and checks that it fits
(variant, version, physics step, state size). At each reset, with probability ``start_state_probability``, the
env draws one of its states uniformly from its seed and continues from there: no reset noise, no settling; the
task's episode state (elapsed time, hop count, start position) starts afresh from that state.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from ..model import tighten_wires
from . import checks

#: The state a bank stores and an env restores (``mj_getState`` / ``mj_setState``).
STATE_SPEC = mujoco.mjtState.mjSTATE_INTEGRATION
FORMAT_VERSION = 1


@dataclass(frozen=True)
class StartStates:
    """A bank of recorded start states (see the module docstring)."""

    states: np.ndarray  #: (n, nstate) float64, ``mj_getState(..., STATE_SPEC)`` of each recorded step
    actions: np.ndarray  #: (n, nu) float64, the env's clipped action of that step (its ``previous_action``)
    meta: dict[str, Any]  #: what it was recorded on: variant, version, timestep, nstate, nu, env id, source

    def __post_init__(self):
        if self.states.ndim != 2 or self.actions.ndim != 2 or len(self.states) != len(self.actions):
            raise ValueError(
                f"start states must be (n, nstate) and actions (n, nu) with the same n, got {self.states.shape} "
                f"and {self.actions.shape}"
            )
        if len(self.states) == 0:
            raise ValueError("a start-state bank needs at least one state")
        if not (np.isfinite(self.states).all() and np.isfinite(self.actions).all()):
            raise ValueError("start states or actions contain NaN or inf")

    def __len__(self) -> int:
        return len(self.states)

    @classmethod
    def load(cls, path: str | os.PathLike) -> StartStates:
        """Read a bank written by ``save``; a clear error if the file is not one."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"start_states: no such file {str(path)!r}")
        try:
            with np.load(path, allow_pickle=False) as z:
                meta = json.loads(str(z["meta"]))
                states, actions = np.array(z["states"], np.float64), np.array(z["actions"], np.float64)
        except (KeyError, ValueError, OSError) as exc:
            raise ValueError(f"start_states: {str(path)!r} is not a start-state bank ({exc})") from None
        if meta.get("format") != FORMAT_VERSION:
            raise ValueError(
                f"start_states: {str(path)!r} has format {meta.get('format')!r}, this version reads {FORMAT_VERSION}"
            )
        return cls(states, actions, meta)

    def save(self, path: str | os.PathLike) -> None:
        """Write the bank as .npz, atomically (beside, fsync, rename)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        with open(tmp, "wb") as f:
            np.savez_compressed(f, states=self.states, actions=self.actions, meta=json.dumps(self.meta))
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)

    def check_fits(self, env) -> None:
        """Raise ``ValueError`` naming the mismatch if the bank was not recorded on a robot like ``env``'s."""
        mine = describe(env)
        del mine["format"]  # checked by load
        wrong = {k: (self.meta.get(k), v) for k, v in mine.items() if self.meta.get(k) != v}
        if wrong:
            detail = ", ".join(f"{k}: bank {a!r}, env {b!r}" for k, (a, b) in wrong.items())
            raise ValueError(f"start_states were recorded on another robot ({detail})")

    def draw(self, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """One (state, action) pair, uniformly."""
        i = int(rng.integers(len(self.states)))
        return self.states[i], self.actions[i]


def describe(env) -> dict[str, Any]:
    """The ``meta`` entries that ``check_fits`` compares, for a bank recorded on ``env`` (unwrapped)."""
    m = env.model
    return {
        "format": FORMAT_VERSION,
        "variant": env.variant,
        "version": env.version,
        "timestep": float(m.opt.timestep),
        "nstate": int(mujoco.mj_stateSize(m, STATE_SPEC)),
        "nu": int(m.nu),
    }


class StartMixin:
    """The two starts of ``KangarooEnv.reset``: standing (every task's own) and from a bank (``start_states``)."""

    def _init_start_states(self, start_states, start_state_probability) -> None:
        """Check the two arguments, load the bank and check that it fits this env's robot."""
        self._start_state_probability = checks.number("start_state_probability", start_state_probability, 0.0, 1.0)
        if start_states is not None and not isinstance(start_states, (str, os.PathLike)):
            raise TypeError(f"start_states must be a file path or None, got {start_states!r}")
        #: The recorded states some episodes start in (None: every episode starts standing).
        self._start_states = None if start_states is None else StartStates.load(start_states)
        if self._start_states is not None:
            self._start_states.check_fits(self)
        self.started_from_bank = False  # this episode started in a state of the bank

    def _reset_standing(self) -> None:
        """The default start: the ``home`` keyframe, reset noise, every wire at the reset action, settled."""
        m, d = self.model, self.data
        # mj_resetDataKeyframe resets everything, including act and the delay history.
        mujoco.mj_resetDataKeyframe(m, d, self._home_key)
        s = self._reset_noise_scale
        if s > 0.0:
            rng = self.np_random
            d.qpos[self._leg_qpos] += rng.uniform(-s, s, self._leg_qpos.size)
            d.qpos[self._tail_qpos] += rng.uniform(-s, s, self._tail_qpos.size)
            d.qvel[:] += rng.uniform(-s, s, m.nv)
            # Keep the soles on the floor as in the home pose: shift the root height by the change of the lowest
            # foot point that the joint noise caused.
            mujoco.mj_kinematics(m, d)
            d.qpos[self._z_qpos] += self._home_foot_bottom - self._lowest_foot_point(d)
        # The robot starts with every wire commanded at its neutral tension (-v1: action 0, standing) or at
        # min_tension (-v0: action -1), each wire wound in to hold it (spools; no-op on the -v0 default).
        self._action[:] = self.reset_action
        self._set_ctrl(self._action)
        self._ctrl_prev[:] = self._ctrl
        tighten_wires(
            m, d, self.action_to_tension(self._action) if self._piecewise else self.min_tension, self.robot_index
        )
        for i in self._delayed_actuators:  # with a command delay, the robot has held that command for a while
            mujoco.mj_initCtrlHistory(m, d, i, None, np.full((m.actuator_history[i, 0], 1), d.ctrl[i]))
        mujoco.mj_forward(m, d)
        if self._settle_time > 0.0:  # the robot settles onto the floor under that command before the episode starts
            mujoco.mj_step(m, d, max(1, round(self._settle_time / m.opt.timestep)))
            mujoco.mj_forward(m, d)

    def _reset_from_bank(self, bank: StartStates) -> None:
        """A start in a recorded state (``start_states``): the whole integration state and the action of that step."""
        m, d = self.model, self.data
        state, action = bank.draw(self.np_random)
        mujoco.mj_resetData(m, d)
        mujoco.mj_setState(m, d, state, STATE_SPEC)
        self._action[:] = action
        self._set_ctrl(self._action)
        self._ctrl_prev[:] = self._ctrl
        mujoco.mj_forward(m, d)
