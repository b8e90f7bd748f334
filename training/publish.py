"""Copy finished training runs into the committed ``results/`` tree, without their checkpoints.

    python -m training.publish runs/kangaroo_gym_KangarooHop-v0__ppo__1__1797170817 [RUN_DIR ...]
    python -m training.publish runs/*__ppo__* --results results

A run directory of ``training.train`` (``runs/{env}__{algo}__{seed}__{time}``) becomes
``results/{algo}/{env name}/seed{seed}/`` (``results/{algo}-{wrapper}/...`` for a run trained through an
``env_wrapper``, e.g. ``sac-jointtorqueaction``) holding what is needed to evaluate the policy (``final_model.zip`` and
``vecnormalize.pkl``), to tell its story (``tb/``, ``monitor/``, ``sessions.csv``: steps and wall time of every
session) and to reproduce it (``config.yml``: the hyperparameters and the command actually used). Checkpoints and
SAC's replay buffer stay in ``runs/``: they are large and only needed to resume, which a published run is done with.

A run is published only when it finished (``sessions.csv`` ends with ``finished``) unless ``--allow-unfinished``;
an existing destination is replaced only with ``--force``.
"""

from __future__ import annotations

import argparse
import csv
import re
import shutil
import sys
from pathlib import Path

import yaml

#: What a published run keeps (files and folders of the run directory); everything else stays in runs/.
#: (eval/evaluations.npz, the evaluation callback's record, but not its best_model.zip: a SAC model is 3.8 MB and the
#: leaderboard evaluates the final model.)
KEEP = ("config.yml", "hyperparams.yml", "sessions.csv", "final_model.zip", "vecnormalize.pkl", "tb", "monitor",
        "eval/evaluations.npz")


def run_state(run_dir: Path) -> str:
    """The status column of the last session in ``sessions.csv`` ('finished', 'interrupted', ...) or 'unknown'."""
    path = run_dir / "sessions.csv"
    if not path.exists():
        return "unknown"
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows[-1].get("status", "unknown") if rows else "unknown"


def run_label(config: dict) -> str:
    """The leaderboard entry a run belongs to: its algorithm, plus the env wrappers it was trained through, lower
    case and joined by ``-`` (``sac``; ``sac-jointtorqueaction`` for ``env_wrapper:...JointTorqueAction``), plus
    every env keyword argument it was trained with as ``-{name}{value}`` (``ppo-impact_cost_weight4.0`` for
    ``--env-kwargs impact_cost_weight:4.0``), so that runs on another action space or another reward are never
    pooled with the others. (The leaderboard evaluates every run on the default task: a reward keyword changes
    what the policy was trained on, not what it is scored on.)"""
    label = str(config["algo"])
    spec = (config.get("hyperparams") or {}).get("env_wrapper")
    for item in (spec if isinstance(spec, list) else [spec] if spec else []):
        name = next(iter(item)) if isinstance(item, dict) else item
        label += "-" + str(name).replace(":", ".").split(".")[-1].lower()
    for key, value in sorted((config.get("env_kwargs") or {}).items()):
        label += "-" + re.sub(r"[^A-Za-z0-9_.]+", "_", f"{key}{value}").strip("_")
    return label


def destination(run_dir: Path, results: Path) -> Path:
    """``results/{label}/{env name}/seed{seed}`` from the run's ``config.yml`` (label: :func:`run_label`)."""
    with open(run_dir / "config.yml") as f:
        config = yaml.safe_load(f)
    env_name = str(config["env"]).split("/")[-1]
    return results / run_label(config) / env_name / f"seed{int(config['seed'])}"


def publish(run_dir: Path, results: Path, force: bool = False, allow_unfinished: bool = False) -> Path:
    """Copy one run; returns its destination. Raises ``ValueError`` on a run that cannot be published."""
    run_dir = Path(run_dir)
    if not (run_dir / "config.yml").exists():
        raise ValueError(f"{run_dir} is not a run directory of training.train (no config.yml)")
    state = run_state(run_dir)
    if state != "finished" and not allow_unfinished:
        raise ValueError(f"{run_dir} has not finished (last session: {state}); resume it with "
                         f"`python -m training.train --resume {run_dir}` or pass --allow-unfinished")
    if not (run_dir / "final_model.zip").exists():
        raise ValueError(f"{run_dir} has no final_model.zip")
    dest = destination(run_dir, Path(results))
    if dest.exists():
        if not force:
            raise ValueError(f"{dest} exists; pass --force to replace it")
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for name in KEEP:
        src = run_dir / name
        if src.is_dir():
            shutil.copytree(src, dest / name)
        elif src.exists():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)
    return dest


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="run directories of training.train")
    parser.add_argument("--results", default="results", help="root of the published tree (default results/)")
    parser.add_argument("--force", action="store_true", help="replace an existing published run")
    parser.add_argument("--allow-unfinished", action="store_true", help="also publish a run that did not finish")
    args = parser.parse_args(argv)
    failed = 0
    for run in args.runs:
        try:
            print(f"{run} -> {publish(Path(run), Path(args.results), args.force, args.allow_unfinished)}")
        except ValueError as exc:
            print(f"error: {exc}", file=sys.stderr)
            failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
