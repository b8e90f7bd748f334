"""The analytic controllers: phase logic on hand-made observations, batched vs single predict, own model copy,
and the scripted jump against the model's single-jump replica. Fast: a few seconds."""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest

import kangaroo_gym.envs  # noqa: F401  (registers the ids)
from kangaroo_gym.controllers import (
    CONTROLLERS,
    CycleHopper,
    RaibertHopper,
    ScriptedJump,
    ScriptedTailSit,
    make_controller,
)
from kangaroo_gym.controllers.scripted import PAPER_JUMP_CAP, PAPER_PUSH_TIME, PRETENSION
from kangaroo_gym.experiments.single_jump import SingleJumpConfig, run_single_jump

ENV_FOR = {
    "raibert": "kangaroo_gym/KangarooHop-v1",
    "hop-cycle": "kangaroo_gym/KangarooHop-v1",
    "jump-paper": "kangaroo_gym/KangarooJump-v1",
    "jump-max": "kangaroo_gym/KangarooJump-v1",
    "jump-land": "kangaroo_gym/KangarooJump-v1",
    "tailsit": "kangaroo_gym/KangarooTailSit-v1",
    "tailsit-paper": "kangaroo_gym/KangarooTailSit-v1",
}


@pytest.fixture(scope="module")
def envs():
    made = {env_id: gym.make(env_id, reset_noise_scale=0.0) for env_id in set(ENV_FOR.values())}
    made["kangaroo_gym/KangarooHop3D-v1"] = gym.make("kangaroo_gym/KangarooHop3D-v1", reset_noise_scale=0.0)
    yield made
    for env in made.values():
        env.close()


def _obs(env, **parts):
    """The reset observation with some parts replaced (a hand-made observation)."""
    obs, _ = env.reset(seed=0)
    obs = obs.astype(np.float64)
    for name, value in parts.items():
        obs[env.unwrapped.obs_index(name)] = value
    return obs


def _tensions(controller, action):
    return controller._base_env.action_to_tension(action)


def test_every_controller_name_builds_and_acts(envs):
    assert set(CONTROLLERS) == set(ENV_FOR)
    for name, env_id in ENV_FOR.items():
        env = envs[env_id]
        policy = make_controller(name, env)
        obs, _ = env.reset(seed=0)
        action, state = policy.predict(obs)
        assert action.shape == (10,) and action.dtype == np.float32
        assert np.all(np.abs(action) <= 1.0)
        assert state["phase"] in policy.PHASES and policy.PHASES[state["phase_id"]] == state["phase"]


def test_scripted_jump_schedule(envs):
    env = envs["kangaroo_gym/KangarooJump-v1"]
    c = ScriptedJump.paper(env, start_time=0.05)
    obs = _obs(env)
    state, phases, tensions = None, [], []
    for _ in range(int(round((0.05 + PAPER_PUSH_TIME + 0.05) / c.dt))):
        action, state = c.predict(obs, state)
        phases.append(state["phase"])
        tensions.append(_tensions(c, action))
    tensions = np.array(tensions)
    n_wait, n_push = int(round(0.05 / c.dt)), int(round(PAPER_PUSH_TIME / c.dt))
    assert phases[:n_wait] == ["wait"] * n_wait
    assert phases[n_wait : n_wait + n_push] == ["push"] * n_push
    assert set(phases[n_wait + n_push :]) == {"release"}
    np.testing.assert_allclose(tensions[:n_wait], PRETENSION, atol=1e-4)
    np.testing.assert_allclose(tensions[n_wait + n_push :], PRETENSION, atol=1e-4)
    push = tensions[n_wait : n_wait + n_push, :8]
    assert push.max() <= PAPER_CAP_TOL and push.min() >= PRETENSION - 1e-4
    assert np.all(push.max(axis=0)[[0, 1, 2]] > PRETENSION + 20.0)  # the extensors do the work
    np.testing.assert_allclose(tensions[:, 8:], PRETENSION, atol=1e-4)  # tail not driven


PAPER_CAP_TOL = PAPER_JUMP_CAP + 1e-3


def test_scripted_jump_landing_phases(envs):
    env = envs["kangaroo_gym/KangarooJump-v1"]
    c = ScriptedJump(env, push_time=0.02, landing=True)
    air = _obs(env, foot_contact=[0.0, 0.0])
    ground = _obs(env, foot_contact=[90.0, 90.0])
    _, state = c.predict(ground)
    _, state = c.predict(ground, state)
    assert state["phase"] == "push"
    for _ in range(3):
        _, state = c.predict(air, state)
    assert state["phase"] == "flight"
    for _ in range(6):
        _, state = c.predict(ground, state)
    assert state["phase"] == "landing"


def test_scripted_jump_matches_single_jump_replica(envs):
    """The first push command through the env equals the replica's (hung robot) within 10 N per wire; the robot's
    posture differs slightly (the replica sinks into its belts), hence not exactly."""
    replica = run_single_jump(SingleJumpConfig(after_time=0.0, push_duration=0.02, hang_posture=None))
    s = replica["series"]
    first = s["commanded"][np.searchsorted(s["t"], replica["t_push"][0] + 1e-9)][:8]
    env = envs["kangaroo_gym/KangarooJump-v1"]
    c = ScriptedJump.paper(env)
    action, _ = c.predict(_obs(env))
    np.testing.assert_allclose(_tensions(c, action)[:8], first, atol=10.0)


