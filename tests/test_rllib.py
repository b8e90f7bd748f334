"""``python -m training.rllib`` (issue 23, item 3): a short local PPO run with 2 env runners writes its JSON, its
TensorBoard events and an RLlib checkpoint; ``--resume`` continues from it (iteration and step counters); the
harness evaluates the checkpoint (``--policy rllib:...``). Needs the ``rllib`` extra (skipped without it)."""

import json
import os
import secrets
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("ray.rllib")

from training import rllib  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
KEYS = {"iterations", "env_steps", "env_steps_per_s", "sample_env_steps_per_s", "episode_return_mean", "checkpoint",
        "history", "sessions", "versions", "env", "algo", "num_env_runners"}


def _run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl"),
           "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]),
           # The private Ray of --address local keeps token authentication on; a token of the test's own (Ray reads
           # RAY_AUTH_TOKEN first), so that nothing is written to ~/.ray.
           "RAY_AUTH_TOKEN": os.environ.get("RAY_AUTH_TOKEN") or secrets.token_hex(32)}
    proc = subprocess.run([sys.executable, "-m", "training.rllib", *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=400)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-6000:]
    return proc


def test_train_checkpoint_resume_and_evaluate(tmp_path):
    run_dir = tmp_path / "run"
    common = ("--train-batch-size", "256", "--minibatch-size", "64", "--num-epochs", "1", "--quiet")
    _run("--env", "kangaroo_gym/KangarooHop-v1", "--address", "local", "--num-env-runners", "2", "--iterations", "1",
         "--checkpoint-dir", str(run_dir), "--json", str(tmp_path / "first.json"), *common, cwd=tmp_path)
    first = json.loads((tmp_path / "first.json").read_text())
    assert KEYS <= set(first)
    assert first["iterations"] == 1 and first["env_steps"] >= 256 and first["env_steps_per_s"] > 0
    assert first["num_env_runners"] == 2 and first["algo"] == "ppo" and first["env"] == "kangaroo_gym/KangarooHop-v1"
    ckpt = run_dir / "checkpoint"
    assert (ckpt / "rllib_checkpoint.json").exists() and Path(first["checkpoint"]).resolve() == ckpt.resolve()
    assert list((run_dir / "tb").glob("events.out.tfevents.*"))

    _run("--resume", str(run_dir), "--iterations", "2", "--json", str(tmp_path / "second.json"), "--quiet",
         cwd=tmp_path)
    second = json.loads((tmp_path / "second.json").read_text())
    assert second["iterations"] == 2 and len(second["history"]) == 2 and len(second["sessions"]) == 2
    assert second["sessions"][1]["start_iteration"] == 1  # Algorithm.from_checkpoint restored the counter
    assert second["env_steps"] > first["env_steps"]  # and the env step counter, continued
    assert second["history"][1]["num_env_steps_sampled_lifetime"] == second["env_steps"]

    from evaluation.evaluate import evaluate

    results = evaluate("kangaroo_gym/KangarooHop-v1", [f"rllib:{run_dir}"], episodes=1, seed=0, progress=False)
    assert list(results["summary"]) == ["rllib:run"]
    assert len(results["episodes"]) == 1 and results["episodes"][0]["length"] > 0


def test_checkpoint_path_and_scalars(tmp_path):
    (tmp_path / "checkpoint").mkdir()
    (tmp_path / "checkpoint" / "rllib_checkpoint.json").write_text("{}")
    assert rllib.checkpoint_path(tmp_path) == (tmp_path / "checkpoint").resolve()
    assert rllib.checkpoint_path(tmp_path / "checkpoint") == (tmp_path / "checkpoint").resolve()
    with pytest.raises(SystemExit, match="no RLlib checkpoint"):
        rllib.checkpoint_path(tmp_path / "nothing")
    killed = tmp_path / "killed"  # a kill between the two renames of save_checkpoint leaves checkpoint.old only
    (killed / "checkpoint.old").mkdir(parents=True)
    (killed / "checkpoint.old" / "rllib_checkpoint.json").write_text("{}")
    assert rllib.checkpoint_path(killed) == (killed / "checkpoint.old").resolve()
    assert rllib._scalars({"a": {"b": 1, "c": float("nan"), "d": "x"}, "e": 2.5}) == {"a/b": 1.0, "e": 2.5}


def test_arguments():
    args = rllib.parse_args(["--address", "auto", "--num-env-runners", "1", "--iterations", "3", "--algo", "sac"])
    assert (args.address, args.num_env_runners, args.iterations, args.algo) == ("auto", 1, 3, "sac")
    with pytest.raises(SystemExit):
        rllib.parse_args(["--iterations", "0"])
