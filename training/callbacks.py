"""Callbacks of a training run: episode statistics for TensorBoard, evaluation, checkpoints, stopping on a signal.

Episode metrics are the evaluation harness's (``kangaroo_gym.metrics.EpisodeRecorder``, issue 4), so training
curves and the leaderboard share one definition. TensorBoard keys, besides stable-baselines3's own
(``rollout/ep_rew_mean``, ``rollout/ep_len_mean``, ``rollout/success_rate``, ``train/...``, ``time/fps``):

    rollout/ep_reward_<term>   episode sum of ``info["reward_<term>"]`` (the terms sum to the reward)
    rollout/<metric>           every other harness metric of the episode (all tasks: peak_wire_tension_measured_N,
                               electrical_energy_J, duration_s, fell, ...; and the task's own, from the task
                               registry: e.g. KangarooHop's hop_count, mean_speed_m_s, speed_error_m_s)
                               -- means over the last 100 training episodes, undefined values (inf, NaN) left out
    eval/<metric>              the same metrics (and return, return_std, success_rate) over ``n_eval_episodes``
                               deterministic episodes every ``eval_freq`` steps, always from the same seeds
"""

from __future__ import annotations

import math
import os
import re
import signal
from collections import defaultdict, deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from stable_baselines3.common.base_class import BaseAlgorithm
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.vec_env import VecEnv, sync_envs_normalization

from kangaroo_gym.metrics import EpisodeRecorder, summarize
from kangaroo_gym.tasks import Task, task_of

from . import atomic

#: harness metrics that stable-baselines3 already logs for training episodes (rollout/ep_rew_mean, ep_len_mean,
#: success_rate)
_SB3_LOGGED = ("return", "length", "success")


def _finite(value: Any) -> float | None:
    """A finite float, or None for anything else (inf, NaN, arrays, strings)."""
    if isinstance(value, (bool, np.bool_, int, float, np.integer, np.floating)):
        value = float(value)
        return value if math.isfinite(value) else None
    return None


def _vec_env_task(env: VecEnv) -> Task | None:
    """The task (``kangaroo_gym.tasks``) of a vector env's envs, from their spec; None if they have none."""
    try:
        return task_of(env.get_attr("spec", indices=[0])[0])
    except Exception:  # an env without a spec attribute (not made by gym.make): the recorders tell from the infos
        return None


class _Episodes:
    """One :class:`kangaroo_gym.metrics.EpisodeRecorder` per env of a vector env, plus the episode sums of the
    ``reward_<term>`` entries; ``add`` returns the metrics of an episode when it ends."""

    def __init__(self, n_envs: int, dt: float, task: Task | None = None):
        self.dt = dt
        self.task = task
        self.recorders = [EpisodeRecorder(dt, task=task) for _ in range(n_envs)]
        self.sums: list[dict[str, float]] = [defaultdict(float) for _ in range(n_envs)]

    def add(self, i: int, reward: float, info: dict[str, Any], done: bool) -> dict[str, float] | None:
        # A vector env marks a time-limit end with TimeLimit.truncated; any other end is a termination (a fall).
        terminated = bool(done) and not info.get("TimeLimit.truncated", False)
        self.recorders[i].add(float(reward), info, terminated)
        sums = self.sums[i]
        for key, value in info.items():
            if key.startswith("reward_"):
                sums[f"ep_{key}"] += float(value)
        if not done:
            return None
        metrics = {**self.recorders[i].metrics(), **sums}
        self.recorders[i], self.sums[i] = EpisodeRecorder(self.dt, task=self.task), defaultdict(float)
        return metrics


def run_episodes(
    model: BaseAlgorithm, env: VecEnv, n_episodes: int, deterministic: bool = True
) -> list[dict[str, float]]:
    """Harness metrics (plus ``ep_reward_<term>`` sums) of ``n_episodes`` played by ``model`` on ``env``.

    ``env`` must not normalize rewards (an eval VecNormalize has ``norm_reward=False``): the recorded returns are
    the env's own."""
    episodes = _Episodes(env.num_envs, float(env.get_attr("dt")[0]), _vec_env_task(env))
    finished: list[dict[str, float]] = []

    def collect(local_vars, _globals):
        metrics = episodes.add(local_vars["i"], local_vars["reward"], local_vars["info"], local_vars["done"])
        if metrics is not None:
            finished.append(metrics)

    evaluate_policy(model, env, n_eval_episodes=n_episodes, deterministic=deterministic, callback=collect, warn=False)
    return finished


