"""Learning curves over seeds, and the budget of every run, from published runs or run directories of ``training.train``.

    python -m training.plot_curves results/ --out results/curves          # the published runs' curves (README)
    python -m training.plot_curves runs/                                  # table of runs + PNGs in runs/curves/
    python -m training.plot_curves runs/ --tag eval/success_rate --tag rollout/ep_reward_ctrl

A run's curve is its ``curve.csv`` (what ``training.publish`` writes; the column of a tag is the tag with ``/`` as
``_``), or for a run directory the same rows computed from its evaluation history and Monitor CSVs
(``training.publish.curve_rows``), and for a tag neither holds its TensorBoard events (``tb/``), if it has them.
Runs are grouped by env and leaderboard entry (``training.publish.run_label``: the algorithm, its env wrappers and
env keywords, so variants are never pooled); one PNG per env (``{env name}.png``) has a panel per tag (default
``eval/success_rate``, ``eval/return`` and ``rollout/ep_rew_mean``) showing, per entry, the mean over seeds (line)
and its spread (band: mean ± std; thin lines: the seeds), on the steps every seed of the entry reached. The table
lists each run's steps, wall time summed over its sessions (``sessions.csv``), sessions and state.
"""

from __future__ import annotations

import argparse
import csv
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

from training.publish import CURVE, curve_rows, run_label  # noqa: E402

DEFAULT_TAGS = ("eval/success_rate", "eval/return", "rollout/ep_rew_mean")
#: What a folder needs, besides its config.yml, to have a curve.
CURVE_SOURCES = (CURVE, "eval/evaluations.npz", "monitor", "tb")


def find_runs(paths: list[str]) -> list[Path]:
    """Run directories (holding a config.yml) given directly or anywhere below the given folders."""
    runs = []
    for path in map(Path, paths):
        if (path / "config.yml").exists():
            runs.append(path)
        else:
            runs += sorted(
                p.parent
                for p in path.glob("**/config.yml")
                if any((p.parent / name).exists() for name in CURVE_SOURCES)
            )
    return runs


