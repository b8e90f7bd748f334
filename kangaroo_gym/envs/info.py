"""What a step reports: the info dict of every task, and the end of an episode whose physics diverged.

Divergence: ``KangarooEnv.step`` ends the episode (truncated, reward 0, ``info["physics_diverged"]``) when MuJoCo
warns that it reset bad state (``data.warning``) or the observation is not finite; the observation and info are
then the last good ones (``_diverged_step``), and every later step returns the same until ``reset``.
"""

from __future__ import annotations

from typing import Any

import numpy as np


class InfoMixin:
    """Info and divergence of ``KangarooEnv``."""

    def _info(self, terms: dict[str, float], success: bool) -> dict[str, Any]:
        # The arrays below are new every step (see _read_sensors): no copy needed, none shared across calls.
        info = {
            "wire_tension": self._actual_tension(),
            "wire_tension_measured": self._measured,
            "motor_current": self._current,
            "electrical_power": self.electrical_power,
            "torso_height": self.torso_height,
            "torso_pitch": self.torso_pitch,
            "com_velocity": self._com_velocity,
            "foot_contact": self._foot_force,
            "tail_contact": self.tail_force,
            "is_success": bool(success),
            "physics_diverged": False,
        }
        if self._cable:
            info["wire_tension_peak"] = self.wire_tension_peak
            info["wire_overload"] = self.wire_overload
        info.update(zip(self._reward_keys, terms.values()))
        self._task_info(info)
        return info

    def _diverged_step(self):
        """The physics blew up (MuJoCo warning or non-finite state): end the episode with the last good values."""
        self._diverged = True
        last = self._last_info
        info = {k: (last[k].copy() if isinstance(last[k], np.ndarray) else last[k]) for k in self._info_keys}
        for key in self._reward_keys:
            info[key] = 0.0
        info["is_success"] = False
        info["physics_diverged"] = True
        return self._obs.astype(np.float32), 0.0, False, True, info