def test_tail_sit_schedule(envs):
    env = envs["kangaroo_gym/KangarooTailSit-v1"]
    c = ScriptedTailSit(env, lean_time=0.1, leap_time=0.2, sit_delay=0.5)
    obs = _obs(env)
    state, rows = None, []
    for _ in range(80):
        action, state = c.predict(obs, state)
        rows.append((state["phase"], _tensions(c, action)[8:]))
    phases = [p for p, _ in rows]
    assert phases[:10] == ["lean"] * 10 and phases[10:30] == ["leap"] * 20
    assert phases[30:60] == ["sit"] * 30 and set(phases[60:]) == {"settle"}
    np.testing.assert_allclose(rows[0][1], (40.0, 30.0), atol=1e-4)
    np.testing.assert_allclose(rows[15][1], (25.0, 25.0), atol=1e-4)
    np.testing.assert_allclose(rows[70][1], (15.0, 15.0), atol=1e-4)


def test_adapted_tail_sit_keyframes(envs):
    """The crouch passes through its keyframes: tail tensions equal the keyframe's at each keyframe time, the phase
    turns from crouch to hold at the last one."""
    env = envs["kangaroo_gym/KangarooTailSit-v1"]
    c = ScriptedTailSit.adapted(env)  # the -v1 preset's keyframes (scripted_sit.V1_SIT)
    obs = _obs(env)
    state, rows = None, {}
    last = c.keyframe_times[-1]
    for k in range(int(round((last + 0.2) / c.dt))):
        action, state = c.predict(obs, state)
        rows[k] = (state["phase"], _tensions(c, action)[8:])
    for t, frame in zip(c.keyframe_times, c.keyframes):
        np.testing.assert_allclose(rows[int(round(t / c.dt))][1], frame[3:], atol=1e-6)
    assert rows[int(round(last / c.dt)) - 1][0] == "crouch"
    assert rows[int(round(last / c.dt)) + 1][0] == "hold"


def test_raibert_phase_logic(envs):
    env = envs["kangaroo_gym/KangarooHop-v1"]
    ground = _obs(env, foot_contact=[90.0, 90.0])
    air = _obs(env, foot_contact=[0.0, 0.0])
    # The touch-signal logic alone: the default phase conditions on the COM and leg velocities (touchdown only
    # while descending, lift-off only while extending or at l0) are off, the hand-made observations are at rest.
    touch_only = dict(touchdown_descending=False, liftoff_extending=False, liftoff_at_rest_length=False)
    # A launch push of launch_time from standing, then flight whatever the contact.
    c = RaibertHopper(env, launch_time=0.05, **touch_only)
    _, state = c.predict(ground)
    assert state["phase"] == "launch"
    for _ in range(5):
        _, state = c.predict(ground, state)
    assert state["phase"] == "flight"
    c = RaibertHopper(env, launch_time=0.0, **touch_only)  # no launch: the episode starts in stance
    _, state = c.predict(ground)
    assert state["phase"] == "stance"
    for _ in range(9):
        _, state = c.predict(ground, state)
    _, state = c.predict(air, state)  # lift-off after 0.1 s of stance
    assert state["phase"] == "flight" and state["hops"] == 1
    assert state["stance_time"] == pytest.approx(0.10, abs=1e-9)
    for _ in range(3):
        _, state = c.predict(air, state)
    _, state = c.predict(ground, state)  # a touch 0.04 s after lift-off is the lift-off flicker, not a touchdown
    assert state["phase"] == "flight"
    for _ in range(3):
        _, state = c.predict(air, state)
    _, state = c.predict(ground, state)
    assert state["phase"] == "stance"
    # A stance shorter than min_stance_time cannot end.
    _, state = c.predict(air, state)
    assert state["phase"] == "stance"


@pytest.mark.parametrize("hop_mean", [False, True])
def test_raibert_speed_integral_uses_the_lift_off_or_the_hop_mean_speed(envs, hop_mean):
    """At lift-off the placement integral adds gain x (v - v*): v the lift-off speed, or with
    speed_integral_hop_mean the COM's mean speed since the last lift-off (here 0.8 m/s, the lift-off 1.0 m/s)."""
    env = envs["kangaroo_gym/KangarooHop-v1"]
    gain = 0.05
    c = RaibertHopper(
        env,
        launch_time=0.0,
        touchdown_descending=False,
        liftoff_extending=False,
        liftoff_at_rest_length=False,
        speed_integral_gain=gain,
        speed_integral_hop_mean=hop_mean,
    )
    air = _obs(env, foot_contact=[0.0, 0.0], target_speed=1.0, torso_velocity=[1.0, 0.0])
    c.kin.pose(air)
    v_liftoff = float(c.kin.com_velocity()[0])  # the whole-body COM at the hand-made posture
    state = dict(
        c.initial_state(),
        phase="stance",
        phase_id=1,
        phase_time=0.2,
        hops=3,
        t=0.4,
        hop_distance=0.8 * 0.4,
        hop_start=0.0,
    )  # 0.4 s since the last lift-off at 0.8 m/s
    _, state = c.predict(air, state)
    assert state["phase"] == "flight" and state["hops"] == 4
    if hop_mean:  # the lift-off step's advance counts too
        v_hop = (0.8 * 0.4 + v_liftoff * c.dt) / (0.4 + c.dt)
        assert state["placement_integral"] == pytest.approx(gain * (v_hop - 1.0), rel=1e-6)
        assert state["placement_integral"] < -0.009  # the mean speed, 0.2 m/s short
    else:
        assert state["placement_integral"] == pytest.approx(gain * (v_liftoff - 1.0), rel=1e-6, abs=1e-9)
    assert state["hop_distance"] == 0.0 and state["hop_start"] == pytest.approx(0.4 + c.dt)  # the next hop's mean


