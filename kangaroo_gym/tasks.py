"""The task registry: everything about a kangaroo task that lives outside its env class, in one place.

Registration with Gymnasium (``kangaroo_gym.envs.register``), the episode metrics (``kangaroo_gym.metrics``), the
leaderboard (``evaluation.leaderboard``), the harness table (``evaluation.evaluate``) and training
(``training.config``: the Monitor's info keywords of a task without its own hyperparameter entry) read this table;
none of them keeps a task list of its own. Adding a task is its env file (``kangaroo_gym/envs/<task>.py``) and one
:class:`Task` in ``TASKS`` below (plus its docs, and hyperparameter entries where the task wants tuned values or
rl-baselines3-zoo must find it: the zoo looks entries up by env id).

Nothing here imports an env module: the env classes are named by entry-point strings, imported by Gymnasium when an
env is made.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

NAMESPACE = "kangaroo_gym"
#: The versions every task is registered in: ``-v1`` the faithful robot, ``-v0`` the superseded robot of
#: kangaroo_gym 0.1 (kept so that published results can be reproduced).
VERSIONS = ("v1", "v0")
#: The robot variants: (id suffix, the env's ``variant`` keyword).
VARIANTS = (("", "planar"), ("3D", "3d"))

#: A task's own episode metrics: (infos of the episode's steps, control period dt in s, TailSit's hold window in s)
#: -> {metric: value}. Called with at least one info.
EpisodeMetrics = Callable[[Sequence[dict[str, Any]], float, float], dict[str, float]]


@dataclass(frozen=True)
class Task:
    """One task of the registry.

    Attributes:
        name: the ids' name (``"KangarooHop"`` -> ``kangaroo_gym/KangarooHop-v1``, ``kangaroo_gym/KangarooHop3D-v1``).
        entry_point: the env class as a Gymnasium entry-point string (``"module:Class"``), imported at ``gym.make``.
        max_episode_steps: the ``TimeLimit`` of the registration, at the default 100 Hz control.
        metrics: the task's metrics in the harness table, after the common ones (``kangaroo_gym.metrics``).
        episode_metrics: computes the task's metrics of an episode (``EpisodeMetrics``).
        info_key: an ``info`` key only this task's env gives: how an episode recorded without an env id is told apart.
        info_keywords: the ``info`` keys a training run's Monitor writes to its CSVs (``monitor_kwargs``).
        baselines: the built-in controllers (``kangaroo_gym.controllers``) the leaderboard compares against.
        score: the leaderboard's task metric: (metric key, label, "higher" or "lower" is better).
    """

    name: str
    entry_point: str
    max_episode_steps: int
    metrics: tuple[str, ...]
    episode_metrics: EpisodeMetrics
    info_key: str
    info_keywords: tuple[str, ...]
    baselines: tuple[str, ...]
    score: tuple[str, str, str]
    variants: tuple[tuple[str, str], ...] = VARIANTS
    versions: tuple[str, ...] = VERSIONS

    @property
    def short(self) -> str:
        """The name without ``Kangaroo`` (``"Hop"``): the leaderboard's task name."""
        return self.name.removeprefix("Kangaroo")

    @property
    def key(self) -> str:
        """The lower-case short name (``"hop"``, ``"tailsit"``)."""
        return self.short.lower()

    def env_id(self, variant: str = "planar", version: str = VERSIONS[0]) -> str:
        """The id of one variant (``"planar"`` or ``"3d"``) and version."""
        suffix = next(s for s, v in self.variants if v == variant)
        return f"{NAMESPACE}/{self.name}{suffix}-{version}"

    def registrations(self) -> list[tuple[str, dict[str, str]]]:
        """Every (env id, ``gym.make`` keyword arguments) of the task: per variant, the current version first."""
        return [
            (f"{NAMESPACE}/{self.name}{suffix}-{version}", {"variant": variant, "version": version})
            for suffix, variant in self.variants
            for version in self.versions
        ]


# -- the tasks' own episode metrics (definitions: kangaroo_gym/metrics.py) ---------------------------------------------


def _jump_metrics(infos: Sequence[dict[str, Any]], dt: float, hold: float) -> dict[str, float]:
    """apex_height_m: the highest torso rise while airborne (``info["apex_height"]``); flight_time_s:
    ``info["flight_time"]`` at the last step."""
    return {
        "apex_height_m": float(max(i["apex_height"] for i in infos)),
        "flight_time_s": float(infos[-1].get("flight_time", 0.0)),
    }


