"""The evaluation harness: metric definitions on synthetic episodes with known answers, and a short real run."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from evaluation import evaluate as ev  # importable from the repository root (pyproject: pytest pythonpath ".")
from kangaroo_gym.metrics import EpisodeRecorder, count_hops, summarize


def test_count_hops_of_a_synthetic_contact_series():
    dt = 0.01
    # stance 0.2 s, then 3 hops of 0.3 s flight with 0.2 s stance, a 0.03 s flicker (too short to count), and a
    # flight still going at the end (does not count: no touchdown yet).
    pattern = [False] * 20
    for _ in range(3):
        pattern += [True] * 30 + [False] * 20
    pattern += [True] * 3 + [False] * 5 + [True] * 40
    assert count_hops(np.array(pattern), dt, min_flight_time=0.05) == 3
    assert count_hops(np.array(pattern), dt, min_flight_time=0.02) == 4
    assert count_hops(np.zeros(50, bool), dt) == 0


def _hop_info(speed, power, hops, tension=100.0, success=False):
    return {
        "forward_speed": speed,
        "electrical_power": power,
        "hop_count": hops,
        "target_speed": 1.5,
        "cost_of_transport": 0.7,
        "wire_tension": np.full(10, tension),
        "is_success": success,
    }


def test_hop_metrics_of_a_synthetic_episode():
    dt = 0.01
    rec = EpisodeRecorder(dt)
    for k in range(100):  # 1 s at 1.0 m/s for half, 2.0 m/s for the other half: mean 1.5 = the target
        rec.add(
            1.0,
            _hop_info(1.0 if k < 50 else 2.0, -50.0 if k % 2 else 100.0, k // 25, tension=100.0 + k, success=k == 99),
        )
    m = rec.metrics()
    assert m["return"] == pytest.approx(100.0)
    assert m["length"] == 100 and m["duration_s"] == pytest.approx(1.0)
    assert m["success"] == 1.0 and m["fell"] == 0.0
    assert m["hop_count"] == 3 and m["hop_rate_per_s"] == pytest.approx(3.0)
    assert m["mean_speed_m_s"] == pytest.approx(1.5) and m["speed_error_m_s"] == pytest.approx(0.0, abs=1e-12)
    assert m["electrical_energy_J"] == pytest.approx(50 * 100.0 * dt)  # regeneration not credited
    assert m["peak_wire_tension_measured_N"] == pytest.approx(199.0)
    assert m["cost_of_transport"] == pytest.approx(0.7)


def test_wire_push_impulse_counts_only_negative_delivered_tension():
    dt = 0.01
    rec = EpisodeRecorder(dt)
    for k in range(10):  # one wire at -200 N for 3 steps, another at -50 N for 1; the rest pull (ignored)
        tension = np.full(10, 150.0)
        if k < 3:
            tension[3] = -200.0
        if k == 5:
            tension[7] = -50.0
        rec.add(0.0, _hop_info(1.0, 0.0, 0) | {"wire_tension": tension})
    assert rec.metrics()["wire_push_impulse_Ns"] == pytest.approx((3 * 200.0 + 50.0) * dt)
    rec = EpisodeRecorder(dt)
    rec.add(0.0, _hop_info(1.0, 0.0, 0, tension=0.0))
    assert rec.metrics()["wire_push_impulse_Ns"] == 0.0


def test_jump_and_tailsit_metrics():
    dt = 0.01
    rec = EpisodeRecorder(dt)
    for apex in (0.0, 0.05, 0.12, 0.12, 0.12):
        rec.add(0.0, {"apex_height": apex, "flight_time": 0.2, "is_success": False}, terminated=apex > 0.1)
    m = rec.metrics()
    assert m["apex_height_m"] == pytest.approx(0.12) and m["fell"] == 1.0
    rec = EpisodeRecorder(dt, hold=0.5)
    for k in range(100):  # tail load 0 for 0.5 s, then 0.3: the last 0.5 s average 0.3
        rec.add(0.0, {"tail_load_fraction": 0.0 if k < 50 else 0.3, "peak_contact_force": 250.0})
    m = rec.metrics()
    assert m["tail_load_fraction"] == pytest.approx(0.3) and m["peak_contact_force_N"] == 250.0


def test_the_recorder_takes_the_task_from_the_env_id_or_else_from_the_infos():
    infos = [_hop_info(1.0 + 0.01 * k, 10.0, k // 20) for k in range(50)]
    by_id, by_info = EpisodeRecorder(0.01, task="kangaroo_gym/KangarooHop3D-v1"), EpisodeRecorder(0.01)
    for info in infos:
        by_id.add(1.0, info)
        by_info.add(1.0, info)
    assert by_id.task.name == "KangarooHop" and by_info.task is None
    assert by_id.metrics() == by_info.metrics() and "speed_error_m_s" in by_id.metrics()
    # An id names the task even when the infos would say another (the registry decides, not the info keys).
    rec = EpisodeRecorder(0.01, task="kangaroo_gym/KangarooJump-v1")
    rec.add(0.0, {"apex_height": 0.1, "hop_count": 3})
    assert "apex_height_m" in rec.metrics() and "hop_count" not in rec.metrics()


def test_the_harness_table_shows_the_metrics_of_the_registry_task():
    from kangaroo_gym.metrics import COMMON_METRICS
    from kangaroo_gym.tasks import TASKS

    episode = {"policy": "p", "return": 1.0, "tail_load_fraction": 0.3}
    table = ev.format_table(
        {"env": "kangaroo_gym/KangarooTailSit-v1", "episodes": [episode], "summary": {"p": summarize([episode])}}
    )
    rows = [line.split()[0] for line in table.splitlines()[2:]]
    assert rows == list(COMMON_METRICS) + list(TASKS["KangarooTailSit"].metrics)


def test_json_default_writes_numpy_values():
    from kangaroo_gym.metrics import json_default

    assert json.loads(
        json.dumps({"a": np.float32(0.5), "b": np.arange(3), "c": np.int64(2)}, default=json_default)
    ) == {"a": 0.5, "b": [0, 1, 2], "c": 2}
    with pytest.raises(TypeError, match="not JSON serialisable"):
        json.dumps({"a": object()}, default=json_default)


def test_summarize_skips_non_finite_values():
    s = summarize([{"a": 1.0, "b": math.inf}, {"a": 3.0, "b": 2.0}])
    assert s["a"]["mean"] == pytest.approx(2.0) and s["a"]["std"] == pytest.approx(1.0)
    assert s["b"]["mean"] == pytest.approx(2.0) and s["b"]["n"] == 1


def test_short_harness_run(tmp_path, capsys):
    """Two policies, two episodes of the Jump task through the command line: table, JSON and plot."""
    out = tmp_path / "r.json"
    results = ev.main(
        [
            "--env",
            "kangaroo_gym/KangarooJump-v1",
            "--policy",
            "jump-paper",
            "pretension",
            "--episodes",
            "2",
            "--seed",
            "3",
            "--json",
            str(out),
            "--plot",
            str(tmp_path),
            "--no-progress",
        ]
    )
    text = capsys.readouterr().out
    assert "apex_height_m" in text and "jump-paper" in text and "pretension" in text
    data = json.loads(out.read_text())
    assert set(data) >= {"episodes", "summary"}
    assert [e["seed"] for e in data["episodes"]] == [3, 4, 3, 4]
    assert set(data["summary"]) == {"jump-paper", "pretension"}
    # The paper's push lifts the torso; doing nothing does not.
    assert data["summary"]["jump-paper"]["apex_height_m"]["mean"] > 0.03
    # (-v1: the legs spring 1.9 mm when the standing tensions of the reset drop to the pretension)
    assert data["summary"]["pretension"]["apex_height_m"]["mean"] < 0.005
    assert data["summary"]["jump-paper"]["peak_wire_tension_measured_N"]["mean"] > 100.0
    assert (tmp_path / "kangaroo_gym_KangarooJump-v1__jump-paper.png").stat().st_size > 10_000
    assert results["summary"] == data["summary"]


def test_unknown_policy_is_rejected():
    import gymnasium as gym

    env = gym.make("kangaroo_gym/KangarooJump-v1")
    with pytest.raises(ValueError, match="unknown policy"):
        ev.load_policy("no-such-policy", env)
    with pytest.raises(FileNotFoundError, match="no SB3 model file at runs/missing/final_model.zip$"):
        ev.load_policy("runs/missing/final_model.zip", env)  # a missing .zip is named as given


def test_sb3_zip_with_vecnormalize_statistics(tmp_path):
    """A stable-baselines3 model and the VecNormalize statistics saved next to it load and run through the harness."""
    pytest.importorskip("stable_baselines3")
    import gymnasium as gym
    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

    venv = VecNormalize(DummyVecEnv([lambda: gym.make("kangaroo_gym/KangarooJump-v1")]))
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=32, n_epochs=1, device="cpu", seed=0)
    model.learn(32)
    path = tmp_path / "ppo_jump.zip"
    model.save(path)
    venv.save(tmp_path / "ppo_jump_vecnormalize.pkl")

    env = gym.make("kangaroo_gym/KangarooJump-v1")
    policy = ev.load_policy(str(path), env)
    assert type(policy.model).__name__ == "PPO" and policy.normalizer is not None
    assert not policy.normalizer.training
    obs, _ = env.reset(seed=0)
    expected, _ = model.predict(venv.normalize_obs(obs), deterministic=True)
    action, _ = policy.predict(obs)
    np.testing.assert_allclose(action, expected)
    results = ev.evaluate("kangaroo_gym/KangarooJump-v1", [str(path)], episodes=1, progress=False)
    assert results["summary"][ev.policy_label(str(path))]["length"]["mean"] > 0


def test_policy_labels_name_model_files_by_their_place_and_stay_unique():
    from evaluation.evaluate import policy_label

    assert policy_label("raibert") == "raibert"
    assert policy_label("results/ppo/KangarooHop-v1/best/final_model.zip") == "ppo/KangarooHop-v1/best"
    assert policy_label("runs/x/eval/best_model.zip") == "x/eval/best_model"
    assert policy_label("model.zip") == "model"
    assert policy_label("raibert", ["raibert"]) == "raibert#2"
    assert policy_label("a/b.zip", ["a/b", "a/b#2"]) == "a/b#3"


def test_video_is_filmed_in_real_time_at_the_video_rate_and_ends_on_the_last_step():
    import gymnasium as gym

    assert ev.video_stride(0.01) == 4 and ev.video_stride(0.04) == 1  # 100 Hz -> every 4th step (25 fps)
    env = gym.make("kangaroo_gym/KangarooJump-v1", render_mode="rgb_array", width=64, height=48)
    metrics, _, frames = ev.run_episode(env, ev.load_policy("pretension", env), seed=0, render=True)
    steps = int(metrics["length"])
    # the reset frame, every 4th step, and the last step (filmed even off the stride)
    assert len(frames) == 1 + steps // 4 + (1 if steps % 4 else 0)
    assert frames[-1].shape == (48, 64, 3)
    env.close()


def test_leaderboard_evaluates_a_run_with_its_dynamics_keywords_only(tmp_path):
    """A run trained on slack wires is scored on slack wires; a reward keyword does not change the scoring env."""
    import yaml

    from evaluation.leaderboard import run_dynamics

    run = tmp_path / "seed1"
    run.mkdir()
    (run / "config.yml").write_text(yaml.safe_dump({"env_kwargs": {"slack_wires": True, "impact_cost_weight": 4.0}}))
    assert run_dynamics(run) == {"slack_wires": True}
    (run / "config.yml").write_text(yaml.safe_dump({"env_kwargs": {}}))
    assert run_dynamics(run) == {}
    assert run_dynamics(tmp_path / "missing") == {}
