"""The six kangaroo_gym environments: the Gymnasium contract, the kangaroo-specific contract of issue 3, and the
task bookkeeping (apex height, hop count, contact peak). Kept fast: well under a minute on two cores."""

from __future__ import annotations

import os
import pickle
import subprocess
import sys
import warnings
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401  (registers the ids even where `import kangaroo_gym` resolves oddly)
from kangaroo_gym.envs import ENV_IDS, ActionFilter, InPhaseLegs, JointTorqueAction, TensionLimit
from kangaroo_gym.physics import KangarooPhysics
from kangaroo_gym.robot import LEG_JOINT_NAMES, LEG_WIRES, TAIL_WIRES, WIRE_NAMES
from kangaroo_gym.tasks import TASKS, Task, task_of

REPO = Path(__file__).resolve().parents[1]
PLANAR_IDS = [i for i in ENV_IDS if "3D" not in i]

#: The only warnings the checkers may give, and why they are acceptable:
#: the observation Box is unbounded (-inf, inf), as in every Gymnasium MuJoCo env (Hopper-v5 gives the same two).
ALLOWED_WARNINGS = (
    "A Box observation space minimum value is -infinity",
    "A Box observation space maximum value is infinity",
)

COMMON_INFO_KEYS = {
    "wire_tension",
    "wire_tension_measured",
    "motor_current",
    "electrical_power",
    "torso_height",
    "torso_pitch",
    "com_velocity",
    "foot_contact",
    "tail_contact",
    "is_success",
    "physics_diverged",
}
#: The contract of each task of the registry (kangaroo_gym.tasks), written out here so that a change of the registry
#: shows: its info keys beyond the common ones, and its time limit (steps at the default 100 Hz control).
TASK_INFO_KEYS = {
    "KangarooJump": {"apex_height"},
    "KangarooHop": {"hop_count", "forward_speed", "cost_of_transport"},
    "KangarooTailSit": {"tail_load_fraction", "peak_contact_force"},
}
MAX_EPISODE_STEPS = {"KangarooJump": 300, "KangarooHop": 1000, "KangarooTailSit": 500}


def expectation(table: dict, task: Task):
    """``task``'s entry of one of the tables above; a registry task without one fails, saying where to add it."""
    assert task.name in table, f"task {task.name} of kangaroo_gym.tasks has no expectation in tests/test_envs.py"
    return table[task.name]


def random_actions(n: int, seed: int = 0) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-1.0, 1.0, (n, len(WIRE_NAMES))).astype(np.float32)


def run(env: gym.Env, actions: np.ndarray, seed: int):
    """Reset with seed and step until the actions run out or the episode ends; returns the whole record."""
    obs, info = env.reset(seed=seed)
    record = [(obs, None, None, None, info)]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        record.append((obs, reward, terminated, truncated, info))
        if terminated or truncated:
            break
    return record


def assert_same_record(r1, r2):
    assert len(r1) == len(r2)
    for (o1, rw1, te1, tr1, i1), (o2, rw2, te2, tr2, i2) in zip(r1, r2):
        np.testing.assert_array_equal(o1, o2)
        assert (rw1, te1, tr1) == (rw2, te2, tr2)
        assert i1.keys() == i2.keys()
        for k in i1:
            np.testing.assert_array_equal(i1[k], i2[k], err_msg=k)


def make_planar_hop(**kwargs) -> gym.Env:
    return gym.make("kangaroo_gym/KangarooHop-v1", **kwargs)


# -- registration -----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("table", [TASK_INFO_KEYS, MAX_EPISODE_STEPS], ids=["info_keys", "max_episode_steps"])
def test_every_registry_task_has_its_expectations(table):
    for task in TASKS.values():
        expectation(table, task)
    extra = table.keys() - TASKS.keys()
    assert not extra, f"expectations for tasks that kangaroo_gym.tasks does not have: {extra}"


def test_registered_with_time_limits():
    """Every id of every registry task is registered with Gymnasium with its time limit, and no other kangaroo id."""
    registered = set()
    for task in TASKS.values():
        assert task.max_episode_steps == expectation(MAX_EPISODE_STEPS, task)
        for env_id, kwargs in task.registrations():
            spec = gym.spec(env_id)
            assert spec.max_episode_steps == expectation(MAX_EPISODE_STEPS, task), env_id
            assert spec.kwargs["variant"] == ("3d" if "3D" in env_id else "planar") == kwargs["variant"]
            assert spec.kwargs["version"] == kwargs["version"] == env_id.rpartition("-")[2]
            registered.add(env_id)
    assert {i for i in gym.registry if i.startswith("kangaroo_gym/")} == registered
    assert set(ENV_IDS) <= registered


