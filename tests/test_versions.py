"""-v1 is the default robot; the -v0 ids stay registered and behave exactly as kangaroo_gym 0.1 did."""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym  # noqa: F401
from kangaroo_gym.envs import ENV_IDS, ENV_IDS_V0

DATA = Path(__file__).with_name("data") / "v0_fingerprint.json"


def test_both_versions_of_every_task_are_registered():
    assert len(ENV_IDS) == len(ENV_IDS_V0) == 6
    for new, old in zip(ENV_IDS, ENV_IDS_V0):
        assert new.endswith("-v1") and old == new.replace("-v1", "-v0")
        assert gym.spec(new).max_episode_steps == gym.spec(old).max_episode_steps
        assert gym.spec(new).kwargs["version"] == "v1" and gym.spec(old).kwargs["version"] == "v0"


def test_v0_is_the_robot_of_kangaroo_gym_0_1():
    """A seeded random-action run of every -v0 id (with and without slack wires) reproduces the one recorded with
    kangaroo_gym 0.1's own code (tests/v0_fingerprint.py): the same return, last observation and info keys."""
    recorded = json.loads(DATA.read_text())
    if recorded["mujoco"] != mujoco.__version__:
        pytest.skip(f"recorded with mujoco {recorded['mujoco']}; a chaotic run differs across releases")
    from v0_fingerprint import fingerprint

    runs = fingerprint()  # every -v0 id of the task registry, with and without slack wires
    assert runs.keys() == recorded["runs"].keys(), (
        f"runs not recorded: {sorted(runs.keys() - recorded['runs'].keys())}, recorded runs no longer made: "
        f"{sorted(recorded['runs'].keys() - runs.keys())} (a new -v0 task: record it, tests/v0_fingerprint.py)"
    )
    for name, now in runs.items():
        then = recorded["runs"][name]
        assert now["info_keys"] == then["info_keys"], name
        # The 3D slack-wire runs are chaotic (wires snapping taut on a robot that rolls): on another CPU of the same
        # kind their last observation differs by up to 0.2 % (a contact force 239.08 against 238.60 N, measured),
        # which a change of the model or the env would exceed by far. Every other run is reproduced to 1e-9.
        tol = 1e-2 if name.endswith("3D-slack") else 1e-9
        assert now["return"] == pytest.approx(then["return"], rel=tol, abs=tol), name
        np.testing.assert_allclose(now["obs"], then["obs"], rtol=tol, atol=tol, err_msg=name)


def test_v0_and_v1_differ_where_v1_is_faithful():
    """-v1: wires on drums that only pull (a cable's tension, never negative), a rated load, a 0.5 ms step;
    -v0: the rotor rigidly coupled to its wire (delivered tension can go negative), 1 ms, no rated load."""
    new, old = gym.make(ENV_IDS[1]).unwrapped, gym.make(ENV_IDS_V0[1]).unwrapped
    assert new.model.opt.timestep == 0.0005 and old.model.opt.timestep == 0.001
    assert new.frame_skip * new.model.opt.timestep == old.frame_skip * old.model.opt.timestep == pytest.approx(0.01)
    assert new.model.opt.integrator == mujoco.mjtIntegrator.mjINT_DISCRETE
    assert new.wire_rated_load == pytest.approx(780.0) and old.wire_rated_load is None
    assert new.model.nq == old.model.nq + 10  # the ten drums
    with pytest.raises(ValueError, match="slack_wires is a -v0 option"):
        gym.make(ENV_IDS[1], slack_wires=True)
    _, info_new = new.reset(seed=0)
    _, info_old = old.reset(seed=0)
    assert "wire_overload" in info_new and "wire_overload" not in info_old


def test_v0_ids_warn_that_they_are_superseded():
    with pytest.warns(DeprecationWarning, match="out of date"):
        gym.make(ENV_IDS_V0[0])
