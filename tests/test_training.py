"""Tests of training/ (issue 6): hyperparameter files, a smoke training per algorithm that saves, loads and
evaluates, resuming after SIGINT/SIGTERM and kill -9, and the rl-baselines3-zoo on the same files.

Tiny networks and a few hundred steps through command-line overrides; about a minute on 2 cores.
"""

from __future__ import annotations

import csv
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")
yaml = pytest.importorskip("yaml")

ROOT = Path(__file__).resolve().parents[1]
# training/ and evaluation/ are top-level folders of the repository, importable from it whatever pytest's rootdir
# handling (pyproject has no ``pythonpath`` setting).
sys.path.insert(0, str(ROOT))

import train_cli  # noqa: E402  (tests/train_cli.py)
from stable_baselines3 import PPO, SAC  # noqa: E402
from tensorboard.backend.event_processing.event_accumulator import EventAccumulator  # noqa: E402

from training.callbacks import latest_checkpoint  # noqa: E402
from training.config import default_conf_file, load_hyperparams, parse_overrides, preprocess  # noqa: E402
from training.train import train  # noqa: E402

PLANAR = ("kangaroo_gym/KangarooJump-v1", "kangaroo_gym/KangarooHop-v1", "kangaroo_gym/KangarooTailSit-v1")
HOP, JUMP = PLANAR[1], PLANAR[0]
TINY = {
    "ppo": ["n_steps:128", "batch_size:64", "n_epochs:2", "policy_kwargs:dict(net_arch=[16])"],
    # train_freq 1 (sac.yml has 4): the resume test counts steps exactly, which a 4-step rollout would round up
    "sac": [
        "learning_starts:100",
        "train_freq:1",
        "batch_size:32",
        "buffer_size:5000",
        "policy_kwargs:dict(net_arch=[16])",
    ],
}
QUIET = train_cli.QUIET
_env = train_cli.env  # the repository on the path of every subprocess (and of SubprocVecEnv workers)


def _only_run(runs_dir: Path) -> Path:
    (run_dir,) = runs_dir.iterdir()
    return run_dir


def _sessions(run_dir: Path) -> list[dict[str, str]]:
    with (run_dir / "sessions.csv").open() as f:
        return list(csv.DictReader(f))


def _scalars(tb_dir: Path) -> dict[str, list[tuple[int, float]]]:
    acc = EventAccumulator(str(tb_dir))
    acc.Reload()
    return {tag: [(e.step, e.value) for e in acc.Scalars(tag)] for tag in acc.Tags()["scalars"]}


# -- hyperparameter files --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_hyperparameter_files_cover_the_planar_tasks(algo):
    raw = yaml.safe_load(default_conf_file(algo).read_text())
    assert "kangaroo-defaults" in raw  # the shared anchor
    for env_id in PLANAR:
        hp = load_hyperparams(default_conf_file(algo), env_id)
        assert isinstance(hp["n_timesteps"], float) and hp["n_timesteps"] > 0  # !!float 1e6 style
        assert hp["policy"] == "MlpPolicy" and hp["normalize"]
        assert isinstance(hp["policy_kwargs"], str)  # the zoo's string form
        exp = preprocess(hp)
        assert exp.normalize and exp.n_envs >= 1
        assert "info_keywords" in exp.monitor_kwargs and exp.callbacks
        cls = {"ppo": PPO, "sac": SAC}[algo]
        # every remaining key is a constructor argument of the algorithm
        assert set(exp.model_kwargs) <= set(cls.__init__.__code__.co_varnames)


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_a_task_without_its_own_entry_trains_on_the_defaults_and_the_registry_keywords(algo):
    """The entries of the hyperparameter files (written out for rl-baselines3-zoo, which looks env ids up) are the
    defaults with the Monitor keywords of the task registry: a new task needs no entry for training.train."""
    from kangaroo_gym.envs import ENV_IDS, ENV_IDS_V0
    from kangaroo_gym.tasks import task_of

    conf = default_conf_file(algo)
    raw = yaml.safe_load(conf.read_text())
    for env_id in ENV_IDS:  # every current id has its entry, the one the fallback would give
        assert env_id in raw
        fallback = {
            **raw["kangaroo-defaults"],
            "monitor_kwargs": f"dict(info_keywords={task_of(env_id).info_keywords!r})",
        }
        assert load_hyperparams(conf, env_id) == fallback
    assert ENV_IDS_V0[2] not in raw
    assert (
        preprocess(load_hyperparams(conf, ENV_IDS_V0[2])).monitor_kwargs["info_keywords"]
        == task_of(ENV_IDS_V0[2]).info_keywords
    )
    with pytest.raises(KeyError, match="has no entry for 'Hopper-v5'"):
        load_hyperparams(conf, "Hopper-v5")


