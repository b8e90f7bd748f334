"""Ids that work in any process (issue 23, item 2): ``kangaroo_gym.make_env`` registers before it makes, pickles by
reference, and takes the dict configs RLlib and TorchRL pass."""

import functools
import multiprocessing as mp
import pickle
import subprocess
import sys

import pytest

import kangaroo_gym


def _first_obs(maker):
    env = maker()
    obs, _ = env.reset(seed=0)
    return env.spec.id, obs.shape, float(env.unwrapped.target_speed) if hasattr(env.unwrapped, "target_speed") else None


def test_make_env_takes_an_id_a_dict_config_and_keywords():
    assert kangaroo_gym.make_env().spec.id == "kangaroo_gym/KangarooHop-v1"
    assert kangaroo_gym.make_env("kangaroo_gym/KangarooJump3D-v1").spec.id == "kangaroo_gym/KangarooJump3D-v1"
    env = kangaroo_gym.make_env({"env_id": "kangaroo_gym/KangarooHop-v1", "target_speed": 1.5}, max_tension=450.0)
    assert env.unwrapped.target_speed == 1.5 and env.unwrapped.max_tension == 450.0


def test_make_env_refuses_what_it_cannot_make():
    with pytest.raises(ValueError, match="unknown kangaroo env id 'Hopper-v5'"):
        kangaroo_gym.make_env("Hopper-v5")
    with pytest.raises(TypeError, match="config must be an env id or a dict"):
        kangaroo_gym.make_env(3)
    with pytest.raises(TypeError, match="target_speed must be a number"):
        kangaroo_gym.make_env({"target_speed": "fast"})


def test_a_spawned_worker_makes_the_env_through_the_pickled_function():
    """A spawned interpreter has not imported kangaroo_gym: the pickled reference imports and registers it."""
    maker = functools.partial(kangaroo_gym.make_env, {"env_id": "kangaroo_gym/KangarooHop-v1", "target_speed": 1.2})
    assert pickle.loads(pickle.dumps(maker)).func is kangaroo_gym.make_env
    with mp.get_context("spawn").Pool(1) as pool:
        env_id, shape, speed = pool.apply(_first_obs, (maker,))
    assert (env_id, shape, speed) == ("kangaroo_gym/KangarooHop-v1", (77,), 1.2)


def test_in_a_fresh_interpreter_the_bare_id_fails_and_the_prefixed_one_works():
    code = (
        "import gymnasium as gym\n"
        "try:\n    gym.make('kangaroo_gym/KangarooHop-v1'); print('bare ok')\n"
        "except Exception as e:\n    print('bare fails', type(e).__name__)\n"
        "env = gym.make('kangaroo_gym:kangaroo_gym/KangarooHop-v1'); print('prefixed ok', env.spec.id)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120).stdout
    assert "bare fails NamespaceNotFound" in out and "prefixed ok kangaroo_gym/KangarooHop-v1" in out


def test_import_kangaroo_gym_registers_without_importing_an_env_module():
    """Issue 20, item 6: the ids are registered with string entry points; the env modules (and MuJoCo) are imported
    when an env is made, and the env classes of ``kangaroo_gym.envs`` when first named."""
    code = (
        "import sys, gymnasium as gym, kangaroo_gym\n"
        "print(sorted(m for m in ('kangaroo_gym.envs.base', 'kangaroo_gym.envs.hop', 'mujoco') if m in sys.modules))\n"
        "print(sum(i.startswith('kangaroo_gym/') for i in gym.registry))\n"
        "from kangaroo_gym.envs import KangarooHopEnv, JointTorqueAction\n"
        "print(KangarooHopEnv.__module__, JointTorqueAction.__module__, 'mujoco' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:3] == ["[]", "12", "kangaroo_gym.envs.hop kangaroo_gym.envs.wrappers True"]


def test_every_task_of_the_registry_is_registered_in_each_variant_and_version():
    import gymnasium as gym

    from kangaroo_gym.envs import ENV_IDS, ENV_IDS_V0
    from kangaroo_gym.tasks import TASKS, task_of

    ids = sorted(i for i in gym.registry if i.startswith("kangaroo_gym/"))
    assert ids == sorted(ENV_IDS + ENV_IDS_V0) and len(ids) == 2 * 2 * len(TASKS)
    for env_id in ids:
        spec, task = gym.spec(env_id), task_of(env_id)
        assert (spec.entry_point, spec.max_episode_steps) == (task.entry_point, task.max_episode_steps)
        assert env_id == task.env_id(spec.kwargs["variant"], spec.kwargs["version"])
        assert task_of(f"kangaroo_gym:{env_id}") is task and task_of(spec) is task
    assert task_of("Hopper-v5") is None and task_of(None) is None