def test_raibert_cone_metric_keeps_the_support_when_the_wires_cannot_give_the_stance_force(envs):
    """A stance that asks for more than the wires give (a hand-made nose-down pitch rate: a large pitch servo
    moment): the stance's fallback with the cone metric gives the axial force and no contact moment exactly and gives
    up force across the leg; the plain least squares misses the axial force by > 10 N. A stance the wires can give
    gets the QP's exact tensions, as without the metric."""
    env = envs["kangaroo_gym/KangarooHop-v1"]
    ground = _obs(env, foot_contact=[90.0, 90.0])

    def stance(pitch_rate):
        # preset=None: the law with the -v0 gains (the -v1 preset caps the stance tensions differently)
        c = RaibertHopper(
            env,
            preset=None,
            launch_time=0.0,
            liftoff_extending=False,
            liftoff_at_rest_length=False,
            cone_weights=(3.0, 1.0, 10.0),
        )
        obs = ground.copy()
        obs[env.unwrapped.obs_index("torso_pitch_rate")] = pitch_rate
        state = dict(c.initial_state(), phase="stance", phase_id=1, phase_time=0.02, hops=3)
        _, state = c.predict(obs, state)
        assert state["phase"] == "stance"
        kin, unit = c.kin, RaibertHopper(env, preset=None, cone_weights=(1.0, 1.0, 1.0))
        points = [kin.foot_point(s, c.contact_along) for s in range(2)]
        leg = kin.com() - 0.5 * (points[0] + points[1])
        leg[1] = 0.0
        e = leg / np.linalg.norm(leg)
        e_perp = np.array([e[2], 0.0, -e[0]])
        M = unit._cone_metric(kin.point_jacobian(0, points[0]), e, e_perp)  # left leg: (along, across, moment)

        def error(tensions):
            return M @ (-kin.leg_moment_arm_matrix(0).T @ tensions[:4] - state["torques"][:3])

        plain, _ = c.leg_tensions(state["torques"])  # the least squares without the metric, at the same posture
        assert np.all(state["tensions"] >= c.env_min_tension - 1e-9) and np.all(state["tensions"] <= 450.0 + 1e-9)
        return state, error(state["tensions"]), plain, error(plain)

    state, _, plain, _ = stance(0.0)  # within the wires: the QP's exact answer whatever the metric
    assert state["qp_feasible"]
    np.testing.assert_array_equal(state["tensions"][:8], plain)
    cone, error, _, plain_error = stance(-3.0)
    assert not cone["qp_feasible"]
    assert abs(error[0]) < 1.0 and abs(error[2]) < 0.5 and error[1] < -10.0  # support kept, pitch servo given up
    assert abs(plain_error[0]) > 10.0
    with pytest.raises(ValueError, match="cone_weights"):
        RaibertHopper(env, cone_weights=(1.0, 0.0, 1.0))
    with pytest.raises(TypeError, match="force_priority"):  # one stance fallback: the options are gone
        RaibertHopper(env, force_priority="pitch")


def test_cycle_hopper_phases(envs):
    env = envs["kangaroo_gym/KangarooHop-v1"]
    c = CycleHopper(env, balance_time=0.05, push_time=0.1)
    ground = _obs(env, foot_contact=[90.0, 90.0])
    air = _obs(env, foot_contact=[0.0, 0.0])
    phases = []
    state = None
    for _ in range(15):  # 0.05 s balance, 0.1 s push: by then in flight whatever the contact
        _, state = c.predict(ground, state)
        phases.append(state["phase"])
    assert phases[:5] == ["balance"] * 5 and phases[5:15] == ["push"] * 10
    for _ in range(3):
        _, state = c.predict(air, state)
    assert state["phase"] == "flight" and state["hops"] == 0
    for _ in range(3):
        _, state = c.predict(air, state)
    _, state = c.predict(ground, state)
    assert state["phase"] == "balance" and state["hops"] == 1


def test_raibert_flight_places_the_foot_ahead_when_fast(envs):
    """CG-print: in flight at a speed above the target the foot is driven further forward than at the target."""
    env = envs["kangaroo_gym/KangarooHop-v1"]
    # A softer swing than the default (87, 58, 10): with it both targets ask for more than the wires give at this
    # hand-made posture, and the least-squares fallback's tensions no longer order with the hip torque.
    c = RaibertHopper(env, swing_kd=0.0, swing_kp=(35.0, 23.5, 4.0))
    air_slow = _obs(env, foot_contact=[0.0, 0.0], target_speed=1.0, torso_velocity=[1.0, 0.0])
    air_fast = _obs(env, foot_contact=[0.0, 0.0], target_speed=1.0, torso_velocity=[2.0, 0.0])
    state = dict(c.initial_state(), phase="flight", phase_id=0, phase_time=0.1)
    a_slow, _ = c.predict(air_slow, dict(state))
    a_fast, _ = c.predict(air_fast, dict(state))
    # Hip flexion swings the foot forward: the flexor wires (rectus femoris, iliopsoas) pull harder when fast.
    t_slow, t_fast = _tensions(c, a_slow), _tensions(c, a_fast)
    flexors = [1, 3]
    assert t_fast[flexors].sum() > t_slow[flexors].sum() + 1.0


