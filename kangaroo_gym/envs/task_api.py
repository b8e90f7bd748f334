"""What every task shares: the task interface a subclass implements and the reward helpers it calls.

A task (``jump.py``, ``hop.py``, ``tail_sit.py``) sets ``_reward_names_by_version`` (and ``_command_names``,
``_reset_option_names``, ``_settle_time`` if it has any) and implements ``_task_reset``, ``_task_step`` and
``_task_success``; ``KangarooEnv`` calls them from reset and step.
"""

from __future__ import annotations

import math
from typing import Any


class TaskMixin:
    """The task interface and the reward helpers of ``KangarooEnv``."""

    #: Names of the task command entries of the observation (the Hop task's target speed), set by a subclass.
    _command_names: tuple[str, ...] = ()
    #: Names of the reward terms of each version, in the order they are summed; set by a subclass.
    _reward_names_by_version: dict[str, tuple[str, ...]] = {}
    #: s of physics under the reset command before an episode starts (a task sets it; 0: start at the keyframe)
    _settle_time = 0.0

    # -- helpers for the tasks ------------------------------------------------------------------------------------

    def _feet_in_contact(self) -> int:
        """Number of feet (0-2) whose touch sensor reads above contact_threshold."""
        f, t = self._foot_force, self._contact_threshold
        return int(f[0] > t) + int(f[1] > t)

    def _action_rate_cost(self) -> float:
        """Sum over wires of (change of the commanded tension since the last control step / module maximum)^2."""
        change = self._ctrl - self._ctrl_prev
        return float(change @ change) * self._ctrl_cost_scale

    def _v1_costs(self, terms: dict[str, float]) -> dict[str, float]:
        """Add the -v1 terms every task pays (``action_rate``, ``overload``) to ``terms``; -v0 has neither."""
        if self.version != "v0":
            terms["action_rate"] = -self._action_rate_cost_weight * self._action_rate_cost()
            terms["overload"] = -self._overload_cost_weight * self._overload_excess()
        return terms

    def _ctrl_cost(self) -> float:
        """Sum over wires of (commanded tension / module maximum)^2 (dimensionless, 0..10)."""
        ctrl = self._ctrl
        return float(ctrl @ ctrl) * self._ctrl_cost_scale

    def _upright_fail(self, pitch_range: tuple[float, float], max_roll: float) -> bool:
        """Torso pitch outside ``pitch_range`` (rad) or, in 3D, |roll| above ``max_roll`` (rad)."""
        pitch = self.torso_pitch
        if not (pitch_range[0] <= pitch <= pitch_range[1]):
            return True
        if self.is_planar:
            return False
        return abs(self._sin_roll) > math.sin(max_roll)  # z of the torso's left axis: sin(roll) at level heading

    # -- task interface -------------------------------------------------------------------------------------------

    #: The reset options a task understands (``_task_options`` checks them).
    _reset_option_names: tuple[str, ...] = ()

    def _task_options(self, options: dict[str, Any]) -> dict[str, Any]:
        """Pop the reset options the task understands from ``options`` and return them checked, raising on a bad
        value: called before the reset changes anything."""
        return {}

    def _task_reset(self, options: dict[str, Any]) -> None:
        """Reset the task state, with the options ``_task_options`` returned."""
        raise NotImplementedError

    def _task_step(self, com_x_before: float) -> tuple[dict[str, float], bool]:
        """The reward terms (name -> signed value, in ``_reward_names`` order) and terminated."""
        raise NotImplementedError

    def _task_success(self) -> bool:
        raise NotImplementedError

    def _command(self) -> tuple[float, ...]:
        """Values of the task command entries of the observation (``_command_names``), fixed for an episode."""
        return ()

    def _task_info(self, info: dict[str, Any]) -> None:
        """Add the task's own entries to ``info``."""
