"""The kangaroo_gym environments and their registration with Gymnasium.

Ids (namespace ``kangaroo_gym``; the time limit is the ``TimeLimit`` of ``max_episode_steps`` at the default
100 Hz control, pass another ``max_episode_steps`` to ``gym.make`` if you change ``frame_skip``):

    kangaroo_gym/KangarooJump-v0      kangaroo_gym/KangarooJump3D-v0       3 s,  300 steps
    kangaroo_gym/KangarooHop-v0       kangaroo_gym/KangarooHop3D-v0       10 s, 1000 steps
    kangaroo_gym/KangarooTailSit-v0   kangaroo_gym/KangarooTailSit3D-v0    5 s,  500 steps
"""

from __future__ import annotations

import gymnasium as gym

from .base import KangarooEnv
from .hop import KangarooHopEnv
from .jump import KangarooJumpEnv
from .tail_sit import KangarooTailSitEnv
from .wrappers import ActionFilter, InPhaseLegs, JointTorqueAction, TensionLimit

NAMESPACE = "kangaroo_gym"

#: task name -> (entry point, max_episode_steps at the default frame_skip of 10)
TASKS = {
    "KangarooJump": ("kangaroo_gym.envs.jump:KangarooJumpEnv", 300),
    "KangarooHop": ("kangaroo_gym.envs.hop:KangarooHopEnv", 1000),
    "KangarooTailSit": ("kangaroo_gym.envs.tail_sit:KangarooTailSitEnv", 500),
}

ENV_IDS = tuple(f"{NAMESPACE}/{task}{suffix}-v0" for task in TASKS for suffix in ("", "3D"))


def register() -> None:
    """Register the six environments with Gymnasium (idempotent: ids already registered are left alone)."""
    for task, (entry_point, steps) in TASKS.items():
        for suffix, variant in (("", "planar"), ("3D", "3d")):
            env_id = f"{NAMESPACE}/{task}{suffix}-v0"
            if env_id in gym.registry:
                continue
            gym.register(id=env_id, entry_point=entry_point, max_episode_steps=steps,
                         kwargs={"variant": variant})


# Registering here too (idempotent) makes ``import kangaroo_gym.envs`` enough on its own.
register()

__all__ = ["KangarooEnv", "KangarooHopEnv", "KangarooJumpEnv", "KangarooTailSitEnv", "JointTorqueAction", "InPhaseLegs",
           "ActionFilter", "TensionLimit", "ENV_IDS", "register"]
