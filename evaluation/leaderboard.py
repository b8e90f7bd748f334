"""The leaderboard: the analytic baselines and every published learned policy, per task, by the harness.

    python -m evaluation.leaderboard                       # all planar tasks, 10 episodes per policy and seed
    python -m evaluation.leaderboard --episodes 10 --seed 0 --randomized --json results/leaderboard.json \
        --readme results/README.md --write-best              # what results/ holds

For each task it runs ``evaluation.evaluate`` (the same episodes, seeds ``seed .. seed + episodes - 1``, the env's
defaults) on the task's baseline controllers and on every published run ``results/{algo}/{env name}/seed*/``
(``training.publish``); a run trained with a keyword that changes the dynamics (``DYNAMICS_KWARGS``:
``slack_wires``) is evaluated with it, and its entry says so (``env_kwargs``). A learned entry pools the episodes of all its seeds: success rate and the task metric are
mean ± std over seeds x episodes, and the success rate of each seed is listed too. The best seed per task and
algorithm (highest success rate, then highest mean return) is named in the JSON and, with ``--write-best``, linked
as ``results/{algo}/{env name}/best`` (a relative symlink to the seed directory), which the README's main job runs.

``--randomized`` evaluates every entry a second time on the same seeds with ``randomize=True`` (domain
randomization: a robot drawn per episode from the env's default ranges, kangaroo_gym.envs.randomization) and adds its
success rate as a column: how much of an entry's success survives the uncertainty of the robot's parameters.

``--readme FILE`` rewrites the table between the markers ``<!-- leaderboard:start -->`` and
``<!-- leaderboard:end -->`` of that file, so the README shows what this command printed.
"""

from __future__ import annotations

import argparse
import json
import math
import re
import shutil
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from evaluation.evaluate import evaluate
from kangaroo_gym import tasks
from kangaroo_gym.metrics import json_default, summarize

#: The planar tasks of the registry (``kangaroo_gym.tasks``) by short name: env id, the baselines to compare
#: against, and the task metric of the table (key, label, better direction).
TASKS: dict[str, dict[str, Any]] = {
    t.short: {"env": t.env_id("planar"), "baselines": t.baselines, "metric": t.score} for t in tasks.TASKS.values()
}
#: Extra columns of the table: (metric key, label).
EXTRA = (("duration_s", "time up (s)"),)
MARK_START, MARK_END = "<!-- leaderboard:start -->", "<!-- leaderboard:end -->"
#: Env keyword arguments that change the robot's dynamics rather than the reward: a run trained with one is
#: evaluated with it too (its entry records them as ``env_kwargs``); every other keyword (reward weights) is not.
DYNAMICS_KWARGS = ("slack_wires",)


def run_dynamics(run_dir: Path) -> dict[str, Any]:
    """The dynamics keyword arguments (``DYNAMICS_KWARGS``) a published run was trained with, from its config.yml."""
    path = Path(run_dir) / "config.yml"
    if not path.exists():
        return {}
    kwargs = (yaml.safe_load(path.read_text()) or {}).get("env_kwargs") or {}
    return {k: kwargs[k] for k in DYNAMICS_KWARGS if k in kwargs}


def published_runs(results: Path, env_id: str) -> dict[str, list[Path]]:
    """``{algo: [seed directories]}`` of the runs published for ``env_id`` (those holding a final_model.zip)."""
    name = env_id.split("/")[-1]
    out: dict[str, list[Path]] = {}
    for algo_dir in sorted(p for p in Path(results).iterdir() if p.is_dir()) if Path(results).exists() else []:
        seeds = sorted(
            (d for d in (algo_dir / name).glob("seed*") if (d / "final_model.zip").exists()),
            key=lambda d: int(re.sub(r"\D", "", d.name) or 0),
        )
        if seeds:
            out[algo_dir.name] = seeds
    return out


