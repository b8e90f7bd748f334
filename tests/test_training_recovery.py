"""A training run survives kill -9 at any moment and damaged files (issue 21, item 1): every file it writes is
written atomically, and ``--resume`` takes the newest checkpoint that loads, says what it skipped, and never counts
a replayed segment twice."""

from __future__ import annotations

import csv
import os
import random
import re
import shutil
import signal
import sys
import time
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("stable_baselines3")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import train_cli  # noqa: E402  (tests/train_cli.py)
from stable_baselines3 import PPO  # noqa: E402

from training.callbacks import complete_checkpoints  # noqa: E402
from training.train import train  # noqa: E402

JUMP = "kangaroo_gym/KangarooJump-v1"
TINY_PPO = ["n_steps:128", "batch_size:64", "n_epochs:1", "policy_kwargs:dict(net_arch=[16])"]
QUIET = train_cli.QUIET


def _sessions(run_dir: Path) -> list[dict[str, str]]:
    with (run_dir / "sessions.csv").open() as f:
        return list(csv.DictReader(f))


def _monitor_steps(run_dir: Path) -> int:
    lines = (run_dir / "monitor" / "0.monitor.csv").read_text().splitlines()[2:]
    return sum(int(line.split(",")[1]) for line in lines)


def _newest_checkpoint(run_dir: Path) -> int:
    found = complete_checkpoints(run_dir / "checkpoints", True, False)
    return found[0][0] if found else 0


def test_a_killed_sessions_row_ends_at_the_checkpoint_the_next_one_starts_from(tmp_path):
    """A kill between a checkpoint and the rewrite of sessions.csv leaves the row one checkpoint behind; the next
    session marks it killed and ends it where it resumes (seen once in the kill -9 test below: 1024 against 1152)."""
    from training.train import SessionLog

    first = SessionLog(tmp_path, 0)
    first.update(1024)  # the last rewrite before the kill; the 1152-step checkpoint was written after it
    SessionLog(tmp_path, 1152)
    rows = _sessions(tmp_path)
    assert [r["status"] for r in rows] == [SessionLog.KILLED, SessionLog.RUNNING]
    assert int(rows[0]["end_step"]) == int(rows[1]["start_step"]) == 1152


def test_kill_9_at_random_moments_loses_at_most_the_last_checkpoint_interval(tmp_path):
    total, save_freq = 2560, 128
    rng = random.Random(7)
    proc = train_cli.start(
        [
            "--algo",
            "ppo",
            "--env",
            JUMP,
            "--n-timesteps",
            str(total),
            "--save-freq",
            str(save_freq),
            "--eval-freq",
            "128",
            "--n-eval-episodes",
            "1",
            "--runs-dir",
            str(tmp_path),
            "--seed",
            "2",
            "--hyperparams",
            *TINY_PPO,
        ]
    )
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob("*/checkpoints/rl_model_*_steps.zip")):  # the first session: one checkpoint
        assert proc.poll() is None and time.monotonic() < deadline, proc.stdout.read() if proc.poll() else "slow"
        time.sleep(0.05)
    (run_dir,) = tmp_path.iterdir()
    kills = 0
    while True:
        time.sleep(rng.uniform(0.0, 1.5))  # anywhere: in a rollout, an update, a checkpoint or an evaluation write
        if proc.poll() is not None:
            break
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate(timeout=30)
        kills += 1
        newest = _newest_checkpoint(run_dir)
        proc = train_cli.start(["--resume", str(run_dir)])
        if kills == 6:  # then let it finish
            break
        # the resumed session starts from the newest checkpoint the killed one completed
        line = ""
        deadline = time.monotonic() + 120
        while "resuming" not in line:
            line = proc.stdout.readline()
            assert line or proc.poll() is None, "the resume ended without resuming"
            assert time.monotonic() < deadline
        assert int(re.search(r"at (\d+) steps", line).group(1)) == newest, line
    out, _ = proc.communicate(timeout=180)
    assert proc.returncode == 0, out
    assert kills == 6

    model = PPO.load(run_dir / "final_model.zip", device="cpu")
    assert total <= model.num_timesteps < total + 128
    rows = _sessions(run_dir)
    assert len(rows) == kills + 1 and rows[-1]["status"] == "finished"
    assert all(r["status"].startswith("killed") for r in rows[:-1])
    for before, after in zip(rows, rows[1:]):  # each session starts where the previous one's last checkpoint was
        assert int(after["start_step"]) == int(before["end_step"])
    # no episode counted twice: the monitor's episodes fit in the steps the run took
    assert _monitor_steps(run_dir) <= model.num_timesteps
    with np.load(run_dir / "eval" / "evaluations.npz") as data:
        steps = data["timesteps"]
    assert np.all(np.diff(steps) > 0)  # no evaluation of a replayed segment kept twice
    assert not list(run_dir.rglob("*.tmp"))  # the resumes removed what the kills left half-written


@pytest.fixture(scope="module")
def finished_run(tmp_path_factory) -> Path:
    runs = tmp_path_factory.mktemp("runs")
    return train(
        [
            "--algo",
            "ppo",
            "--env",
            JUMP,
            "--n-timesteps",
            "384",
            "--save-freq",
            "128",
            "--eval-freq",
            "128",
            "--n-eval-episodes",
            "1",
            "--runs-dir",
            str(runs),
            "--seed",
            "5",
            "--hyperparams",
            *TINY_PPO,
            *QUIET,
        ]
    )


@pytest.mark.parametrize(
    "damaged, resumes_at, says",
    [
        ("checkpoints/rl_model_384_steps.zip", 256, "skipping checkpoint rl_model_384_steps.zip"),
        ("checkpoints/rl_model_vecnormalize_384_steps.pkl", 256, "skipping checkpoint rl_model_384_steps.zip"),
        ("eval/evaluations.npz", 384, "evaluations.npz is unreadable"),
        ("monitor/0.monitor.csv", 384, None),
        ("sessions.csv", 384, None),
        ("config.yml", 384, "cannot read"),
    ],
)
def test_resume_recovers_from_a_file_cut_short(finished_run, tmp_path, capsys, damaged, resumes_at, says):
    run_dir = tmp_path / "run"
    shutil.copytree(finished_run, run_dir)
    path = run_dir / damaged
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])  # as a power cut would leave a file written in place
    capsys.readouterr()
    train(["--resume", str(run_dir), "--n-timesteps", "512", *QUIET])
    out = capsys.readouterr().out
    assert f"at {resumes_at} steps" in out, out
    if says:
        assert says in out, out
    assert PPO.load(run_dir / "final_model.zip", device="cpu").num_timesteps >= 512
    assert _sessions(run_dir)[-1]["status"] == "finished"
    assert _monitor_steps(run_dir) <= 512 + 128