def test_raibert_prelanding_cap_acts_on_the_step_before_a_predicted_touchdown(envs):
    """prelanding_time: in flight, the legs' tensions are capped on a step where a sole end reaches the floor within
    that time at its current descent (the touch sensors see the touchdown a step later), and not while the feet
    are high, rising, or just off the floor (before min_flight_time)."""
    from kangaroo_gym import robot
    from kangaroo_gym.controllers.raibert import PRESETS

    env = envs["kangaroo_gym/KangarooHop-v1"]
    cap = 120.0
    on = RaibertHopper(env, prelanding_time=0.01, prelanding_max_tension=cap)
    off = RaibertHopper(env, prelanding_time=None)
    assert PRESETS["v0"].prelanding_time is None and PRESETS["v1"].prelanding_time == 0.01  # -v0: off
    rest = _obs(env, foot_contact=[0.0, 0.0])
    on.kin.pose(rest)  # the standing posture: the height of the lowest sole end
    low = min(on.kin.foot_point_list(s, a)[2] for s in (0, 1) for a in robot.SOLE_ENDS)
    height0 = rest[env.unwrapped.obs_index("torso_height")][0]

    def step(clearance, vz, phase_time=0.2):
        # the whole robot translated (joint velocities 0): every foot point clears the floor by clearance at vz
        obs = _obs(env, foot_contact=[0.0, 0.0], torso_height=height0 - low + clearance, torso_velocity=[1.0, vz])
        state = dict(on.initial_state(), phase="flight", phase_id=0, phase_time=phase_time, hops=3, t=1.0)
        a_on, s_on = on.predict(obs, dict(state))
        a_off, _ = off.predict(obs, dict(state))
        return s_on["prelanding"], _tensions(on, a_on)[:8], _tensions(off, a_off)[:8]

    near, legs, legs_off = step(0.005, -1.0)  # 5 ms to contact, within the 10 ms
    assert near and legs_off.max() > cap + 20.0  # the cap binds here
    assert legs.max() <= cap + 1.0
    np.testing.assert_allclose(legs, np.minimum(legs_off, cap), atol=1.0)
    for clearance, vz, phase_time in [(0.05, -1.0, 0.2), (0.015, -1.0, 0.2), (0.005, 1.0, 0.2), (0.005, -1.0, 0.02)]:
        near, legs, legs_off = step(clearance, vz, phase_time)  # high, 15 ms away, rising, just lifted off
        assert not near, (clearance, vz, phase_time)
        np.testing.assert_allclose(legs, legs_off, atol=1e-6)
    with pytest.raises(ValueError, match="prelanding"):
        RaibertHopper(env, preset="v0", prelanding_time=0.01)  # no cap to apply


def test_raibert_slack_limit_caps_only_a_slack_wire(envs):
    """slack_reel_speed: a leg wire whose drum has reeled in more than its path needs (the own model's cable length
    below its rest length: slack) is commanded at most env min + slack_impedance (slack_reel_speed - reel-in speed),
    so its drum does not run onto the line; a taut wire, however fast its drum reels in, keeps its command; the
    -v0 preset has the limit off and the -v0 robot (no drums) refuses it."""
    from kangaroo_gym.controllers.raibert import PRESETS

    env = envs["kangaroo_gym/KangarooHop-v1"]
    assert PRESETS["v0"].slack_reel_speed is None and PRESETS["v1"].slack_reel_speed == 0.8
    on, off = RaibertHopper(env, slack_reel_speed=0.8), RaibertHopper(env, slack_reel_speed=None)
    lo, impedance = on.env_min_tension, on.slack_impedance
    at_length, at_speed = env.unwrapped.obs_index("wire_length").start, env.unwrapped.obs_index("wire_velocity").start
    wire = 3  # left iliopsoas-tibialis: the wire the landing slackens (docs/baseline.md)

    def legs(paid_out, reel_in):
        obs = _obs(env)
        obs[at_length + wire] += paid_out  # the encoder: this much more wire paid out than at the reset
        obs[at_speed + wire] = -reel_in
        state = dict(on.initial_state(), phase="stance", phase_id=1, phase_time=0.05, hops=3, t=1.0)
        a_on, _ = on.predict(obs, dict(state))
        a_off, _ = off.predict(obs, dict(state))
        return _tensions(on, a_on)[:8], _tensions(off, a_off)[:8]

    for reel_in in (0.0, 0.5, 0.75, 1.2):
        cap = lo + impedance * max(0.8 - reel_in, 0.0)
        slack, slack_off = legs(0.005, reel_in)  # 5 mm slack (the pretension stretches it by < 1 mm)
        assert slack[wire] == pytest.approx(min(slack_off[wire], cap), abs=0.5), reel_in
        np.testing.assert_allclose(np.delete(slack, wire), np.delete(slack_off, wire), atol=1e-6)
        taut, taut_off = legs(0.0, reel_in)
        np.testing.assert_allclose(taut, taut_off, atol=1e-6)
    slack, slack_off = legs(0.005, 0.75)
    assert slack_off[wire] > slack[wire] + 20.0  # the cap binds (22.5 N against the QP's floor, 57.7 N)
    with pytest.raises(ValueError, match="slack_reel_speed"):
        RaibertHopper(gym.make("kangaroo_gym/KangarooHop-v0"), slack_reel_speed=0.8)


