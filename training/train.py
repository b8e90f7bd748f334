"""Train a stable-baselines3 agent on a kangaroo_gym task; resumable.

    python -m training.train --algo ppo --env kangaroo_gym/KangarooHop-v1
    python -m training.train --algo sac --env kangaroo_gym/KangarooJump-v1 --seed 2 --n-timesteps 2e5
    python -m training.train --algo ppo --env kangaroo_gym/KangarooHop-v1 --hyperparams learning_rate:3e-4 n_steps:512
    python -m training.train --resume runs/kangaroo_gym_KangarooHop-v1__ppo__1__1765600000 [--n-timesteps 2e6]

Hyperparameters: the entry of ``--env`` in ``training/hyperparams/{algo}.yml`` (rl-baselines3-zoo format), then
``--hyperparams key:value ...``, then ``--n-envs`` / ``--n-timesteps``. Run directory
``{runs-dir}/{env with / as _}__{algo}__{seed}__{unix time}``:

    config.yml         everything needed to rebuild the run (algo, env, seed, the hyperparameters actually used in
                       zoo format, env_kwargs, vec env, eval/checkpoint settings, command, versions)
    hyperparams.yml    the same hyperparameters as a one-entry zoo conf file (``rl_zoo3.train --conf-file``)
    tb/                TensorBoard events, every session of the run in this one directory
    monitor/           per-env episode CSVs (return, length, time and the task metrics of ``monitor_kwargs``)
    checkpoints/       rl_model_{steps}_steps.zip + rl_model_vecnormalize_{steps}_steps.pkl
                       (+ rl_model_replay_buffer_{steps}_steps.pkl, newest only) every --save-freq steps and on stop
    eval/              evaluations.npz, best_model.zip, best_vecnormalize.pkl
    final_model.zip, vecnormalize.pkl    when the budget is reached
    sessions.csv       one row per session: UTC start/end, steps at start/end, wall time, how it ended (rewritten at
                       every checkpoint: a killed session keeps its row, up to its last checkpoint)

Every file is written atomically (``training/atomic.py``: beside, fsynced, renamed), so a kill -9 or a power cut
leaves each file old or new, never torn. SIGINT (Ctrl-C) or SIGTERM stops at the next env step and saves a
checkpoint (exit code 128 + signal); ``--resume RUN_DIR`` loads the newest checkpoint that loads (saying which it
skipped and why) and continues the same step counter, learning-rate schedule, TensorBoard directory (what the
killed session logged after the checkpoint is purged from view) and monitor files (cut back to the checkpoint, so
no episode counts twice; an unreadable evaluation history, monitor row or session row is set aside, said so, and
never stops the resume). A resumed run differs from an uninterrupted one only in its
random streams (the envs are reseeded with seed + steps) and the partial episodes/rollout at the interruption.
"""

from __future__ import annotations

import argparse
import csv
import datetime as dt
import inspect
import platform
import shlex
import signal
import subprocess
import sys
import time
import traceback
from pathlib import Path
from typing import Any

import gymnasium as gym
import torch
import yaml
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.logger import Logger, TensorBoardOutputFormat, make_output_format
from stable_baselines3.common.utils import set_random_seed
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecEnv, VecNormalize
from torch.utils.tensorboard import SummaryWriter

from training import atomic
from training import callbacks as cb
from training.config import Experiment, default_conf_file, load_hyperparams, parse_overrides, preprocess

ALGOS = {"ppo": PPO, "sac": SAC}
EVAL_SEED_OFFSET = 10_000  # evaluation episodes start from seeds seed + 10000, ... (disjoint from training's)
#: options a resumed run may change; everything else comes from its config.yml
RESUMABLE_OPTIONS = (
    "n_timesteps",
    "save_freq",
    "eval_freq",
    "n_eval_episodes",
    "device",
    "num_threads",
    "progress_bar",
    "verbose",
)