def test_command_line_overrides():
    assert parse_overrides(
        [
            "learning_rate:3e-4",
            "n_steps:512",
            "normalize:False",
            "learning_rate:lin_1e-3",
            "policy_kwargs:dict(net_arch=[64, 64])",
            "train_freq:[1, 'episode']",
        ]
    ) == {
        "learning_rate": "lin_1e-3",
        "n_steps": 512,
        "normalize": False,
        "policy_kwargs": "dict(net_arch=[64, 64])",
        "train_freq": [1, "episode"],
    }
    exp = preprocess(
        {
            "policy": "MlpPolicy",
            "n_timesteps": 1e3,
            "learning_rate": "lin_1e-3",
            "gamma": 0.9,
            "normalize": "dict(norm_obs=True, norm_reward=False)",
            "policy_kwargs": "dict(net_arch=[8])",
        }
    )
    assert exp.model_kwargs["learning_rate"](0.5) == pytest.approx(5e-4)
    assert exp.normalize_kwargs == {"norm_obs": True, "norm_reward": False, "gamma": 0.9}
    assert exp.model_kwargs["policy_kwargs"] == {"net_arch": [8]}


# -- smoke training: save, load, evaluate ----------------------------------------------------------------------------


@pytest.mark.parametrize("algo,env_id", [("ppo", HOP), ("sac", JUMP)])
def test_smoke_training_saves_loads_and_evaluates(algo, env_id, tmp_path):
    from evaluation.evaluate import evaluate, policy_label
    from evaluation.leaderboard import format_markdown, run_task
    from training.publish import publish

    # 500 steps: SB3's off-policy algorithms log rollout/ep_rew_mean every 4th episode, and random tensions keep the
    # -v1 robot standing for 75 steps on average (measured, Jump, 10 episodes)
    run_dir = train(
        [
            "--algo",
            algo,
            "--env",
            env_id,
            "--seed",
            "3",
            "--n-timesteps",
            "500",
            "--save-freq",
            "128",
            "--eval-freq",
            "256",
            "--n-eval-episodes",
            "1",
            "--runs-dir",
            str(tmp_path),
            "--hyperparams",
            *TINY[algo],
            *QUIET,
        ]
    )
    assert run_dir.name.startswith(f"{env_id.replace('/', '_')}__{algo}__3__")
    config = yaml.safe_load((run_dir / "config.yml").read_text())
    assert (
        config["hyperparams"]["n_timesteps"] == 500 and config["hyperparams"]["policy_kwargs"] == "dict(net_arch=[16])"
    )
    assert yaml.safe_load((run_dir / "hyperparams.yml").read_text()) == {env_id: config["hyperparams"]}
    for name in (
        "final_model.zip",
        "vecnormalize.pkl",
        "eval/best_model.zip",
        "eval/best_model_vecnormalize.pkl",
        "eval/evaluations.npz",
        "monitor/0.monitor.csv",
    ):
        assert (run_dir / name).exists(), name
    step, paths = latest_checkpoint(run_dir / "checkpoints", True, algo == "sac")
    assert step >= 500
    assert _sessions(run_dir)[0]["status"] == "finished"

    scalars = _scalars(run_dir / "tb")
    assert "rollout/ep_rew_mean" in scalars and "rollout/success_rate" in scalars
    assert "eval/success_rate" in scalars and "eval/return" in scalars
    assert "rollout/ep_reward_ctrl" in scalars and "rollout/peak_wire_tension_measured_N" in scalars
    assert ("rollout/apex_height_m" if algo == "sac" else "rollout/hop_count") in scalars

    model = {"ppo": PPO, "sac": SAC}[algo].load(run_dir / "final_model.zip", device="cpu")
    assert model.num_timesteps >= 500
    # the evaluation harness finds vecnormalize.pkl next to the model
    results = evaluate(env_id, [str(run_dir / "final_model.zip")], episodes=1, progress=False)
    summary = results["summary"][policy_label(str(run_dir / "final_model.zip"))]
    assert summary["length"]["mean"] >= 1 and "success" in summary

    # published without its checkpoints, then on the leaderboard (pooled over its one seed, named best)
    dest = publish(run_dir, tmp_path / "results")
    assert dest == tmp_path / "results" / algo / env_id.split("/")[-1] / "seed3"
    assert (dest / "final_model.zip").exists() and (dest / "vecnormalize.pkl").exists()
    assert (dest / "config.yml").exists() and not (dest / "checkpoints").exists()
    # the learning curve as a small CSV instead of TensorBoard's event files and the Monitor CSVs
    assert not (dest / "tb").exists() and not (dest / "monitor").exists() and not (dest / "hyperparams.yml").exists()
    with (dest / "curve.csv").open() as f:
        curve = list(csv.DictReader(f))
    evaluations = np.load(run_dir / "eval" / "evaluations.npz")
    assert [float(r["timesteps"]) for r in curve] == [float(t) for t in evaluations["timesteps"]]
    assert [float(r["eval_return"]) for r in curve] == pytest.approx(list(evaluations["return"]), rel=1e-5)
    assert {"eval_success_rate", "rollout_ep_rew_mean", "rollout_success_rate"} <= set(curve[0])
    with pytest.raises(ValueError, match="exists"):
        publish(run_dir, tmp_path / "results")
    task = {HOP: "Hop", JUMP: "Jump"}[env_id]
    board = run_task(task, tmp_path / "results", episodes=2, seed=5, progress=False, baselines=(), randomized=True)
    entry = board["entries"][algo]
    assert entry["kind"] == "learned" and entry["n_seeds"] == 1 and entry["n_episodes"] == 2
    assert entry["best_seed"] == "seed3" and set(entry["per_seed"]) == {"seed3"}
    # the same seeds again on randomized robots (issue 24): other robots, other episodes, their own column
    rand = entry["randomized"]
    assert rand["env_kwargs"] == {"randomize": True} and rand["n_episodes"] == 2
    assert [e["return"] for e in rand["episodes"]] != [e["return"] for e in entry["episodes"]]
    table = format_markdown({"tasks": {task: board}})
    assert f"| {task} | {algo} (learned) | 1 × 2 |" in table and "success, randomized robot" in table

    from training.plot_curves import main as plot_curves
    from training.plot_curves import read_curve

    # from the published curve.csv and from the run directory (its evaluation history, Monitor CSV and, for a tag
    # these do not hold, TensorBoard)
    for where in (tmp_path / "results", run_dir):
        pngs = plot_curves([str(where), "--out", str(tmp_path / "curves"), "--tag", "eval/return"])
        assert [p.name for p in pngs] == [f"{env_id.split('/')[-1]}.png"]
    curve = read_curve(run_dir, ("eval/return", "rollout/ep_reward_ctrl"))
    assert set(curve) == {"eval/return", "rollout/ep_reward_ctrl"}