def read_curve(run_dir: Path, tags: tuple[str, ...]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """tag -> (steps, values) of a run: from its curve.csv, else computed from its run files
    (``training.publish.curve_rows``), then from TensorBoard for the tags these do not hold."""
    if (run_dir / CURVE).exists():
        with (run_dir / CURVE).open(newline="") as f:
            rows = [{k: float(v) for k, v in row.items() if v not in (None, "")} for row in csv.DictReader(f)]
    else:
        rows = curve_rows(run_dir)[1]
    out = {}
    for tag in tags:
        column = tag.replace("/", "_")
        points = [(row["timesteps"], row[column]) for row in rows if column in row and "timesteps" in row]
        if points:
            out[tag] = (np.array([t for t, _ in points]), np.array([v for _, v in points]))
    missing = tuple(tag for tag in tags if tag not in out)
    if missing and (run_dir / "tb").is_dir():
        out.update(read_scalars(run_dir, missing))
    return out


def read_scalars(run_dir: Path, tags: tuple[str, ...]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """tag -> (steps, values) of a run's TensorBoard events (``tb/``), sorted by step; a step logged twice (by two
    sessions) keeps the last."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    acc = EventAccumulator(str(run_dir / "tb"), size_guidance={"scalars": 0})
    acc.Reload()
    out = {}
    for tag in tags:
        if tag not in acc.Tags()["scalars"]:
            continue
        by_step = {}
        for event in sorted(acc.Scalars(tag), key=lambda e: e.wall_time):
            by_step[event.step] = event.value
        steps = np.array(sorted(by_step), dtype=float)
        out[tag] = (steps, np.array([by_step[s] for s in steps.astype(int)], dtype=float))
    return out


def run_summary(run_dir: Path) -> dict:
    config = yaml.safe_load((run_dir / "config.yml").read_text())
    sessions = []
    if (run_dir / "sessions.csv").exists():
        with (run_dir / "sessions.csv").open() as f:
            sessions = list(csv.DictReader(f))
    # runs/ directories are named after the run; published ones (results/{algo}/{env}/seed{N}) by their place
    name = "/".join(run_dir.parts[-3:]) if run_dir.name.startswith("seed") else run_dir.name
    return {
        "run": name,
        "env": config["env"],
        "algo": config["algo"],
        "label": run_label(config),
        "seed": config["seed"],
        "budget": int(float(config["hyperparams"]["n_timesteps"])),
        "steps": int(sessions[-1]["end_step"]) if sessions else 0,
        "wall_time_s": sum(float(s["wall_time_s"]) for s in sessions),
        "sessions": len(sessions),
        "state": sessions[-1]["status"] if sessions else "running or never stopped",
    }


def plot(groups: dict[tuple[str, str], list[Path]], tags: tuple[str, ...], out_dir: Path, dpi: int = 90) -> list[Path]:
    """One PNG per env of ``groups`` ((env, entry) -> its runs), a panel per tag; returns the paths written."""
    out_dir.mkdir(parents=True, exist_ok=True)
    curves = {key: [read_curve(run, tags) for run in runs] for key, runs in groups.items()}
    written = []
    for env in sorted({env for env, _ in groups}):
        fig, axes = plt.subplots(1, len(tags), figsize=(4.2 * len(tags), 3.3), squeeze=False)
        drawn = False
        for ax, tag in zip(axes[0], tags):
            for (group_env, label), per_run in sorted(curves.items()):
                series = [c[tag] for c in per_run if group_env == env and tag in c and len(c[tag][0])]
                if not series:
                    continue
                end = min(s[-1] for s, _ in series)
                grid = np.linspace(max(s[0] for s, _ in series), end, 200)
                values = np.array([np.interp(grid, s, v) for s, v in series])
                mean, std = values.mean(axis=0), values.std(axis=0)
                (line,) = ax.plot(
                    grid, mean, linewidth=1.2, label=f"{label} ({len(series)} seed{'s' * (len(series) > 1)})"
                )
                low, high = mean - std, mean + std
                if "success_rate" in tag:  # a rate: the band stays within [0, 1]
                    low, high = np.clip(low, 0, 1), np.clip(high, 0, 1)
                if len(series) > 1:
                    ax.fill_between(grid, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
                    for row in values:
                        ax.plot(grid, row, color=line.get_color(), alpha=0.3, linewidth=0.5)
                drawn = True
            ax.set_xlabel("env steps")
            ax.set_title(tag, fontsize=10)
            ax.grid(alpha=0.3)
            ax.tick_params(labelsize=8)
        if not drawn:
            plt.close(fig)
            continue
        handles, labels = axes[0][0].get_legend_handles_labels()
        if not handles:  # the first tag has no data: take the legend of a panel that has
            handles, labels = max((ax.get_legend_handles_labels() for ax in axes[0]), key=lambda h: len(h[0]))
        axes[0][0].legend(handles, labels, fontsize=7)
        fig.suptitle(env.split("/")[-1], fontsize=11)
        path = out_dir / f"{env.split('/')[-1]}.png"
        fig.tight_layout()
        fig.savefig(path, dpi=dpi)
        plt.close(fig)
        written.append(path)
    return written


def main(argv: list[str] | None = None) -> list[Path]:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("paths", nargs="+", help="run directories or folders holding them")
    p.add_argument(
        "--tag",
        action="append",
        default=None,
        help=f"curve column or TensorBoard tag (default {', '.join(DEFAULT_TAGS)})",
    )
    p.add_argument("--out", default=None, help="folder of the PNGs (default <first path>/curves)")
    p.add_argument("--dpi", type=int, default=90, help="resolution of the PNGs (default 90)")
    args = p.parse_args(argv)

    runs = find_runs(args.paths)
    if not runs:
        raise SystemExit("no run directories found")
    summaries = [run_summary(run) for run in runs]
    print(f"{'run':60} {'steps':>9} {'budget':>9} {'wall min':>8} {'sessions':>8}  state")
    groups: dict[tuple[str, str], list[Path]] = defaultdict(list)
    for run, s in zip(runs, summaries):
        print(
            f"{s['run']:60} {s['steps']:>9} {s['budget']:>9} {s['wall_time_s'] / 60:>8.1f} {s['sessions']:>8}  "
            f"{s['state']}"
        )
        groups[(s["env"], s["label"])].append(run)
    out_dir = Path(args.out) if args.out else Path(args.paths[0]) / "curves"
    written = plot(groups, tuple(args.tag or DEFAULT_TAGS), out_dir, args.dpi)
    for path in written:
        print(path)
    return written


if __name__ == "__main__":
    main()
