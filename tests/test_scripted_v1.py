"""The scripted baselines' -v1 presets (``ScriptedJump.land``, ``ScriptedTailSit.adapted`` on a -v1 env) and the
-v0 presets they leave as they were. Fast: about 15 s."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401  (registers the ids)
from kangaroo_gym.controllers import ScriptedJump, ScriptedTailSit, make_controller
from kangaroo_gym.controllers.scripted import V1_LAND
from kangaroo_gym.controllers.scripted_sit import SIT_KEYFRAME_TIMES, SIT_KEYFRAMES, V1_SIT

JUMP_V1, SIT_V1 = "kangaroo_gym/KangarooJump-v1", "kangaroo_gym/KangarooTailSit-v1"
JUMP_V0, SIT_V0 = "kangaroo_gym/KangarooJump-v0", "kangaroo_gym/KangarooTailSit-v0"


def _episode(env, controller, seed):
    """Run one episode; (last info, largest delivered tension N, overloaded steps, return, last obs)."""
    obs, info = env.reset(seed=seed)
    state, peak, overloads, total = None, 0.0, 0, 0.0
    while True:
        action, state = controller.predict(obs, state)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if "wire_overload" in info:
            overloads += int(info["wire_overload"])
            peak = max(peak, float(np.max(env.unwrapped.wire_tension_peak)))
        if terminated or truncated:
            return info, peak, overloads, total, obs


@pytest.fixture(scope="module")
def v0_envs():
    with pytest.warns(DeprecationWarning):
        made = {env_id: gym.make(env_id) for env_id in (JUMP_V0, SIT_V0)}
    yield made
    for env in made.values():
        env.close()


def test_v0_presets_are_the_v0_settings(v0_envs):
    """On a -v0 env the presets are those of kangaroo_gym 0.1: no rate limit, no COM servo, 10 N, v0 keyframes."""
    jump = ScriptedJump.land(v0_envs[JUMP_V0])
    assert jump.push_time == pytest.approx(0.15) and jump.pretension == pytest.approx(10.0)
    assert jump.tension_rate_limit is None and jump.touchdown_rate_limit is None
    assert jump.landing_com_kp == 0.0 and jump.landing_com_kd == 0.0 and not jump.foot_placement
    np.testing.assert_allclose(jump.landing_kd, (3.0, 3.0, 0.5))
    sit = ScriptedTailSit.adapted(v0_envs[SIT_V0])
    np.testing.assert_allclose(sit.keyframes, SIT_KEYFRAMES)
    np.testing.assert_allclose(sit.keyframe_times, SIT_KEYFRAME_TIMES)
    assert sit.tension_rate_limit is None and sit.pretension == pytest.approx(10.0)


# Recorded with scripted.py as it was before the -v1 presets (the actions of both versions of the code were compared
# step by step and are identical; mujoco as installed, 4.1): return and the leg joint angles of the last observation of
# one seeded -v0 episode each. A -v1 setting leaking into -v0 changes them.
V0_RECORD = {
    "jump-land": (
        JUMP_V0,
        3,
        22.399036167932397,
        [
            -0.6865316033363342,
            -1.3942700624465942,
            -0.3229511082172394,
            -0.6877596974372864,
            -1.3934227228164673,
            -0.32090455293655396,
        ],
    ),
    "tailsit": (
        SIT_V0,
        3,
        981.9535522726538,
        [
            -1.3814048767089844,
            -1.7912828922271729,
            0.11171116679906845,
            -1.3814048767089844,
            -1.7912801504135132,
            0.11170181632041931,
        ],
    ),
}


@pytest.mark.parametrize("name", sorted(V0_RECORD))
def test_v0_rollouts_unchanged(v0_envs, name):
    env_id, seed, ret, obs_head = V0_RECORD[name]
    info, _, _, total, obs = _episode(v0_envs[env_id], make_controller(name, v0_envs[env_id]), seed)
    assert total == pytest.approx(ret, rel=1e-9, abs=1e-9)
    np.testing.assert_allclose(obs[: len(obs_head)], obs_head, rtol=1e-7, atol=1e-7)


def test_v1_presets_are_chosen_by_version():
    env = gym.make(JUMP_V1)
    jump = ScriptedJump.land(env)
    for key, value in V1_LAND.items():
        got = getattr(jump, key)
        np.testing.assert_allclose(np.asarray(got, float), np.asarray(value, float), err_msg=key)
    # explicit arguments still win over the preset
    assert ScriptedJump.land(env, push_time=0.2).push_time == pytest.approx(0.2)
    env.close()
    env = gym.make(SIT_V1)
    sit = ScriptedTailSit.adapted(env)
    np.testing.assert_allclose(sit.keyframes, np.asarray(V1_SIT["keyframes"]).reshape(-1, 5))
    assert sit.tension_rate_limit == pytest.approx(V1_SIT["tension_rate_limit"])
    env.close()


def test_rate_limit_bounds_every_command_change():
    """-v1 tail sit: from the reset command (the neutral tensions) on, no commanded tension changes by more than the
    preset's limit per control step (a step of the command overshoots ~70 % in the delivered tension)."""
    env = gym.make(SIT_V1)
    base = env.unwrapped
    sit = ScriptedTailSit.adapted(env)
    obs, _ = env.reset(seed=7)
    last, state = base.neutral_tension.copy(), None
    for _ in range(60):
        action, state = sit.predict(obs, state)
        tension = base.action_to_tension(action)
        assert np.max(np.abs(tension - last)) <= sit.tension_rate_limit + 1e-3
        last = tension
        obs, *_ = env.step(action)
    env.close()


def test_v1_jump_land_succeeds_without_overload():
    """KangarooJump-v1: the landing jump flies (>= 0.1 s), lands, comes to rest and no wire goes above its rated
    load (the -v0 settings fall after the landing on -v1)."""
    env = gym.make(JUMP_V1)
    info, peak, overloads, _, _ = _episode(env, make_controller("jump-land", env), seed=100)
    rated = env.unwrapped.wire_rated_load
    env.close()
    assert info["is_success"] and info["flight_time"] >= 0.1 and info["landed"]
    assert overloads == 0 and peak < 0.9 * rated


def test_v1_tail_sit_holds_without_overload_and_far_softer_than_the_v0_crouch():
    """KangarooTailSit-v1: the v1 crouch overloads no wire, does not fall and holds still three-point support to the
    end with the tail carrying over half the weight; after the reset's settle (first 0.1 s) no physics step's ground
    contact exceeds 480 N (the -v0 crouch on -v1: 1.3-2.5 kN, 21 overloaded steps). It does NOT meet the task's 400 N
    bound (the reset's own settle onto the hard floor and 0.5 ms tail-tip taps exceed it: docs/baseline.md)."""
    env = gym.make(SIT_V1)
    base = env.unwrapped
    sit = make_controller("tailsit", env)
    obs, info = env.reset(seed=100)
    state, late, overloads, k = None, 0.0, 0, 0
    while True:
        action, state = sit.predict(obs, state)
        obs, _, terminated, truncated, info = env.step(action)
        k += 1
        overloads += int(info["wire_overload"])
        if k > 10:
            late = max(late, base.step_contact_peak)
        if terminated or truncated:
            break
    env.close()
    assert not terminated and overloads == 0
    assert info["hold_time"] >= 2.0 and info["three_point_support"] and info["tail_load_fraction"] > 0.5
    assert late < 480.0 and info["peak_contact_force"] < 800.0