def _hop_metrics(infos: Sequence[dict[str, Any]], dt: float, hold: float) -> dict[str, float]:
    """hop_count: hops counted by the env (a flight of at least min_flight_time ending in a touchdown);
    hop_rate_per_s: hop_count / duration_s; mean_speed_m_s: mean forward speed of the centre of mass (mean of
    ``info["forward_speed"]``); speed_error_m_s: |mean_speed - target_speed|; cost_of_transport:
    ``info["cost_of_transport"]`` at the last step (electrical energy / (m g distance))."""
    last = infos[-1]
    hops = float(last["hop_count"])
    speed = float(np.mean([i["forward_speed"] for i in infos]))
    return {
        "hop_count": hops,
        "hop_rate_per_s": hops / (len(infos) * dt),
        "mean_speed_m_s": speed,
        "speed_error_m_s": abs(speed - float(last["target_speed"])),
        "cost_of_transport": float(last["cost_of_transport"]),
    }


def _tail_sit_metrics(infos: Sequence[dict[str, Any]], dt: float, hold: float) -> dict[str, float]:
    """tail_load_fraction: its mean over the last ``hold`` s of the episode; peak_contact_force_N: the largest total
    ground force of a control step (-v1: its mean over the physics steps; -v0: their largest), ``info["peak_contact_force"]``
    at the last step."""
    window = max(1, int(round(hold / dt)))
    return {
        "tail_load_fraction": float(np.mean([i["tail_load_fraction"] for i in infos[-window:]])),
        "peak_contact_force_N": float(infos[-1]["peak_contact_force"]),
    }


# -- the registry ----------------------------------------------------------------------------------------------------

#: Every task by name, in the order of the docs and the leaderboard.
TASKS: dict[str, Task] = {
    t.name: t
    for t in (
        Task(
            name="KangarooJump",
            entry_point="kangaroo_gym.envs.jump:KangarooJumpEnv",
            max_episode_steps=300,
            metrics=("apex_height_m", "flight_time_s"),
            episode_metrics=_jump_metrics,
            info_key="apex_height",
            info_keywords=("is_success", "apex_height", "flight_time"),
            baselines=("jump-land", "jump-max"),
            score=("apex_height_m", "apex height (m)", "higher"),
        ),
        Task(
            name="KangarooHop",
            entry_point="kangaroo_gym.envs.hop:KangarooHopEnv",
            max_episode_steps=1000,
            metrics=("hop_count", "mean_speed_m_s", "speed_error_m_s", "cost_of_transport"),
            episode_metrics=_hop_metrics,
            info_key="hop_count",
            info_keywords=("is_success", "hop_count", "cost_of_transport"),
            baselines=("raibert", "hop-cycle"),
            score=("speed_error_m_s", "speed error (m/s)", "lower"),
        ),
        Task(
            name="KangarooTailSit",
            entry_point="kangaroo_gym.envs.tail_sit:KangarooTailSitEnv",
            max_episode_steps=500,
            metrics=("tail_load_fraction", "peak_contact_force_N"),
            episode_metrics=_tail_sit_metrics,
            info_key="tail_load_fraction",
            info_keywords=("is_success", "peak_contact_force", "hold_time"),
            baselines=("tailsit",),
            score=("tail_load_fraction", "tail load fraction", "higher"),
        ),
    )
}

#: Every registered id -> its task.
_BY_ID: dict[str, Task] = {env_id: t for t in TASKS.values() for env_id, _ in t.registrations()}


def env_ids(version: str = VERSIONS[0]) -> tuple[str, ...]:
    """The ids of one version, task by task, planar before 3D."""
    return tuple(
        t.env_id(variant, version) for t in TASKS.values() for _, variant in t.variants if version in t.versions
    )


def task_of(source: Any) -> Task | None:
    """The task of an env id (``"kangaroo_gym/KangarooHop3D-v1"``, also with a ``module:`` prefix), a Gymnasium
    ``EnvSpec`` or an env (its ``spec``); None for anything that is not a kangaroo env."""
    spec = getattr(source, "spec", source)
    env_id = getattr(spec, "id", spec)
    if not isinstance(env_id, str):
        return None
    return _BY_ID.get(env_id.rpartition(":")[2])


def task_of_info(info: dict[str, Any]) -> Task | None:
    """The task whose env gives ``info`` (by its ``info_key``), for an episode recorded without an env id."""
    return next((t for t in TASKS.values() if t.info_key in info), None)