# -- callbacks -------------------------------------------------------------------------------------------------------


class EpisodeInfoCallback(BaseCallback):
    """Log the harness metrics and reward terms of finished training episodes (keys in the module docstring):
    means over the last ``window`` episodes, recorded for SB3's next log dump.

    Also named in the hyperparameter files (``callback:``), so ``python -m rl_zoo3.train`` logs them too.
    """

    def __init__(self, window: int = 100, verbose: int = 0):
        super().__init__(verbose)
        self.window = window

    def _on_training_start(self) -> None:
        env = self.training_env
        self._episodes = _Episodes(env.num_envs, float(env.get_attr("dt")[0]), _vec_env_task(env))
        self._buffers: dict[str, deque] = defaultdict(lambda: deque(maxlen=self.window))

    def _on_step(self) -> bool:
        # The rewards here may be VecNormalize's scaled ones, so the recorder's return is not logged (Monitor's
        # rollout/ep_rew_mean is the env's own); the infos, and so every other metric, are the env's own.
        rewards, infos, dones = self.locals["rewards"], self.locals["infos"], self.locals["dones"]
        finished = False
        for i, info in enumerate(infos):
            metrics = self._episodes.add(i, rewards[i], info, dones[i])
            if metrics is None:
                continue
            finished = True
            for key, value in metrics.items():
                value = _finite(value)
                if key not in _SB3_LOGGED and value is not None:
                    self._buffers[key].append(value)
        if finished:
            for key, values in self._buffers.items():
                self.logger.record(f"rollout/{key}", float(np.mean(values)))
        return True