def test_a_model_trained_through_an_env_wrapper_is_published_and_evaluated_inside_it(tmp_path):
    """The joint-torque action space: the run's env_wrapper names its leaderboard entry and wraps the harness's env."""
    import gymnasium as gym

    from evaluation.evaluate import evaluate, policy_label, run_config, wrap_for_model
    from kangaroo_gym.envs import JointTorqueAction
    from training.publish import publish, run_label

    wrapper = "kangaroo_gym.envs.wrappers.JointTorqueAction"
    run_dir = train(
        [
            "--algo",
            "ppo",
            "--env",
            JUMP,
            "--seed",
            "4",
            "--n-timesteps",
            "128",
            "--save-freq",
            "128",
            "--eval-freq",
            "10000",
            "--runs-dir",
            str(tmp_path),
            "--hyperparams",
            *TINY["ppo"],
            f"env_wrapper:{wrapper}",
            *QUIET,
        ]
    )
    model = PPO.load(run_dir / "final_model.zip", device="cpu")
    assert model.action_space.shape == (8,)  # six joint torques, two tail tensions

    dest = publish(run_dir, tmp_path / "results")
    assert run_label(run_config(dest / "final_model.zip")) == "ppo-jointtorqueaction"
    assert dest == tmp_path / "results" / "ppo-jointtorqueaction" / "KangarooJump-v1" / "seed4"
    assert run_label({"algo": "sac", "hyperparams": {}}) == "sac"
    assert run_label({"algo": "sac", "hyperparams": {}, "env_kwargs": {}}) == "sac"
    # a run trained on another reward gets its own entry, never pooled with the default-reward runs
    assert (
        run_label({"algo": "ppo", "hyperparams": {}, "env_kwargs": {"impact_cost_weight": 4.0, "hold_time": 0.5}})
        == "ppo-hold_time0.5-impact_cost_weight4.0"
    )
    start = {"start_states": "runs/start_states/hop-v1-raibert.npz", "overload_cost_weight": 10.0}
    assert (
        run_label({"algo": "sac", "hyperparams": {}, "env_kwargs": start})
        == "sac-overload_cost_weight10.0-startstates_hop_v1_raibert"
    )
    wrapped = wrap_for_model(gym.make(JUMP), dest / "final_model.zip")
    assert isinstance(wrapped, JointTorqueAction) and wrapped.action_space == model.action_space
    # a model trained on the bare env is not wrapped
    assert not isinstance(wrap_for_model(gym.make(JUMP), tmp_path / "no_run" / "model.zip"), JointTorqueAction)

    results = evaluate(JUMP, [str(dest / "final_model.zip")], episodes=1, progress=False)  # 8-d actions accepted
    assert results["summary"][policy_label(str(dest / "final_model.zip"))]["length"]["mean"] >= 1