def parse_args(argv: list[str] | None = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    p.add_argument("--algo", choices=sorted(ALGOS), default="ppo")
    p.add_argument("--env", default="kangaroo_gym/KangarooHop-v1", help="registered env id")
    p.add_argument("--conf-file", default=None, help="zoo-format YAML (default training/hyperparams/{algo}.yml)")
    p.add_argument(
        "--hyperparams",
        "-params",
        nargs="+",
        default=None,
        metavar="KEY:VALUE",
        help="override hyperparameters: learning_rate:3e-4 n_steps:512 'policy_kwargs:dict(net_arch=[64])'",
    )
    p.add_argument("--n-timesteps", "-n", type=float, default=None, help="total env steps (overrides n_timesteps)")
    p.add_argument("--n-envs", type=int, default=None, help="parallel envs (overrides n_envs)")
    p.add_argument(
        "--vec-env",
        choices=("auto", "dummy", "subproc"),
        default="auto",
        help="auto: SubprocVecEnv for n_envs > 1, DummyVecEnv for 1",
    )
    p.add_argument("--env-kwargs", nargs="+", default=None, metavar="KEY:VALUE", help="keyword arguments of gym.make")
    p.add_argument(
        "--eval-env-kwargs",
        nargs="+",
        default=None,
        metavar="KEY:VALUE",
        help="keyword arguments of the evaluation env that differ from --env-kwargs (e.g. start_states:None, so "
        "that a run trained with start states is evaluated from the task's own start)",
    )
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--runs-dir", default="runs")
    p.add_argument(
        "--save-freq",
        type=int,
        default=None,
        help="env steps between checkpoints (default 20000; 0: only at the end or on a signal)",
    )
    p.add_argument("--eval-freq", type=int, default=None, help="env steps between evaluations (default 20000; 0: none)")
    p.add_argument("--n-eval-episodes", type=int, default=None, help="episodes per evaluation (default 5)")
    p.add_argument("--device", default=None, help="torch device (default auto)")
    p.add_argument(
        "--num-threads",
        type=int,
        default=None,
        help="torch CPU threads (default 1: these small networks gain nothing from more, and on a busy "
        "2-core machine a second thread makes updates 2-3x slower; 0: torch's default)",
    )
    p.add_argument("--no-progress-bar", dest="progress_bar", action="store_false", default=None)
    p.add_argument("--verbose", type=int, default=None, help="0: quiet, 1: SB3 tables (default 1)")
    p.add_argument("--resume", default=None, metavar="RUN_DIR", help="continue this run from its newest checkpoint")
    return p.parse_args(argv)


DEFAULTS = {
    "save_freq": 20_000,
    "eval_freq": 20_000,
    "n_eval_episodes": 5,
    "device": "auto",
    "num_threads": 1,
    "progress_bar": True,
    "verbose": 1,
}


# -- configuration ---------------------------------------------------------------------------------------------------

#: What a run's config.yml must hold to be resumed: one cut short (a power cut during a write in place, before the
#: writes were atomic) lacks its last keys (``versions`` is written last).
REQUIRED_CONFIG_KEYS = frozenset({"algo", "env", "seed", "hyperparams", "env_kwargs", "vec_env", *DEFAULTS, "versions"})


def _versions() -> dict[str, str]:
    import mujoco
    import stable_baselines3
    import torch

    import kangaroo_gym

    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=Path(__file__).resolve().parent
        ).stdout.strip()
    except OSError:
        commit = ""
    versions = {
        "python": platform.python_version(),
        "stable_baselines3": stable_baselines3.__version__,
        "torch": torch.__version__,
        "gymnasium": gym.__version__,
        "mujoco": mujoco.__version__,
        "kangaroo_gym": kangaroo_gym.__version__,
        "git_commit": commit,
    }
    return {k: str(v) for k, v in versions.items()}  # torch's version is a str subclass YAML cannot write