def test_make_with_module_prefix_in_a_fresh_interpreter():
    """gym.make("kangaroo_gym:...") imports the package itself: no prior import needed."""
    code = (
        "import gymnasium as gym\n"
        "env = gym.make('kangaroo_gym:kangaroo_gym/KangarooHop-v1')\n"
        "obs, _ = env.reset(seed=0)\n"
        "print(obs.shape)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "(77,)"


# -- the checkers -------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_gymnasium_and_sb3_check_env(env_id):
    from gymnasium.utils.env_checker import check_env
    from stable_baselines3.common.env_checker import check_env as sb3_check_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        env = gym.make(env_id)
        check_env(env.unwrapped, skip_render_check=True)  # rendering: test_render_rgb_array
        sb3_check_env(gym.make(env_id), warn=True)
    unexpected = [str(w.message) for w in caught if not any(a in str(w.message) for a in ALLOWED_WARNINGS)]
    assert not unexpected, unexpected


# -- vector envs --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_sync_vector_env(env_id):
    envs = gym.vector.SyncVectorEnv([lambda: gym.make(env_id)] * 2)
    obs, _ = envs.reset(seed=0)
    for _ in range(60):  # long enough for random episodes to end and autoreset
        obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert obs.shape == (2, *gym.make(env_id).observation_space.shape) and np.isfinite(obs).all()
    envs.close()


@pytest.mark.parametrize("env_id", ["kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooTailSit3D-v1"])
def test_async_vector_env(env_id):
    envs = gym.vector.AsyncVectorEnv([lambda: gym.make(env_id)] * 2)
    envs.reset(seed=0)
    for _ in range(40):
        obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert np.isfinite(obs).all()
    envs.close()


def test_sb3_subproc_vec_env():
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import SubprocVecEnv

    # SB3's default start method (forkserver) starts fresh interpreters: the "kangaroo_gym:" prefix makes
    # gym.make import (and so register) the package there.
    venv = make_vec_env("kangaroo_gym:kangaroo_gym/KangarooJump3D-v1", n_envs=2, seed=0, vec_env_cls=SubprocVecEnv)
    venv.reset()
    for _ in range(40):
        obs, reward, done, infos = venv.step(np.stack([venv.action_space.sample() for _ in range(2)]))
    assert np.isfinite(obs).all() and "apex_height" in infos[0]
    venv.close()


# -- reproducibility ----------------------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_pickled_env_reproduces_reset_and_step(env_id):
    env = gym.make(env_id, tension_noise_std=2.0)
    env.reset(seed=5)
    env.step(random_actions(1)[0])  # a used env pickles as its constructor arguments
    clone = pickle.loads(pickle.dumps(env))
    actions = random_actions(15, seed=3)
    assert_same_record(run(env, actions, seed=11), run(clone, actions, seed=11))


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_same_seed_same_episode_different_seed_different_start(env_id):
    env = gym.make(env_id)
    actions = random_actions(25)
    first = run(env, actions, seed=42)
    assert_same_record(first, run(env, actions, seed=42))
    assert_same_record(first, run(gym.make(env_id), actions, seed=42))
    other, _ = env.reset(seed=43)
    assert not np.array_equal(first[0][0], other)


@pytest.mark.parametrize("variant", ["planar", "3d"])
def test_reset_noise_zero_is_exactly_home(variant):
    env = gym.make(f"kangaroo_gym/KangarooJump{'3D' if variant == '3d' else ''}-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    key = base.model.key("home")
    obs0, info = env.reset(seed=0)
    robot = slice(0, base.model.nq - 10)  # every joint but the ten wire drums (the last ten, parts/modules.xml)
    np.testing.assert_array_equal(base.data.qpos[robot], key.qpos[robot])
    np.testing.assert_array_equal(base.data.qvel, np.zeros(base.model.nv))
    np.testing.assert_array_equal(base.data.act, np.zeros(base.model.na))
    # ... and the drums wound in so that every wire holds the tension it is commanded at action 0: the standing
    # tensions, at least the pretension on every wire
    np.testing.assert_allclose(info["wire_tension"], base.neutral_tension, rtol=1e-6)
    assert base.neutral_tension.min() >= 30.0 - 1e-9
    env.step(random_actions(1)[0])
    obs1, _ = env.reset(seed=123)
    np.testing.assert_array_equal(obs0, obs1)
    np.testing.assert_array_equal(base.data.qpos[robot], key.qpos[robot])


def test_reset_noise_keeps_the_soles_on_the_floor():
    env = gym.make("kangaroo_gym/KangarooHop-v1", reset_noise_scale=0.05)
    base = env.unwrapped
    for seed in range(3):
        env.reset(seed=seed)
        assert base._lowest_foot_point(base.data) == pytest.approx(base._home_foot_bottom, abs=1e-9)


# -- rewards, info, observation -----------------------------------------------------------------------------------


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_reward_terms_sum_to_reward_and_info_keys(env_id):
    env = gym.make(env_id)
    base = env.unwrapped
    task = task_of(env_id)
    expected_keys = COMMON_INFO_KEYS | expectation(TASK_INFO_KEYS, task) | {f"reward_{t}" for t in base._reward_names}
    assert task.info_key in expected_keys  # the key that tells the task's episodes apart (kangaroo_gym.tasks)
    record = run(env, random_actions(200, seed=1), seed=1)
    assert expected_keys <= record[0][4].keys()
    previous = record[0][4]
    for obs, reward, terminated, truncated, info in record[1:]:
        assert expected_keys <= info.keys()
        assert isinstance(reward, float) and isinstance(terminated, bool) and isinstance(truncated, bool)
        assert reward == sum(info[f"reward_{t}"] for t in base._reward_names)
        for key, value in info.items():  # copies: nothing shared with the previous step's info
            if isinstance(value, np.ndarray):
                assert not np.shares_memory(value, previous[key]), key
        assert info["physics_diverged"] is False
        assert info["wire_tension"].shape == info["wire_tension_measured"].shape == (10,)
        previous = info
    last = record[-1]
    if last[2]:  # a fall: no survive reward on the falling step
        assert last[4]["reward_healthy"] == 0.0


@pytest.mark.parametrize("env_id", ENV_IDS)
def test_no_constant_observation_entry(env_id):
    """Over an episode of random actions every entry moves, except the task command and the tail contact: random
    tensions topple the robot forward before its tail reaches the floor (the tail contact is tested below)."""
    env = gym.make(env_id)
    base = env.unwrapped
    obs = np.array([r[0] for r in run(env, random_actions(1000, seed=2), seed=2)])
    constant = {base.observation_labels[j] for j in np.flatnonzero(obs.std(axis=0) == 0.0)}
    assert constant <= {"target_speed[value]", "tail_contact[total]"}, constant
    assert obs.dtype == np.float32 and np.isfinite(obs).all()


def test_tail_contact_reads_the_tail_on_the_floor():
    env = gym.make("kangaroo_gym/KangarooTailSit-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    # Lower the robot's rear onto its tail: pitch the torso nose-up, lift it clear of the (hard) floor, let it settle.
    base.data.qpos[2] += 0.5
    mujoco.mj_forward(base.model, base.data)
    base.data.qpos[1] -= min(0.0, float(base.data.contact.dist[: base.data.ncon].min())) if base.data.ncon else 0.0
    mujoco.mj_forward(base.model, base.data)
    tail = []
    for _ in range(20):
        obs, reward, terminated, truncated, info = env.step(-np.ones(10, np.float32))
        tail.append(obs[base.obs_index("tail_contact")][0])
        if terminated:
            break
    assert max(tail) > 1.0
    assert info["tail_load_fraction"] == pytest.approx(info["tail_contact"] / base.body_weight)


@pytest.mark.parametrize("env_id", ["kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooHop3D-v1"])
def test_observation_layout_by_name(env_id):
    env = gym.make(env_id, reset_noise_scale=0.0)
    base = env.unwrapped
    obs, info = env.reset(seed=0)
    layout = base.observation_layout
    covered = np.zeros(obs.size, bool)
    for part in layout.values():
        assert not covered[part].any()
        covered[part] = True
    assert covered.all() and len(base.observation_labels) == obs.size
    assert obs[base.obs_index("torso_pitch")][0] == pytest.approx(np.deg2rad(20.0), abs=1e-5)
    assert obs[base.obs_index("torso_height")][0] == pytest.approx(base.standing_torso_height, abs=1e-6)
    assert obs[base.obs_index("target_speed")][0] == pytest.approx(2.0)
    np.testing.assert_array_equal(obs[base.obs_index("previous_action")], np.zeros(10))  # -v1 starts at action 0
    np.testing.assert_allclose(obs[base.obs_index("wire_tension_measured")], base.neutral_tension, rtol=1e-6)
    with pytest.raises(KeyError, match="torso_pitch"):
        base.obs_index("torso_pich")


def test_info_matches_the_named_physics_api():
    """The env's fast readings equal KangarooPhysics' named accessors, step after step (stance, falls, contacts)."""
    env = make_planar_hop()
    base = env.unwrapped
    phys = KangarooPhysics(base.model, base.data)
    env.reset(seed=0)
    for a in random_actions(40, seed=7):
        obs, reward, terminated, truncated, info = env.step(a)
        np.testing.assert_allclose(info["wire_tension_measured"], phys.measured_tension())
        np.testing.assert_allclose(info["motor_current"], phys.motor_current())
        assert info["electrical_power"] == pytest.approx(phys.electrical_power().sum())
        np.testing.assert_allclose(info["foot_contact"], phys.foot_contact_force())
        assert info["tail_contact"] == pytest.approx(phys.tail_contact_force().sum())
        np.testing.assert_allclose(info["wire_tension"], phys.actual_tension(), atol=1e-9)
        np.testing.assert_allclose(obs[base.obs_index("wire_length")], phys.wire_paid_out(), rtol=1e-6)
        # the encoder reads the path less the wire's stretch (tension / (EA / length): 4 mm at 500 N on the longest
        # wire), or more than the path while the wire is slack; tension = k s + c ds/dt, so a wire relaxing at up to
        # 4 m/s (the module's no-load speed) is stretched up to 4 c / k (2 mm) more than tension / k
        stretch = phys.wire_lengths() - phys.wire_paid_out()
        k, c = base.model.tendon_stiffness[:10], base.model.tendon_damping[:10]
        assert np.all(stretch < (info["wire_tension_peak"] + 4.0 * c) / k + 2e-4)
        assert np.any(stretch > 1e-4)
        np.testing.assert_allclose(info["com_velocity"], phys.com_velocity(), atol=1e-12)
        if terminated:
            break


def test_action_maps_to_tension_through_the_neutral_and_clips():
    """-1 -> min_tension, 0 -> the neutral tension, +1 -> max_tension, linear on each side; out of range clipped."""
    a = np.array([-1, 1, 0, 0.5, -1, 1, 0, 0.5, 2.0, -7.0], np.float32)
    env = make_planar_hop(min_tension=145.0, max_tension=450.0, neutral_tension="midpoint")
    base = env.unwrapped
    env.reset(seed=0)
    env.step(a)
    np.testing.assert_allclose(base.data.ctrl * 124.4, [145, 450, 297.5, 373.75, 145, 450, 297.5, 373.75, 450, 145])

    env = make_planar_hop()  # default: action 0 is the standing tensions
    base = env.unwrapped
    env.reset(seed=0)
    f0 = base.neutral_tension
    assert np.all(f0 >= 30.0 - 1e-9) and np.all(f0 < base.max_tension)
    assert f0.max() > 100.0  # the leg's weight-bearing wire carries far more than the pretension
    env.step(a)
    expected = np.where(a >= 0, f0 + np.clip(a, 0, 1) * (500.0 - f0), f0 + np.clip(a, -1, 0) * (f0 - 10.0))
    np.testing.assert_allclose(base.data.ctrl * 124.4, expected, rtol=1e-12)
    np.testing.assert_allclose(base.action_to_tension(a), expected, rtol=1e-12)
    np.testing.assert_allclose(base.tension_to_action(expected), np.clip(a, -1, 1), atol=1e-12)
    np.testing.assert_allclose(base.tension_to_action([0.0] * 10), -1.0)  # below the range: clipped
    with pytest.raises(ValueError, match="max_tension"):
        make_planar_hop(max_tension=600.0)
    with pytest.raises(ValueError, match="neutral_tension"):
        make_planar_hop(neutral_tension="rest")


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.full(10, np.nan), "NaN or inf"),
        (np.r_[np.zeros(9), np.inf], "tail_lower=inf"),
        (np.zeros(9), r"shape \(10,\)"),
        (np.zeros((1, 10)), r"shape \(10,\)"),
        (0.0, r"shape \(10,\)"),
    ],
)
def test_bad_actions_raise(bad, message):
    env = make_planar_hop()
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(bad)


