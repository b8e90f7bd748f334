"""Domain randomization (issue 24): the robot's parameters drawn per episode from the env's seed, reproducible,
within their ranges, written into the model (and felt by the physics), refused when unknown."""

import copy

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym  # noqa: F401
from kangaroo_gym.envs.randomization import PARAMETERS

HOP = "kangaroo_gym/KangarooHop-v1"


def _flat(params):
    out = {}
    for name, value in params.items():
        if isinstance(value, dict):
            out.update({f"{name}.{k}": v for k, v in value.items()})
        else:
            out[name] = value
    return out


def test_the_nominal_robot_reports_the_models_values():
    env = gym.make(HOP).unwrapped
    env.reset(seed=0)
    p = env.model_params()
    assert set(p) == set(PARAMETERS)
    assert sum(p["link_mass"].values()) == pytest.approx(18.5, abs=1e-6)  # [P]: 18.5 kg
    assert p["floor_friction"] == 1.0 and p["motor_resistance"] == 0.15 and p["torque_constant"] == 0.1005
    assert p["rotor_inertia"] == 1.6e-4 and p["relay_friction"] == pytest.approx(2.0, abs=1e-4)
    assert p["tail_stiffness"] == 10.0 and p["command_delay"] == 0.0 and p["tension_noise_std"] == 0.0
    assert p["wire_stiffness"]["tail_upper"] == pytest.approx(1.5e5 / 0.4477, rel=1e-3)  # EA / free length at home
    env.reset(seed=1)
    assert env.model_params() == p  # nothing is drawn without randomize


def test_a_randomized_robot_is_drawn_within_the_ranges_and_reproduced_by_its_seed():
    env = gym.make(HOP, randomize=True).unwrapped
    nominal = gym.make(HOP).unwrapped
    nominal.reset(seed=0)
    base = nominal.model_params()
    draws = []
    for seed in (1, 2, 1):
        env.reset(seed=seed)
        draws.append(env.model_params())
    assert draws[0] == draws[2] and draws[0] != draws[1]
    for p in draws:
        for name, spec in PARAMETERS.items():
            values = p[name] if isinstance(p[name], dict) else {"": p[name]}
            nominal_values = base[name] if isinstance(base[name], dict) else {"": base[name]}
            for key, v in values.items():
                lo, hi = (
                    (spec.low, spec.high)
                    if spec.kind == "value"
                    else (spec.low * nominal_values[key], spec.high * nominal_values[key])
                )
                assert lo - 1e-12 <= v <= hi + 1e-12, (name, key, v)
    # the bodies are drawn each on its own
    drawn, nominal_mass = (np.array(list(p["link_mass"].values())) for p in (draws[0], base))
    heavy = nominal_mass > 0  # (the massless mounts stay massless)
    assert (drawn[heavy] / nominal_mass[heavy]).std() > 0.01


def test_the_same_seed_gives_the_same_episode_and_another_seed_another():
    def rollout(seed):
        env = gym.make(HOP, randomize=True)
        obs = [env.reset(seed=seed)[0]]
        rng = np.random.default_rng(0)
        for _ in range(40):
            obs.append(env.step(rng.uniform(-0.2, 0.2, 10).astype(np.float32))[0])
        return np.array(obs)

    np.testing.assert_array_equal(rollout(5), rollout(5))
    assert not np.array_equal(rollout(5), rollout(6))