def new_config(args: argparse.Namespace) -> dict[str, Any]:
    """The config of a new run from the command line."""
    conf_file = Path(args.conf_file) if args.conf_file else default_conf_file(args.algo)
    hyperparams = load_hyperparams(conf_file, args.env)
    hyperparams.update(parse_overrides(args.hyperparams))
    if args.n_timesteps is not None:
        hyperparams["n_timesteps"] = float(args.n_timesteps)
    if args.n_envs is not None:
        hyperparams["n_envs"] = args.n_envs
    n_envs = int(hyperparams.get("n_envs", 1))
    vec_env = args.vec_env if args.vec_env != "auto" else ("subproc" if n_envs > 1 else "dummy")
    if conf_file.resolve().is_relative_to(Path.cwd()):
        conf_file = conf_file.resolve().relative_to(Path.cwd())
    config = {
        "algo": args.algo,
        "env": args.env,
        "seed": args.seed,
        "conf_file": str(conf_file),
        "hyperparams": dict(sorted(hyperparams.items())),
        "env_kwargs": parse_overrides(args.env_kwargs),
        "eval_env_kwargs": parse_overrides(args.eval_env_kwargs),
        "vec_env": vec_env,
    }
    for key, default in DEFAULTS.items():
        value = getattr(args, key)
        config[key] = default if value is None else value
    return config


def resumed_config(args: argparse.Namespace, run_dir: Path) -> dict[str, Any]:
    """The saved config of ``run_dir`` with the options a resumed session may change."""
    config = None
    for path in (run_dir / "config.yml", run_dir / "checkpoints" / "config.yml"):  # the second: the copy
        try:
            config = yaml.safe_load(path.read_text())
            missing = REQUIRED_CONFIG_KEYS - set(config) if isinstance(config, dict) else REQUIRED_CONFIG_KEYS
            if not missing:
                break
            raise ValueError(f"not a whole run config: no {', '.join(sorted(missing))}")
        except (OSError, ValueError, yaml.YAMLError) as exc:
            print(f"warning: cannot read {path} ({type(exc).__name__}: {exc})", flush=True)
            config = None
    if config is None:
        raise SystemExit(f"{run_dir} has no readable config.yml (nor a copy in checkpoints/): cannot resume")
    if args.n_timesteps is not None:
        config["hyperparams"]["n_timesteps"] = float(args.n_timesteps)
    for key in RESUMABLE_OPTIONS[1:]:
        if getattr(args, key) is not None:
            config[key] = getattr(args, key)
    return config


def run_name(config: dict[str, Any]) -> str:
    return f"{config['env'].replace('/', '_')}__{config['algo']}__{config['seed']}__{int(time.time())}"


def write_config(run_dir: Path, config: dict[str, Any]) -> None:
    """config.yml (and a copy beside the checkpoints, for a resume that finds config.yml damaged) and
    hyperparams.yml, each written atomically."""
    text = yaml.safe_dump(config, sort_keys=False)
    atomic.write_text(run_dir / "config.yml", text)
    atomic.write_text(run_dir / "checkpoints" / "config.yml", text)
    atomic.write_text(run_dir / "hyperparams.yml", yaml.safe_dump({config["env"]: config["hyperparams"]}))


def trim_monitor(monitor_dir: Path, steps_per_env: int) -> None:
    """Make each Monitor CSV of a resumed run end at the checkpoint: keep the episodes that ended at or before
    ``steps_per_env`` steps of their env (the later ones are replayed from the checkpoint and would be counted
    twice) and every readable row (a torn last line is dropped); say what was dropped."""
    for path in sorted(monitor_dir.glob("*.monitor.csv")):
        lines = path.read_text(errors="replace").splitlines(keepends=True)
        head = [ln for ln in lines[:2] if ln.startswith("#") or ln.startswith("r,")]
        kept, total, dropped = [], 0, 0
        for line in lines[len(head) :]:
            fields = line.rstrip("\n").split(",")
            try:
                length = int(fields[1])
                float(fields[0]), float(fields[2])
            except (IndexError, ValueError):
                dropped += 1
                continue
            if total + length > steps_per_env or not line.endswith("\n"):
                dropped += 1
                continue
            total += length
            kept.append(line)
        if dropped:
            print(
                f"{path.name}: {dropped} row(s) after the checkpoint or unreadable dropped "
                f"({len(kept)} episodes, {total} steps kept)",
                flush=True,
            )
            atomic.write_text(path, "".join(head + kept))


# -- environments ----------------------------------------------------------------------------------------------------


