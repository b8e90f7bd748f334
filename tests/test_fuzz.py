"""The fuzz command and its physics probe: the -v1 robot holds its bounds under adversarial action streams.

Bounds (issue 19; envs_assets/README.md, step 8): a wire never pushes, no joint passes a limit by more than
0.05 rad, no contact is deeper than 10 mm, no MuJoCo warning, no divergence, no exception. A short run per id here;
``python -m evaluation.fuzz --env all --steps N`` runs the long one.
"""

import json

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401
from evaluation import fuzz
from evaluation.probe import PhysicsProbe
from kangaroo_gym.envs import ENV_IDS

V1_IDS = [i for i in ENV_IDS if i.endswith("-v1")]
MAX_OVERSHOOT = 0.05  # rad
MAX_DEPTH = 0.010  # m


def test_the_probe_sees_a_joint_past_its_limit_and_a_foot_in_the_floor():
    env = gym.make("kangaroo_gym/KangarooHop-v1").unwrapped
    env.reset(seed=0)
    m, d = env.model, env.data
    knee = m.joint("left_knee")
    d.qpos[knee.qposadr[0]] = knee.range[1] + 0.2  # 0.2 rad past the straight knee
    d.qpos[1] -= 0.02  # the whole robot 2 cm lower: the other foot 2 cm into the floor
    with PhysicsProbe(m) as probe:
        mujoco.mj_step(m, d)
    assert probe.overshoot == pytest.approx(0.2, abs=1e-9)
    assert "left_knee" in probe.overshoot_at
    assert 0.015 < probe.depth < 0.025
    assert probe.tension_min >= 0.0 and probe.physics_steps == 1
    assert mujoco.get_mjcb_control() is None  # the callback is removed on exit


@pytest.mark.parametrize("env_id", V1_IDS)
def test_v1_holds_its_bounds_under_adversarial_streams(env_id):
    report = fuzz.fuzz(env_id, steps=700, episode_steps=100)  # the seven streams, 100 steps each
    assert report["steps"] == 700 and report["episodes"] == 7
    assert report["exceptions"] == []
    assert report["warnings"] == 0 and report["divergences"] == 0
    assert report["wire_tension_min_N"] >= 0.0  # a wire only pulls
    assert report["joint_limit_overshoot_rad"] <= MAX_OVERSHOOT, report["joint_limit_overshoot_at"]
    assert report["contact_depth_m"] <= MAX_DEPTH, report["contact_depth_at"]
    # the streams do overload the wires, and the env says so
    assert report["wire_tension_max_N"] > report["wire_rated_load_N"]
    assert report["overload_steps"] > 0


def test_v0_fails_the_bounds_that_v1_holds():
    """The probe tells the robots apart: -v0's soft stops let a joint run far past its limit, and its wires push."""
    report = fuzz.fuzz(
        "kangaroo_gym/KangarooHop-v0", steps=300, episode_steps=100, streams=("bang-bang", "all-max", "alternating")
    )
    assert report["joint_limit_overshoot_rad"] > 4 * MAX_OVERSHOOT
    assert report["wire_tension_min_N"] is None  # no cables: the delivered tension is not a cable's


def test_fuzz_rejects_bad_input():
    with pytest.raises(ValueError, match="unknown stream 'nope'"):
        fuzz.fuzz("kangaroo_gym/KangarooHop-v1", steps=10, streams=("nope",))
    with pytest.raises(ValueError, match="steps"):
        fuzz.fuzz("kangaroo_gym/KangarooHop-v1", steps=0)


def test_fuzz_command_writes_its_report(tmp_path, capsys):
    out = tmp_path / "fuzz.json"
    fuzz.main(["--env", "kangaroo_gym/KangarooJump-v1", "--steps", "30", "--episode-steps", "15", "--json", str(out)])
    printed = capsys.readouterr().out
    assert "KangarooJump-v1" in printed and "worst joint-limit overshoot" in printed
    report = json.loads(out.read_text())
    if isinstance(report, list):
        report = report[0]
    assert report["steps"] == 30 and report["episodes"] == 2
    assert np.isfinite(report["contact_depth_m"]) and report["wire_rated_load_N"] == 780.0