# -- divergence ---------------------------------------------------------------------------------------------------


class DivergeAt(gym.Wrapper):
    """Poison the physics state before step ``at`` (test helper; module level so that it pickles)."""

    def __init__(self, env, at: int, value: float = np.nan):
        super().__init__(env)
        self._at, self._value, self._count = at, value, 0

    def reset(self, **kwargs):
        self._count = 0
        return self.env.reset(**kwargs)

    def step(self, action):
        self._count += 1
        if self._count == self._at:
            self.env.unwrapped.data.qvel[:] = self._value
        return self.env.step(action)


@pytest.fixture
def in_tmp_dir(tmp_path, monkeypatch):
    """MuJoCo writes its warnings to MUJOCO_LOG.TXT in the current directory: keep that out of the repository."""
    monkeypatch.chdir(tmp_path)


@pytest.mark.parametrize("value", [np.nan, 1e12])
def test_forced_divergence_truncates_cleanly(value, in_tmp_dir):
    env = DivergeAt(make_planar_hop(), at=3, value=value)
    env.reset(seed=0)
    for k in range(1, 4):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
    assert truncated and not terminated and info["physics_diverged"] and not info["is_success"]
    assert np.isfinite(obs).all() and reward == 0.0
    assert all(info[f"reward_{t}"] == 0.0 for t in env.unwrapped._reward_names)
    obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))  # stepping on: still ended
    assert truncated and info["physics_diverged"]
    obs, info = env.reset(seed=1)  # and a reset recovers
    assert not info["physics_diverged"]
    obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
    assert not truncated and np.isfinite(obs).all()