# -- interruption and resume -----------------------------------------------------------------------------------------


def _wait_for_checkpoint(proc: subprocess.Popen, runs_dir: Path, timeout: float = 90.0) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if proc.poll() is not None:
            pytest.fail(f"training ended before its first checkpoint:\n{proc.stdout.read()}")
        if any(runs_dir.glob("*/checkpoints/rl_model_*_steps.zip")):
            return
        time.sleep(0.2)
    proc.kill()
    pytest.fail("no checkpoint in time")


def test_resume_after_ctrl_c_continues_steps_schedule_and_logs(tmp_path):
    """PPO with 2 SubprocVecEnv workers; SIGINT to the whole process group, as Ctrl-C in a terminal."""
    total = 3000
    proc = train_cli.start(
        [
            "--algo",
            "ppo",
            "--env",
            HOP,
            "--n-envs",
            "2",
            "--n-timesteps",
            str(total),
            "--save-freq",
            "256",
            "--eval-freq",
            "0",
            "--runs-dir",
            str(tmp_path),
            "--hyperparams",
            *TINY["ppo"],
            "learning_rate:lin_1e-3",
        ]
    )
    _wait_for_checkpoint(proc, tmp_path)
    os.killpg(proc.pid, signal.SIGINT)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGINT, out
    run_dir = _only_run(tmp_path)
    (first,) = _sessions(run_dir)
    stopped = int(first["end_step"])
    assert first["status"] == "interrupted (SIGINT)" and 0 < stopped < total
    assert latest_checkpoint(run_dir / "checkpoints", True, False)[0] == stopped
    monitor_rows = len((run_dir / "monitor" / "0.monitor.csv").read_text().splitlines())

    train_cli.resume(run_dir)
    second = _sessions(run_dir)[1]
    assert int(second["start_step"]) == stopped and second["status"] == "finished"
    model = PPO.load(run_dir / "final_model.zip", device="cpu")
    assert total <= model.num_timesteps < total + 256  # continued to the budget, not restarted
    assert int(second["end_step"]) == model.num_timesteps

    # TensorBoard: one directory, one event file per session, steps continuing; lr schedule not restarted
    assert len(list((run_dir / "tb").glob("events.out.tfevents.*"))) == 2
    scalars = _scalars(run_dir / "tb")
    steps = (
        [s for s, _ in scalars["time/total_timesteps"]]
        if "time/total_timesteps" in scalars
        else [s for s, _ in scalars["rollout/ep_rew_mean"]]
    )
    assert min(steps) <= stopped < max(steps) and max(steps) >= total
    lr = sorted(scalars["train/learning_rate"], key=lambda point: point[0])  # stable: log order within a step
    after = [v for s, v in lr if s > stopped]
    assert after and after[0] < 1e-3 * (1 - stopped / total) + 1e-9
    assert all(a >= b for (_, a), (_, b) in zip(lr, lr[1:]))
    # the monitor files were appended to, under their single header
    lines = (run_dir / "monitor" / "0.monitor.csv").read_text().splitlines()
    assert len(lines) > monitor_rows and sum(line.startswith("r,l,t") for line in lines) == 1