@pytest.mark.parametrize("name", sorted(ENV_FOR))
def test_batched_and_single_predict_agree(envs, name):
    env = envs[ENV_FOR[name]]
    c = make_controller(name, env)
    rng = np.random.default_rng(0)
    base = _obs(env, foot_contact=[80.0, 80.0])
    batch = base + rng.normal(0.0, 0.01, (3, base.size)) * (np.arange(base.size) < 30)
    actions, states = c.predict(batch)
    assert actions.shape == (3, 10) and len(states) == 3
    for _ in range(3):  # a few steps so the phase timers advance
        actions, states = c.predict(batch, states, episode_start=np.zeros(3, bool))
    for i in range(3):
        state = None
        for _ in range(4):
            single, state = c.predict(batch[i], state)
        np.testing.assert_allclose(single, actions[i], atol=1e-6)
        assert state["phase"] == states[i]["phase"] and state["t"] == pytest.approx(states[i]["t"])
    # episode_start resets a state
    _, fresh = c.predict(batch, states, episode_start=np.ones(3, bool))
    assert all(s["t"] == pytest.approx(c.dt) for s in fresh)


def test_controller_uses_its_own_model(envs):
    env = envs["kangaroo_gym/KangarooHop3D-v1"]
    c = RaibertHopper(env)
    assert c.kin.model is not env.unwrapped.model and c.kin.data is not env.unwrapped.data
    obs, _ = env.reset(seed=0)
    before = env.unwrapped.data.qpos.copy()
    c.predict(obs)
    np.testing.assert_array_equal(env.unwrapped.data.qpos, before)
    # The own copy reproduces the env's kinematics from the observation alone (COM height, wire Jacobian).
    base = env.unwrapped
    np.testing.assert_allclose(c.kin.com()[2], base.data.subtree_com[base.model.body("torso").id][2], atol=1e-6)
    from kangaroo_gym.physics import KangarooPhysics

    G_env = KangarooPhysics(base.model, base.data).leg_moment_arm_matrix()[:4, :3]
    np.testing.assert_allclose(c.kin.leg_moment_arm_matrix(0), G_env, atol=1e-9)


def test_raibert_roll_servo_pushes_harder_on_the_low_side_in_3d(envs):
    """KangarooHop3D: a stance with the torso rolled left side up (+roll about the forward axis) asks the right
    leg for more force along the leg and the left for less (their difference is the roll moment), and nothing
    changes without roll or with the gains at 0. The planar env has no roll: its torques do not depend on the gains."""
    env = envs["kangaroo_gym/KangarooHop3D-v1"]
    ground = _obs(env, foot_contact=[90.0, 90.0])
    roll = 0.05
    rolled = ground.copy()
    rolled[env.unwrapped.obs_index("torso_orientation")] = [np.cos(roll / 2), np.sin(roll / 2), 0.0, 0.0]

    def stance_torques(obs, **kw):
        c = RaibertHopper(env, launch_time=0.0, **kw)
        state = dict(c.initial_state(), phase="stance", phase_id=1, phase_time=0.02, hops=3)
        _, state = c.predict(obs, state)
        assert state["phase"] == "stance"
        return c, state["torques"]

    c, level = stance_torques(ground)
    _, off = stance_torques(ground, roll_kp=0.0, roll_kd=0.0)
    np.testing.assert_allclose(level, off, atol=1e-9)  # a level torso: no roll moment
    c, tilted = stance_torques(rolled)
    _, tilted_off = stance_torques(rolled, roll_kp=0.0, roll_kd=0.0)
    kin = c.kin  # posed at the rolled observation by the last predict with c
    points = [kin.foot_point(s, c.contact_along) for s in range(2)]
    assert points[0][1] > points[1][1]  # side 0 is the left (+y) foot
    leg = kin.com() - 0.5 * (points[0] + points[1])
    leg[1] = 0.0
    e = leg / np.linalg.norm(leg)
    extra = tilted - tilted_off
    push = [
        float(np.linalg.lstsq(-kin.point_jacobian(s, points[s]).T, extra[3 * s : 3 * s + 3], rcond=None)[0] @ e)
        for s in range(2)
    ]
    assert push[0] < -1.0 and push[1] > 1.0  # less on the raised left foot, more on the low right one
    assert push[0] == pytest.approx(-push[1], rel=1e-6)
    planar = envs["kangaroo_gym/KangarooHop-v1"]
    grounded = _obs(planar, foot_contact=[90.0, 90.0])
    torques = []
    for gains in ((400.0, 40.0), (0.0, 0.0)):
        p = RaibertHopper(planar, launch_time=0.0, roll_kp=gains[0], roll_kd=gains[1])
        _, st = p.predict(grounded, dict(p.initial_state(), phase="stance", phase_id=1, phase_time=0.02, hops=3))
        torques.append(st["torques"])
    np.testing.assert_array_equal(*torques)