def test_divergence_with_non_finite_state_and_no_mujoco_warning(in_tmp_dir):
    env = make_planar_hop()
    base = env.unwrapped
    env.reset(seed=0)
    good, *_ = env.step(np.zeros(10, np.float32))
    base._simulate = lambda: base.data.qpos.__setitem__(3, np.inf)  # integration itself went non-finite
    obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
    assert truncated and info["physics_diverged"]
    np.testing.assert_array_equal(obs, good)


@pytest.mark.parametrize("vector", ["sync", "async"])
def test_divergence_inside_a_vector_env(vector, in_tmp_dir):
    fns = [lambda: DivergeAt(make_planar_hop(), at=4), lambda: make_planar_hop()]
    envs = gym.vector.SyncVectorEnv(fns) if vector == "sync" else gym.vector.AsyncVectorEnv(fns)
    envs.reset(seed=0)
    zeros = np.zeros((2, 10), np.float32)
    for _ in range(4):
        obs, reward, terminated, truncated, info = envs.step(zeros)
    assert truncated[0] and not truncated[1] and info["physics_diverged"][0]
    assert np.isfinite(obs).all()
    obs, *_ = envs.step(zeros)  # autoreset of the diverged env
    assert np.isfinite(obs).all()
    envs.close()


# -- options ------------------------------------------------------------------------------------------------------


def test_target_speed_argument_and_reset_option():
    env = make_planar_hop(target_speed=1.0)
    base = env.unwrapped
    obs, info = env.reset(seed=0)
    assert obs[base.obs_index("target_speed")][0] == 1.0 and info["target_speed"] == 1.0
    obs, info = env.reset(seed=0, options={"target_speed": 2.5})
    assert obs[base.obs_index("target_speed")][0] == 2.5 and info["target_speed"] == 2.5
    obs, info = env.reset(seed=0)  # the option holds for one episode
    assert info["target_speed"] == 1.0
    with pytest.raises(ValueError, match="target_speed"):
        env.reset(options={"target_speed": 5.0})
    with pytest.raises(ValueError, match="target_speed"):
        make_planar_hop(target_speed=-1.0)
    with pytest.raises(ValueError, match="unknown reset option"):
        env.reset(options={"speed": 1.0})


def test_command_delay_and_tension_noise_options():
    delayed = make_planar_hop(command_delay=0.005, reset_noise_scale=0.0, frame_skip=4)  # 2 ms control steps
    assert np.all(delayed.unwrapped.model.actuator_delay == 0.005)
    prompt = make_planar_hop(reset_noise_scale=0.0, frame_skip=4)
    for env in (delayed, prompt):
        env.reset(seed=0)
        obs, *_ = env.step(np.ones(10, np.float32))
    # 2 ms after a command step from the standing tensions to 500 N the delayed module still pulls the standing
    # tensions, the prompt one 500 N
    meas = delayed.unwrapped.obs_index("wire_tension_measured")
    np.testing.assert_allclose(prompt.unwrapped._measured, 500.0, rtol=1e-6)
    np.testing.assert_allclose(delayed.unwrapped._measured, delayed.unwrapped.neutral_tension, rtol=1e-6)  # held
    for _ in range(3):
        obs, *_ = delayed.step(np.ones(10, np.float32))
    np.testing.assert_allclose(obs[meas], 500.0, rtol=1e-6)

    noisy = make_planar_hop(tension_noise_std=5.0, reset_noise_scale=0.0)
    o1, i1 = noisy.reset(seed=0)
    o2, i2 = noisy.reset(seed=1)
    o0, _ = prompt.reset(seed=0)
    assert not np.array_equal(o1[meas], o0[meas]) and not np.array_equal(o1[meas], o2[meas])
    np.testing.assert_array_equal(o1[meas], i1["wire_tension_measured"].astype(np.float32))


def test_frame_skip_sets_the_control_period():
    env = make_planar_hop(frame_skip=5, physics_timestep=0.0005)
    assert env.unwrapped.dt == pytest.approx(0.0025)
    assert env.unwrapped.metadata["render_fps"] == 400
    env.reset(seed=0)
    env.step(np.zeros(10, np.float32))
    assert env.unwrapped.data.time == pytest.approx(0.0025)
    with pytest.raises(ValueError, match="frame_skip"):
        make_planar_hop(frame_skip=0)


# -- task bookkeeping ---------------------------------------------------------------------------------------------


def launch(env: gym.Env, up_speed: float) -> None:
    """Give the robot (just reset) a vertical speed, as if it had pushed off."""
    base = env.unwrapped
    base.data.qvel[base._z_qpos if base.is_planar else 2] = up_speed
    mujoco.mj_forward(base.model, base.data)


