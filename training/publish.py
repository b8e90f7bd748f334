"""Copy finished training runs into the committed ``results/`` tree: the policy, its record and its learning curve.

    python -m training.publish runs/kangaroo_gym_KangarooHop-v0__ppo__1__1797170817 [RUN_DIR ...]
    python -m training.publish runs/*__ppo__* --results results

A run directory of ``training.train`` (``runs/{env}__{algo}__{seed}__{time}``) becomes
``results/{algo}/{env name}/seed{seed}/`` (``results/{algo}-{wrapper}/...`` for a run trained through an
``env_wrapper``, e.g. ``sac-jointtorqueaction``) holding what the leaderboard and the harness evaluate
(``final_model.zip``, ``vecnormalize.pkl``), what says how it was trained (``config.yml``: the hyperparameters, the
command and the versions; ``sessions.csv``: steps and wall time of every session), its evaluation history
(``eval/evaluations.npz``) and its learning curve as a small CSV (``curve.csv``, see :func:`curve_rows`), which
``python -m training.plot_curves results/`` draws. What stays in ``runs/``: TensorBoard's event files (``tb/``, MBs
per run), the Monitor CSVs (one row per training episode; ``curve.csv`` holds their running means),
``hyperparams.yml`` (``config.yml``'s ``hyperparams`` as a zoo conf file), the checkpoints and SAC's replay buffer
(only ``--resume`` needs them, and a published run is done) and the evaluation callback's best model.

A run is published only when it finished (``sessions.csv`` ends with ``finished``) unless ``--allow-unfinished``;
an existing destination is replaced only with ``--force``. A published run can be published again (into another
tree): its ``curve.csv`` is then copied, the Monitor CSVs it came from being gone.
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import re
import shutil
import sys
from pathlib import Path

import numpy as np
import yaml

#: What a published run keeps (files of the run directory) besides the curve.csv it gets; everything else stays in
#: runs/. (eval/evaluations.npz, the evaluation callback's record, but not its best_model.zip: a SAC model is 3.8 MB
#: and the leaderboard evaluates the final model.)
KEEP = ("config.yml", "sessions.csv", "final_model.zip", "vecnormalize.pkl", "eval/evaluations.npz")
CURVE = "curve.csv"
#: Training episodes the rollout columns of curve.csv average over: SB3's window for rollout/ep_rew_mean.
ROLLOUT_WINDOW = 100
#: evaluations.npz key -> curve.csv column (the column of a TensorBoard tag is the tag with ``/`` as ``_``)
EVAL_COLUMNS = {
    "success_rate": "eval_success_rate",
    "return": "eval_return",
    "return_std": "eval_return_std",
    "length": "eval_length",
}


def monitor_episodes(run_dir: Path, n_envs: int = 1) -> list[dict[str, float]]:
    """The training episodes of the run's Monitor CSVs (``monitor/*.monitor.csv``), ordered by the env step they
    ended at (``step``: n_envs times the steps of their env up to their end, the run's step counter when every env
    runs at the same pace); ``r``, ``l`` and the ``monitor_kwargs`` info keys as floats (``is_success`` 0/1)."""
    episodes = []
    for path in sorted((Path(run_dir) / "monitor").glob("*.monitor.csv")):
        lines = [line for line in path.read_text().splitlines() if line and not line.startswith("#")]
        steps = 0
        for row in csv.DictReader(lines):
            try:
                episode = {
                    key: float({"True": 1, "False": 0}.get(value, value))
                    for key, value in row.items()
                    if key is not None and value not in (None, "")
                }
                steps += int(episode["l"])
            except (KeyError, ValueError):
                continue  # a torn or repeated header row
            episode["step"] = steps * n_envs
            episodes.append(episode)
    return sorted(episodes, key=lambda e: e["step"])


def curve_rows(run_dir: Path) -> tuple[list[str], list[dict[str, float]]]:
    """A run's learning curve: one row per evaluation of ``eval/evaluations.npz`` (at its ``timesteps``), with

    - ``eval_success_rate``, ``eval_return``, ``eval_return_std``, ``eval_length``: the evaluation callback's
      deterministic episodes at that step (mean success, return mean and std, mean length);
    - ``rollout_episodes``: the training episodes ended by then; ``rollout_ep_rew_mean``, ``rollout_ep_len_mean``,
      ``rollout_success_rate`` and ``rollout_{key}`` for the other Monitor info keys (``hop_count``, ...): their
      means over the last ``ROLLOUT_WINDOW`` of them (what SB3 logs as rollout/ep_rew_mean), from the Monitor CSVs.

    Without an evaluation history the rows are 50 steps spread over the training episodes. Returns (columns, rows);
    an empty list of rows if the run has neither."""
    run_dir = Path(run_dir)
    config = yaml.safe_load((run_dir / "config.yml").read_text()) or {}
    n_envs = int((config.get("hyperparams") or {}).get("n_envs", 1) or 1)
    columns, rows = ["timesteps"], []
    npz = run_dir / "eval" / "evaluations.npz"
    if npz.exists():
        with np.load(npz) as data:
            keys = [k for k in EVAL_COLUMNS if k in data.files]
            columns += [EVAL_COLUMNS[k] for k in keys]
            rows = [
                {"timesteps": float(t), **{EVAL_COLUMNS[k]: float(data[k][i]) for k in keys}}
                for i, t in enumerate(data["timesteps"])
            ]
    episodes = monitor_episodes(run_dir, n_envs)
    if not episodes:
        return columns, rows
    if not rows:
        ends = np.array([e["step"] for e in episodes])
        rows = [{"timesteps": float(t)} for t in np.unique(np.linspace(ends[0], ends[-1], 50).round())]
    names = {"r": "rollout_ep_rew_mean", "l": "rollout_ep_len_mean", "is_success": "rollout_success_rate"}
    keys = [k for k in episodes[0] if k not in ("t", "step")]
    keys.sort(key=lambda k: (k not in names, list(names).index(k) if k in names else 0))
    columns += ["rollout_episodes"] + [names.get(k, f"rollout_{k}") for k in keys]
    ends = np.array([e["step"] for e in episodes])
    for row in rows:
        n = int(np.searchsorted(ends, row["timesteps"], side="right"))
        row["rollout_episodes"] = float(n)
        window = episodes[max(0, n - ROLLOUT_WINDOW) : n]
        for key in keys:
            values = [e[key] for e in window if key in e and math.isfinite(e[key])]
            if values:
                row[names.get(key, f"rollout_{key}")] = float(np.mean(values))
    return columns, rows


def write_curve(run_dir: Path, path: Path) -> bool:
    """Write :func:`curve_rows` of ``run_dir`` as CSV (6 significant digits, empty where a value is missing: the
    rollout columns before the first training episode ended); False, and nothing written, if there is no curve."""
    columns, rows = curve_rows(run_dir)
    if not rows:
        return False
    out = io.StringIO()
    writer = csv.writer(out, lineterminator="\n")
    writer.writerow(columns)
    for row in rows:
        writer.writerow([f"{row[c]:.6g}" if c in row else "" for c in columns])
    Path(path).write_text(out.getvalue())
    return True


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
    ``--env-kwargs impact_cost_weight:4.0``; a ``start_states`` bank by its file name,
    ``-startstates_hop_v1_raibert``), so that runs on another action space or another reward are never
    pooled with the others. (The leaderboard evaluates every run on the default task: a reward keyword changes
    what the policy was trained on, not what it is scored on.)"""
    label = str(config["algo"])
    spec = (config.get("hyperparams") or {}).get("env_wrapper")
    for item in spec if isinstance(spec, list) else [spec] if spec else []:
        name = next(iter(item)) if isinstance(item, dict) else item
        label += "-" + str(name).replace(":", ".").split(".")[-1].lower()
    for key, value in sorted((config.get("env_kwargs") or {}).items()):
        if key == "start_states" and value:  # a bank's path: its file name says which bank
            key, value = "startstates_", Path(str(value)).stem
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
        raise ValueError(
            f"{run_dir} has not finished (last session: {state}); resume it with "
            f"`python -m training.train --resume {run_dir}` or pass --allow-unfinished"
        )
    if not (run_dir / "final_model.zip").exists():
        raise ValueError(f"{run_dir} has no final_model.zip")
    dest = destination(run_dir, Path(results))
    if dest.resolve() == run_dir.resolve():
        raise ValueError(f"{run_dir} would be published onto itself; publish it into another --results tree")
    if dest.exists():
        if not force:
            raise ValueError(f"{dest} exists; pass --force to replace it")
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for name in KEEP:
        src = run_dir / name
        if src.exists():
            (dest / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / name)
    if (run_dir / CURVE).exists() and not (run_dir / "monitor").exists():  # a published run, published again
        shutil.copy2(run_dir / CURVE, dest / CURVE)
    else:
        write_curve(run_dir, dest / CURVE)
    return dest


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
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
