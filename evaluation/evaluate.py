"""Evaluate policies on a kangaroo task: built-in analytic controllers or stable-baselines3 models.

    python -m evaluation.evaluate --env kangaroo_gym/KangarooHop-v0 --policy raibert --episodes 10 --seed 0
    python -m evaluation.evaluate --env kangaroo_gym/KangarooJump-v0 --policy jump-paper --policy jump-max \
        --json results.json --plot plots/ --video videos/

``--policy`` (repeatable, or several after one flag) is a built-in controller name
(``kangaroo_gym.controllers.CONTROLLERS``: raibert, hop-cycle, jump-paper, jump-max, jump-land, tailsit,
tailsit-paper), ``random``
(uniform actions), ``pretension`` (every wire at min_tension), ``rllib:CHECKPOINT`` (an RLlib checkpoint of
``training.rllib``, or its run directory; needs the ``rllib`` extra), or the path of a stable-baselines3 ``.zip``;
its VecNormalize statistics are loaded when a file ``vecnormalize.pkl`` or ``<name>_vecnormalize.pkl`` sits next
to it (or given with ``--vecnormalize``), and a model trained through an ``env_wrapper`` (its run's ``config.yml``,
e.g. the joint-torque action space) is evaluated inside the same wrapper. Episode ``k`` is reset with seed ``seed + k``, the same for every policy.

Prints one table, mean ± std per metric over the episodes (metric definitions: ``kangaroo_gym/metrics.py``; the
task's own metrics: its entry in ``kangaroo_gym/tasks.py``).
``--json PATH`` writes ``{"env", "episodes": [per-episode metrics with policy and seed], "summary":
{policy: {metric: {"mean", "std", "n"}}}}``; ``--plot DIR`` writes, per policy, time plots of its first episode
(module wire tensions, torso height and pitch, forward speed, controller phase and contact forces);
``--video DIR`` an mp4 of that episode
(rendered offscreen: ``MUJOCO_GL=egl`` is set unless ``MUJOCO_GL`` is already set).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

if "--video" in sys.argv:  # the GL backend must be chosen before MuJoCo's renderer is first imported
    os.environ.setdefault("MUJOCO_GL", "egl")

import gymnasium as gym
import numpy as np
from tqdm import tqdm

import kangaroo_gym.envs  # noqa: F401  (registers the kangaroo_gym ids)
from kangaroo_gym.controllers import CONTROLLERS, make_controller
from kangaroo_gym.metrics import COMMON_METRICS, EpisodeRecorder, json_default, summarize
from kangaroo_gym.tasks import task_of

from .probe import PhysicsProbe

# -- policies -------------------------------------------------------------------------------------------------------


class RandomPolicy:
    """Uniform random actions (seeded)."""

    def __init__(self, env: gym.Env, seed: int = 0):
        self.space = env.action_space
        self.space.seed(seed)

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return self.space.sample(), state


class PretensionPolicy:
    """Every wire at the env's min_tension (action -1): the robot does nothing."""

    def __init__(self, env: gym.Env):
        self.shape = env.action_space.shape

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        return -np.ones(self.shape, np.float32), state


class SB3Policy:
    """A stable-baselines3 model, with its VecNormalize observation statistics when given."""

    ALGORITHMS = ("PPO", "SAC", "TD3", "A2C", "DDPG")

    def __init__(self, path: str, env: gym.Env, vecnormalize: str | None = None):
        import stable_baselines3 as sb3
        from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize

        if not Path(path).is_file():  # SB3 would try path + ".zip" and report that name instead
            raise FileNotFoundError(f"no SB3 model file at {path}")
        errors = []
        self.model = None
        for name in self.ALGORITHMS:
            try:
                self.model = getattr(sb3, name).load(path, device="cpu")
                break
            except Exception as exc:  # the wrong algorithm class fails to load: try the next
                errors.append(f"{name}: {exc}")
        if self.model is None:
            raise ValueError(f"could not load {path} with any of {self.ALGORITHMS}: {errors}")
        self.normalizer = None
        stats = vecnormalize or _find_vecnormalize(Path(path))
        if stats:
            venv = DummyVecEnv([lambda: env])
            self.normalizer = VecNormalize.load(str(stats), venv)
            self.normalizer.training = False
            self.normalizer.norm_reward = False

    def predict(self, obs, state=None, episode_start=None, deterministic=True):
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(np.asarray(obs, np.float32))
        return self.model.predict(obs, state=state, episode_start=episode_start, deterministic=deterministic)