@pytest.mark.parametrize("variant", ["planar", "3d"])
def test_jump_reward_sums_to_weight_times_apex(variant):
    # overload_forfeit 0: the hard landing at action 0 overloads a wire, which would take back part of the pay
    env = gym.make(
        f"kangaroo_gym/KangarooJump{'3D' if variant == '3d' else ''}-v1", reset_noise_scale=0.0, overload_forfeit=0.0
    )
    env.reset(seed=0)
    launch(env, 2.5)  # the slack legs first unfold (feet still down), then the robot flies
    total, rise = 0.0, 0.0
    for _ in range(80):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        total += info["reward_jump"]
        rise = max(rise, info["torso_height"] - env.unwrapped.standing_torso_height)
        if terminated or info["landed"]:
            break
    assert info["landed"] and info["flight_time"] >= 0.1
    assert 0.1 < info["apex_height"] <= rise  # the apex counts the airborne steps only
    assert total == pytest.approx(50.0 * info["apex_height"])


def test_a_jump_that_ends_in_a_fall_earns_no_jump_reward():
    """Height is paid at an upright touchdown only: a robot launched high and spun nose-up falls and earns 0."""
    env = gym.make("kangaroo_gym/KangarooJump-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    launch(env, 2.5)
    base.data.qvel[2] = 8.0  # nose-up pitch rate (rad/s): past the pitch limit before it comes down
    mujoco.mj_forward(base.model, base.data)
    total = 0.0
    for _ in range(100):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        total += info["reward_jump"]
        if terminated:
            break
    assert terminated and not info["landed"]
    assert info["apex_height"] > 0.05  # it did fly
    assert total == 0.0


def test_a_fall_after_the_landing_takes_the_jump_reward_back():
    """Landing upright pays the height; falling later in the episode takes it all back on the falling step."""
    env = gym.make("kangaroo_gym/KangarooJump-v1", reset_noise_scale=0.0, overload_forfeit=0.0)  # see above
    base = env.unwrapped
    env.reset(seed=0)
    launch(env, 2.5)
    total, paid, tipped = 0.0, 0.0, False
    for _ in range(200):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        total += info["reward_jump"]
        if info["landed"] and not tipped:
            paid, tipped = total, True
            base.data.qvel[2] = -12.0  # nose-down: tip it over after the landing
            mujoco.mj_forward(base.model, base.data)
        elif terminated:
            break
    assert tipped and paid == pytest.approx(50.0 * info["apex_height"]) and paid > 5.0
    assert terminated and info["reward_jump"] == pytest.approx(-paid)
    assert total == pytest.approx(0.0, abs=1e-9)
    assert reward == pytest.approx(sum(v for k, v in info.items() if k.startswith("reward_")))


def test_hop_count_and_forward_speed():
    env = make_planar_hop(reset_noise_scale=0.0, neutral_tension="midpoint")  # action 0: 255 N on every wire
    base = env.unwrapped
    env.reset(seed=0)
    launch(env, 1.0)
    base.data.qvel[0] = 0.5  # and a forward speed
    mujoco.mj_forward(base.model, base.data)
    hops = []
    for _ in range(60):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        hops.append(info["hop_count"])
        if terminated or (info["hop_count"] == 1 and np.all(info["foot_contact"] > 5.0)):
            break  # back on the ground after the first flight (a limp robot may bounce again later)
    assert hops[0] == 0 and hops[-1] == 1 and max(hops) == 1
    assert np.isfinite(info["cost_of_transport"]) and info["cost_of_transport"] > 0.0


def test_tail_sit_peak_contact_covers_every_physics_step():
    env = gym.make("kangaroo_gym/KangarooTailSit-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    obs, info = env.reset(seed=0)
    launch(env, 0.5)  # a hop and a landing: the impact peak lies between control steps
    peaks, sampled = [], []
    for _ in range(25):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        peaks.append(info["peak_contact_force"])
        sampled.append(info["foot_contact"].sum() + info["tail_contact"])
    assert np.all(np.diff(peaks) >= 0.0)
    assert peaks[-1] > max(sampled)  # the 1 ms peak is larger than what the 100 Hz samples saw
    assert peaks[-1] > base.body_weight


def test_a_hard_sit_ends_the_support_reward_on_v0():
    """-v0: support and stillness are paid while success is possible: after a contact above max_contact_force,
    never."""
    from kangaroo_gym.controllers import make_controller

    env = gym.make("kangaroo_gym/KangarooTailSit-v0", reset_noise_scale=0.0)
    # the soft scripted sit is paid support (feet down, tail loaded) ...
    sit = make_controller("tailsit", env)
    obs, info = env.reset(seed=0)
    support, state, start = 0.0, None, True
    for _ in range(300):
        action, state = sit.predict(obs, state=state, episode_start=start)
        obs, reward, terminated, truncated, info = env.step(action)
        support, start = support + info["reward_support"], False
    assert info["peak_contact_force"] <= 400.0 and support > 10.0
    # ... a drop onto the feet well above 400 N is not, from then on
    env.reset(seed=0)
    launch(env, 1.5)  # a drop onto the feet well above 400 N
    hard = False
    for _ in range(40):
        obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        hard = hard or info["peak_contact_force"] > 400.0
        if hard:
            assert info["reward_support"] == 0.0 and info["reward_still"] == 0.0
        if terminated:
            break
    assert hard and not info["is_success"]


# -- the joint-torque wrapper -------------------------------------------------------------------------------------


def test_joint_torque_wrapper_produces_the_requested_torques():
    env = JointTorqueAction(make_planar_hop(reset_noise_scale=0.0), normalized=False)
    base = env.unwrapped
    env.reset(seed=0)
    torque = np.array([5.0, 8.0, 2.0, 5.0, 8.0, 2.0])
    tension, produced, feasible, residual = env.tensions(np.r_[torque, 30.0, 20.0])
    assert feasible and residual < 1e-6
    assert np.all(tension >= base.min_tension - 1e-9) and np.all(tension <= base.max_tension + 1e-9)
    G = KangarooPhysics(base.model, base.data).leg_moment_arm_matrix()  # (10 wires, 6 leg joints)
    np.testing.assert_allclose(-G.T @ tension, torque, atol=1e-6)
    np.testing.assert_allclose(tension[8:], [30.0, 20.0])
    obs, reward, terminated, truncated, info = env.step(np.r_[torque, 30.0, 20.0])
    assert info["qp_feasible"] and np.allclose(info["joint_torque_command"], torque)
    np.testing.assert_allclose(base.data.ctrl * 124.4, tension, rtol=1e-9)
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(8, np.nan))


def test_joint_torque_wrapper_normalized_passes_check_env():
    from gymnasium.utils.env_checker import check_env

    env = JointTorqueAction(gym.make("kangaroo_gym/KangarooHop3D-v1"))
    assert env.action_space.shape == (8,) and env.action_space.high.max() == 1.0
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    assert not [
        w
        for w in caught
        if not any(a in str(w.message) for a in ALLOWED_WARNINGS)
        and "different from the unwrapped" not in str(w.message)
    ]


# -- the action filter --------------------------------------------------------------------------------------------


def test_action_filter_is_a_first_order_lag_seen_in_the_observation():
    env = ActionFilter(make_planar_hop(reset_noise_scale=0.0), time_constant=0.03)
    base = env.unwrapped
    alpha = base.dt / (0.03 + base.dt)
    assert env.alpha == pytest.approx(alpha)
    obs, info = env.reset(seed=0)
    prev = base.obs_index("previous_action")
    np.testing.assert_allclose(obs[prev], 0.0)  # the env's starting action (-v1: 0, the standing tensions)
    for k in range(1, 6):
        obs, *_, info = env.step(np.ones(10, np.float32) * 5.0)  # clipped to +1 before filtering
        expected = 1.0 - (1.0 - alpha) ** k
        np.testing.assert_allclose(info["filtered_action"], expected, rtol=1e-6)
        # the filter state is the env's previous action, in the observation: the task stays Markov
        np.testing.assert_allclose(obs[prev], expected, rtol=1e-5)
    env.reset(seed=1)  # the state starts over
    *_, info = env.step(-np.ones(10, np.float32))
    np.testing.assert_allclose(info["filtered_action"], -alpha, rtol=1e-6)
    v0 = ActionFilter(gym.make("kangaroo_gym/KangarooHop-v0"), time_constant=0.03)  # -v0 starts at -1
    v0.reset(seed=0)
    *_, info = v0.step(np.ones(10, np.float32))
    np.testing.assert_allclose(info["filtered_action"], -1.0 + 2.0 * v0.alpha, rtol=1e-6)
    # time_constant 0 passes the action through
    direct = ActionFilter(make_planar_hop(reset_noise_scale=0.0), time_constant=0.0)
    direct.reset(seed=0)
    a = np.linspace(-1, 1, 10).astype(np.float32)
    obs, *_ = direct.step(a)
    np.testing.assert_allclose(obs[prev], a, atol=1e-7)


def test_action_filter_takes_the_chatter_out_of_the_wire_tensions():
    """A bang-bang command (all wires +-1 every other step): the tensions the wires feel swing far less."""

    def swing(env):
        env.reset(seed=0)
        tension = []
        for k in range(60):
            *_, info = env.step(np.full(10, 1.0 if k % 2 else -1.0, np.float32))
            tension.append(np.asarray(info["wire_tension"], float))
        return np.abs(np.diff(np.array(tension)[20:], axis=0)).mean()

    raw = swing(make_planar_hop(reset_noise_scale=0.0))
    filtered = swing(ActionFilter(make_planar_hop(reset_noise_scale=0.0), time_constant=0.03))
    # -v1: 423 N -> 126 N per step measured (the rotors already smooth the delivered tension; -v0: 479 -> 70 N)
    assert filtered < 0.35 * raw


def test_action_filter_rejects_bad_input_and_wrong_envs():
    env = ActionFilter(make_planar_hop(reset_noise_scale=0.0))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(10, np.nan))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(9))
    with pytest.raises(ValueError, match="time_constant"):
        ActionFilter(make_planar_hop(), time_constant=-0.1)
    with pytest.raises(TypeError, match="works on the wire tensions"):
        ActionFilter(JointTorqueAction(make_planar_hop()))  # filter inside the torque wrapper instead
    inner = JointTorqueAction(ActionFilter(make_planar_hop(reset_noise_scale=0.0)))
    inner.reset(seed=0)
    *_, info = inner.step(np.zeros(8, np.float32))
    assert "filtered_action" in info and info["qp_feasible"]


