"""Analytic baseline controllers of the kangaroo tasks, with stable-baselines3's ``predict`` signature.

    from kangaroo_gym.controllers import CycleHopper, RaibertHopper, ScriptedJump, ScriptedTailSit, make_controller
    policy = RaibertHopper(env)                      # or make_controller("raibert", env); gains: RaibertGains
    action, state = policy.predict(obs, state)       # state: the controller's phase, per env

Each controller computes its kinematics on its own copy of the env's model (``kinematics.Kinematics``), never from
the env's ``MjData``, so it can drive an env in another process, or a robot. See docs/baseline.md.
"""

from .base import KangarooController
from .cycle_hopper import CycleHopper
from .raibert import RaibertGains, RaibertHopper
from .scripted import ScriptedJump
from .scripted_sit import ScriptedTailSit

#: Built-in controllers by name (``evaluation.evaluate --policy NAME``): name -> factory(env) -> controller.
CONTROLLERS = {
    "raibert": RaibertHopper,
    "hop-cycle": CycleHopper,
    "jump-paper": ScriptedJump.paper,
    "jump-max": ScriptedJump.max,
    "jump-land": ScriptedJump.land,
    "tailsit": ScriptedTailSit.adapted,
    "tailsit-paper": ScriptedTailSit,
}


def make_controller(name: str, env, **kwargs) -> KangarooController:
    """A built-in controller by name (``CONTROLLERS``), built from ``env``."""
    try:
        factory = CONTROLLERS[name]
    except KeyError:
        raise KeyError(f"unknown controller {name!r}; built-in: {sorted(CONTROLLERS)}") from None
    return factory(env, **kwargs)


__all__ = [
    "KangarooController",
    "CycleHopper",
    "RaibertGains",
    "RaibertHopper",
    "ScriptedJump",
    "ScriptedTailSit",
    "CONTROLLERS",
    "make_controller",
]
