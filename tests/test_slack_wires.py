"""The -v0 option of slack-able wires (``slack_wires=True``): each rotor its own spool joint, the wire a rope that
pulls and never pushes (-v1 wires are pull-only cables on drums: tests/test_wires.py).

The default -v0 model couples the rotor inertia rigidly to its wire (the actuator's armature): in a hard landing
a wire that shortens faster than its rotor would follow is pushed by the rotor. These tests pin down both models'
behaviour: the rope model never delivers a negative tension and goes slack instead; while taut it is the same
robot (same observation at reset, the same held tension).
"""

import gymnasium as gym
import mujoco
import numpy as np
import pytest

import kangaroo_gym  # noqa: F401
from kangaroo_gym import wire_module as wm
from kangaroo_gym.controllers import RaibertHopper
from kangaroo_gym.model import SPOOL_STORE, build_model, spool_indices, tighten_wires
from kangaroo_gym.physics import KangarooPhysics
from kangaroo_gym.robot import WIRE_NAMES

HOP = "kangaroo_gym/KangarooHop-v0"


def test_slack_model_adds_a_spool_per_wire_after_every_other_joint():
    rigid, slack = build_model("planar", version="v0"), build_model("planar", version="v0", slack_wires=True)
    assert spool_indices(rigid) is None
    qadr, dadr = spool_indices(slack)
    assert slack.nq == rigid.nq + len(WIRE_NAMES) and slack.nv == rigid.nv + len(WIRE_NAMES)
    np.testing.assert_array_equal(qadr, np.arange(rigid.nq, slack.nq))  # appended: keyframes only grow
    np.testing.assert_array_equal(slack.key("home").qpos[: rigid.nq], rigid.key("home").qpos)
    home = mujoco.MjData(rigid)
    mujoco.mj_resetDataKeyframe(rigid, home, rigid.key("home").id)
    mujoco.mj_forward(rigid, home)
    for name in WIRE_NAMES:
        act = slack.actuator(f"{name}_module")
        assert act.trntype == mujoco.mjtTrn.mjTRN_JOINT and slack.joint(act.trnid[0]).name == f"{name}_spool"
        assert act.gear[0] == pytest.approx(wm.GEAR)  # + torque winds the wire in
        t = slack.tendon(name).id
        # the rope: as long as the wire's path at home plus the run stored behind the module's exit
        assert slack.tendon_limited[t]
        assert slack.tendon_range[t, 1] == pytest.approx(home.ten_length[rigid.tendon(name).id] + SPOOL_STORE)
    # The rotor inertia moved with the actuator: the same 4.0 kg along every wire (-v0).
    np.testing.assert_allclose(
        slack.actuator_armature * slack.actuator_gear[:, 0] ** 2, wm.ROTOR_INERTIA_V0 * wm.GEAR**2
    )
    assert slack.body_subtreemass[slack.body("torso").id] == pytest.approx(
        rigid.body_subtreemass[rigid.body("torso").id], abs=2e-3
    )


def test_tighten_wires_leaves_every_rope_just_taut_and_still():
    model = build_model("planar", version="v0", slack_wires=True)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(3)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    qadr, dadr = spool_indices(model)
    legs = np.arange(3, 17)  # leg and tail joints of the planar model
    data.qpos[legs] += rng.uniform(-0.2, 0.2, legs.size)
    data.qvel[:] = rng.uniform(-1.0, 1.0, model.nv)
    tighten_wires(model, data)
    mujoco.mj_forward(model, data)
    tendons = [model.tendon(n).id for n in WIRE_NAMES]
    np.testing.assert_allclose(data.ten_length[tendons], model.tendon_range[tendons, 1], atol=1e-9)
    np.testing.assert_allclose(data.ten_velocity[tendons], 0.0, atol=1e-9)


@pytest.mark.parametrize("env_id", [HOP, "kangaroo_gym/KangarooHop3D-v0"])
def test_slack_env_observation_at_reset_is_the_rigid_envs(env_id):
    """While every wire is taut the two models are one robot: same seed, same observation (the encoder's paid-out
    wire equals the rigid model's path length)."""
    rigid, slack = gym.make(env_id), gym.make(env_id, slack_wires=True)
    for seed in (0, 7):
        o_rigid, _ = rigid.reset(seed=seed)
        o_slack, info = slack.reset(seed=seed)
        # The touch sensors are left out: they read the constraint solver's contact forces of a state not in
        # equilibrium, which the rope constraints (absent in the rigid model) share differently in 3D.
        layout = slack.unwrapped.observation_layout
        keep = np.ones(o_slack.size, bool)
        keep[layout["foot_contact"]] = keep[layout["tail_contact"]] = False
        np.testing.assert_allclose(o_slack[keep], o_rigid[keep], atol=1e-5)
        assert np.all(info["wire_tension"] >= 0.0)


def test_a_held_tension_is_delivered_with_a_stiff_rope():
    """Torso fixed, one wire pulled at 500 N until the leg rests: the rope delivers the module's force (less at
    most the relay friction) and stretches under a millimetre (model.WIRE_SOLREF)."""
    model = build_model("planar", version="v0", fixed_torso=True, slack_wires=True)
    p = KangarooPhysics(model)
    p.reset(None)
    wire = WIRE_NAMES.index("left_gastrocnemius")
    ctrl = np.full(model.nu, wm.tension_to_ctrl(10.0))
    ctrl[wire] = wm.tension_to_ctrl(500.0)
    p.data.ctrl[:] = ctrl
    p.step(2000)
    tension = p.actual_tension()
    assert tension[wire] == pytest.approx(500.0, abs=float(model.dof_frictionloss.max()) + 1.0)
    t = model.tendon(WIRE_NAMES[wire]).id
    stretch = p.data.ten_length[t] - model.tendon_range[t, 1]
    assert 0.0 < stretch < 1e-3


def _hop(slack: bool, seconds: float = 2.0):
    env = gym.make(HOP, slack_wires=slack)
    controller = RaibertHopper(env)
    obs, _ = env.reset(seed=0)
    state, tension, measured, slack_length = None, [], [], []
    base = env.unwrapped
    for _ in range(int(round(seconds / base.dt))):
        action, state = controller.predict(obs, state=state)
        obs, _, terminated, _, info = env.step(action)
        tension.append(info["wire_tension"])
        measured.append(info["wire_tension_measured"])
        if slack:  # the rope's length less the path it spans (spool run included): > 0 = slack
            slack_length.append(base.model.tendon_range[:10, 1] - base.data.ten_length[:10])
        if terminated:
            break
    return np.array(tension), np.array(measured), np.array(slack_length)


def test_rigid_rotor_pushes_its_wire_in_landings_and_a_slack_wire_does_not():
    rigid, _, _ = _hop(False)
    assert rigid.min() < -100.0  # the -v0 model's known fault: the rotor pushes through the wire
    slack, measured, slack_length = _hop(True)
    assert slack.min() >= 0.0
    # The wires do go slack in the landings: no tension while the module pulls, the wire paid out beyond its path.
    gone = (slack == 0.0) & (measured > 5.0)
    assert gone.any()
    assert slack_length[gone].max() > 0.005  # centimetres of slack, not a rope that merely relaxes
    assert np.median(slack_length[gone]) > 0.0