def test_raibert_roll_servo_keeps_the_3d_hopper_level(envs):
    """Behaviour: with the default roll servo the 3D hopper is up and level after 3 s (|roll| < 0.02 rad); without
    it the roll grows (session 8's defaults fell at about 2 s, rolled over). The env's reset noise starts the roll.
    (-v0 until the hopper is retuned on -v1.)"""
    env = gym.make("kangaroo_gym/KangarooHop3D-v0")

    def run(**kw):
        c = RaibertHopper(env, **kw)
        obs, _ = env.reset(seed=1, options={"target_speed": 1.0})
        state, worst = None, 0.0
        for _ in range(300):
            action, state = c.predict(obs, state)
            obs, _, terminated, _, _ = env.step(action)
            w, x, y, z = obs[env.unwrapped.obs_index("torso_orientation")]
            worst = max(worst, abs(np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))))
            if terminated:
                return False, worst
        return True, worst

    up, worst = run()
    assert up and worst < 0.02
    up_off, worst_off = run(roll_kp=0.0, roll_kd=0.0)
    env.close()
    assert worst_off > 0.1 and worst_off > 10 * worst


def test_tail_sit_roll_servo_keeps_the_3d_sit_up():
    """KangarooTailSit3D: the adapted sit with its roll servo (3D only) ends in the task's success on seed 0; with
    the roll gains at 0 it falls sideways before the 5 s are over (the adapted sit's 3D result before the servo).
    (-v0 until the sit is retuned on -v1.)"""
    env = gym.make("kangaroo_gym/KangarooTailSit3D-v0")

    def run(**kw):
        c = ScriptedTailSit.adapted(env, **kw)
        obs, _ = env.reset(seed=0)
        state = None
        while True:
            action, state = c.predict(obs, state)
            obs, _, terminated, truncated, info = env.step(action)
            if terminated or truncated:
                return terminated, bool(info["is_success"])

    assert run() == (False, True)
    fell, _ = run(roll_kp=0.0, roll_kd=0.0)
    env.close()
    assert fell


def test_cycle_hopper_roll_servo_only_acts_in_3d(envs):
    """The cycle hopper's roll servo (3D only): a torso rolled left side up, in the standing balance, makes the
    right foot push down harder and the left less (the commanded joint torques read as foot forces); a level torso
    and the planar env are untouched."""
    env = envs["kangaroo_gym/KangarooHop3D-v1"]
    ground = _obs(env, foot_contact=[90.0, 90.0])
    rolled = ground.copy()
    rolled[env.unwrapped.obs_index("torso_orientation")] = [np.cos(0.025), np.sin(0.025), 0.0, 0.0]  # 0.05 rad

    def balance_torques_of(c, obs):
        state = dict(c.initial_state(), phase="balance", phase_id=0, phase_time=0.0, hops=2)
        _, state = c.predict(obs, state)
        assert state["phase"] == "balance"
        return state["torques"]

    on, off = CycleHopper(env), CycleHopper(env, roll_kp=0.0, roll_kd=0.0)
    np.testing.assert_allclose(balance_torques_of(on, ground), balance_torques_of(off, ground), atol=1e-6)
    extra = balance_torques_of(on, rolled) - balance_torques_of(off, rolled)
    kin = on.kin  # posed at the rolled observation
    vertical = []
    for side in range(2):
        J = kin.point_jacobian(side, kin.foot_point(side, 0.0))
        force = np.linalg.lstsq(-J.T, extra[3 * side : 3 * side + 3], rcond=None)[0]
        vertical.append(force[2])
    assert vertical[0] < -1.0 and vertical[1] > 1.0
    planar = envs["kangaroo_gym/KangarooHop-v1"]
    grounded = _obs(planar, foot_contact=[90.0, 90.0])
    out = []
    for kw in ({}, {"roll_kp": 0.0, "roll_kd": 0.0}):
        c = CycleHopper(planar, **kw)
        a, _ = c.predict(grounded, dict(c.initial_state(), phase="balance", phase_id=0, phase_time=0.0, hops=2))
        out.append(a)
    np.testing.assert_array_equal(*out)


# -- the hot path's shortcuts (issue 25): each gives what the plain numpy / MuJoCo way gives -------------------------


def _posed(env, seed=3, steps=25):
    """A controller on ``env`` posed at an observation a few random steps after a reset (legs bent, moving)."""
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    for _ in range(steps):
        obs, *_ = env.step(rng.uniform(-0.3, 0.3, 10).astype(np.float32))
    c = RaibertHopper(env)
    c.kin.pose(np.asarray(obs, np.float64))
    return c


