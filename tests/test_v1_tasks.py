"""The -v1 tasks: the reward terms every task adds (action_rate, overload), Hop's gait term and gait measure, and
success that an overload or a bounding gait rules out."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import kangaroo_gym  # noqa: F401
from kangaroo_gym import wire_module
from kangaroo_gym.envs import ENV_IDS
from kangaroo_gym.envs.gait import StanceTracker


def _run(tracker: StanceTracker, contacts: str) -> StanceTracker:
    """contacts: one character per control step, 'b' both feet, 'l' / 'r' one, '-' none."""
    for c in contacts:
        tracker.update(c in "bl", c in "br")
    return tracker


def test_stance_tracker_counts_in_phase_and_bounding_stances():
    # the starting stance is not counted; a stance ends when both feet are off
    t = _run(StanceTracker(), "bbbb----bbbb----")
    assert t.stances == 1 and t.in_phase == 1 and t.in_phase_fraction == 1.0
    # bounding: one foot, then the other, a short overlap: 1 of 4 steps with both feet < 0.5
    t = _run(StanceTracker(), "--llbr--")
    assert t.stances == 1 and t.in_phase == 0 and t.in_phase_fraction == 0.0
    # exactly half the stance on both feet counts as in phase (IN_PHASE_OVERLAP = 0.5)
    t = _run(StanceTracker(), "--lbbr--rrbb--")
    assert t.stances == 2 and t.in_phase == 2
    # a stance still going on is not counted yet; none completed: 1.0
    t = _run(StanceTracker(), "--lll")
    assert t.stances == 0 and t.in_phase_fraction == 1.0
    t.reset()
    assert t.stances == 0 and _run(t, "-r-").in_phase_fraction == 0.0


@pytest.mark.parametrize("env_id", ENV_IDS[:3])
def test_v1_reward_is_the_sum_of_its_terms_with_action_rate_and_overload(env_id):
    env = gym.make(env_id)
    base = env.unwrapped
    assert base._reward_names[-2:] == ("action_rate", "overload")
    env.reset(seed=0)
    rng = np.random.default_rng(0)
    prev = base.action_to_tension(np.zeros(10))
    for _ in range(5):
        a = rng.uniform(-1, 1, 10).astype(np.float32)
        _, reward, terminated, truncated, info = env.step(a)
        f = base.action_to_tension(a)
        expected = -base._action_rate_cost_weight * float(np.sum(((f - prev) / wire_module.MAX_TENSION) ** 2))
        assert info["reward_action_rate"] == pytest.approx(expected, rel=1e-9)
        prev = f
        excess = np.maximum(info["wire_tension_peak"] / base.wire_rated_load - 1.0, 0.0)
        assert info["reward_overload"] == pytest.approx(-np.sum(excess), abs=1e-12)
        assert reward == pytest.approx(sum(info[f"reward_{n}"] for n in base._reward_names), rel=1e-12)
        if terminated or truncated:
            break
    # the -v0 ids keep their own terms only
    old = gym.make(env_id.replace("-v1", "-v0")).unwrapped
    assert "action_rate" not in old._reward_names and "overload" not in old._reward_names


def test_an_overload_costs_reward_and_rules_out_success():
    """With a rated load below the standing tensions every step overloads: the cost is paid and no success."""
    env = gym.make("kangaroo_gym/KangarooTailSit-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    base.wire_rated_load = 100.0  # below the standing gastrocnemius' 244 N
    _, _, _, _, info = env.step(np.zeros(10, np.float32))
    assert info["wire_overload"] and base.wire_overloaded
    assert info["reward_overload"] < -1.0  # 244 N / 100 N: 1.4 on each leg
    base.hold_elapsed = 10.0  # as if the sit had been held long enough
    base.peak_contact_force = 0.0
    assert not base._task_success()
    base.wire_overloaded = False
    assert base._task_success()


def test_hop_v1_pays_single_support_and_its_success_needs_the_in_phase_gait():
    env = gym.make("kangaroo_gym/KangarooHop-v1", reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.zeros(10, np.float32))
    assert info["reward_gait"] == 0.0 and info["stance_count"] == 0 and info["in_phase_fraction"] == 1.0
    # a successful-looking episode state: 1 s, on speed, hopping, but bounding
    base.elapsed, base.hop_count, base.fallen = 2.0, 4, False
    base._start_x = base.com_x - 2.0 * base.target_speed
    _run(base._stances, "--llbr--rrbl--")
    assert base._stances.in_phase_fraction == 0.0 and not base._task_success()
    relaxed = gym.make("kangaroo_gym/KangarooHop-v1", gait="any").unwrapped
    relaxed.reset(seed=0)
    relaxed.elapsed, relaxed.hop_count, relaxed.fallen = 2.0, 4, False
    relaxed._start_x = relaxed.com_x - 2.0 * relaxed.target_speed
    _run(relaxed._stances, "--llbr--rrbl--")
    assert relaxed._task_success()
    with pytest.raises(ValueError, match="gait"):
        gym.make("kangaroo_gym/KangarooHop-v1", gait="bound")
    assert gym.make("kangaroo_gym/KangarooHop-v0").unwrapped._gait == "any"


def test_tailsit_v1_starts_settled_on_the_floor():
    """-v1 TailSit settles 0.1 s before the episode: no drop onto the hard floor whatever the policy then does."""
    env = gym.make("kangaroo_gym/KangarooTailSit-v1").unwrapped
    weight = env.body_weight
    for seed in range(5):
        env.reset(seed=seed)
        info = env.step(np.zeros(10, np.float32))[-1]
        assert 0.9 * weight < info["peak_contact_force"] < 1.2 * weight  # standing: one body weight, no impact
    v0 = gym.make("kangaroo_gym/KangarooTailSit-v0").unwrapped
    assert v0._settle_time == 0.0 and env._settle_time == pytest.approx(0.1)


def test_tailsit_v1_contact_force_is_the_control_steps_mean():
    import copy

    import mujoco

    env = gym.make("kangaroo_gym/KangarooTailSit-v1").unwrapped
    env.reset(seed=0)
    action = np.full(10, 0.3, np.float32)
    for _ in range(20):
        env.step(action)
    twin = copy.deepcopy(env)
    env.step(action)
    twin._set_ctrl(np.clip(action.astype(np.float64), -1, 1))
    forces = []
    for _ in range(twin.frame_skip):
        mujoco.mj_step(twin.model, twin.data)
        forces.append(float(twin._sensordata @ twin._touch_weight))
    assert env.step_contact_peak == pytest.approx(np.mean(forces), rel=1e-12)
    assert env.step_contact_peak < max(forces) or np.ptp(forces) == 0.0


def test_jump_lift_record_pays_each_new_ballistic_apex_and_a_fall_takes_it_back():
    """`lift_mode="record"`: each step pays 50 x the rise of the best ballistic apex of the centre of mass so far
    (never negative), so an episode that stays up sums to 50 x (best - start); a fall returns all of it."""
    from kangaroo_gym.controllers import make_controller

    env = gym.make("kangaroo_gym/KangarooJump-v1", lift_mode="record")
    base = env.unwrapped
    g = abs(base.model.opt.gravity[2])

    def apex():
        vz = float(base._com_velocity[2])
        return float(base._com_view[2]) - base.standing_com_height + max(vz, 0.0) ** 2 / (2 * g)

    controller = make_controller("jump-land", env)
    obs, _ = env.reset(seed=1)
    best = start = apex()
    state, paid = None, []
    for _ in range(300):
        action, state = controller.predict(obs, state)
        obs, _, terminated, truncated, info = env.step(action)
        best = max(best, apex())
        paid.append(info["reward_lift"])
        if terminated or truncated:
            break
    assert info["is_success"] and min(paid) >= 0.0
    assert sum(paid) == pytest.approx(50.0 * (best - start), rel=1e-9) and sum(paid) > 2.0

    push = np.zeros(10, np.float32)
    push[[0, 2, 4, 6]] = 0.5  # every extensor at 0.5 for good: a high push that falls
    env.reset(seed=0)
    total = 0.0
    for _ in range(300):
        _, _, terminated, _, info = env.step(push)
        total += info["reward_lift"]
        if terminated:
            break
    assert terminated and total == pytest.approx(0.0, abs=1e-9) and info["reward_lift"] < -1.0
    with pytest.raises(ValueError, match="lift_mode"):
        gym.make("kangaroo_gym/KangarooJump-v1", lift_mode="ballistic")


def test_jump_lift_shaping_is_potential_based_and_rewards_a_push_up():
    """Jump-v1's `lift` term: gamma Phi(s') - Phi(s) with Phi the weighted ballistic apex of the centre of mass.
    With gamma = 1 it telescopes (an episode's sum is Phi(end) - Phi(start), 0 at a fall); a push upwards earns
    on the step it happens; the scripted jump that lands and rests earns about nothing from it in total."""
    env = gym.make("kangaroo_gym/KangarooJump-v1", lift_mode="potential", lift_discount=1.0, overload_forfeit=0.0)
    base = env.unwrapped
    assert "lift" in base._reward_names
    g = abs(base.model.opt.gravity[2])

    def phi():
        vz = float(base._com_velocity[2])
        return 50.0 * (float(base._com_view[2]) - base.standing_com_height + max(vz, 0.0) ** 2 / (2 * g))

    env.reset(seed=0)
    start, total = phi(), 0.0
    extend = np.zeros(10, np.float32)
    extend[[0, 2, 4, 6]] = 1.0  # gluteal_vastus and gastrocnemius of both legs: hip, knee and ankle extension
    _, _, terminated, _, info = env.step(extend)
    assert info["reward_lift"] > 0.1 and base._com_velocity[2] > 0.0  # the push up is paid as it happens
    total += info["reward_lift"]
    for _ in range(299):
        _, _, terminated, truncated, info = env.step(np.zeros(10, np.float32))
        total += info["reward_lift"]
        if terminated or truncated:
            break
    end = 0.0 if terminated else phi()
    assert total == pytest.approx(end - start, abs=1e-9)

    from kangaroo_gym.controllers import make_controller

    env = gym.make("kangaroo_gym/KangarooJump-v1", lift_mode="potential")
    controller = make_controller("jump-land", env)
    obs, _ = env.reset(seed=1)
    state, lift, jump = None, 0.0, 0.0
    for _ in range(300):
        action, state = controller.predict(obs, state)
        obs, _, terminated, truncated, info = env.step(action)
        lift, jump = lift + info["reward_lift"], jump + info["reward_jump"]
        if terminated or truncated:
            break
    # what is left of the shaping is (gamma - 1) x the potential summed over the episode (the rest posture a few mm
    # off the standing centre of mass): small against the jump's pay (0.80 against 4.2 here)
    assert info["is_success"] and jump > 3.0 and abs(lift) < 0.25 * jump
    # -v0 keeps its terms
    assert "lift" not in gym.make("kangaroo_gym/KangarooJump-v0").unwrapped._reward_names


def _tailsit_episode(env, policy: str = "tailsit", seed: int = 0):
    """One TailSit episode of the scripted sit ("tailsit") or of action 0 ("zero"): (each reward term's sum, the
    last info, the tail clearance at the start and at the end, terminated)."""
    from kangaroo_gym.controllers import make_controller

    base = env.unwrapped
    controller = make_controller(policy, env) if policy != "zero" else None
    obs, _ = env.reset(seed=seed)
    start = base.tail_clearance()
    state, totals = None, dict.fromkeys(base._reward_names, 0.0)
    while True:
        action = np.zeros(10, np.float32)
        if controller is not None:
            action, state = controller.predict(obs, state)
        obs, _, terminated, truncated, info = env.step(action)
        for name in totals:
            totals[name] += info[f"reward_{name}"]
        if terminated or truncated:
            return totals, info, start, base.tail_clearance(), terminated


def test_tailsit_v1_pays_sitting_after_a_hard_contact_shrunk_by_the_excess():
    """-v1 has no cliff: with a bound below one body weight every step passes it, yet the scripted sit still earns
    support and still, scaled by 1 / (1 + E)^2 with E the running peak's excess in body weights (-v0: nothing)."""
    bound = 150.0  # N, below the standing robot's 181.5 N
    env = gym.make("kangaroo_gym/KangarooTailSit-v1", max_contact_force=bound)
    totals, info, *_ = _tailsit_episode(env)
    assert totals["support"] > 50.0 and totals["still"] > 50.0 and not info["is_success"]
    base = env.unwrapped
    excess = (info["peak_contact_force"] - bound) / base.body_weight
    nominal = _tailsit_episode(gym.make("kangaroo_gym/KangarooTailSit-v1"))[0]
    assert totals["support"] < nominal["support"] / (1.0 + 0.5 * excess) ** 2  # shrunk, by at least the end's excess
    v0 = gym.make("kangaroo_gym/KangarooTailSit-v0", max_contact_force=bound)
    totals, info, *_ = _tailsit_episode(v0)
    assert totals["support"] == 0.0 and totals["still"] == 0.0  # -v0: the gate


def test_tailsit_v1_approach_pays_the_tail_near_the_floor():
    """`approach` = 0.5 (feet down / 2) (1 - min(c, 0.10 m) / 0.10 m), c the tail's clearance: about 0 standing
    (the tail hangs 0.10 m up), 0.5 in the scripted sit (tail on the floor), never more than `healthy_reward`."""
    from kangaroo_gym.controllers import make_controller

    env = gym.make("kangaroo_gym/KangarooTailSit-v1")
    base = env.unwrapped
    controller = make_controller("tailsit", env)
    obs, _ = env.reset(seed=0)
    assert 0.08 < base.tail_clearance() < 0.11
    state, paid = None, []
    for _ in range(500):
        action, state = controller.predict(obs, state)
        obs, _, terminated, truncated, info = env.step(action)
        near = 1.0 - min(max(base.tail_clearance(), 0.0), 0.10) / 0.10
        assert info["reward_approach"] == pytest.approx(0.25 * base._feet_in_contact() * near, abs=1e-12)
        paid.append(info["reward_approach"])
        if terminated or truncated:
            break
    assert paid[0] < 0.1 and paid[-1] == pytest.approx(0.5, abs=0.01) and max(paid) <= 0.5
    assert info["is_success"]


def test_tailsit_v1_fresh_policy_returns_vary_with_what_it_does():
    """A fresh policy's signal: action 0 (stands about a second, then tips over), gentle noise and rough noise earn distinct returns,
    rough noise less than gentle (the impact, action-rate and overload costs), and the scripted sit far more."""
    env = gym.make("kangaroo_gym/KangarooTailSit-v1")
    rng = np.random.default_rng(0)

    def episode_return(std, seed):
        env.reset(seed=seed)
        total = 0.0
        while True:
            action = np.clip(rng.normal(0.0, std, 10), -1, 1).astype(np.float32) if std else np.zeros(10, np.float32)
            _, reward, terminated, truncated, _ = env.step(action)
            total += reward
            if terminated or truncated:
                return total

    returns = {std: np.mean([episode_return(std, seed) for seed in range(4)]) for std in (0.0, 0.1, 0.6)}
    assert returns[0.1] > returns[0.6] + 5.0 and abs(returns[0.1] - returns[0.0]) > 0.5
    totals, *_ = _tailsit_episode(env)
    assert sum(totals.values()) > 10 * returns[0.0] > 0


def test_jump_overloads_take_back_a_share_of_the_height_pay():
    """Jump-v1's overload forfeit: `jump` and `lift` pay their credit x 1 / (1 + E), E the episode's summed overload
    excess; with `overload_forfeit=0` they are the credit itself. An episode without overloads is not touched."""
    push = np.zeros(10, np.float32)
    push[[0, 2, 4, 6]] = 1.0  # every extensor at full tension from standing: a hard push that overloads

    def episode(**kwargs):
        env = gym.make("kangaroo_gym/KangarooJump-v1", **kwargs)
        env.reset(seed=0)
        height, excess = 0.0, 0.0
        for _ in range(20):  # the push and the rise, before any landing or fall
            _, _, terminated, _, info = env.step(push)
            height += info["reward_jump"] + info["reward_lift"]
            excess += -info["reward_overload"]  # overload_cost_weight 1: the step's excess
            assert not terminated
        return height, excess

    credit, excess = episode(overload_forfeit=0.0)
    assert excess > 0.1 and credit > 1.0  # the push overloads and rises
    paid, excess_again = episode()
    assert excess_again == pytest.approx(excess, rel=1e-12)
    assert paid == pytest.approx(credit / (1.0 + excess), rel=1e-9)
    half, _ = episode(overload_forfeit=0.5)
    assert half == pytest.approx(credit / (1.0 + 0.5 * excess), rel=1e-9)

    from kangaroo_gym.controllers import make_controller

    totals = {}
    for forfeit in (0.0, 1.0):
        env = gym.make("kangaroo_gym/KangarooJump-v1", overload_forfeit=forfeit)
        controller = make_controller("jump-land", env)
        obs, _ = env.reset(seed=1)
        state, total = None, 0.0
        for _ in range(300):
            action, state = controller.predict(obs, state)
            obs, reward, terminated, truncated, info = env.step(action)
            total += reward
            if terminated or truncated:
                break
        assert info["is_success"]
        totals[forfeit] = total
    assert totals[1.0] == totals[0.0]  # the scripted landing jump does not overload: nothing forfeited
    with pytest.raises(ValueError, match="overload_forfeit"):
        gym.make("kangaroo_gym/KangarooJump-v1", overload_forfeit=-1.0)


def test_jump_v1_defaults_record_lift_and_a_stronger_rest():
    v1, v0 = gym.make("kangaroo_gym/KangarooJump-v1").unwrapped, gym.make("kangaroo_gym/KangarooJump-v0").unwrapped
    assert v1._lift_mode == "record" and v1._rest_reward_weight == pytest.approx(0.1)
    assert v0._rest_reward_weight == pytest.approx(0.02)


def test_hop_target_speed_range_draws_a_command_per_episode_from_the_seed():
    env = gym.make("kangaroo_gym/KangarooHop-v1", target_speed_range=(0.5, 1.5))
    u = env.unwrapped
    targets = []
    for seed in range(12):
        obs, info = env.reset(seed=seed)
        assert 0.5 <= u.target_speed <= 1.5
        assert obs[u.obs_index("target_speed")] == pytest.approx(u.target_speed)  # the policy sees its command
        targets.append(u.target_speed)
    assert np.ptp(targets) > 0.5  # spread over the range, not one value
    env.reset(seed=3)
    assert u.target_speed == targets[3]  # from the seed
    _, info = env.reset(seed=3, options={"target_speed": 2.5})  # an explicit command wins
    assert u.target_speed == 2.5
    obs, _, _, _, info = env.step(np.zeros(env.action_space.shape, np.float32))
    assert info["target_speed"] == 2.5
    # the draw comes after the reset noise: the physics of a seed is the same with or without the range
    plain = gym.make("kangaroo_gym/KangarooHop-v1")
    plain.reset(seed=3)
    env.reset(seed=3)
    np.testing.assert_array_equal(plain.unwrapped.data.qpos, u.data.qpos)
    for bad, error in (((1.5, 0.5), ValueError), ((0.0, 5.0), ValueError), (1.0, TypeError)):
        with pytest.raises(error, match="target_speed_range"):
            gym.make("kangaroo_gym/KangarooHop-v1", target_speed_range=bad)
