"""The kangaroo_gym environments and their registration with Gymnasium.

Ids (namespace ``kangaroo_gym``): per task of the registry (``kangaroo_gym.tasks``), a planar and a 3D variant in
two versions, e.g. ``kangaroo_gym/KangarooHop-v1`` and ``kangaroo_gym/KangarooHop3D-v1`` (``ENV_IDS``; the time limit
is the ``TimeLimit`` of the task's ``max_episode_steps`` at the default 100 Hz control, pass another
``max_episode_steps`` to ``gym.make`` if you change ``frame_skip``). Today's tasks:

    kangaroo_gym/KangarooJump-v1      kangaroo_gym/KangarooJump3D-v1       3 s,  300 steps
    kangaroo_gym/KangarooHop-v1       kangaroo_gym/KangarooHop3D-v1       10 s, 1000 steps
    kangaroo_gym/KangarooTailSit-v1   kangaroo_gym/KangarooTailSit3D-v1    5 s,  500 steps

``-v1`` is the faithful robot (pull-only wires with a rated load, hard stops and floor). The ``-v0`` ids (the same
names with ``-v0``, ``ENV_IDS_V0``) are the robot of kangaroo_gym 0.1, kept unchanged so that results published on
them can be reproduced; they are superseded.

The env classes and wrappers named here (``KangarooHopEnv``, ``JointTorqueAction``, ...) are imported on first use:
``import kangaroo_gym.envs`` imports neither them nor MuJoCo.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import gymnasium as gym

from ..tasks import NAMESPACE, TASKS, VERSIONS, env_ids

if TYPE_CHECKING:  # imported on first use (module ``__getattr__`` below): ``import kangaroo_gym`` builds no model
    from .base import KangarooEnv
    from .hop import KangarooHopEnv
    from .jump import KangarooJumpEnv
    from .tail_sit import KangarooTailSitEnv
    from .wrappers import ActionFilter, InPhaseLegs, JointTorqueAction, TensionLimit

#: The current ids (-v1) and the superseded ones (-v0), from the task registry (``kangaroo_gym.tasks``).
ENV_IDS = env_ids("v1")
ENV_IDS_V0 = env_ids("v0")

#: The env classes and wrappers this package exports, by the module that defines them: imported when first used.
_LAZY = {
    "KangarooEnv": "base",
    "KangarooHopEnv": "hop",
    "KangarooJumpEnv": "jump",
    "KangarooTailSitEnv": "tail_sit",
    "ActionFilter": "wrappers",
    "InPhaseLegs": "wrappers",
    "JointTorqueAction": "wrappers",
    "TensionLimit": "wrappers",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))


def register() -> None:
    """Register every task of the registry with Gymnasium, each variant in each version (twelve ids; idempotent:
    ids already registered are left alone). The entry points are strings: an env module is imported when an env is
    made, not here."""
    for task in TASKS.values():
        for env_id, kwargs in task.registrations():
            if env_id in gym.registry:
                continue
            gym.register(
                id=env_id, entry_point=task.entry_point, max_episode_steps=task.max_episode_steps, kwargs=kwargs
            )


def make_env(config: Mapping[str, Any] | str | None = None, **kwargs: Any) -> gym.Env:
    """Make a kangaroo env in any process: registers the ids (a fresh interpreter, e.g. a spawned worker, an RLlib
    env runner or a TorchRL ``ParallelEnv`` worker, has not imported ``kangaroo_gym``), then ``gym.make``.

    ``config``: an env id, or a dict as RLlib's ``register_env`` and TorchRL's env creators pass one
    (``{"env_id": "kangaroo_gym/KangarooHop-v1", "target_speed": 1.5, ...}``: every key but ``env_id`` is a
    ``gym.make`` keyword); ``kwargs`` are more ``gym.make`` keywords. A module-level function, so it pickles by
    reference: ``functools.partial(kangaroo_gym.make_env, "kangaroo_gym/KangarooHop-v1")`` travels to workers.
    Without it, in a worker, use the id with its module prefix: ``gym.make("kangaroo_gym:kangaroo_gym/KangarooHop-v1")``.
    """
    register()
    if config is None:
        config = {}
    if isinstance(config, str):
        config = {"env_id": config}
    if not isinstance(config, Mapping):
        raise TypeError(f"config must be an env id or a dict with 'env_id', got {type(config).__name__}: {config!r}")
    options = {**dict(config), **kwargs}
    env_id = options.pop("env_id", DEFAULT_ENV_ID)
    if not isinstance(env_id, str) or env_id not in gym.registry or not env_id.startswith(f"{NAMESPACE}/"):
        raise ValueError(f"unknown kangaroo env id {env_id!r}; ids: {', '.join(ENV_IDS + ENV_IDS_V0)}")
    return gym.make(env_id, **options)


#: The id ``make_env`` makes when its config names none.
DEFAULT_ENV_ID = f"{NAMESPACE}/KangarooHop-v1"

# Registering here too (idempotent) makes ``import kangaroo_gym.envs`` enough on its own.
register()

__all__ = [
    "KangarooEnv",
    "KangarooHopEnv",
    "KangarooJumpEnv",
    "KangarooTailSitEnv",
    "JointTorqueAction",
    "InPhaseLegs",
    "ActionFilter",
    "TensionLimit",
    "ENV_IDS",
    "ENV_IDS_V0",
    "NAMESPACE",
    "TASKS",
    "VERSIONS",
    "register",
    "make_env",
]