def test_the_draw_is_written_into_the_physics():
    env = gym.make(
        HOP,
        randomize={
            "link_mass": (1.1, 1.1),
            "tail_stiffness": (0.8, 0.8),
            "floor_friction": (0.5, 0.5),
            "command_delay": (0.01, 0.01),
        },
    ).unwrapped
    env.reset(seed=0)
    m = env.model
    # mj_setConst ran (the spool drums, 10 x 0.1 g, are not links and keep their mass)
    assert m.body_subtreemass[m.body("torso").id] == pytest.approx(1.1 * 18.5 + 1e-3, rel=1e-9)
    assert env.mass == pytest.approx(1.1 * 18.5, rel=1e-4) and env.body_weight == pytest.approx(
        1.1 * 18.5 * 9.81, rel=1e-3
    )
    assert np.all(m.jnt_stiffness[[m.joint(f"tail_joint{i}").id for i in range(1, 9)]] == pytest.approx(8.0))
    # what the robot-floor contacts use (-v1: the explicit pairs): the drawn friction, both tangential directions
    assert m.npair and np.all(m.pair_friction[:, :2] == 0.5)
    for _ in range(3):
        env.step(np.zeros(10, np.float32))
    assert env.data.ncon and np.all(env.data.contact.friction[: env.data.ncon, :2] == 0.5)
    assert np.all(m.actuator_delay == 0.01) and np.all(m.actuator_history[:, 0] > 0)
    # a 10 ms delay: a step of the command reaches the module only after a control step
    env.reset(seed=0)
    before = env.data.actuator_force.copy()
    env.step(np.ones(10, np.float32))
    np.testing.assert_allclose(env.data.actuator_force, before, rtol=0.2)


def test_overrides_and_exclusions():
    env = gym.make(HOP, randomize={"motor_resistance": (0.2, 0.2), "wire_stiffness": None}).unwrapped
    env.reset(seed=3)
    p = env.model_params()
    assert p["motor_resistance"] == 0.2
    nominal = gym.make(HOP).unwrapped
    assert p["wire_stiffness"] == nominal.model_params()["wire_stiffness"]  # left nominal
    assert p["floor_friction"] != 1.0  # the others still drawn


@pytest.mark.parametrize(
    "randomize, error, match",
    [
        ({"gravity": (0.9, 1.1)}, ValueError, "unknown parameter 'gravity'; parameters: link_mass"),
        ({"link_mass": (1.2, 0.8)}, ValueError, "0 <= low <= high"),
        ({"link_mass": 1.1}, TypeError, r"must be a \(low, high\) pair"),
        ({"link_mass": ("a", "b")}, TypeError, "pair of finite numbers"),
        ({"command_delay": (0.0, 1.0)}, ValueError, "within 0.2 s"),
        ("yes", TypeError, "randomize must be True, False or a dict"),
    ],
)
def test_bad_randomize_arguments_are_refused(randomize, error, match):
    with pytest.raises(error, match=match):
        gym.make(HOP, randomize=randomize)


def test_cable_parameters_are_refused_on_v0():
    with pytest.raises(ValueError, match="'wire_stiffness' is a -v1 parameter"):
        gym.make("kangaroo_gym/KangarooHop-v0", randomize={"wire_stiffness": (0.9, 1.1)})
    env = gym.make("kangaroo_gym/KangarooHop-v0", randomize=True).unwrapped  # the rest works on -v0
    env.reset(seed=0)
    assert "wire_stiffness" not in env.model_params()


def test_vector_envs_draw_a_robot_each():
    envs = gym.make_vec(HOP, num_envs=2, vectorization_mode="sync", randomize=True)
    envs.reset(seed=0)
    a, b = (e.unwrapped.model_params() for e in envs.envs)
    assert a != b


def test_a_copy_keeps_the_episodes_robot():
    env = gym.make(HOP, randomize=True).unwrapped
    env.reset(seed=4)
    for _ in range(10):
        env.step(np.zeros(10, np.float32))
    twin = copy.deepcopy(env)
    assert _flat(twin.model_params()) == _flat(env.model_params())
    a = np.full(10, 0.1, np.float32)
    for _ in range(30):
        np.testing.assert_array_equal(env.step(a)[0], twin.step(a)[0])


def test_randomized_v0_keeps_v0_bit_identical_when_off():
    """randomize=False writes nothing: the -v0 model is untouched (its fingerprints are in test_versions.py)."""
    env = gym.make("kangaroo_gym/KangarooHop-v0").unwrapped
    fresh = mujoco.MjModel.from_xml_path(str(kangaroo_gym.assets.model_path("planar", version="v0")))
    env.reset(seed=0)
    np.testing.assert_array_equal(env.model.body_mass, fresh.body_mass)
    np.testing.assert_array_equal(env.model.geom_friction, fresh.geom_friction)