def test_tension_limit_maps_the_action_onto_a_lower_tension_range():
    env = TensionLimit(make_planar_hop(reset_noise_scale=0.0), max_tension=260.0)
    base = env.unwrapped
    env.reset(seed=0)
    a = np.array([-1.0, -0.5, 0.0, 0.5, 1.0, 3.0, -3.0, 0.2, 0.4, 0.6], np.float32)
    env.step(a)
    expected = base.min_tension + 0.5 * (np.clip(a, -1, 1) + 1.0) * (260.0 - base.min_tension)  # the env's mapping
    np.testing.assert_allclose(base.data.ctrl * 124.4, expected, rtol=1e-5)  # 124.4 N per ctrl unit (dcmotor)
    # with the filter inside, the command the env gets is the filtered one; the policy's 0 asks for 135 N
    both = TensionLimit(ActionFilter(make_planar_hop(reset_noise_scale=0.0), time_constant=0.0), max_tension=260.0)
    both.reset(seed=0)
    *_, info = both.step(np.zeros(10, np.float32))
    np.testing.assert_allclose(both.unwrapped.data.ctrl * 124.4, 135.0, rtol=1e-5)
    with pytest.raises(ValueError, match="max_tension"):
        TensionLimit(make_planar_hop(), max_tension=600.0)
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(10, np.nan))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(3))
    with pytest.raises(TypeError, match="works on the wire tensions"):
        TensionLimit(JointTorqueAction(make_planar_hop()))


