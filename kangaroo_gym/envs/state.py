"""Copies and pickles of a kangaroo env carry the episode: ``copy.deepcopy`` and ``pickle`` both go through
``__getstate__`` / ``__setstate__`` here, so a copy made mid-episode steps on exactly as the original does."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from gymnasium import utils


def _is_mujoco_memory(value: Any) -> bool:
    """A numpy array that views MuJoCo's memory (its base chain ends in the bindings' capsule), or a MuJoCo object."""
    if isinstance(value, (mujoco.MjModel, mujoco.MjData)):
        return True
    if not isinstance(value, np.ndarray):
        return False
    while isinstance(value.base, np.ndarray):
        value = value.base
    return value.base is not None


class EpisodeStateMixin:
    """``__getstate__`` and ``__setstate__`` of ``KangarooEnv`` (whose subclasses are ``utils.EzPickle``)."""

    #: Attributes a copy does not take from the original: the model and data (rebuilt from the constructor arguments;
    #: the data's contents are copied), the renderer (a copy opens its own when it renders), the robot index (a
    #: copy looks its own up).
    _NOT_COPIED = frozenset({"model", "data", "mujoco_renderer", "_ezpickle_args", "_ezpickle_kwargs", "robot_index"})

    def __getstate__(self) -> dict[str, Any]:
        """The constructor arguments (``utils.EzPickle``) and, once reset, the episode: the whole ``MjData`` and
        every attribute that is not a view into MuJoCo's memory. ``copy.deepcopy`` and ``pickle`` both go through
        here, so a copy made mid-episode steps on exactly as the original does. (Edits made to ``env.model`` at run
        time are not carried: the copy's model is built from the constructor arguments.)"""
        state = utils.EzPickle.__getstate__(self)
        if getattr(self, "_last_info", None) is not None:
            attrs = {k: v for k, v in self.__dict__.items() if k not in self._NOT_COPIED and not _is_mujoco_memory(v)}
            state["_episode"] = {"data": self.data, "attrs": attrs}
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        state = dict(state)
        episode = state.pop("_episode", None)
        utils.EzPickle.__setstate__(self, state)  # a fresh env from the constructor arguments
        if episode is None:
            return
        randomizer = episode["attrs"].get("_randomizer")
        if randomizer is not None and randomizer.last_draw is not None:
            # The copy's model was rebuilt nominal: this episode's robot again (before the data: mj_setConst
            # computes in it).
            self._randomizer = randomizer
            randomizer.apply(self.model, randomizer.last_draw)
            self._model_changed()
        mujoco.mj_copyData(self.data, self.model, episode["data"])
        for name, value in episode["attrs"].items():
            current = self.__dict__.get(name)
            if (
                isinstance(current, np.ndarray)
                and isinstance(value, np.ndarray)
                and current.shape == value.shape
                and current.dtype == value.dtype
            ):
                current[...] = value  # in place: other attributes may hold views of it
            else:
                setattr(self, name, value)
