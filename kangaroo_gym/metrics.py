"""Episode metrics of the kangaroo tasks, defined once for the evaluation harness and for training callbacks.

An episode is recorded step by step with ``EpisodeRecorder.add(reward, info)`` (the ``info`` of ``env.step``);
``EpisodeRecorder.metrics()`` returns a flat dict of floats. The common metrics, for every task:

  return                  sum of rewards
  length                  control steps
  duration_s              simulated time (s)
  success                 1.0 if ``info["is_success"]`` at the last step, else 0.0
  fell                    1.0 if the episode terminated (a fall), else 0.0 (truncation: time limit or divergence)
  peak_wire_tension_measured_N   largest module tension of any wire, Kt I / r (``info["wire_tension_measured"]``):
                          what the robot measures, the number the tension caps (145 / 450 / 500 N) bound; never
                          above 500 N
  peak_wire_tension_delivered_N largest tension any wire delivered to the leg or tail, at any physics step
                          (-v1: ``info["wire_tension_peak"]``; -v0: ``info["wire_tension"]``): the module's plus the
                          rotor's momentum, so above the module's 500 N when a wire snaps taut
  wire_overload_steps     control steps with a delivered tension above the wire's rated load
                          (``info["wire_overload"]``, -v1; an episode with one cannot succeed)
  electrical_energy_J     energy drawn from the supply: sum of max(0, electrical power) x dt (no regeneration)
  wire_push_impulse_Ns    impulse of the negative part of the delivered tensions (``info["wire_tension"]``),
                          summed over the wires: sum of max(0, -tension) x dt. A real wire cannot push; in the
                          default (-v0) model the rotor, rigidly coupled to its wire, pushes it when the wire
                          shortens faster than the rotor follows (hard landings). 0 with ``slack_wires=True``.
                          A policy with a large value relies on that fault of the model. 0 on -v1.
  joint_limit_overshoot_rad, contact_depth_m   the worst joint-limit overshoot and contact depth of any physics
                          step (the evaluation harness adds them, evaluation/probe.py)
The task's own metrics come from its entry in the task registry (``kangaroo_gym.tasks``: ``Task.episode_metrics``,
whose docstrings define them; e.g. Hop's hop_count, mean_speed_m_s, speed_error_m_s, cost_of_transport). The task is
the recorder's ``task`` (an env id, ``EnvSpec`` or env) or, for an episode recorded without one, the task whose
``info_key`` the infos have.

``count_hops`` gives the hop count of a contact time series by the env's own rule, so that a recorded or
synthetic trajectory can be checked against it; ``json_default`` writes metric records (numpy scalars and arrays)
with ``json.dump``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .tasks import TASKS, Task, task_of, task_of_info

#: Metrics shown by default in the harness table, before the task's own (``Task.metrics``, kangaroo_gym.tasks).
COMMON_METRICS = (
    "return",
    "success",
    "length",
    "duration_s",
    "peak_wire_tension_measured_N",
    "peak_wire_tension_delivered_N",
    "wire_overload_steps",
    "electrical_energy_J",
    "wire_push_impulse_Ns",
    "joint_limit_overshoot_rad",
    "contact_depth_m",
)
#: The task metrics of the harness table, by task key ("jump", "hop", "tailsit"), from the registry.
TASK_METRICS = {t.key: t.metrics for t in TASKS.values()}


def count_hops(airborne: np.ndarray, dt: float, min_flight_time: float = 0.05) -> int:
    """Hops in a boolean series (True = no robot-floor contact) sampled every ``dt`` s: flights of at least
    ``min_flight_time`` that end in a touchdown (a flight still going at the end does not count), the rule of
    ``KangarooHopEnv``."""
    hops, flight = 0, 0.0
    for up in np.asarray(airborne, bool):
        if up:
            flight += dt
        else:
            if flight >= min_flight_time - 1e-12:
                hops += 1
            flight = 0.0
    return hops


class EpisodeRecorder:
    """Collects one episode's rewards and infos and turns them into metrics (see the module docstring).

    Args:
        dt: control period (s) of the env.
        hold: window (s) at the end of the episode over which TailSit's tail load fraction is averaged.
        task: the env's task (a :class:`kangaroo_gym.tasks.Task`, an env id, an ``EnvSpec`` or an env); None: the
            task whose ``info_key`` the last info has (an episode recorded without an id), or none.
    """

    def __init__(self, dt: float, hold: float = 1.0, task: Task | Any = None):
        self.dt = float(dt)
        self.hold = float(hold)
        self.task = task if isinstance(task, Task) or task is None else task_of(task)
        self.rewards: list[float] = []
        self.infos: list[dict[str, Any]] = []
        self.terminated = False

    def add(self, reward: float, info: dict[str, Any], terminated: bool = False) -> None:
        self.rewards.append(float(reward))
        self.infos.append(info)
        self.terminated = self.terminated or bool(terminated)

    def metrics(self) -> dict[str, float]:
        infos = self.infos
        n = len(infos)
        out = {
            "return": float(np.sum(self.rewards)),
            "length": float(n),
            "duration_s": n * self.dt,
            "success": 0.0,
            "fell": float(self.terminated),
            "peak_wire_tension_measured_N": 0.0,
            "peak_wire_tension_delivered_N": 0.0,
            "wire_overload_steps": 0.0,
            "electrical_energy_J": 0.0,
            "wire_push_impulse_Ns": 0.0,
        }
        if n == 0:
            return out
        last = infos[-1]
        out["success"] = float(bool(last.get("is_success", False)))
        key = "wire_tension_measured" if "wire_tension_measured" in last else "wire_tension"
        if key in last:
            out["peak_wire_tension_measured_N"] = float(max(np.max(i[key]) for i in infos))
        key = "wire_tension_peak" if "wire_tension_peak" in last else "wire_tension"
        if key in last:
            out["peak_wire_tension_delivered_N"] = float(max(np.max(i[key]) for i in infos))
        out["wire_overload_steps"] = float(sum(bool(i.get("wire_overload", False)) for i in infos))
        if "electrical_power" in last:
            out["electrical_energy_J"] = float(sum(max(0.0, i["electrical_power"]) for i in infos) * self.dt)
        if "wire_tension" in last:
            out["wire_push_impulse_Ns"] = float(sum(-np.minimum(i["wire_tension"], 0.0).sum() for i in infos) * self.dt)
        task = self.task or task_of_info(last)
        if task is not None:
            out.update(task.episode_metrics(infos, self.dt, self.hold))
        return out


def summarize(episodes: list[dict[str, float]]) -> dict[str, dict[str, float]]:
    """Mean and standard deviation of every metric over episodes (non-finite values are left out of both; ``n``
    says how many finite values there were)."""
    keys = []
    for ep in episodes:
        keys += [k for k, v in ep.items() if isinstance(v, (int, float)) and k not in keys]
    out = {}
    for k in keys:
        values = np.array([ep[k] for ep in episodes if k in ep], dtype=float)
        finite = values[np.isfinite(values)]
        out[k] = {
            "mean": float(finite.mean()) if finite.size else math.nan,
            "std": float(finite.std()) if finite.size else math.nan,
            "n": int(finite.size),
        }
    return out


def json_default(value: Any) -> Any:
    """``json.dump``'s ``default`` for metric records: numpy scalars and arrays as Python numbers and lists."""
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