def test_in_phase_legs_drives_both_legs_with_one_command():
    env = InPhaseLegs(make_planar_hop(reset_noise_scale=0.0))
    base = env.unwrapped
    assert env.action_space.shape == (6,)
    env.reset(seed=0)
    a = np.array([-1.0, -0.2, 0.5, 3.0, 0.1, -0.7], np.float32)  # 3.0 is clipped to +1
    env.step(a)
    full = np.concatenate([a[:4], a[:4], a[4:]])  # robot.WIRE_NAMES order
    expected = base.action_to_tension(full)
    np.testing.assert_allclose(base.data.ctrl * 124.4, expected, rtol=1e-5)  # 124.4 N per ctrl unit (dcmotor)
    # from a symmetric start the two legs then move as one: the same joint angles through a hop-like push
    for k in range(60):
        obs, *_ = env.step(np.array([0.6, -0.8, 0.4, -0.9, -0.5, -0.5]) if k < 30 else np.full(6, -0.9))
    q = base.data.qpos[[base.model.joint(j).qposadr[0] for j in LEG_JOINT_NAMES]]
    assert np.ptp(q[:3] - q[3:]) < 1e-6 and np.ptp(q) > 0.05  # the legs moved, and moved together
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(10))
    with pytest.raises(ValueError, match="NaN"):
        env.step(np.full(6, np.nan))
    with pytest.raises(TypeError, match="works on the wire tensions"):
        InPhaseLegs(JointTorqueAction(make_planar_hop()))


def test_in_phase_legs_with_a_differential_bounds_the_left_right_difference():
    env = InPhaseLegs(make_planar_hop(reset_noise_scale=0.0), differential=0.2)
    assert env.action_space.shape == (10,)
    names = list(env.unwrapped.wire_names)
    left = [names.index(f"left_{w}") for w in LEG_WIRES]
    right = [names.index(f"right_{w}") for w in LEG_WIRES]
    tail = [names.index(w) for w in TAIL_WIRES]
    shared, diff, tail_cmd = np.array([0.1, -0.5, 0.95, 0.0]), np.array([1.0, -1.0, 1.0, 0.3]), np.array([-0.4, 0.2])
    out = env.action(np.concatenate([shared, diff, tail_cmd]))
    np.testing.assert_allclose(out[left], np.clip(shared + 0.2 * diff, -1, 1), atol=1e-6)  # 0.95 + 0.2 is clipped
    np.testing.assert_allclose(out[right], shared - 0.2 * diff, atol=1e-6)
    np.testing.assert_allclose(out[tail], tail_cmd, atol=1e-6)
    assert np.abs(out[left] - out[right]).max() <= 2 * 0.2 + 1e-6
    # no difference commanded: both legs get the shared command, as with differential 0
    same = env.action(np.concatenate([shared, np.zeros(4), tail_cmd]))
    np.testing.assert_array_equal(same[left], same[right])
    env.reset(seed=0)
    env.step(np.zeros(10))
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros(6))
    for bad in (-0.1, 1.5, float("nan")):
        with pytest.raises(ValueError, match="differential must be a finite number in"):
            InPhaseLegs(make_planar_hop(), differential=bad)
    for bad in (True, "0.2"):
        with pytest.raises(TypeError, match="differential must be a number"):
            InPhaseLegs(make_planar_hop(), differential=bad)


# -- rendering ----------------------------------------------------------------------------------------------------


def test_render_rgb_array():
    code = (
        "import gymnasium as gym, kangaroo_gym.envs, numpy as np\n"
        "env = gym.make('kangaroo_gym/KangarooHop3D-v1', render_mode='rgb_array', width=320, height=240)\n"
        "env.reset(seed=0)\n"
        "frames = [env.render() for _ in range(2) if env.step(env.action_space.sample())]\n"
        "assert frames[0].shape == (240, 320, 3) and frames[0].std() > 0\n"
        "env.close()\n"
        "print('ok')\n"
    )
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    out = subprocess.run([sys.executable, "-c", code], cwd=REPO, env=env, capture_output=True, text=True, timeout=120)
    if out.returncode != 0 and ("EGL" in out.stderr or "OpenGL" in out.stderr or "GL" in out.stderr):
        pytest.skip(f"no headless OpenGL here: {out.stderr.strip().splitlines()[-1]}")
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


def test_render_draws_the_wires_as_mujoco_would_without_its_drum_turns():
    """-v1 renders hide MuJoCo's tendons (60 turns on each drum: 5,209 scene geoms) and draw each wire as capsules
    along its path: the picture is MuJoCo's own to anti-aliasing, with a few dozen geoms instead of thousands."""
    code = (
        "import gymnasium as gym, kangaroo_gym.envs, mujoco, numpy as np\n"
        "from kangaroo_gym import rendering\n"
        "env = gym.make('kangaroo_gym/KangarooHop-v1', render_mode='rgb_array', width=160, height=120)\n"
        "env.reset(seed=0)\n"
        "env.step(np.zeros(10, np.float32))\n"
        "ours = env.render().astype(int)\n"
        "u = env.unwrapped\n"
        "scene = env.unwrapped.mujoco_renderer.viewer.scn\n"
        "assert rendering.has_drums(u.model) and scene.ngeom < 200, scene.ngeom\n"
        "r = mujoco.Renderer(u.model, 120, 160)\n"
        "cam = env.unwrapped.mujoco_renderer.viewer.cam\n"
        "r.update_scene(u.data, camera=cam)\n"
        "assert r.scene.ngeom > 1000, r.scene.ngeom\n"
        "theirs = r.render().astype(int)\n"
        "diff = np.abs(ours - theirs).sum(axis=2)\n"
        "assert diff.mean() < 0.2 and np.mean(diff > 60) < 0.001, (diff.mean(), np.mean(diff > 60))\n"  # no wires: 0.57, 0.0045
        "segments = list(rendering.wire_segments(u.model, u.data))\n"
        "assert 40 < len(segments) < 100\n"
        "end = u.data.site_xpos[u.model.site('left_gastrocnemius_heel_insertion').id]\n"
        "assert min(np.linalg.norm(p + m.reshape(3, 3)[:, 2] * s[1] - end) for p, m, s, _ in segments) < 1e-9\n"
        "assert not rendering.has_drums(gym.make('kangaroo_gym/KangarooHop-v0').unwrapped.model)\n"
        "print('ok')\n"
    )
    env = dict(os.environ, MUJOCO_GL=os.environ.get("MUJOCO_GL", "egl"))
    out = subprocess.run(
        [sys.executable, "-W", "ignore", "-c", code], cwd=REPO, env=env, capture_output=True, text=True, timeout=300
    )
    if out.returncode != 0 and ("EGL" in out.stderr or "OpenGL" in out.stderr or "GL" in out.stderr):
        pytest.skip(f"no headless OpenGL here: {out.stderr.strip().splitlines()[-1]}")
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr


