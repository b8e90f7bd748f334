"""Hyperparameter files in rl-baselines3-zoo's format: reading, command-line overrides, and the translation into
the objects stable-baselines3 takes.

The translation follows ``rl_zoo3.exp_manager.ExperimentManager._preprocess_hyperparams`` (rl_zoo3 2.9) key by key,
so that ``python -m training.train`` and ``python -m rl_zoo3.train --conf-file training/hyperparams/<algo>.yml`` build
the same model from the same entry; ``tests/test_training.py`` checks it against the zoo itself.
"""

from __future__ import annotations

import ast
import copy
import importlib
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml
from stable_baselines3.common.utils import LinearSchedule
from torch import nn

from kangaroo_gym.tasks import task_of

HYPERPARAMS_DIR = Path(__file__).resolve().parent / "hyperparams"
#: The entry of a hyperparameter file every task's entry starts from (a YAML anchor, ``<<: *kangaroo-defaults``).
DEFAULTS_ENTRY = "kangaroo-defaults"

#: keys whose string value is a schedule (``lin_3e-4``: linear from 3e-4 to 0), as in the zoo
SCHEDULE_KEYS = ("learning_rate", "clip_range", "clip_range_vf")
#: keys whose string value is a Python expression, evaluated as the zoo does (``nn`` is torch.nn)
EVAL_KEYS = ("policy_kwargs", "replay_buffer_class", "replay_buffer_kwargs", "monitor_kwargs")


def default_conf_file(algo: str) -> Path:
    return HYPERPARAMS_DIR / f"{algo}.yml"


def load_hyperparams(conf_file: str | Path, env_id: str) -> dict[str, Any]:
    """The entry of ``env_id`` in a zoo-format YAML file (anchors and ``<<`` merges resolved), as a new dict.

    A kangaroo id without an entry of its own (a task added to the registry, ``kangaroo_gym.tasks``, without tuned
    values) gets the file's ``kangaroo-defaults`` entry with the Monitor's ``info_keywords`` of its task, the entry
    it would be given in the file (rl-baselines3-zoo itself needs the entry written out: it looks up env ids)."""
    with open(conf_file) as f:
        # safe_load, as the zoo since 2.x: ``!!float 1e6`` and ``<<: *anchor`` are standard YAML.
        entries = yaml.safe_load(f)
    if env_id in entries:
        return copy.deepcopy(entries[env_id])
    task = task_of(env_id)
    if task is not None and DEFAULTS_ENTRY in entries:
        return {
            **copy.deepcopy(entries[DEFAULTS_ENTRY]),
            "monitor_kwargs": f"dict(info_keywords={tuple(task.info_keywords)!r})",
        }
    raise KeyError(f"{conf_file} has no entry for {env_id!r} (it has {sorted(entries)})")


def parse_value(text: str) -> Any:
    """A command-line value: a Python literal (``3e-4``, ``512``, ``True``, ``[64, 64]``) or else the string itself
    (``lin_3e-4``, ``dict(net_arch=[64, 64])``: the zoo's string forms, translated later)."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def parse_overrides(items: list[str] | None) -> dict[str, Any]:
    """``["learning_rate:3e-4", "n_steps:512"]`` -> ``{"learning_rate": 3e-4, "n_steps": 512}`` (the zoo's
    ``--hyperparams key:value`` syntax; the value may itself contain colons)."""
    overrides: dict[str, Any] = {}
    for item in items or []:
        key, sep, value = item.partition(":")
        if not sep or not key:
            raise ValueError(f"hyperparameter override {item!r} is not key:value")
        overrides[key] = parse_value(value)
    return overrides


def import_by_name(name: str) -> Any:
    """``"package.module.Name"`` -> the object."""
    module_name, _, attr = name.rpartition(".")
    return getattr(importlib.import_module(module_name), attr)


def instances(spec: Any) -> list[tuple[Any, dict[str, Any]]]:
    """The zoo's wrapper/callback spec (a name, ``{name: kwargs}``, or a list of those) -> [(class, kwargs)]."""
    if spec is None:
        return []
    out = []
    for item in spec if isinstance(spec, list) else [spec]:
        if isinstance(item, dict):
            ((name, kwargs),) = item.items()
        else:
            name, kwargs = item, {}
        out.append((import_by_name(name) if isinstance(name, str) else name, dict(kwargs or {})))
    return out


def _evaluate(text: str) -> Any:
    return eval(text, {"nn": nn, "dict": dict, "__builtins__": {}})  # noqa: S307  (trusted config, as in the zoo)


@dataclass
class Experiment:
    """One hyperparameter entry translated for stable-baselines3."""

    n_timesteps: int
    n_envs: int
    policy: str
    normalize: bool
    normalize_kwargs: dict[str, Any]
    monitor_kwargs: dict[str, Any]
    env_wrappers: list[tuple[Any, dict[str, Any]]]
    callbacks: list[tuple[Any, dict[str, Any]]]
    #: the remaining keyword arguments of the algorithm's constructor (schedules and policy_kwargs as objects)
    model_kwargs: dict[str, Any] = field(default_factory=dict)

    def wrap_env(self) -> Callable | None:
        """A single ``wrapper_class`` for ``make_vec_env`` applying every env_wrapper in order, or None."""
        if not self.env_wrappers:
            return None
        wrappers = self.env_wrappers

        def wrap(env):
            for cls, kwargs in wrappers:
                env = cls(env, **kwargs)
            return env

        return wrap


def preprocess(hyperparams: dict[str, Any]) -> Experiment:
    """Zoo-format entry -> :class:`Experiment` (the input is not modified)."""
    hp = copy.deepcopy(hyperparams)
    for key in SCHEDULE_KEYS:
        value = hp.get(key)
        if isinstance(value, str):
            schedule, _, initial = value.partition("_")
            if schedule != "lin":
                raise ValueError(f"{key}: only linear schedules 'lin_<value>' are supported, got {value!r}")
            # SB3's own class (not the zoo's) so that a saved model loads without rl_zoo3 installed.
            hp[key] = LinearSchedule(float(initial), 0.0, 1.0)
    if isinstance(hp.get("train_freq"), list):
        hp["train_freq"] = tuple(hp["train_freq"])

    normalize = hp.pop("normalize", False)
    normalize_kwargs: dict[str, Any] = {}
    if isinstance(normalize, str):
        normalize_kwargs, normalize = _evaluate(normalize), True
    elif isinstance(normalize, dict):
        normalize_kwargs, normalize = dict(normalize), True
    if normalize and "gamma" in hp:
        # The zoo discounts the reward normalization with the algorithm's gamma.
        normalize_kwargs["gamma"] = hp["gamma"]

    for key in EVAL_KEYS:
        if isinstance(hp.get(key), str):
            hp[key] = _evaluate(hp[key])
    if "replay_buffer_class" in hp and isinstance(hp["replay_buffer_class"], str):
        hp["replay_buffer_class"] = import_by_name(hp["replay_buffer_class"])

    return Experiment(
        n_timesteps=int(hp.pop("n_timesteps")),
        n_envs=int(hp.pop("n_envs", 1)),
        policy=hp.pop("policy"),
        normalize=bool(normalize),
        normalize_kwargs=normalize_kwargs,
        monitor_kwargs=hp.pop("monitor_kwargs", {}) or {},
        env_wrappers=instances(hp.pop("env_wrapper", None)),
        callbacks=instances(hp.pop("callback", None)),
        model_kwargs=hp,
    )