def test_a_killed_session_keeps_its_row_and_the_resume_marks_it(tmp_path):
    """kill -9 (no clean stop, as at the end of a machine session): sessions.csv still holds the session's steps
    and wall time up to its last checkpoint, and the resumed session marks it killed and starts where it ended."""
    total = 4000
    proc = train_cli.start(
        [
            "--algo",
            "ppo",
            "--env",
            JUMP,
            "--n-timesteps",
            str(total),
            "--save-freq",
            "512",
            "--eval-freq",
            "0",
            "--runs-dir",
            str(tmp_path),
            "--hyperparams",
            *TINY["ppo"],
        ]
    )
    deadline = time.monotonic() + 90
    while time.monotonic() < deadline and proc.poll() is None:
        runs = list(tmp_path.glob("*/sessions.csv"))
        if runs and int(_sessions(runs[0].parent)[-1]["end_step"]) > 0:
            break
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.communicate(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    run_dir = _only_run(tmp_path)
    (first,) = _sessions(run_dir)
    assert first["status"] == "running" and 0 < int(first["end_step"]) < total and float(first["wall_time_s"]) > 0
    train_cli.resume(run_dir)
    first, second = _sessions(run_dir)
    assert first["status"].startswith("killed")
    assert int(second["start_step"]) >= int(first["end_step"]) and second["status"] == "finished"
    assert int(second["end_step"]) >= total


def test_resume_after_sigterm_restores_the_replay_buffer(tmp_path):
    total = 1000
    proc = train_cli.start(
        [
            "--algo",
            "sac",
            "--env",
            JUMP,
            "--n-timesteps",
            str(total),
            "--save-freq",
            "200",
            "--eval-freq",
            "0",
            "--runs-dir",
            str(tmp_path),
            "--hyperparams",
            *TINY["sac"],
        ]
    )
    _wait_for_checkpoint(proc, tmp_path)
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 128 + signal.SIGTERM, out
    run_dir = _only_run(tmp_path)
    stopped = int(_sessions(run_dir)[0]["end_step"])
    assert 0 < stopped < total

    train_cli.resume(run_dir)
    step, paths = latest_checkpoint(run_dir / "checkpoints", True, True)
    assert step == total
    with paths["replay_buffer"].open("rb") as f:
        buffer = pickle.load(f)
    # The first session's transitions were kept: all but the step the stop happened on (SB3 leaves a callback's
    # stop before storing that step's transition).
    assert buffer.size() == total - 1
    # only the newest replay buffer is kept on disk
    assert len(list((run_dir / "checkpoints").glob("*replay_buffer*"))) == 1


# -- rl-baselines3-zoo -----------------------------------------------------------------------------------------------


def _vecnormalize_settings(path: Path) -> dict:
    with path.open("rb") as f:
        vn = pickle.load(f)
    return {k: getattr(vn, k) for k in ("norm_obs", "norm_reward", "gamma", "clip_obs", "clip_reward", "epsilon")}


@pytest.mark.parametrize("algo", ["ppo", "sac"])
def test_rl_zoo_trains_the_same_thing(algo, tmp_path):
    pytest.importorskip("rl_zoo3")
    steps = "256"
    zoo = subprocess.run(
        [
            sys.executable,
            "-m",
            "rl_zoo3.train",
            "--algo",
            algo,
            "--env",
            HOP,
            "--gym-packages",
            "kangaroo_gym",
            "--conf-file",
            f"training/hyperparams/{algo}.yml",
            "-n",
            steps,
            "--seed",
            "1",
            "--num-threads",
            "1",
            "--log-folder",
            str(tmp_path / "zoo"),
            "-tb",
            str(tmp_path / "zoo_tb"),
            "--eval-freq",
            "-1",
            "--verbose",
            "0",
            "-params",
            *TINY[algo],
        ],
        cwd=ROOT,
        env=_env(),
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert zoo.returncode == 0, zoo.stdout[-3000:] + zoo.stderr[-3000:]
    (zoo_dir,) = (tmp_path / "zoo" / algo).iterdir()
    zoo_model = zoo_dir / "kangaroo_gym-KangarooHop-v1.zip"
    assert zoo_model.exists()

    run_dir = train(
        [
            "--algo",
            algo,
            "--env",
            HOP,
            "--n-timesteps",
            steps,
            "--eval-freq",
            "0",
            "--seed",
            "1",
            "--runs-dir",
            str(tmp_path / "runs"),
            "--hyperparams",
            *TINY[algo],
            *QUIET,
        ]
    )
    cls = {"ppo": PPO, "sac": SAC}[algo]
    ours, theirs = cls.load(run_dir / "final_model.zip", device="cpu"), cls.load(zoo_model, device="cpu")
    keys = {
        "ppo": (
            "n_steps",
            "batch_size",
            "n_epochs",
            "gamma",
            "gae_lambda",
            "ent_coef",
            "vf_coef",
            "max_grad_norm",
            "n_envs",
        ),
        "sac": (
            "buffer_size",
            "batch_size",
            "learning_starts",
            "gamma",
            "tau",
            "gradient_steps",
            "target_update_interval",
            "n_envs",
        ),
    }[algo]
    for key in keys:
        assert getattr(ours, key) == getattr(theirs, key), key
    if algo == "sac":
        assert ours.train_freq == theirs.train_freq and ours.ent_coef == theirs.ent_coef
    else:
        assert ours.clip_range(0.5) == theirs.clip_range(0.5)
    for progress in (1.0, 0.5, 0.1):
        assert ours.lr_schedule(progress) == pytest.approx(theirs.lr_schedule(progress))
    assert {k: v.shape for k, v in ours.policy.state_dict().items()} == {
        k: v.shape for k, v in theirs.policy.state_dict().items()
    }
    assert ours.policy_kwargs == theirs.policy_kwargs
    assert _vecnormalize_settings(run_dir / "vecnormalize.pkl") == _vecnormalize_settings(
        zoo_dir / "kangaroo_gym-KangarooHop-v1" / "vecnormalize.pkl"
    )
    # the zoo logs the reward terms too, through the callback named in the YAML
    (zoo_tb,) = (tmp_path / "zoo_tb").glob("*/*")
    if algo == "ppo":  # SAC logs episodes only every 4 episodes: too few in 256 steps to be sure
        assert "rollout/ep_reward_forward" in _scalars(zoo_tb)


def test_publish_refuses_what_it_cannot_publish(tmp_path):
    from training.publish import publish

    with pytest.raises(ValueError, match="not a run directory"):
        publish(tmp_path, tmp_path / "results")
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yml").write_text("algo: ppo\nenv: kangaroo_gym/KangarooHop-v1\nseed: 2\n")
    (run / "sessions.csv").write_text(
        "started_utc,ended_utc,start_step,end_step,wall_time_s,status\na,b,0,4096,10.0,interrupted\n"
    )
    with pytest.raises(ValueError, match="has not finished"):
        publish(run, tmp_path / "results")
    with pytest.raises(ValueError, match="no final_model.zip"):
        publish(run, tmp_path / "results", allow_unfinished=True)


def test_the_published_curve_is_the_evaluation_history_and_the_monitors_running_means(tmp_path):
    """curve.csv: a row per evaluation; the rollout columns average the last 100 training episodes ended by then."""
    from training.plot_curves import read_curve
    from training.publish import ROLLOUT_WINDOW, publish

    run = tmp_path / "run"
    (run / "eval").mkdir(parents=True)
    (run / "monitor").mkdir()
    (run / "config.yml").write_text("algo: sac\nenv: kangaroo_gym/KangarooHop-v1\nseed: 1\nhyperparams: {n_envs: 1}\n")
    (run / "sessions.csv").write_text(
        "started_utc,ended_utc,start_step,end_step,wall_time_s,status\na,b,0,300,1.0,finished\n"
    )
    (run / "final_model.zip").write_bytes(b"")
    np.savez(
        run / "eval" / "evaluations.npz",
        timesteps=[5, 100, 300],
        success_rate=[0.0, 0.2, 1.0],
        **{"return": [1.0, 2.0, 3.0]},
        return_std=[0.1, 0.2, 0.3],
        length=[10.0, 20.0, 30.0],
    )
    # 150 episodes of 2 steps (ending at steps 2, 4, ..., 300), return = the episode's index, success on odd ones
    rows = "".join(f"{i},2,0.1,{i % 2 == 1},{i * 10}\n" for i in range(150))
    (run / "monitor" / "0.monitor.csv").write_text('#{"t_start": 0}\nr,l,t,is_success,hop_count\n' + rows)
    dest = publish(run, tmp_path / "results")
    with (dest / "curve.csv").open() as f:
        curve = list(csv.DictReader(f))
    assert list(curve[0]) == [
        "timesteps",
        "eval_success_rate",
        "eval_return",
        "eval_return_std",
        "eval_length",
        "rollout_episodes",
        "rollout_ep_rew_mean",
        "rollout_ep_len_mean",
        "rollout_success_rate",
        "rollout_hop_count",
    ]
    assert [r["timesteps"] for r in curve] == ["5", "100", "300"] and curve[1]["eval_success_rate"] == "0.2"
    assert curve[0]["rollout_episodes"] == "2" and curve[0]["rollout_ep_rew_mean"] == "0.5"  # episodes 0 and 1
    assert curve[1]["rollout_episodes"] == "50" and curve[1]["rollout_ep_rew_mean"] == "24.5"
    last = range(150 - ROLLOUT_WINDOW, 150)  # the last 100 episodes
    assert float(curve[2]["rollout_ep_rew_mean"]) == pytest.approx(np.mean(last))
    assert float(curve[2]["rollout_success_rate"]) == 0.5 and float(curve[2]["rollout_hop_count"]) == pytest.approx(
        10 * np.mean(last)
    )
    steps, values = read_curve(dest, ("rollout/success_rate",))["rollout/success_rate"]
    assert list(steps) == [5, 100, 300] and list(values) == [0.5, 0.5, 0.5]
    # a published run published again (its Monitor CSVs gone) keeps its curve; never onto itself
    again = publish(dest, tmp_path / "again")
    assert (again / "curve.csv").read_text() == (dest / "curve.csv").read_text()
    with pytest.raises(ValueError, match="onto itself"):
        publish(dest, tmp_path / "results", force=True)


def test_leaderboard_rewrites_only_its_block(tmp_path):
    from evaluation.leaderboard import MARK_END, MARK_START, write_readme

    readme = tmp_path / "README.md"
    readme.write_text(f"before\n{MARK_START}\nold table\n{MARK_END}\nafter\n")
    write_readme(readme, "| new |", "python -m evaluation.leaderboard")
    text = readme.read_text()
    assert text.startswith("before\n") and text.endswith("\nafter\n")
    assert "old table" not in text and "| new |" in text
    readme.write_text("no markers")
    with pytest.raises(ValueError, match="leaderboard:start"):
        write_readme(readme, "| new |", "cmd")