# -- the 3D variant reads like the planar one -----------------------------------------------------------------------


def test_symmetric_3d_motion_matches_the_planar_model():
    """Both legs driven alike from the noise-free home pose: the 3D robot stays in its sagittal plane, so its torso
    readings (heading-frame velocity, pitch, pitch rate from the IMU quaternion and gyro) match the planar ones."""
    planar = make_planar_hop(reset_noise_scale=0.0)
    free = gym.make("kangaroo_gym/KangarooHop3D-v1", reset_noise_scale=0.0)
    planar.reset(seed=0)
    free.reset(seed=0)
    p, f = planar.unwrapped, free.unwrapped
    for a in random_actions(8, seed=4):
        a[4:8] = a[0:4]
        op, *_ = planar.step(a)
        of, *_ = free.step(a)
        for name in ("torso_height", "torso_pitch", "torso_pitch_rate", "leg_joint_angle", "wire_length"):
            np.testing.assert_allclose(of[f.obs_index(name)], op[p.obs_index(name)], rtol=0.05, atol=1e-2, err_msg=name)
        np.testing.assert_allclose(
            of[f.obs_index("torso_velocity")][[0, 2]], op[p.obs_index("torso_velocity")], rtol=0.05, atol=1e-2
        )
        assert abs(of[f.obs_index("torso_velocity")][1]) < 1e-6  # no sideways motion


def test_3d_heading_frame_and_attitude():
    """A robot turned 0.3 rad to the left and moving along its heading reads forward speed, no sideways speed, the
    same pitch, and pays the yaw in the attitude cost."""
    env = gym.make("kangaroo_gym/KangarooHop3D-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    yaw = 0.3
    turn = np.array([np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)])
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, turn, base.data.qpos[3:7].copy())
    base.data.qpos[3:7] = quat
    base.data.qvel[0:2] = 0.5 * np.cos(yaw), 0.5 * np.sin(yaw)
    mujoco.mj_forward(base.model, base.data)
    obs, reward, terminated, truncated, info = env.step(np.zeros(10, np.float32))
    assert base.torso_yaw == pytest.approx(yaw, abs=0.01) and abs(base.torso_roll) < 0.01
    assert obs[base.obs_index("torso_pitch")][0] == pytest.approx(base.standing_pitch, abs=0.02)
    forward, left, up = obs[base.obs_index("torso_velocity")]
    assert forward == pytest.approx(0.5, abs=0.1) and abs(left) < 0.05
    pitch_error = base.torso_pitch - base.standing_pitch
    expected = -0.5 * (pitch_error**2 + base.torso_roll**2 + base.torso_yaw**2)
    assert info["reward_attitude"] == pytest.approx(expected)


@pytest.mark.parametrize("env_id", PLANAR_IDS)
def test_docstring_documents_every_observation_part(env_id):
    env = gym.make(env_id)
    doc = type(env.unwrapped).__doc__ + type(gym.make("kangaroo_gym/KangarooHop-v1").unwrapped).__doc__
    for name in env.unwrapped.observation_layout:
        assert f"`{name}`" in doc, name
    for variant_id in (env_id, env_id.replace("-v1", "3D-v1")):
        size = gym.make(variant_id).observation_space.shape[0]
        assert f"({size},)" in type(env.unwrapped).__doc__, (variant_id, size)
    for term in env.unwrapped._reward_names:
        assert f"`{term} =" in type(env.unwrapped).__doc__, term


def test_env_reads_its_indices_from_the_robot_layer():
    """The env looks no robot part up by name itself: every index it steps with is robot.RobotIndex's, and a copy
    looks its own up (env.robot_index is not carried)."""
    import copy

    env = gym.make("kangaroo_gym/KangarooHop-v1").unwrapped
    env.reset(seed=0)
    idx = env.robot_index
    assert env._leg_qpos is idx.leg_qpos and env._tail_dof is idx.tail_dof and env._tendon is idx.tendon
    assert env._gear is idx.gear and env._spool_arm is idx.spool_arm
    assert env._spool == (idx.spool_qpos_slice, idx.spool_dof_slice) and env._cable == idx.cables
    twin = copy.deepcopy(env)
    assert twin.robot_index is not idx and twin._leg_qpos.tolist() == idx.leg_qpos.tolist()
    env.close()


def test_package_modules_stay_small():
    """Issue 20: no file of the package over 450 lines (the env base split by concern, the robot layer, the
    controllers, the experiments and the analysis alike)."""
    package = REPO / "kangaroo_gym"
    files = sorted(package.rglob("*.py"))
    assert package / "envs" / "base.py" in files and package / "controllers" / "raibert.py" in files
    long = {str(f.relative_to(package)): n for f in files if (n := len(f.read_text().splitlines())) > 450}
    assert not long, f"files over 450 lines: {long}"
