"""Learning curves over seeds, and the budget of every run, from run directories of ``training.train``.

    python -m training.plot_curves runs/                                  # table of runs + PNGs in runs/curves/
    python -m training.plot_curves runs/ --out docs/img/training --tag eval/success_rate --tag eval/return

Runs are grouped by (env, algo) from their ``config.yml``; for each TensorBoard tag (default ``eval/success_rate``,
``eval/return`` and ``rollout/ep_rew_mean``) one PNG per env shows, per algorithm, the mean over seeds (line) and
its spread (band: mean ± std; thin lines: the seeds), on the steps every seed of the group reached. The table lists
each run's steps, wall time summed over its sessions (``sessions.csv``), sessions and state.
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

DEFAULT_TAGS = ("eval/success_rate", "eval/return", "rollout/ep_rew_mean")


def find_runs(paths: list[str]) -> list[Path]:
    """Run directories (holding a config.yml) given directly or anywhere below the given folders."""
    runs = []
    for path in map(Path, paths):
        if (path / "config.yml").exists():
            runs.append(path)
        else:
            runs += sorted(p.parent for p in path.glob("**/config.yml") if (p.parent / "tb").exists())
    return runs


def read_scalars(run_dir: Path, tags: tuple[str, ...]) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """tag -> (steps, values) of a run, sorted by step; a step logged twice (by two sessions) keeps the last."""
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
    return {"run": name, "env": config["env"], "algo": config["algo"], "seed": config["seed"],
            "budget": int(float(config["hyperparams"]["n_timesteps"])),
            "steps": int(sessions[-1]["end_step"]) if sessions else 0,
            "wall_time_s": sum(float(s["wall_time_s"]) for s in sessions), "sessions": len(sessions),
            "state": sessions[-1]["status"] if sessions else "running or never stopped"}


def plot(groups: dict[tuple[str, str], list[Path]], tags: tuple[str, ...], out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    curves = {key: [read_scalars(run, tags) for run in runs] for key, runs in groups.items()}
    written = []
    for env in sorted({env for env, _ in groups}):
        for tag in tags:
            fig, ax = plt.subplots(figsize=(6.4, 4.0))
            drawn = False
            for (group_env, algo), per_run in sorted(curves.items()):
                series = [c[tag] for c in per_run if group_env == env and tag in c and len(c[tag][0])]
                if not series:
                    continue
                end = min(s[-1] for s, _ in series)
                grid = np.linspace(max(s[0] for s, _ in series), end, 200)
                values = np.array([np.interp(grid, s, v) for s, v in series])
                mean, std = values.mean(axis=0), values.std(axis=0)
                (line,) = ax.plot(grid, mean, label=f"{algo} ({len(series)} seed{'s' * (len(series) > 1)})")
                ax.fill_between(grid, mean - std, mean + std, color=line.get_color(), alpha=0.2, linewidth=0)
                for row in values:
                    ax.plot(grid, row, color=line.get_color(), alpha=0.3, linewidth=0.6)
                drawn = True
            if not drawn:
                plt.close(fig)
                continue
            ax.set_xlabel("env steps")
            ax.set_ylabel(tag)
            ax.set_title(env)
            ax.grid(alpha=0.3)
            ax.legend()
            path = out_dir / f"{env.replace('/', '_')}__{tag.replace('/', '_')}.png"
            fig.tight_layout()
            fig.savefig(path, dpi=120)
            plt.close(fig)
            written.append(path)
    return written


def main(argv: list[str] | None = None) -> list[Path]:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("paths", nargs="+", help="run directories or folders holding them")
    p.add_argument("--tag", action="append", default=None, help=f"TensorBoard tag (default {', '.join(DEFAULT_TAGS)})")
    p.add_argument("--out", default=None, help="folder of the PNGs (default <first path>/curves)")
    args = p.parse_args(argv)

    runs = find_runs(args.paths)
    if not runs:
        raise SystemExit("no run directories found")
    summaries = [run_summary(run) for run in runs]
    print(f"{'run':60} {'steps':>9} {'budget':>9} {'wall min':>8} {'sessions':>8}  state")
    groups: dict[tuple[str, str], list[Path]] = defaultdict(list)
    for run, s in zip(runs, summaries):
        print(f"{s['run']:60} {s['steps']:>9} {s['budget']:>9} {s['wall_time_s'] / 60:>8.1f} {s['sessions']:>8}  "
              f"{s['state']}")
        groups[(s["env"], s["algo"])].append(run)
    out_dir = Path(args.out) if args.out else Path(args.paths[0]) / "curves"
    written = plot(groups, tuple(args.tag or DEFAULT_TAGS), out_dir)
    for path in written:
        print(path)
    return written


if __name__ == "__main__":
    main()