def env_factory(env_id: str, in_subprocess: bool):
    """``make_vec_env``'s env callable. In SubprocVecEnv workers it ignores SIGINT and SIGTERM: Ctrl-C reaches the
    whole process group, and the main process must find its workers alive to stop cleanly and save."""

    def make(**kwargs) -> gym.Env:
        if in_subprocess:
            signal.signal(signal.SIGINT, signal.SIG_IGN)
            signal.signal(signal.SIGTERM, signal.SIG_IGN)
        import kangaroo_gym  # noqa: F401  (registers the ids in a fresh worker process)

        return gym.make(env_id, **kwargs)

    return make


def env_kwargs_of(config: dict[str, Any], eval_env: bool = False) -> dict[str, Any]:
    """The keyword arguments of the run's training env, or of its evaluation env (``env_kwargs`` updated with
    ``eval_env_kwargs``; a run made before that option has none)."""
    kwargs = dict(config.get("env_kwargs") or {})
    if eval_env:
        kwargs.update(config.get("eval_env_kwargs") or {})
    return kwargs


def make_envs(
    config: dict[str, Any], exp: Experiment, run_dir: Path, seed: int, eval_env: bool = False, resuming: bool = False
) -> VecEnv:
    """The (Monitor-wrapped, env_wrapper-wrapped) vector env of the run; VecNormalize is added by the caller."""
    subproc = config["vec_env"] == "subproc" and not eval_env
    monitor_kwargs = dict(exp.monitor_kwargs)
    if resuming and not eval_env:
        monitor_kwargs["override_existing"] = False  # append to the first session's monitor CSVs
    return make_vec_env(
        env_factory(config["env"], subproc),
        n_envs=1 if eval_env else exp.n_envs,
        seed=seed,
        env_kwargs=env_kwargs_of(config, eval_env),
        monitor_dir=None if eval_env else str(run_dir / "monitor"),
        monitor_kwargs=monitor_kwargs,
        wrapper_class=exp.wrap_env(),
        vec_env_cls=SubprocVecEnv if subproc else DummyVecEnv,
    )


# -- the run ---------------------------------------------------------------------------------------------------------


class SessionLog:
    """The run's ``sessions.csv``: one row per session, written when the session starts and rewritten at every
    checkpoint and at the end, so a session that dies without a clean stop (kill -9, the end of a machine session)
    still records its steps and wall time up to its last checkpoint, which is where ``--resume`` continues. Such a
    row is left saying ``running``; the next session marks it ``killed``."""

    FIELDS = ("started_utc", "ended_utc", "start_step", "end_step", "wall_time_s", "status")
    RUNNING, KILLED = "running", "killed (no clean stop: steps and time up to its last checkpoint)"

    def __init__(self, run_dir: Path, start_step: int):
        self.path = run_dir / "sessions.csv"
        self.rows: list[dict[str, Any]] = []
        if self.path.exists():
            try:
                with self.path.open(newline="") as f:
                    rows = list(csv.DictReader(f))
            except (OSError, csv.Error, UnicodeDecodeError) as exc:
                rows = []
                print(f"warning: {self.path} is unreadable ({exc}); its session rows are lost", flush=True)
            self.rows = [r for r in rows if set(self.FIELDS) <= set(r) and None not in r.values()]
            if len(self.rows) < len(rows):
                print(f"warning: {len(rows) - len(self.rows)} damaged row(s) of {self.path} dropped", flush=True)
        if self.rows and self.rows[-1]["status"] == self.RUNNING:
            # Its last checkpoint is the one this session starts from: a kill between writing a checkpoint and
            # rewriting this file left the row one checkpoint behind (or a damaged newest checkpoint was skipped).
            self.rows[-1]["status"] = self.KILLED
            self.rows[-1]["end_step"] = start_step
        now = _utc_now()
        self.row = {
            "started_utc": now,
            "ended_utc": now,
            "start_step": start_step,
            "end_step": start_step,
            "wall_time_s": 0.0,
            "status": self.RUNNING,
        }
        self.rows.append(self.row)
        self._t0 = time.monotonic()
        self._write()

    def update(self, step: int, status: str = RUNNING) -> None:
        self.row.update(
            ended_utc=_utc_now(), end_step=step, wall_time_s=round(time.monotonic() - self._t0, 1), status=status
        )
        self._write()

    def _write(self) -> None:
        with atomic.replacing(self.path) as tmp, tmp.open("w", newline="") as f:  # a kill leaves the old file
            writer = csv.DictWriter(f, fieldnames=list(self.FIELDS))
            writer.writeheader()
            writer.writerows(self.rows)


