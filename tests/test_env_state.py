"""Env state that survives copies and pickles, resets that refuse without side effects, arguments checked where they
enter (issue 21)."""

import copy
import math
import pickle

import gymnasium as gym
import numpy as np
import pytest
from test_envs import assert_same_record  # the step-by-step record comparison of the env tests

import kangaroo_gym  # noqa: F401
from kangaroo_gym.robot import STANDING_TORSO_HEIGHT


def _rollout(env, actions):
    """Step an env that is already mid-episode (unlike test_envs.run, which resets first)."""
    out = []
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        out.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return out


@pytest.mark.parametrize(
    "env_id",
    [
        "kangaroo_gym/KangarooHop-v1",
        "kangaroo_gym/KangarooJump-v1",
        "kangaroo_gym/KangarooTailSit-v1",
        "kangaroo_gym/KangarooHop3D-v1",
        "kangaroo_gym/KangarooHop-v0",
    ],
)
@pytest.mark.parametrize("how", ["deepcopy", "pickle", "deepcopy-unwrapped"])
def test_a_copy_made_mid_episode_steps_on_exactly_as_the_original(env_id, how):
    env = gym.make(env_id)
    if how == "deepcopy-unwrapped":
        env = env.unwrapped
    env.reset(seed=3, options={"target_speed": 1.2} if "Hop" in env_id else None)
    rng = np.random.default_rng(0)
    _rollout(env, rng.uniform(-0.3, 0.3, (25, 10)).astype(np.float32))
    twin = pickle.loads(pickle.dumps(env)) if how == "pickle" else copy.deepcopy(env)
    actions = rng.uniform(-0.3, 0.3, (60, 10)).astype(np.float32)
    assert_same_record(_rollout(env, actions), _rollout(twin, actions))
    # and its next episode draws the same start from the copied random generator
    np.testing.assert_array_equal(env.reset()[0], twin.reset()[0])


def test_an_env_pickled_before_reset_refuses_to_step_until_reset():
    env = pickle.loads(pickle.dumps(gym.make("kangaroo_gym/KangarooHop-v1").unwrapped))
    with pytest.raises(RuntimeError, match=r"call reset\(\) before step\(\)"):
        env.step(np.zeros(10, np.float32))
    env.reset(seed=0)
    assert np.isfinite(env.step(np.zeros(10, np.float32))[0]).all()


def _snapshot(env):
    u = env.unwrapped
    return (
        u.data.qpos.copy(),
        u.data.qvel.copy(),
        u.data.time,
        u._obs.copy(),
        u.elapsed,
        u.hop_count,
        u.target_speed,
        u.np_random.bit_generator.state["state"]["state"],
    )


@pytest.mark.parametrize(
    "options, seed, error, match",
    [
        ({"target_speed": 100.0}, None, ValueError, r"target_speed must be in \[0.0, 3.0\]"),
        ({"target_speed": "fast"}, None, TypeError, "target_speed must be a number"),
        (
            {"bogus": 1},
            None,
            ValueError,
            r"unknown reset option\(s\) \['bogus'\]; KangarooHopEnv takes \['target_speed'\]",
        ),
        ("abc", None, TypeError, "options must be a dict"),
        (None, -1, TypeError, "seed must be None or an integer"),
        (None, 1.5, TypeError, "seed must be None or an integer"),
    ],
)
def test_a_refused_reset_changes_nothing(options, seed, error, match):
    env = gym.make("kangaroo_gym/KangarooHop-v1").unwrapped
    env.reset(seed=0)
    for _ in range(30):
        env.step(np.full(10, 0.1, np.float32))
    before = _snapshot(env)
    with pytest.raises(error, match=match):
        env.reset(seed=seed, options=options)
    after = _snapshot(env)
    for x, y in zip(before, after):
        np.testing.assert_array_equal(x, y)