class EvalCallback(BaseCallback):
    """Every ``eval_freq`` calls: play ``n_eval_episodes`` deterministic episodes on ``eval_env`` from the same seeds
    each time, log the harness summary under ``eval/``, append the main figures to ``{log_dir}/evaluations.npz``
    and keep the best policy (highest success rate, then highest mean return) as ``best_model.zip`` +
    ``best_model_vecnormalize.pkl`` in ``log_dir`` (the names ``python -m evaluation.evaluate --policy`` finds).

    ``eval_env`` is a 1-env VecEnv, Monitor-wrapped, with a VecNormalize(training=False, norm_reward=False) when
    the training env normalizes (its statistics are copied from the training env before each evaluation)."""

    def __init__(
        self,
        eval_env: VecEnv,
        eval_freq: int,
        n_eval_episodes: int = 5,
        eval_seed: int = 10_000,
        log_dir: str | Path | None = None,
        deterministic: bool = True,
        verbose: int = 1,
    ):
        super().__init__(verbose)
        self.eval_env = eval_env
        self.eval_freq, self.n_eval_episodes, self.eval_seed = eval_freq, n_eval_episodes, eval_seed
        self.log_dir = Path(log_dir) if log_dir is not None else None
        self.deterministic = deterministic
        self.best_key: tuple[float, float] | None = None
        self.history: dict[str, list] = defaultdict(list)
        if self.log_dir is not None and (self.log_dir / "evaluations.npz").exists():
            # A resumed run continues its evaluation history and its best policy; a damaged history (a file
            # written by an older version in place and torn by a kill) is set aside, not a reason to stop.
            path = self.log_dir / "evaluations.npz"
            try:
                with np.load(path) as data:
                    self.history.update({k: list(data[k]) for k in data.files})
            except Exception as exc:  # noqa: BLE001  (any unreadable file: zip, pickle or EOF errors)
                self.history.clear()
                aside = path.with_name(path.name + ".damaged")
                os.replace(path, aside)
                print(
                    f"warning: {path} is unreadable ({type(exc).__name__}: {exc}); moved to {aside.name}, "
                    "the evaluation history starts again",
                    flush=True,
                )

    def _init_callback(self) -> None:
        # On resume, evaluations after the checkpoint were made by a policy the run no longer has: drop them.
        steps = self.history.get("timesteps", [])
        keep = sum(1 for t in steps if t <= self.model.num_timesteps)
        if keep < len(steps):
            print(
                f"evaluation history: dropping {len(steps) - keep} evaluation(s) after the resumed checkpoint "
                f"({self.model.num_timesteps} steps)",
                flush=True,
            )
            for key in self.history:
                del self.history[key][keep:]
        if self.history.get("success_rate"):
            self.best_key = max(zip(self.history["success_rate"], self.history["return"]))

    def _on_step(self) -> bool:
        if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
            self.evaluate()
        return True

    def evaluate(self) -> dict[str, float]:
        sync_envs_normalization(self.training_env, self.eval_env)
        self.eval_env.seed(self.eval_seed)
        episodes = run_episodes(self.model, self.eval_env, self.n_eval_episodes, self.deterministic)
        stats = summarize(episodes)
        summary = {key: s["mean"] for key, s in stats.items() if math.isfinite(s["mean"])}
        summary["return_std"] = stats["return"]["std"]
        summary["success_rate"] = summary.pop("success")
        for key, value in summary.items():
            self.logger.record(f"eval/{key}", value)
        self.logger.record("time/total_timesteps", self.num_timesteps, exclude="tensorboard")
        self.logger.dump(self.num_timesteps)
        if self.verbose:
            print(
                f"eval at {self.num_timesteps} steps: success {summary['success_rate']:.2f}, "
                f"return {summary['return']:.2f} +- {summary['return_std']:.2f}"
            )
        if self.log_dir is not None:
            self.log_dir.mkdir(parents=True, exist_ok=True)
            self.history["timesteps"].append(self.num_timesteps)
            for key in ("success_rate", "return", "return_std", "length"):
                self.history[key].append(summary[key])
            atomic.save_npz(self.log_dir / "evaluations.npz", **{k: np.asarray(v) for k, v in self.history.items()})
            key = (summary["success_rate"], summary["return"])
            if self.best_key is None or key > self.best_key:
                self.best_key = key
                vec_normalize = self.model.get_vec_normalize_env()
                if vec_normalize is not None:  # statistics first: a best model never pairs with older ones
                    atomic.save_vecnormalize(vec_normalize, self.log_dir / "best_model_vecnormalize.pkl")
                atomic.save_model(self.model, self.log_dir / "best_model.zip")
        return summary


# -- checkpoints -----------------------------------------------------------------------------------------------------

CHECKPOINT_PREFIX = "rl_model"  # the file names of SB3's CheckpointCallback
_STEPS = re.compile(rf"^{CHECKPOINT_PREFIX}_(\d+)_steps\.zip$")


def checkpoint_paths(ckpt_dir: str | Path, steps: int) -> dict[str, Path]:
    ckpt_dir = Path(ckpt_dir)
    return {
        "model": ckpt_dir / f"{CHECKPOINT_PREFIX}_{steps}_steps.zip",
        "vecnormalize": ckpt_dir / f"{CHECKPOINT_PREFIX}_vecnormalize_{steps}_steps.pkl",
        "replay_buffer": ckpt_dir / f"{CHECKPOINT_PREFIX}_replay_buffer_{steps}_steps.pkl",
    }


def save_checkpoint(model: BaseAlgorithm, ckpt_dir: str | Path, keep_replay_buffers: int = 1) -> Path:
    """Save model, VecNormalize statistics and (off-policy) replay buffer at ``model.num_timesteps``.

    Each file is written atomically (``training.atomic``: beside, fsynced, renamed), the model last: a model
    ``.zip`` exists only when its companions do, so a process killed mid-save leaves the previous checkpoint as the
    latest complete one. Replay buffers are large (buffer_size x about 0.7 kB here), so only the newest
    ``keep_replay_buffers`` are kept (older ones are deleted only after the new checkpoint is complete).
    """
    ckpt_dir = Path(ckpt_dir)
    ckpt_dir.mkdir(parents=True, exist_ok=True)
    paths = checkpoint_paths(ckpt_dir, model.num_timesteps)
    vec_normalize = model.get_vec_normalize_env()
    if vec_normalize is not None:
        atomic.save_vecnormalize(vec_normalize, paths["vecnormalize"])
    has_buffer = getattr(model, "replay_buffer", None) is not None
    if has_buffer:
        atomic.save_replay_buffer(model, paths["replay_buffer"])
    atomic.save_model(model, paths["model"])
    if has_buffer and keep_replay_buffers > 0:
        old = sorted(
            ckpt_dir.glob(f"{CHECKPOINT_PREFIX}_replay_buffer_*_steps.pkl"), key=lambda p: int(p.name.split("_")[-2])
        )
        for path in old[:-keep_replay_buffers]:
            path.unlink()
    return paths["model"]