class _TensorBoard(TensorBoardOutputFormat):
    """SB3's TensorBoard output with torch's ``purge_step``: events at or after it, logged by an earlier session
    that was killed, are hidden when this session logs its own."""

    def __init__(self, folder: str, purge_step: int | None = None):  # the state of SB3's __init__, plus purge_step
        self.writer = SummaryWriter(log_dir=folder, purge_step=purge_step)
        self._is_closed = False


def _utc_now() -> str:
    return dt.datetime.now(dt.UTC).isoformat(timespec="seconds")


def _yaml_callbacks(exp: Experiment) -> list[BaseCallback]:
    """The ``callback:`` entries of the hyperparameters (as the zoo builds them), EpisodeInfoCallback always."""
    callbacks = [cls(**kwargs) for cls, kwargs in exp.callbacks]
    if not any(isinstance(c, cb.EpisodeInfoCallback) for c in callbacks):
        callbacks.append(cb.EpisodeInfoCallback())
    return callbacks


def _check_hyperparams(algo_cls, exp: Experiment) -> None:
    accepted = set(inspect.signature(algo_cls.__init__).parameters)
    unknown = sorted(set(exp.model_kwargs) - accepted)
    if unknown:
        raise SystemExit(f"{algo_cls.__name__} has no hyperparameter {', '.join(unknown)}")