def _find_vecnormalize(path: Path) -> Path | None:
    for candidate in (path.with_name(f"{path.stem}_vecnormalize.pkl"), path.with_name("vecnormalize.pkl")):
        if candidate.exists():
            return candidate
    return None


def run_config(model_path: str | Path) -> dict[str, Any] | None:
    """The ``config.yml`` of the training run a model file belongs to (next to it, as in a run or a published run,
    or one folder up, as for ``eval/best_model.zip`` and ``checkpoints/...``), or None."""
    import yaml

    path = Path(model_path)
    for folder in (path.parent, path.parent.parent):
        candidate = folder / "config.yml"
        if candidate.exists():
            with open(candidate) as f:
                config = yaml.safe_load(f)
            if isinstance(config, dict) and "hyperparams" in config:
                return config
    return None


def wrap_for_model(env: gym.Env, model_path: str | Path) -> gym.Env:
    """``env`` inside the ``env_wrapper`` the model was trained with (its run's ``config.yml``), e.g.
    ``kangaroo_gym.envs.wrappers.JointTorqueAction``; unchanged when it was trained on the bare env."""
    config = run_config(model_path)
    spec = (config or {}).get("hyperparams", {}).get("env_wrapper")
    if not spec:
        return env
    from training.config import instances  # zoo-format spec -> [(class, kwargs)], as in training

    for cls, kwargs in instances(spec):
        env = cls(env, **kwargs)
    return env


#: ``--policy rllib:PATH``: an RLlib checkpoint (or the run directory holding ``checkpoint/``) of ``training.rllib``.
RLLIB_PREFIX = "rllib:"


def _is_model(name: str) -> bool:
    """An SB3 model file (not an RLlib checkpoint: those are named with ``rllib:``)."""
    return (
        name not in CONTROLLERS
        and name not in ("random", "pretension")
        and not name.startswith(RLLIB_PREFIX)
        and (name.endswith(".zip") or Path(name).exists())
    )


def load_policy(name: str, env: gym.Env, seed: int = 0, vecnormalize: str | None = None):
    """A policy object with SB3's ``predict`` from a name or a ``.zip`` path (see the module docstring)."""
    if name in CONTROLLERS:
        return make_controller(name, env)
    if name == "random":
        return RandomPolicy(env, seed)
    if name == "pretension":
        return PretensionPolicy(env)
    if name.startswith(RLLIB_PREFIX):  # an RLlib checkpoint (training/rllib.py): needs the rllib extra
        from training.rllib import RLlibPolicy

        return RLlibPolicy(name[len(RLLIB_PREFIX) :], env)
    if _is_model(name):
        return SB3Policy(name, env, vecnormalize)
    raise ValueError(
        f"unknown policy {name!r}: a controller ({', '.join(CONTROLLERS)}), 'random', "
        "'pretension', an SB3 .zip path or rllib:CHECKPOINT"
    )


# -- episodes -------------------------------------------------------------------------------------------------------


def run_episode(
    env: gym.Env, policy, seed: int, reset_options: dict | None = None, record: bool = False, render: bool = False
) -> tuple[dict[str, float], dict[str, np.ndarray] | None, list]:
    """One episode. Returns (metrics, time series or None, video frames)."""
    base = env.unwrapped
    obs, info = env.reset(seed=seed, options=dict(reset_options or {}))
    recorder = EpisodeRecorder(base.dt, task=base)
    state, start = None, np.ones(1, bool)
    series: dict[str, list] = {
        k: []
        for k in (
            "t",
            "wire_tension",
            "torso_height",
            "forward_speed",
            "torso_pitch",
            "phase_id",
            "foot_contact",
            "tail_contact",
        )
    }
    frames = []
    if render:
        frames.append(env.render())
    t, step_count = 0.0, 0
    probe = PhysicsProbe(base.model)  # the worst joint-limit overshoot and contact depth of every physics step
    while True:
        action, state = policy.predict(obs, state=state, episode_start=start, deterministic=True)
        start = np.zeros(1, bool)
        with probe:
            obs, reward, terminated, truncated, info = env.step(action)
        t += base.dt
        recorder.add(reward, info, terminated)
        if record:
            series["t"].append(t)
            series["wire_tension"].append(np.asarray(info["wire_tension_measured"], float))
            series["torso_height"].append(info["torso_height"])
            series["forward_speed"].append(info.get("forward_speed", float(info["com_velocity"][0])))
            series["torso_pitch"].append(info["torso_pitch"])
            series["phase_id"].append(state["phase_id"] if isinstance(state, dict) else 0)
            series["foot_contact"].append(float(np.sum(info["foot_contact"])))
            series["tail_contact"].append(info["tail_contact"])
        step_count += 1
        # Video at about VIDEO_FPS, not every control step; the last step is always filmed (the fall, the landing).
        if render and (step_count % video_stride(base.dt) == 0 or terminated or truncated):
            frames.append(env.render())
        if terminated or truncated:
            break
    out = {k: np.asarray(v) for k, v in series.items()} if record else None
    if out is not None:
        out["phases"] = tuple(getattr(policy, "PHASES", ()))
        out["wire_names"] = tuple(base.wire_names)
    metrics = recorder.metrics()
    metrics["joint_limit_overshoot_rad"] = probe.overshoot
    metrics["contact_depth_m"] = probe.depth
    return metrics, out, frames