def complete_checkpoints(
    ckpt_dir: str | Path, needs_vecnormalize: bool, needs_replay_buffer: bool
) -> list[tuple[int, dict[str, Path]]]:
    """(steps, paths) of every complete checkpoint in ``ckpt_dir`` (all its files present), newest first."""
    ckpt_dir = Path(ckpt_dir)
    steps = sorted(
        (int(m.group(1)) for p in ckpt_dir.glob(f"{CHECKPOINT_PREFIX}_*_steps.zip") if (m := _STEPS.match(p.name))),
        reverse=True,
    )
    out = []
    for step in steps:
        paths = checkpoint_paths(ckpt_dir, step)
        if needs_vecnormalize and not paths["vecnormalize"].exists():
            continue
        if needs_replay_buffer and not paths["replay_buffer"].exists():
            continue
        out.append((step, paths))
    return out


def latest_checkpoint(
    ckpt_dir: str | Path, needs_vecnormalize: bool, needs_replay_buffer: bool
) -> tuple[int, dict[str, Path]] | None:
    """(steps, paths) of the newest complete checkpoint in ``ckpt_dir``, or None (whether it loads is the
    loader's to find out: ``training.train`` falls back to older ones)."""
    found = complete_checkpoints(ckpt_dir, needs_vecnormalize, needs_replay_buffer)
    return found[0] if found else None


class CheckpointCallback(BaseCallback):
    """:func:`save_checkpoint` every ``save_freq`` calls (one call = one step of every env), then
    ``on_save(num_timesteps)`` if given (the run's session log)."""

    def __init__(
        self,
        ckpt_dir: str | Path,
        save_freq: int,
        keep_replay_buffers: int = 1,
        verbose: int = 0,
        on_save: Callable[[int], None] | None = None,
    ):
        super().__init__(verbose)
        self.ckpt_dir, self.save_freq, self.keep_replay_buffers = Path(ckpt_dir), save_freq, keep_replay_buffers
        self.on_save = on_save

    def _on_step(self) -> bool:
        if self.save_freq > 0 and self.n_calls % self.save_freq == 0:
            path = save_checkpoint(self.model, self.ckpt_dir, self.keep_replay_buffers)
            if self.on_save is not None:
                self.on_save(self.model.num_timesteps)
            if self.verbose:
                print(f"checkpoint {path}")
        return True


class StopOnSignal(BaseCallback):
    """Turn SIGINT (Ctrl-C) and SIGTERM into a clean stop at the next env step, so the caller can save a final
    checkpoint from a consistent state. A second signal raises KeyboardInterrupt at once."""

    SIGNALS = (signal.SIGINT, signal.SIGTERM)

    def __init__(self, verbose: int = 1):
        super().__init__(verbose)
        self.received: int | None = None
        self._previous: dict[int, Any] = {}

    def install(self) -> None:
        for sig in self.SIGNALS:
            self._previous[sig] = signal.signal(sig, self._handle)

    def uninstall(self) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        self._previous.clear()

    def _handle(self, signum, _frame) -> None:
        if self.received is not None:
            raise KeyboardInterrupt
        self.received = signum
        if self.verbose:
            print(
                f"\n{signal.Signals(signum).name} received: stopping after this step and saving a checkpoint "
                "(send it again to stop at once)",
                flush=True,
            )

    def _on_step(self) -> bool:
        return self.received is None