def train(argv: list[str] | None = None) -> Path:
    """Run (or resume) a training; returns the run directory. Exits with 128 + signal after a SIGINT/SIGTERM."""
    args = parse_args(argv)
    resuming = args.resume is not None
    if resuming:
        run_dir = Path(args.resume)
        config = resumed_config(args, run_dir)
    else:
        config = new_config(args)
        _check_hyperparams(ALGOS[config["algo"]], preprocess(config["hyperparams"]))  # before any file is written
        run_dir = Path(args.runs_dir) / run_name(config)
        run_dir.mkdir(parents=True, exist_ok=False)
        config["command"] = (
            shlex.join([Path(sys.executable).name, "-m", "training.train", *sys.argv[1:]])
            if argv is None
            else shlex.join(["python", "-m", "training.train", *argv])
        )
        config["versions"] = _versions()
    algo_cls = ALGOS[config["algo"]]
    exp = preprocess(config["hyperparams"])
    off_policy = config["algo"] == "sac"
    ckpt_dir = run_dir / "checkpoints"
    verbose = config["verbose"]

    if resuming:
        for stale in sorted(run_dir.rglob("*.tmp")):  # a file a killed session was writing: never renamed, unused
            print(f"removing {stale.relative_to(run_dir)}: a write the killed session did not finish", flush=True)
            stale.unlink()
        candidates = cb.complete_checkpoints(ckpt_dir, exp.normalize, off_policy)
        if not candidates:
            raise SystemExit(f"{ckpt_dir} holds no complete checkpoint to resume from")
    write_config(run_dir, config)  # a resumed run records its (possibly extended) budget
    if config.get("num_threads", 1) > 0:
        torch.set_num_threads(config["num_threads"])

    if resuming:
        # The newest checkpoint that loads: a damaged one (a file cut short by a power cut) is skipped, said so.
        model = None
        for step, paths in candidates:
            seed = config["seed"] + step  # new seeds for a resumed session, or it would replay the first one's
            set_random_seed(seed)
            trim_monitor(run_dir / "monitor", step // exp.n_envs)
            env = make_envs(config, exp, run_dir, seed, resuming=True)
            try:
                if exp.normalize:
                    env = VecNormalize.load(str(paths["vecnormalize"]), env)
                model = algo_cls.load(paths["model"], env=env, device=config["device"])
                if off_policy:
                    model.load_replay_buffer(paths["replay_buffer"])
            except Exception as exc:  # noqa: BLE001  (zip, pickle, EOF or shape errors of a damaged file)
                print(
                    f"skipping checkpoint {paths['model'].name}: it does not load ({type(exc).__name__}: {exc})",
                    flush=True,
                )
                env.close()
                model = None
                continue
            model.set_random_seed(seed)
            print(f"resuming {run_dir} at {model.num_timesteps} steps from {paths['model'].name}", flush=True)
            break
        if model is None:
            raise SystemExit(f"no checkpoint in {ckpt_dir} loads: cannot resume")
    else:
        seed = config["seed"]
        set_random_seed(seed)
        env = make_envs(config, exp, run_dir, seed)
        if exp.normalize:
            env = VecNormalize(env, **exp.normalize_kwargs)
        model = algo_cls(exp.policy, env, seed=seed, verbose=verbose, device=config["device"], **exp.model_kwargs)
    # On resume, TensorBoard hides what the killed session logged after the checkpoint (it is replayed).
    tb = _TensorBoard(str(run_dir / "tb"), purge_step=model.num_timesteps if resuming else None)
    model.set_logger(
        Logger(str(run_dir / "tb"), [make_output_format("stdout", str(run_dir / "tb")), tb] if verbose else [tb])
    )

    n_envs = exp.n_envs
    stopper = cb.StopOnSignal()
    callbacks: list[BaseCallback] = [stopper, *_yaml_callbacks(exp)]
    session = SessionLog(run_dir, model.num_timesteps)
    callbacks.append(
        cb.CheckpointCallback(
            ckpt_dir,
            max(config["save_freq"] // n_envs, 1) if config["save_freq"] else 0,
            verbose=verbose,
            on_save=session.update,
        )
    )
    eval_env = None
    if config["eval_freq"]:
        eval_env = make_envs(config, exp, run_dir, config["seed"] + EVAL_SEED_OFFSET, eval_env=True)
        if exp.normalize:
            eval_kwargs = {**exp.normalize_kwargs, "training": False, "norm_reward": False}
            eval_env = VecNormalize(eval_env, **eval_kwargs)
        callbacks.append(
            cb.EvalCallback(
                eval_env,
                max(config["eval_freq"] // n_envs, 1),
                config["n_eval_episodes"],
                config["seed"] + EVAL_SEED_OFFSET,
                log_dir=run_dir / "eval",
                verbose=verbose,
            )
        )

    remaining = exp.n_timesteps - model.num_timesteps
    status = "finished"
    stopper.install()
    try:
        if remaining > 0:
            model.learn(
                remaining,
                callback=callbacks,
                reset_num_timesteps=not resuming,
                progress_bar=config["progress_bar"],
                tb_log_name=config["algo"],
            )
        if stopper.received is not None:
            status = f"interrupted ({signal.Signals(stopper.received).name})"
    except KeyboardInterrupt:
        status = "interrupted (KeyboardInterrupt)"
    except Exception:
        if stopper.received is None:
            status = "crashed"
            raise
        # A signal that also reached the env workers can break the vector env mid-step: the model is still whole.
        traceback.print_exc()
        status = f"interrupted ({signal.Signals(stopper.received).name})"
    finally:
        stopper.uninstall()
        if model.logger.name_to_value:
            model.logger.dump(model.num_timesteps)  # what the last, interrupted iteration recorded
        path = cb.save_checkpoint(model, ckpt_dir)
        print(f"{status} at {model.num_timesteps} steps; checkpoint {path}", flush=True)
        if status == "finished":
            if exp.normalize:
                atomic.save_vecnormalize(model.get_vec_normalize_env(), run_dir / "vecnormalize.pkl")
            atomic.save_model(model, run_dir / "final_model.zip")
        session.update(model.num_timesteps, status)
        for venv in (env, eval_env):
            try:
                if venv is not None:
                    venv.close()
            except (EOFError, BrokenPipeError, ConnectionResetError):
                pass
    if stopper.received is not None:
        sys.exit(128 + stopper.received)
    return run_dir


def main() -> None:
    train()


if __name__ == "__main__":
    main()