def _entry(episodes: list[dict[str, float]], seeds: dict[str, list[dict[str, float]]] | None = None) -> dict:
    entry: dict[str, Any] = {"n_episodes": len(episodes), "summary": summarize(episodes), "episodes": episodes}
    if seeds is not None:
        entry["n_seeds"] = len(seeds)
        entry["per_seed"] = {
            name: {
                "success": float(np.mean([e["success"] for e in eps])),
                "return": float(np.mean([e["return"] for e in eps])),
            }
            for name, eps in seeds.items()
        }
        entry["best_seed"] = max(
            entry["per_seed"], key=lambda s: (entry["per_seed"][s]["success"], entry["per_seed"][s]["return"])
        )
    return entry


#: The keyword of the randomized column (``--randomized``).
RANDOMIZED = {"randomize": True}


def _randomized(episodes: list[dict[str, float]]) -> dict[str, Any]:
    return {"env_kwargs": RANDOMIZED, "n_episodes": len(episodes), "summary": summarize(episodes), "episodes": episodes}


def run_task(
    task: str,
    results: Path,
    episodes: int,
    seed: int,
    progress: bool = True,
    baselines: tuple[str, ...] | None = None,
    randomized: bool = False,
) -> dict[str, Any]:
    """Evaluate the baselines and the published runs of one task (with ``randomized``, each also under
    ``randomize=True``, as the entry's ``"randomized"``); returns ``{"env", "entries"}``."""
    spec = TASKS[task]
    env_id = spec["env"]
    entries: dict[str, Any] = {}
    names = spec["baselines"] if baselines is None else baselines
    if names:
        res = evaluate(env_id, list(names), episodes, seed, progress=progress)
        rand = (
            evaluate(env_id, list(names), episodes, seed, env_kwargs=RANDOMIZED, progress=progress)
            if randomized
            else None
        )
        for name in names:
            entries[name] = {"kind": "baseline", **_entry([e for e in res["episodes"] if e["policy"] == name])}
            if rand is not None:
                entries[name]["randomized"] = _randomized([e for e in rand["episodes"] if e["policy"] == name])
    for algo, seed_dirs in published_runs(results, env_id).items():
        per_seed: dict[str, list[dict[str, float]]] = {}
        rand_episodes: list[dict[str, float]] = []
        dynamics = run_dynamics(seed_dirs[0])  # one label = one training setup (training.publish.run_label)
        for d in seed_dirs:
            res = evaluate(env_id, [str(d / "final_model.zip")], episodes, seed, env_kwargs=dynamics, progress=progress)
            per_seed[d.name] = [{**e, "run": d.name} for e in res["episodes"]]
            if randomized:
                res = evaluate(
                    env_id,
                    [str(d / "final_model.zip")],
                    episodes,
                    seed,
                    env_kwargs={**dynamics, **RANDOMIZED},
                    progress=progress,
                )
                rand_episodes += [{**e, "run": d.name} for e in res["episodes"]]
        pooled = [e for eps in per_seed.values() for e in eps]
        entries[algo] = {"kind": "learned", "runs": [str(d) for d in seed_dirs], **_entry(pooled, per_seed)}
        if dynamics:
            entries[algo]["env_kwargs"] = dynamics
        if randomized:
            entries[algo]["randomized"] = _randomized(rand_episodes)
    return {"env": env_id, "episodes": episodes, "seed": seed, "entries": entries}


def _fmt(s: dict[str, float] | None, digits: int) -> str:
    if s is None or not math.isfinite(s["mean"]):
        return "-"
    return f"{s['mean']:.{digits}f} ± {s['std']:.{digits}f}"


def format_markdown(board: dict[str, Any]) -> str:
    """One markdown table: a row per task and policy (and a randomized-robot column when the board has one)."""
    randomized = any("randomized" in e for tb in board["tasks"].values() for e in tb["entries"].values())
    lines = [
        "| task | policy | seeds × episodes | success rate | "
        + ("success, randomized robot | " if randomized else "")
        + "task metric | "
        + " | ".join(label for _, label in EXTRA)
        + " | per-seed success |",
        "|---|---|---|---|" + ("---|" if randomized else "") + "---|" + "---|" * len(EXTRA) + "---|",
    ]
    for task, tb in board["tasks"].items():
        key, label, better = TASKS[task]["metric"]
        for name, e in tb["entries"].items():
            s = e["summary"]
            seeds = e.get("n_seeds", 1)
            per_seed = ", ".join(f"{v['success']:.1f}" for v in e.get("per_seed", {}).values()) or "—"
            rand = (
                (_fmt(e["randomized"]["summary"].get("success"), 2) if "randomized" in e else "—") + " | "
                if randomized
                else ""
            )
            lines.append(
                f"| {task} | {name}{' (learned)' if e['kind'] == 'learned' else ''} | "
                f"{seeds} × {tb['episodes']} | {_fmt(s.get('success'), 2)} | {rand}"
                f"{label}: {_fmt(s.get(key), 3)} ({better} is better) | "
                + " | ".join(_fmt(s.get(k), 2) for k, _ in EXTRA)
                + f" | {per_seed} |"
            )
    return "\n".join(lines)


