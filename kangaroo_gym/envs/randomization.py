"""Domain randomization: the robot's uncertain physical parameters, sampled at every reset from the env's own seed.

``gym.make(id, randomize=True)`` draws every parameter below from its default range at each reset;
``randomize={"floor_friction": (0.5, 0.8), "wire_stiffness": None}`` overrides a range (a (low, high) pair, low ==
high fixes the value) or leaves a parameter at its nominal value (None); an unknown name is refused.
``env.unwrapped.model_params()`` gives the current values by the same names, also without randomization (the
nominal robot). Values are written into the compiled model (no recompilation; ``mj_setConst`` re-derives the
mass-dependent constants), so a randomized reset costs little more than a nominal one
(``python -m evaluation.benchmark_env`` prints both).

Each range is the uncertainty of the value it perturbs (envs_assets/README.md gives the nominal values and their
sources). ``scale`` ranges multiply the nominal value; ``value`` ranges are absolute:

==================  =====  ==============  =======================================================================
name                kind   default range   why that range
==================  =====  ==============  =======================================================================
link_mass           scale  0.9 .. 1.1      each body on its own: the paper gives the total (18.5 kg) and the leg
                                           and tail masses, the split among links is PROPOSED; inertia scales along
floor_friction      value  0.7 .. 1.2      a rubber sole (nominal 1.0, PROPOSED) from polished concrete to a mat
motor_resistance    value  0.13 .. 0.23 Ω  the KV95 winding is unpublished: its sibling motors' range
torque_constant     scale  0.95 .. 1.05    Kt = Ke from KV 95, within a motor's usual ±5 % KV tolerance
rotor_inertia       value  1.6 .. 2.6e-4   the PROPOSED range of an 87 mm outrunner (kg m²), calibrated at 1.6e-4
relay_friction      value  2 .. 5 N        the PROPOSED range of the needle-bearing relay pulleys, per wire
wire_stiffness      scale  0.75 .. 1.25    EA from a fibre modulus of 109-132 GPa, a braid fill and angle factor
                                           that are estimates (-v1 only)
wire_damping        scale  0.5 .. 2.0      a damping ratio of 0.05-0.2 around the PROPOSED 0.1 (-v1 only)
tail_stiffness      scale  0.8 .. 1.2      the paper's 10 N m/rad tension springs: spring-rate tolerance and preload
command_delay       value  0 .. 0.01 s     the hardware showed a signal delay at take-off ([P] §VI-A): up to one
                                           control step
tension_noise_std   value  0 .. 5 N        current-sensing noise of the drivers, up to 1 % of 500 N
==================  =====  ==============  =======================================================================

Not randomized: the action map (action 0 stays the nominal robot's standing tensions, so an action means the same
command in every episode) and the geometry (the wire routing and the joint ranges are the design).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from .. import robot


@dataclass(frozen=True)
class Parameter:
    kind: str  # "scale" (x nominal) or "value" (absolute)
    low: float
    high: float
    unit: str
    cable_only: bool = False  # a -v1 parameter (the -v0 wires are no cables)


PARAMETERS: dict[str, Parameter] = {
    "link_mass": Parameter("scale", 0.9, 1.1, "kg"),
    "floor_friction": Parameter("value", 0.7, 1.2, ""),
    "motor_resistance": Parameter("value", 0.13, 0.23, "ohm"),
    "torque_constant": Parameter("scale", 0.95, 1.05, "N m/A"),
    "rotor_inertia": Parameter("value", 1.6e-4, 2.6e-4, "kg m^2"),
    "relay_friction": Parameter("value", 2.0, 5.0, "N"),
    "wire_stiffness": Parameter("scale", 0.75, 1.25, "N/m", cable_only=True),
    "wire_damping": Parameter("scale", 0.5, 2.0, "N s/m", cable_only=True),
    "tail_stiffness": Parameter("scale", 0.8, 1.2, "N m/rad"),
    "command_delay": Parameter("value", 0.0, 0.01, "s"),
    "tension_noise_std": Parameter("value", 0.0, 5.0, "N"),
}


def resolve_ranges(randomize: Any, cables: bool) -> dict[str, tuple[float, float]]:
    """``randomize`` (False, True or a dict of overrides) -> {name: (low, high)} of the parameters to draw."""
    if randomize is False or randomize is None:
        return {}
    names = [n for n, p in PARAMETERS.items() if cables or not p.cable_only]
    ranges = {n: (PARAMETERS[n].low, PARAMETERS[n].high) for n in names}
    if randomize is True:
        return ranges
    if not isinstance(randomize, Mapping):
        raise TypeError(f"randomize must be True, False or a dict of parameter ranges, got {randomize!r}")
    for name, value in randomize.items():
        if name not in PARAMETERS:
            raise ValueError(f"randomize: unknown parameter {name!r}; parameters: {', '.join(PARAMETERS)}")
        if name not in names:
            raise ValueError(f"randomize: {name!r} is a -v1 parameter (the -v0 wires are no cables)")
        if value is None:
            del ranges[name]
            continue
        if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
            raise TypeError(f"randomize[{name!r}] must be a (low, high) pair or None, got {value!r}")
        low, high = value
        for v in (low, high):
            if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) or not math.isfinite(v):
                raise TypeError(f"randomize[{name!r}] must be a pair of finite numbers, got {value!r}")
        if not 0.0 <= low <= high:
            raise ValueError(f"randomize[{name!r}] must have 0 <= low <= high, got {value!r}")
        if name == "command_delay" and high > 0.2:
            raise ValueError(f"randomize['command_delay'] must stay within 0.2 s, got {value!r}")
        ranges[name] = (float(low), float(high))
    return ranges


class Randomizer:
    """The nominal values of a compiled model, read once; ``sample`` draws a robot and ``apply`` writes it into a
    model (the env's, or a copy's: the randomizer holds no reference to a model, so it copies and pickles with
    the env, and a copy re-applies ``last_draw`` to its own model)."""

    def __init__(
        self,
        model: mujoco.MjModel,
        ranges: dict[str, tuple[float, float]],
        index: robot.RobotIndex,
        tension_noise_std: float,
        command_delay: float,
    ):
        m = model
        if m.ntendon != len(robot.WIRE_NAMES):
            raise ValueError(f"randomization expects the {len(robot.WIRE_NAMES)} wires as the model's only tendons")
        self.ranges = ranges
        self.cables = index.cables
        self._bodies = index.link_bodies
        self.body_names = tuple(m.body(int(b)).name for b in self._bodies)
        # Floor friction lives where the contacts take it from: the explicit robot-floor pairs (-v1,
        # parts/contacts.xml) and the geoms of dynamic contacts (-v0).
        self._collision_geoms = np.flatnonzero((m.geom_contype != 0) | (m.geom_conaffinity != 0))
        self._has_pairs = m.npair > 0
        self._tail_joints = index.tail_joint
        self._spool_dof = index.spool_dof_slice if index.spools else None
        self._spool_arm = index.spool_arm if index.spools else None
        self.nominal = {
            "link_mass": m.body_mass[self._bodies].copy(),
            "body_inertia": m.body_inertia[self._bodies].copy(),
            "torque_constant": m.actuator_gainprm[:, 1].copy(),
            "wire_stiffness": m.tendon_stiffness.copy(),
            "wire_damping": m.tendon_damping.copy(),
            "tail_stiffness": m.jnt_stiffness[self._tail_joints].copy(),
            "command_delay": float(command_delay),
            "tension_noise_std": float(tension_noise_std),
        }
        #: The robot of the current episode (None: the nominal one, never written).
        self.last_draw: dict[str, Any] | None = None

    def sample(self, rng: np.random.Generator) -> dict[str, Any]:
        """Draw every randomized parameter from its range, in a fixed order (the same seed, the same robot); the
        others keep their nominal values."""
        draw: dict[str, Any] = {}
        for name, (low, high) in self.ranges.items():
            draw[name] = (
                rng.uniform(low, high, len(self._bodies)) if name == "link_mass" else float(rng.uniform(low, high))
            )
        self.last_draw = draw
        return draw

    def apply(self, m: mujoco.MjModel, draw: dict[str, Any]) -> None:
        """Write a draw into ``m``: every parameter of the draw, the others back at their nominal values."""
        n = self.nominal
        scale = np.asarray(draw.get("link_mass", 1.0), dtype=float) * np.ones(len(self._bodies))
        m.body_mass[self._bodies] = n["link_mass"] * scale
        m.body_inertia[self._bodies] = n["body_inertia"] * scale[:, None]
        if "floor_friction" in draw:
            m.geom_friction[self._collision_geoms, 0] = draw["floor_friction"]
            m.pair_friction[:, :2] = draw["floor_friction"]  # both tangential directions: isotropic
        if "motor_resistance" in draw:
            m.actuator_gainprm[:, 0] = draw["motor_resistance"]
        m.actuator_gainprm[:, 1] = n["torque_constant"] * draw.get("torque_constant", 1.0)
        if "rotor_inertia" in draw:
            m.actuator_armature[:] = draw["rotor_inertia"]
        if "relay_friction" in draw:
            if self.cables:
                m.dof_frictionloss[self._spool_dof] = draw["relay_friction"] * self._spool_arm
            else:
                m.tendon_frictionloss[:] = draw["relay_friction"]
        if self.cables:
            m.tendon_stiffness[:] = n["wire_stiffness"] * draw.get("wire_stiffness", 1.0)
            m.tendon_damping[:] = n["wire_damping"] * draw.get("wire_damping", 1.0)
        m.jnt_stiffness[self._tail_joints] = n["tail_stiffness"] * draw.get("tail_stiffness", 1.0)
        if "command_delay" in self.ranges:
            m.actuator_delay[:] = draw.get("command_delay", n["command_delay"])

    def tension_noise_std(self) -> float:
        return float((self.last_draw or {}).get("tension_noise_std", self.nominal["tension_noise_std"]))

    def read(self, m: mujoco.MjModel) -> dict[str, Any]:
        """The current values by parameter name, read off the model (nominal or drawn)."""
        friction = m.pair_friction[:, 0] if self._has_pairs else m.geom_friction[self._collision_geoms, 0]
        values = {
            "link_mass": dict(zip(self.body_names, m.body_mass[self._bodies].tolist())),
            "floor_friction": float(friction.max()),
            "motor_resistance": float(m.actuator_gainprm[0, 0]),
            "torque_constant": float(m.actuator_gainprm[0, 1]),
            "rotor_inertia": float(m.actuator_armature[0]),
            "relay_friction": float(m.dof_frictionloss[self._spool_dof][0] / self._spool_arm[0])
            if self.cables
            else float(m.tendon_frictionloss[0]),
            "tail_stiffness": float(m.jnt_stiffness[self._tail_joints[0]]),
            "command_delay": float(m.actuator_delay[0]) if m.actuator_history[0, 0] > 0 else 0.0,
            "tension_noise_std": self.tension_noise_std(),
        }
        if self.cables:  # per wire: a wire's stiffness is the line's EA over its free length
            values["wire_stiffness"] = dict(zip(robot.WIRE_NAMES, m.tendon_stiffness.tolist()))
            values["wire_damping"] = dict(zip(robot.WIRE_NAMES, m.tendon_damping.tolist()))
        return values
