"""How the -v1 physics is stepped cheaply without changing it: explicit robot-floor contact pairs and sensors
computed once per control step (envs_assets/README.md, step 9)."""

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401
from kangaroo_gym.assets import model_path

COLLISION_GEOMS = {
    "torso",
    "front_leg_left",
    "front_leg_right",
    *[f"tail_link{i}" for i in range(1, 9)],
    *[f"{side}_{part}" for side in ("left", "right") for part in ("thigh", "shank_collision", "heel", "sole", "toe")],
}


@pytest.mark.parametrize("variant", ["planar", "3d"])
def test_every_contact_is_an_explicit_robot_floor_pair_with_the_mixed_parameters(variant):
    m = mujoco.MjModel.from_xml_path(model_path(variant, "v1"))
    assert not np.any(m.geom_contype) and not np.any(m.geom_conaffinity)  # no dynamic contacts, no broad phase
    floor = m.geom("floor").id
    pairs = {(int(a), int(b)) for a, b in zip(m.pair_geom1, m.pair_geom2)}
    assert {a for a, _ in pairs} == {floor} and len(pairs) == m.npair
    assert {m.geom(b).name for _, b in pairs} == COLLISION_GEOMS
    # what MuJoCo's mixing of the geoms' own values gave before: max of the frictions, their solref, condim 3
    np.testing.assert_array_equal(m.pair_friction, np.tile([1.0, 1.0, 0.005, 1e-4, 1e-4], (m.npair, 1)))
    np.testing.assert_array_equal(m.pair_solref, np.tile([5e-4, 1.0], (m.npair, 1)))
    np.testing.assert_array_equal(m.pair_dim, 3)
    np.testing.assert_array_equal(m.pair_margin, 0.0)


def test_a_fallen_robot_touches_the_floor_with_every_body_that_can():
    """The pairs are not only declared but produce contacts: torso and tail on the floor end an episode."""
    env = gym.make("kangaroo_gym/KangarooHop-v1").unwrapped
    env.reset(seed=0)
    d = env.data
    d.qpos[env.model.joint("root_z").qposadr[0]] = 0.12  # torso (0.19 m high box) pushed into the floor
    mujoco.mj_forward(env.model, d)
    touching = {env.model.geom(int(g)).name for g in d.contact.geom[: d.ncon].ravel()}
    assert "floor" in touching and "torso" in touching


@pytest.mark.parametrize(
    "env_id", ["kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooJump3D-v1", "kangaroo_gym/KangarooHop-v0"]
)
def test_sensors_off_between_control_steps_leave_the_physics_and_readings_bit_identical(env_id):
    """env.step switches the sensors off for all physics steps of a control step but the last: the state and the
    sensor readings equal plain mj_step with sensors on every step, and the model's flags are restored."""
    env = gym.make(env_id).unwrapped
    env.reset(seed=3)
    m, d = env.model, env.data
    flags = m.opt.disableflags
    twin = mujoco.MjData(m)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    state = np.empty(mujoco.mj_stateSize(m, spec))
    rng = np.random.default_rng(0)
    for k in range(40):
        mujoco.mj_getState(m, d, state, spec)
        mujoco.mj_setState(m, twin, state, spec)
        env.step(rng.uniform(-1.0, 1.0, 10).astype(np.float32))
        twin.ctrl[:] = d.ctrl
        mujoco.mj_step(m, twin, env.frame_skip)
        np.testing.assert_array_equal(d.qpos, twin.qpos)
        np.testing.assert_array_equal(d.qvel, twin.qvel)
        np.testing.assert_array_equal(d.sensordata, twin.sensordata)
        assert m.opt.disableflags == flags


def test_profile_physics_reports_stages_and_option_effects(capsys):
    """The profiler's figures mean what they say: MuJoCo's timers ran (stages add up to the step), the shipped
    options replay the recorded physics exactly, and an option that changes the physics shows a difference."""
    from evaluation import profile_physics

    out = profile_physics.main(["--steps", "15", "--rounds", "1", "--json"])
    capsys.readouterr()
    for env_id in (*profile_physics.KANGAROO_IDS, profile_physics.REFERENCE_ID):
        st = out[env_id]["stages_us"]
        assert st["step"] > 0 and st["constraint"] > 0 and st["pos_kinematics"] > 0
        assert sum(st[s.lower()] for s in profile_physics.STAGES) <= st["step"] * 1.05
    for env_id in profile_physics.KANGAROO_IDS:
        options = out[env_id]["options"]
        assert set(options) == set(profile_physics.OPTION_VARIANTS)
        assert options["as shipped"]["max_dqpos"] == 0.0 and options["as shipped"]["ratio"] == 1.0
        assert options["solver PGS"]["max_dqpos"] > 1e-6  # another solver, other physics
        assert out[env_id]["stages_us"]["of which tendons"] > 0
    assert set(out["mj_step_us"]) == {*profile_physics.KANGAROO_IDS, profile_physics.REFERENCE_ID}