def _reference_foot_ik(kin, side, target, along, foot_pitch, iterations=6, damping=1e-3):
    """The damped Newton steps of Kinematics.foot_ik in plain numpy on a copy of the posed MjData: mj_jac at the
    sole point, np.linalg.solve, np.clip, mj_kinematics (which leaves cdof and the subtree COM as posed)."""
    import mujoco

    d = mujoco.MjData(kin.model)
    d.qpos[:], d.xpos[:], d.xmat[:] = kin.data.qpos, kin.data.xpos, kin.data.xmat
    d.cdof[:], d.subtree_com[:] = kin.data.cdof, kin.data.subtree_com
    adr, dofs = kin._leg_qpos[3 * side : 3 * side + 3], kin._leg_dof[3 * side : 3 * side + 3]
    lo, hi = kin._leg_range[0][3 * side : 3 * side + 3], kin._leg_range[1][3 * side : 3 * side + 3]
    foot = kin._foot[side]
    q = d.qpos[adr].copy()
    jacp = np.zeros((3, kin.model.nv))
    for _ in range(iterations):
        point = d.xpos[foot] + d.xmat[foot].reshape(3, 3) @ np.array([along, 0.0, -0.035])
        mujoco.mj_jac(kin.model, d, jacp, None, point, foot)
        xm = d.xmat[foot].reshape(3, 3)
        A = np.vstack([jacp[0, dofs], jacp[2, dofs], [-1.0, 1.0, -1.0]])
        err = [
            target[0] - point[0],
            target[-1] - point[2],
            foot_pitch - np.arctan2(xm[2, 0], np.hypot(xm[0, 0], xm[1, 0])),
        ]
        q = np.clip(q + np.linalg.solve(A.T @ A + damping * np.eye(3), A.T @ np.array(err)), lo, hi)
        d.qpos[adr] = q
        mujoco.mj_kinematics(kin.model, d)
    return q


@pytest.mark.parametrize("env_id", ["kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooHop3D-v1"])
def test_kinematics_shortcuts_match_numpy_and_mujoco(envs, env_id):
    import mujoco

    kin = _posed(envs[env_id]).kin
    m, d = kin.model, kin.data
    # leg G from the sparse ten_J directly: the dense copy's entries, bit for bit
    dense = np.zeros((m.ntendon, m.nv))
    mujoco.mju_sparse2dense(dense, d.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
    for side in range(2):
        rows, cols = kin._tendon[4 * side : 4 * side + 4], kin._leg_dof[3 * side : 3 * side + 3]
        np.testing.assert_array_equal(kin.leg_moment_arm_matrix(side), dense[np.ix_(rows, cols)])
        for along in (0.0, 0.03, 0.17):
            np.testing.assert_allclose(
                kin.foot_point(side, along),
                d.xpos[kin._foot[side]] + d.xmat[kin._foot[side]].reshape(3, 3) @ [along, 0.0, -0.035],
                atol=1e-15,
            )
    # inverse kinematics: the scratch-data, float version against the numpy one; the posed state untouched
    posed = {name: getattr(d, name).copy() for name in ("qpos", "xpos", "xmat", "cdof", "subtree_com", "ten_J")}
    com = kin.com()
    for dx, dz, pitch in ((0.05, -0.45, 0.02), (-0.1, -0.38, 0.3), (0.3, -0.5, -0.2)):
        target = (com[0] + dx, com[2] + dz)
        both = kin.legs_ik(target, 0.02, pitch)
        for side in range(2):
            reference = _reference_foot_ik(kin, side, target, 0.02, pitch)
            np.testing.assert_allclose(both[3 * side : 3 * side + 3], reference, rtol=0.0, atol=1e-10)  # rad
            np.testing.assert_array_equal(kin.foot_ik(side, target, 0.02, pitch), both[3 * side : 3 * side + 3])
    for name, value in posed.items():
        np.testing.assert_array_equal(getattr(d, name), value, err_msg=name)
    # joint rates of a foot velocity: the damped least squares of np.linalg.solve
    for side in range(2):
        J = kin.point_jacobian(side, kin.foot_point(side, 0.02))
        A = np.vstack([J[0], J[2], [-1.0, 1.0, -1.0]])
        rate = np.array([-0.1, 0.2, 0.0])
        np.testing.assert_allclose(
            kin.leg_rates(side, 0.02, rate),
            np.linalg.solve(A.T @ A + 1e-3 * np.eye(3), A.T @ rate),
            rtol=1e-12,
            atol=1e-14,
        )


@pytest.mark.parametrize("variant,version", [("planar", "v1"), ("3d", "v1"), ("planar", "v0"), ("3d", "v0")])
def test_leg_chain_model_gives_the_feet_frames_bit_for_bit(variant, version):
    """The inverse kinematics' forward kinematics on the legs' chains alone: the feet's frames are the whole
    model's, bit for bit, at random postures."""
    import mujoco

    from kangaroo_gym import robot
    from kangaroo_gym.controllers.leg_chain import leg_chain_model
    from kangaroo_gym.model import build_model

    model = build_model(variant, version=version)
    chain, qpos = leg_chain_model(variant, version, model)
    assert chain.nbody == 10 and chain.ngeom == 0 and chain.nsite == 0
    d, c = mujoco.MjData(model), mujoco.MjData(chain)
    feet = [(model.body(f"{side}_foot").id, chain.body(f"{side}_foot").id) for side in robot.SIDES]
    rng = np.random.default_rng(0)
    for _ in range(200):
        d.qpos[:] = model.qpos0 + rng.normal(0.0, 0.5, model.nq)
        if variant == "3d":
            d.qpos[3:7] /= np.linalg.norm(d.qpos[3:7])
        c.qpos[:] = d.qpos[qpos]
        mujoco.mj_kinematics(model, d)
        mujoco.mj_kinematics(chain, c)
        for whole, alone in feet:
            np.testing.assert_array_equal(c.xpos[alone], d.xpos[whole])
            np.testing.assert_array_equal(c.xmat[alone], d.xmat[whole])


@pytest.mark.parametrize("env_id", ["kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooHop3D-v1"])
def test_pitched_inverse_kinematics_is_that_of_the_pitched_posed_state(envs, env_id):
    """pitch_scratch + legs_ik(pitched=True): the COM and joint targets of posing the own data pitched (the Raibert
    flight's old way: pitch, solve, pose back), bit for bit, the posed state untouched."""
    import mujoco

    kin = _posed(envs[env_id]).kin
    m, d = kin.model, kin.data
    posed = {name: getattr(d, name).copy() for name in ("qpos", "xpos", "xmat", "cdof", "subtree_com")}
    for delta in (0.07, -0.12):
        com = kin.pitch_scratch(delta)
        target = (com[0] + 0.05, com[2] - 0.45)
        answer = kin.legs_ik(target, 0.02, 0.03, pitched=True)
        for name, value in posed.items():
            np.testing.assert_array_equal(getattr(d, name), value, err_msg=name)
        if kin.is_planar:
            d.qpos[2] += delta
        else:
            q = np.zeros(4)
            mujoco.mju_mulQuat(q, np.array([math.cos(delta / 2), 0.0, -math.sin(delta / 2), 0.0]), d.qpos[3:7])
            d.qpos[3:7] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        np.testing.assert_array_equal(kin.com(), com)
        np.testing.assert_array_equal(kin.legs_ik(target, 0.02, 0.03), answer)
        d.qpos[:] = posed["qpos"]
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)