@pytest.mark.parametrize(
    "env_id, kwargs, error, match",
    [
        ("KangarooHop-v1", {"slack_wires": "False"}, TypeError, "slack_wires must be True or False, got 'False'"),
        ("KangarooHop-v0", {"slack_wires": 1}, TypeError, "slack_wires must be True or False"),
        ("KangarooHop-v1", {"frame_skip": True}, TypeError, "frame_skip must be an integer, got True"),
        ("KangarooHop-v1", {"frame_skip": 2.0}, TypeError, "frame_skip must be an integer"),
        ("KangarooHop-v1", {"healthy_reward": math.nan}, ValueError, "healthy_reward must be a finite number"),
        ("KangarooHop-v1", {"pitch_range": (1.0, -1.0)}, ValueError, "pitch_range must have low < high"),
        ("KangarooHop-v1", {"pitch_range": (0.5, 1.0)}, ValueError, "pitch_range must contain 0.349"),
        ("KangarooJump-v1", {"pitch_range": "wide"}, TypeError, "pitch_range must be a"),
        (
            "KangarooHop-v1",
            {"min_torso_height": 10},
            ValueError,
            r"min_torso_height must be a finite number in \[0.0, ",
        ),
        ("KangarooTailSit-v1", {"max_roll": 0.0}, ValueError, "max_roll must be"),
        ("KangarooHop-v1", {"command_delay": 20}, ValueError, r"command_delay must be a finite number in \[0.0, 0.2\]"),
        ("KangarooHop-v1", {"width": 0}, ValueError, r"width must be an integer in \[1, 16384\]"),
        ("KangarooHop-v1", {"camera_name": "nope"}, ValueError, r"camera_name 'nope' is not a camera.*\['track'\]"),
        ("KangarooHop-v1", {"max_tension": None}, TypeError, "max_tension must be a number, got None"),
        ("KangarooHop-v1", {"target_speed": "abc"}, TypeError, "target_speed must be a number"),
        ("KangarooHop-v1", {"gait": "gallop"}, ValueError, "gait must be one of 'in-phase', 'any'"),
        ("KangarooHop-v1", {"neutral_tension": "low"}, ValueError, "neutral_tension must be one of"),
        ("KangarooTailSit-v1", {"tail_load_target": 2.0}, ValueError, "tail_load_target must be"),
        ("KangarooJump-v1", {"rest_time": -1.0}, ValueError, "rest_time must be"),
        ("KangarooHop-v1", {"physics_timestep": "1ms"}, TypeError, "physics_timestep must be a number"),
        ("KangarooHop-v1", {"default_camera_config": [1, 2]}, TypeError, "default_camera_config must be a dict"),
    ],
)
def test_bad_arguments_are_refused_with_their_name(env_id, kwargs, error, match):
    with pytest.raises(error, match=match):
        gym.make(f"kangaroo_gym/{env_id}", **kwargs)


def test_good_arguments_of_other_types_still_work():
    env = gym.make(
        "kangaroo_gym/KangarooHop-v1",
        frame_skip=np.int64(10),
        target_speed=np.float32(1.0),
        pitch_range=np.array([-0.4, 1.2]),
        slack_wires=np.bool_(False),
    ).unwrapped
    env.reset(seed=0)
    assert env.frame_skip == 10 and env.target_speed == pytest.approx(1.0)


def test_bad_actions_name_the_problem():
    env = gym.make("kangaroo_gym/KangarooHop-v1").unwrapped
    env.reset(seed=0)
    with pytest.raises(ValueError, match="got None"):
        env.step(None)
    with pytest.raises(TypeError, match="action must be 10 numbers"):
        env.step(["a"] * 10)
    with pytest.raises(ValueError, match=r"got shape \(9,\)"):
        env.step(np.zeros(9))
    with pytest.raises(ValueError, match="NaN or inf: left_rectus_femoris=nan"):
        env.step(np.array([0, np.nan, 0, 0, 0, 0, 0, 0, 0, 0]))


def test_human_rendering_without_a_display_is_a_python_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="needs a display"):
        gym.make("kangaroo_gym/KangarooHop-v1", render_mode="human")


@pytest.mark.parametrize(
    "env_id", ["kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooHop3D-v1", "kangaroo_gym/KangarooHop-v0"]
)
def test_the_standing_torso_height_constant_is_the_models(env_id):
    env = gym.make(env_id, reset_noise_scale=0.0).unwrapped
    env.reset(seed=0)
    assert env.torso_height == pytest.approx(STANDING_TORSO_HEIGHT, abs=1e-3)
