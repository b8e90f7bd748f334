"""Start states (``start_states=PATH``, a training option): an episode restored from a recorded state continues
exactly as the recorded one did, the share of such starts follows ``start_state_probability``, a bank that does
not fit the env is refused by name, and the recorder keeps only clean episodes."""

from __future__ import annotations

import sys
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401
from kangaroo_gym.controllers import make_controller
from kangaroo_gym.envs.start_states import STATE_SPEC, StartStates, describe
from kangaroo_gym.envs.wrappers import ActionFilter

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from training.start_states import record  # noqa: E402
from training.train import env_kwargs_of  # noqa: E402

HOP = "kangaroo_gym/KangarooHop-v1"


@pytest.fixture(scope="module")
def hop_trace(tmp_path_factory):
    """A Raibert hop at 1.5 m/s: the bank of its state after 60 steps, and the next 40 actions and observations."""
    env = gym.make(HOP).unwrapped
    controller = make_controller("raibert", env)
    obs, _ = env.reset(seed=3, options={"target_speed": 1.5})
    state = controller.initial_state()
    for _ in range(60):
        action, state = controller.predict(obs, state)
        obs, *_ = env.step(action)
    buf = np.empty(mujoco.mj_stateSize(env.model, STATE_SPEC))
    mujoco.mj_getState(env.model, env.data, buf, STATE_SPEC)
    path = tmp_path_factory.mktemp("bank") / "one.npz"
    StartStates(buf[None], env.last_action[None], describe(env)).save(path)
    actions, observations, heights = [], [], []
    for _ in range(40):
        action, state = controller.predict(obs, state)
        obs, *_ = env.step(action)
        actions.append(action)
        observations.append(obs.copy())
        heights.append(env.torso_height)
    assert max(heights) - min(heights) > 0.02  # the trace hops: it is not a robot standing still
    return path, np.array(actions), np.array(observations)


def test_a_start_from_a_recorded_state_continues_exactly_as_the_recording(hop_trace):
    path, actions, observations = hop_trace
    env = gym.make(HOP, start_states=str(path), start_state_probability=1.0).unwrapped
    env.reset(seed=0, options={"target_speed": 1.5})
    assert env.started_from_bank
    replay = np.array([env.step(a)[0] for a in actions])
    np.testing.assert_array_equal(replay, observations)
    assert env.elapsed == pytest.approx(40 * env.dt)  # the task's episode state starts afresh at the restored state


def test_the_share_of_starts_from_the_bank_follows_the_probability(hop_trace):
    path = str(hop_trace[0])
    standing = gym.make(HOP).unwrapped
    home_obs, _ = standing.reset(seed=5)
    for p, lo, hi in ((0.0, 0, 0), (1.0, 40, 40), (0.5, 12, 28)):
        env = gym.make(HOP, start_states=path, start_state_probability=p).unwrapped
        env.reset(seed=11)
        starts = 0
        for _ in range(40):
            env.reset()
            starts += env.started_from_bank
        assert lo <= starts <= hi, (p, starts)
    # a start that is not from the bank is the task's own (probability 0: the same as without a bank)
    env = gym.make(HOP, start_states=path, start_state_probability=0.0).unwrapped
    np.testing.assert_array_equal(env.reset(seed=5)[0], home_obs)


def test_the_action_filter_starts_from_the_recorded_action(hop_trace):
    path = str(hop_trace[0])
    env = ActionFilter(gym.make(HOP, start_states=path, start_state_probability=1.0))
    _, info = env.reset(seed=0)
    recorded = StartStates.load(path).actions[0]
    assert np.abs(recorded).max() > 0.05  # a hopping command, not the standing 0
    np.testing.assert_allclose(info["filtered_action"], recorded)
    np.testing.assert_allclose(env.unwrapped.last_action, recorded)


def test_banks_that_do_not_fit_or_are_not_banks_are_refused_by_name(hop_trace, tmp_path):
    path = str(hop_trace[0])
    with pytest.raises(ValueError, match=r"recorded on another robot \(variant: bank 'planar', env '3d'"):
        gym.make("kangaroo_gym/KangarooHop3D-v1", start_states=path)
    with pytest.raises(ValueError, match="recorded on another robot.*timestep"):
        gym.make(HOP, start_states=path, physics_timestep=0.001)
    with pytest.raises(FileNotFoundError, match="start_states: no such file"):
        gym.make(HOP, start_states=str(tmp_path / "missing.npz"))
    junk = tmp_path / "junk.npz"
    np.savez(junk, x=np.zeros(3))
    with pytest.raises(ValueError, match="is not a start-state bank"):
        gym.make(HOP, start_states=str(junk))
    with pytest.raises(ValueError, match="start_state_probability must be a finite number in"):
        gym.make(HOP, start_states=path, start_state_probability=1.5)
    with pytest.raises(TypeError, match="start_states must be a file path or None"):
        gym.make(HOP, start_states=3)
    with pytest.raises(ValueError, match="NaN or inf"):
        StartStates(np.full((1, 4), np.nan), np.zeros((1, 10)), {})


def test_the_recorder_keeps_only_clean_episodes_every_stride_th_step(tmp_path):
    bank = record(
        HOP, "raibert", episodes=1, seed=500, target_speeds=[1.0], stride=50, from_time=2.0, log=lambda s: None
    )
    assert len(bank) == 17  # steps 200, 250, ..., 1000 of a clean 10 s episode
    assert bank.meta["episodes_kept"] == 1 and bank.meta["policy"] == "raibert"
    env = gym.make(HOP).unwrapped
    bank.check_fits(env)
    bank.save(tmp_path / "b.npz")
    again = StartStates.load(tmp_path / "b.npz")
    np.testing.assert_array_equal(again.states, bank.states)
    # a controller that falls at once leaves nothing to record
    with pytest.raises(RuntimeError, match="no clean episode"):
        record("kangaroo_gym/KangarooJump-v1", "jump-max", episodes=1, seed=0, target_speeds=[None], log=lambda s: None)


def test_the_evaluation_env_takes_its_own_keyword_arguments():
    config = {"env_kwargs": {"start_states": "bank.npz", "overload_cost_weight": 10.0}}
    assert env_kwargs_of(config, eval_env=True) == config["env_kwargs"]  # a run made before the option
    config["eval_env_kwargs"] = {"start_states": None}
    assert env_kwargs_of(config) == {"start_states": "bank.npz", "overload_cost_weight": 10.0}
    assert env_kwargs_of(config, eval_env=True) == {"start_states": None, "overload_cost_weight": 10.0}