def test_tension_to_action_is_the_envs_mapping():
    """The controllers map tensions to actions from the env's constants read at construction: the same floats as
    the env's own ``tension_to_action``, below, within and above the range, -v0 (midpoint) and -v1 (standing)."""
    rng = np.random.default_rng(2)
    for env_id, options in (
        ("kangaroo_gym/KangarooHop-v1", {}),
        ("kangaroo_gym/KangarooJump-v0", {}),
        ("kangaroo_gym/KangarooTailSit3D-v1", {}),
        ("kangaroo_gym/KangarooJump-v1", {"neutral_tension": "midpoint"}),
    ):
        env = gym.make(env_id, **options)
        base, c = env.unwrapped, ScriptedJump.paper(env)
        edges = [base.neutral_tension, np.full(10, base.min_tension), np.full(10, base.max_tension)]
        tensions = np.concatenate([rng.uniform(base.min_tension - 50.0, base.max_tension + 50.0, (500, 10)), edges])
        for t in tensions:
            np.testing.assert_array_equal(c.tension_to_action(t), base.tension_to_action(t))
        env.close()


def test_raibert_cone_metric_is_the_pseudo_inverse(envs):
    c = RaibertHopper(envs["kangaroo_gym/KangarooHop-v1"])
    rng = np.random.default_rng(4)
    for i in range(300):
        J = rng.normal(0.0, 0.2, (3, 3))
        if i % 10 == 0:
            J[:, 1] = 0.5 * J[:, 0]  # the force torques parallel: a degenerate basis
        a = rng.uniform(0.0, 2.0 * np.pi)
        e = np.array([np.sin(a), 0.0, np.cos(a)])
        e_perp = np.array([e[2], 0.0, -e[0]])
        t_axial, t_across = -J.T @ e, -J.T @ e_perp
        t_moment = np.cross(t_axial, t_across)
        t_moment /= max(np.linalg.norm(t_moment), 1e-9)
        reference = c.cone_weights[:, None] * np.linalg.pinv(np.column_stack([t_axial, t_across, t_moment]))
        np.testing.assert_allclose(
            c._cone_metric(J, e, e_perp), reference, rtol=0.0, atol=1e-12 * np.abs(reference).max()
        )


@pytest.mark.parametrize("name", ["raibert", "hop-cycle"])
def test_a_pickled_or_copied_controller_acts_as_the_original(name):
    """A controller pickled (a worker process) or deep-copied mid-episode goes on with the same actions, bit for
    bit: its kinematics' views into MuJoCo data are bound again on unpickling (they came back as stale copies, and
    the copies' actions differed by up to 2.0 within 150 steps)."""
    import copy
    import pickle

    env = gym.make("kangaroo_gym/KangarooHop-v1")
    controller = make_controller(name, env)
    obs, _ = env.reset(seed=0)
    state = None
    for _ in range(60):
        action, state = controller.predict(obs, state)
        obs, *_ = env.step(action)
    twins = [
        (pickle.loads(pickle.dumps(controller)), copy.deepcopy(state)),
        (copy.deepcopy(controller), copy.deepcopy(state)),
    ]
    for _ in range(150):
        action, state = controller.predict(obs, state)
        for i, (twin, twin_state) in enumerate(twins):
            twin_action, twin_state = twin.predict(obs, twin_state)
            twins[i] = (twin, twin_state)
            np.testing.assert_array_equal(twin_action, action)
        obs, _, terminated, truncated, _ = env.step(action)
        if terminated or truncated:
            break
