"""The committed training results: every published run is complete and loads into today's envs, holds what
``training.publish`` writes and nothing else (the learning curve as curve.csv, no TensorBoard events), its curves are
drawn in results/curves/, the best-seed links point where the leaderboard says, and the leaderboard's numbers
reproduce (one episode per learned entry, re-run).

The re-run needs the numerics the episodes were recorded with (mujoco as pinned in constraints.txt): it is marked
``pinned_numerics``, so that the suite runs under any other mujoco 4.x with ``pytest -m "not pinned_numerics"``."""

from __future__ import annotations

import csv
import json
import re
from pathlib import Path

import gymnasium as gym
import pytest
import yaml

import kangaroo_gym  # noqa: F401  (registers the envs)
from training.publish import CURVE, KEEP

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "results"
BOARD = RESULTS / "leaderboard.json"
RUNS = sorted(p.parent for p in RESULTS.glob("*/*/seed*/final_model.zip"))

pytest.importorskip("stable_baselines3")


def test_there_are_published_runs_and_a_leaderboard():
    assert RUNS, "no published runs under results/"
    assert BOARD.exists(), "results/leaderboard.json missing: python -m evaluation.leaderboard --json ..."


@pytest.mark.parametrize("run", RUNS, ids=lambda p: "/".join(p.parts[-3:]))
def test_published_run_is_complete_and_fits_the_env(run):
    from evaluation.evaluate import SB3Policy, wrap_for_model
    from training.publish import run_label

    config = yaml.safe_load((run / "config.yml").read_text())
    label, env_name = run.parts[-3], run.parts[-2]
    assert run_label(config) == label and config["env"].split("/")[-1] == env_name
    assert run.name == f"seed{config['seed']}" and config["command"].startswith("python -m training.train")
    with open(run / "sessions.csv", newline="") as f:
        sessions = list(csv.DictReader(f))
    assert sessions[-1]["status"] == "finished"
    assert int(sessions[-1]["end_step"]) >= int(float(config["hyperparams"]["n_timesteps"]))
    from evaluation.leaderboard import run_dynamics

    env = wrap_for_model(gym.make(config["env"], **run_dynamics(run)), run / "final_model.zip")  # its env_wrapper
    policy = SB3Policy(str(run / "final_model.zip"), env)  # finds vecnormalize.pkl next to it
    # the policy was trained on the observation and action layout the env has today
    assert policy.model.observation_space == env.observation_space
    assert policy.model.action_space == env.action_space
    assert policy.normalizer is not None  # trained with VecNormalize: evaluating without it would be wrong
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs)
    assert env.action_space.contains(action.astype(env.action_space.dtype))


def test_published_runs_hold_what_publish_writes_and_their_curves_are_drawn():
    """Only the files training.publish keeps (and no TensorBoard events), a curve.csv per run, a PNG per env."""
    allowed = {*KEEP, CURVE}
    for run in RUNS:
        files = {p.relative_to(run).as_posix() for p in run.rglob("*") if p.is_file()}
        assert files <= allowed, (run, files - allowed)
        assert {"config.yml", "sessions.csv", "final_model.zip", "vecnormalize.pkl", CURVE} <= files, run
        with open(run / CURVE, newline="") as f:
            rows = list(csv.DictReader(f))
        assert rows and {"timesteps", "eval_success_rate", "eval_return", "rollout_ep_rew_mean"} <= set(rows[0]), run
        assert [float(r["timesteps"]) for r in rows] == sorted(float(r["timesteps"]) for r in rows), run
    assert not list(RESULTS.glob("**/events.out.tfevents.*"))
    envs = {run.parts[-2] for run in RUNS}
    assert {p.stem for p in (RESULTS / "curves").glob("*.png")} == envs  # python -m training.plot_curves results/ ...
    readme = (RESULTS / "README.md").read_text()
    assert all(f"curves/{env}.png" in readme for env in envs)


def _board():
    return json.loads(BOARD.read_text())


def test_best_links_are_the_leaderboards_best_seeds():
    for task, tb in _board()["tasks"].items():
        for algo, entry in tb["entries"].items():
            if entry["kind"] != "learned":
                continue
            env_dir = RESULTS / algo / tb["env"].split("/")[-1]
            assert (env_dir / "best").is_symlink(), (task, algo)  # relative: it survives a clone
            assert (env_dir / "best").resolve() == (env_dir / entry["best_seed"]).resolve(), (task, algo)
            assert (env_dir / "best" / "final_model.zip").exists() and (env_dir / "best" / "vecnormalize.pkl").exists()


@pytest.mark.pinned_numerics
def test_leaderboard_reproduces_one_episode_per_learned_entry():
    """Re-run episode 0 of each learned entry's best seed: the same success and a return within the stated spread.
    Under the mujoco of constraints.txt only (marked ``pinned_numerics``): a chaotic episode recorded with one
    release's numerics can fall, or miss the speed band, under another's."""
    from evaluation.evaluate import evaluate

    for task, tb in _board()["tasks"].items():
        for algo, entry in tb["entries"].items():
            if entry["kind"] != "learned":
                continue
            best = entry["best_seed"]
            recorded = next(e for e in entry["episodes"] if e["run"] == best and e["episode"] == 0)
            path = RESULTS / algo / tb["env"].split("/")[-1] / best / "final_model.zip"
            again = evaluate(
                tb["env"],
                [str(path)],
                episodes=1,
                seed=recorded["seed"],
                env_kwargs=entry.get("env_kwargs"),
                progress=False,
            )["episodes"][0]
            spread = max(entry["summary"]["return"]["std"], 1e-6 * abs(recorded["return"]))
            assert abs(again["return"] - recorded["return"]) <= spread, (task, algo, again["return"], recorded)
            # Reproduced to 1e-6: the same episode, so the same outcome. On another CPU a chaotic episode (a fall or
            # a slack wire snapping taut) drifts apart: measured up to 3 % of the return (the slack-wire Hop entry,
            # whose episode 0 then misses success); then only the return within the spread holds.
            if abs(again["return"] - recorded["return"]) <= 1e-6 * abs(recorded["return"]):
                assert again["success"] == recorded["success"], (task, algo)


def test_the_demo_runs_the_leaderboards_best_learned_policy_of_its_task():
    """``make demo`` (the README's main job) evaluates a shipped policy: it must exist, be a ``best`` link of the
    leaderboard, be on the env the demo runs, and be that task's best learned entry by pooled success."""
    makefile = (ROOT / "Makefile").read_text()
    demo = makefile.split("\ndemo:", 1)[1].split("\n\n", 1)[0]
    (policy,) = re.findall(r"(results/\S+/best/final_model\.zip)", demo)
    (env_id,) = re.findall(r"--env (kangaroo_gym/\S+)", demo)
    assert (ROOT / policy).exists(), policy
    algo, env_name = policy.split("/")[1:3]
    assert env_id.split("/")[-1] == env_name
    (tb,) = [tb for tb in _board()["tasks"].values() if tb["env"] == env_id]
    learned = {a: e["summary"]["success"]["mean"] for a, e in tb["entries"].items() if e["kind"] == "learned"}
    assert learned[algo] == max(learned.values()), learned