def write_readme(path: Path, table: str, command: str) -> None:
    text = Path(path).read_text()
    if MARK_START not in text or MARK_END not in text:
        raise ValueError(f"{path} has no {MARK_START} ... {MARK_END} block to rewrite")
    head, rest = text.split(MARK_START, 1)
    _, tail = rest.split(MARK_END, 1)
    block = f"{MARK_START}\n`{command}`:\n\n{table}\n{MARK_END}"
    Path(path).write_text(head + block + tail)


def write_best(board: dict[str, Any], results: Path) -> list[Path]:
    """Point ``results/{algo}/{env name}/best`` (a relative symlink) at each learned entry's best seed."""
    out = []
    for tb in board["tasks"].values():
        for algo, e in tb["entries"].items():
            if e["kind"] != "learned":
                continue
            dst = Path(results) / algo / tb["env"].split("/")[-1] / "best"
            if dst.is_symlink() or dst.is_file():
                dst.unlink()
            elif dst.exists():
                shutil.rmtree(dst)
            dst.symlink_to(e["best_seed"], target_is_directory=True)
            out.append(dst)
    return out


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--tasks", nargs="+", default=list(TASKS), choices=list(TASKS))
    parser.add_argument("--results", default="results", help="published runs (training.publish)")
    parser.add_argument("--episodes", type=int, default=10, help="per policy and seed")
    parser.add_argument("--seed", type=int, default=0, help="episode k uses seed + k")
    parser.add_argument("--json", default=None, help="write the leaderboard here")
    parser.add_argument("--readme", default=None, help="rewrite the leaderboard block of this markdown file")
    parser.add_argument("--write-best", action="store_true", help="link .../best to each best seed")
    parser.add_argument(
        "--merge",
        action="store_true",
        help="keep the other tasks of an existing --json file (re-evaluate only --tasks)",
    )
    parser.add_argument(
        "--randomized", action="store_true", help="also evaluate every entry under randomize=True (its own column)"
    )
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error("--episodes must be at least 1")
    if args.merge and not (args.json and Path(args.json).exists()):
        parser.error("--merge needs an existing --json file")
    board = json.loads(Path(args.json).read_text()) if args.merge else {"tasks": {}}
    if args.merge and (board.get("episodes"), board.get("seed")) != (args.episodes, args.seed):
        parser.error(
            f"--merge: {args.json} was made with --episodes {board.get('episodes')} --seed "
            f"{board.get('seed')}; use the same"
        )
    for t in args.tasks:
        board["tasks"][t] = run_task(
            t, Path(args.results), args.episodes, args.seed, not args.no_progress, randomized=args.randomized
        )
    board["tasks"] = {t: board["tasks"][t] for t in TASKS if t in board["tasks"]}  # table order
    board["episodes"], board["seed"] = args.episodes, args.seed
    table = format_markdown(board)
    print(table)
    command = (
        f"python -m evaluation.leaderboard --tasks {' '.join(board['tasks'])} --episodes {args.episodes} "
        f"--seed {args.seed}" + (" --randomized" if args.randomized else "")
    )
    board["command"] = command
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        Path(args.json).write_text(json.dumps(board, indent=1, default=json_default))
    if args.readme:
        write_readme(Path(args.readme), table, command)
    if args.write_best:
        for d in write_best(board, Path(args.results)):
            print(f"best: {d}")
    return board


if __name__ == "__main__":
    main()