def evaluate(
    env_id: str,
    policies: list[str],
    episodes: int = 10,
    seed: int = 0,
    env_kwargs: dict | None = None,
    reset_options: dict | None = None,
    plot_dir: str | None = None,
    video_dir: str | None = None,
    vecnormalize: str | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Run every policy over the same seeded episodes; returns ``{"env", "episodes", "summary"}``."""
    env_kwargs = dict(env_kwargs or {})
    results: dict[str, Any] = {
        "env": env_id,
        "env_kwargs": env_kwargs,
        "reset_options": reset_options or {},
        "episodes": [],
        "summary": {},
    }
    total = episodes * len(policies)
    bar = tqdm(total=total, desc="episodes", disable=not progress, file=sys.stderr)
    for name in policies:
        # A model trained through an env_wrapper (e.g. the joint-torque action space) acts on that wrapper.
        wrap = (lambda e: wrap_for_model(e, name)) if _is_model(name) else (lambda e: e)
        env = wrap(gym.make(env_id, **env_kwargs))
        policy = load_policy(name, env, seed, vecnormalize)
        label = policy_label(name, list(results["summary"]))
        per_policy = []
        for k in range(episodes):
            record = k == 0 and (plot_dir is not None or video_dir is not None)
            render_env = None
            if k == 0 and video_dir is not None:
                render_env = wrap(gym.make(env_id, render_mode="rgb_array", **env_kwargs))
                policy_env = render_env
            else:
                policy_env = env
            metrics, series, frames = run_episode(
                policy_env, policy, seed + k, reset_options, record=record, render=render_env is not None
            )
            if render_env is not None:
                render_env.close()
            metrics = {"policy": label, "episode": k, "seed": seed + k, **metrics}
            per_policy.append(metrics)
            results["episodes"].append(metrics)
            if series is not None and plot_dir is not None:
                plot_episode(series, Path(plot_dir) / f"{_slug(env_id)}__{_slug(label)}.png", f"{env_id} — {label}")
            if frames:
                _write_video(frames, Path(video_dir) / f"{_slug(env_id)}__{_slug(label)}.mp4", env.unwrapped.dt)
            bar.update(1)
            bar.set_postfix(policy=label, ret=f"{metrics['return']:.1f}")
        results["summary"][label] = summarize(per_policy)
        env.close()
    bar.close()
    return results


def policy_label(name: str, taken: list[str] = ()) -> str:
    """The name of a policy in tables and file names: a controller's name, or for a model file the last three parts
    of its path without ``.zip`` and a generic ``final_model`` (``results/ppo/KangarooHop-v0/best/final_model.zip``
    -> ``ppo/KangarooHop-v0/best``), with ``#2``, ``#3`` ... when the same label is already taken."""
    label = name
    if name.startswith(RLLIB_PREFIX):  # rllib:runs/rllib/<run>/checkpoint -> rllib:<run>
        parts = Path(name[len(RLLIB_PREFIX) :]).parts
        if parts and parts[-1] == "checkpoint" and len(parts) > 1:
            parts = parts[:-1]
        label = RLLIB_PREFIX + "/".join(parts[-1:])
    elif name.endswith(".zip"):
        parts = Path(name).with_suffix("").parts
        if parts[-1] == "final_model" and len(parts) > 1:
            parts = parts[:-1]
        label = "/".join(parts[-3:])
    base, k = label, 1
    while label in taken:
        k += 1
        label = f"{base}#{k}"
    return label


def _slug(text: str) -> str:
    return text.replace("/", "_").replace("#", "-")


#: Frame rate of the harness's videos: rendering (software EGL here) costs more than the simulation, so a 100 Hz
#: control loop is filmed every ``video_stride(dt)``-th step (every 4th at 100 Hz: 25 fps, real time).
VIDEO_FPS = 25.0


def video_stride(dt: float) -> int:
    """Control steps per video frame for a control period ``dt`` (s)."""
    return max(1, int(round(1.0 / (dt * VIDEO_FPS))))


def _write_video(frames: list, path: Path, dt: float) -> None:
    import imageio.v2 as imageio

    path.parent.mkdir(parents=True, exist_ok=True)
    fps = 1.0 / (dt * video_stride(dt))  # real time
    imageio.mimsave(path, [np.asarray(f) for f in frames], fps=fps, macro_block_size=1)


def plot_episode(series: dict, path: Path, title: str = "") -> Path:
    """Wire tensions, torso height, forward speed and pitch, controller phase and contacts, against time."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = series["t"]
    fig, axes = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    tension = np.atleast_2d(series["wire_tension"])
    for i, name in enumerate(series.get("wire_names", range(tension.shape[1]))):
        axes[0].plot(t, tension[:, i], lw=0.8, label=str(name))
    axes[0].set_ylabel("module tension Kt I / r (N)")
    axes[0].legend(fontsize=6, ncol=5, loc="upper right")
    axes[1].plot(t, series["torso_height"], label="torso height (m)")
    axes[1].plot(t, series["torso_pitch"], label="torso pitch (rad)")
    axes[1].legend(fontsize=8)
    axes[1].set_ylabel("m, rad")
    axes[2].plot(t, series["forward_speed"])
    axes[2].set_ylabel("forward speed (m/s)")
    axes[3].step(t, series["phase_id"], where="post", label="phase")
    phases = series.get("phases", ())
    if phases:
        axes[3].set_yticks(range(len(phases)), phases)
    ax = axes[3].twinx()
    ax.plot(t, series["foot_contact"], "g", lw=0.6, label="feet")
    ax.plot(t, series["tail_contact"], "r", lw=0.6, label="tail")
    ax.set_ylabel("contact force (N)")
    ax.legend(fontsize=8, loc="upper right")
    axes[3].set_xlabel("time (s)")
    fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


# -- table ------------------------------------------------------------------------------------------------------------


def format_table(results: dict[str, Any]) -> str:
    """Mean ± std per metric (rows) and policy (columns)."""
    summary = results["summary"]
    task = task_of(results["env"])  # the registry's task of the env id (None: not a kangaroo id)
    metrics = list(COMMON_METRICS) + list(task.metrics if task is not None else ())
    policies = list(summary)
    rows = [["metric"] + policies]
    for m in metrics:
        row = [m]
        for p in policies:
            s = summary[p].get(m)
            row.append("-" if s is None or not math.isfinite(s["mean"]) else _fmt(s["mean"], s["std"]))
        rows.append(row)
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = ["  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _fmt(mean: float, std: float) -> str:
    scale = max(abs(mean), abs(std))
    digits = 3 if scale < 10 else (1 if scale < 1000 else 0)
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


def main(argv: list[str] | None = None) -> dict[str, Any]:
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--env", required=True, help="env id, e.g. kangaroo_gym/KangarooHop-v0")
    parser.add_argument(
        "--policy",
        action="extend",
        nargs="+",
        required=True,
        help="controller name, 'random', 'pretension', an SB3 .zip or rllib:CHECKPOINT (repeatable)",
    )
    parser.add_argument("--episodes", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0, help="episode k uses seed + k")
    parser.add_argument("--target-speed", type=float, default=None, help="Hop: target speed (m/s) of every episode")
    parser.add_argument("--env-kwargs", type=json.loads, default={}, help="JSON dict of gym.make keyword arguments")
    parser.add_argument("--vecnormalize", default=None, help="VecNormalize statistics (.pkl) for an SB3 model")
    parser.add_argument("--json", default=None, help="write per-episode and summary results here")
    parser.add_argument("--plot", default=None, help="directory for time plots of the first episode")
    parser.add_argument("--video", default=None, help="directory for an mp4 of the first episode")
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    args = parser.parse_args(argv)
    options = {"target_speed": args.target_speed} if args.target_speed is not None else None
    results = evaluate(
        args.env,
        args.policy,
        args.episodes,
        args.seed,
        args.env_kwargs,
        options,
        args.plot,
        args.video,
        args.vecnormalize,
        progress=not args.no_progress,
    )
    print(
        f"{args.env}: {args.episodes} episodes, seeds {args.seed}..{args.seed + args.episodes - 1}"
        + (f", target speed {args.target_speed} m/s" if args.target_speed is not None else "")
    )
    print(format_table(results))
    if args.json:
        Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1, default=json_default)
    return results


if __name__ == "__main__":
    main()
