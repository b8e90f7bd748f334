"""The paper's tail-bending experiment, replayed on the model ([P] §IV, §VI-B).

Torso fixed in space; the two tail wires get constant tensions (one case per row below) or anti-phase sinusoidal
tensions. The paper's observations: at zero tension a gentle curve; one wire clearly stronger bends the tail
toward it; equal tensions keep the shape but stiffen the tail; tensions far above the springs lock the joints at
their +-30 deg limits; anti-phase sinusoids give a stable up-down oscillation.
"""

from __future__ import annotations

import mujoco
import numpy as np

from ..model import build_model
from ..physics import KangarooPhysics
from ..robot import WIRE_NAMES

UPPER = WIRE_NAMES.index("tail_upper")
LOWER = WIRE_NAMES.index("tail_lower")

#: (name, upper N, lower N)
CONSTANT_CASES = (
    ("relaxed", 0.0, 0.0),
    ("upper_stronger", 150.0, 10.0),
    ("lower_stronger", 10.0, 150.0),
    ("co_contraction_100", 100.0, 100.0),
    ("co_contraction_300", 300.0, 300.0),
    ("upper_450", 450.0, 0.0),
    ("lower_450", 0.0, 450.0),
)
TEST_LOAD = 20.0  # N, downward at the tail tip, for the stiffness comparison (CHOSEN: of the order of the tail's own weight, 1.6 kg = 15.7 N)


class TailRig:
    """The tail with the torso welded to the world, and helpers to read its shape."""

    def __init__(self, variant: str = "planar"):
        self.model = build_model(variant, fixed_torso=True)
        self.phys = KangarooPhysics(self.model)
        index = self.phys.index  # robot.RobotIndex
        self._link_bodies = index.tail_body  # base to tip
        self._tip_body = int(index.tail_body[-1])
        self._base_body = index.tail_mount

    def settle(self, upper: float, lower: float, duration: float = 2.0, tip_load: float = 0.0) -> dict:
        """Hold constant tensions until the tail is at rest; returns its shape."""
        mujoco.mj_resetData(self.model, self.phys.data)
        self.phys.data.xfrc_applied[self._tip_body, 2] = -tip_load
        command = np.zeros(len(WIRE_NAMES))
        command[UPPER], command[LOWER] = upper, lower
        self.phys.set_tension_command(command)
        self.phys.step(int(round(duration / self.phys.timestep)))
        self.phys.data.xfrc_applied[self._tip_body] = 0.0
        return self.shape()

    def tip_position(self) -> np.ndarray:
        """Tail tip relative to the tail base, in the world frame (m)."""
        d = self.phys.data
        tip = d.xpos[self._tip_body] + d.xmat[self._tip_body].reshape(3, 3) @ np.array([-0.05, 0.0, 0.0])
        return tip - d.xpos[self._base_body]

    def shape(self) -> dict:
        angles = self.phys.tail_joint_angles()
        tip = self.tip_position()
        d = self.phys.data
        base = d.xpos[self._base_body]
        points = [d.xpos[b] - base for b in self._link_bodies] + [tip]
        return {
            "points_xz_m": [[float(p[0]), float(p[2])] for p in points],
            "tip_dx_m": float(tip[0]),
            "tip_dz_m": float(tip[2]),
            "joint_angles_deg": [float(a) for a in np.rad2deg(angles)],
            "joints_at_limit": int(np.sum(np.abs(angles) > np.deg2rad(29.0))),
            "speed": float(np.abs(self.phys.tail_joint_velocities()).max()),
        }


def run_tail_bend(
    variant: str = "planar",
    sine_mean: float = 40.0,
    sine_amplitude: float = 25.0,
    sine_frequency: float = 0.5,
    sine_duration: float = 10.0,
) -> dict:
    """Constant cases, the stiffness comparison and anti-phase sinusoids (upper = mean + A sin wt, lower = mean -
    A sin wt; defaults PROPOSED: the paper gives no values). The first two drive periods are the transient."""
    rig = TailRig(variant)
    constant = {name: {"upper_N": up, "lower_N": low, **rig.settle(up, low)} for name, up, low in CONSTANT_CASES}
    # Stiffness: tip drop caused by an extra downward tip load, relaxed versus co-contracted.
    stiffness = {}
    for name, up, low in (("relaxed", 0.0, 0.0), ("co_contraction_100", 100.0, 100.0)):
        free = rig.settle(up, low)["tip_dz_m"]
        loaded = rig.settle(up, low, tip_load=TEST_LOAD)["tip_dz_m"]
        stiffness[name] = {"tip_drop_under_load_m": float(free - loaded)}

    # Anti-phase sinusoids.
    mujoco.mj_resetData(rig.model, rig.phys.data)
    dt = rig.phys.timestep
    t_series, tip_z, commands = [], [], []
    command = np.zeros(len(WIRE_NAMES))
    for k in range(int(round(sine_duration / dt))):
        t = k * dt
        s = np.sin(2 * np.pi * sine_frequency * t)
        command[UPPER] = sine_mean + sine_amplitude * s
        command[LOWER] = sine_mean - sine_amplitude * s
        rig.phys.set_tension_command(command)
        rig.phys.step()
        t_series.append(rig.phys.data.time)
        tip_z.append(rig.tip_position()[2])
        commands.append(command[[UPPER, LOWER]].copy())
    t_arr, z_arr = np.asarray(t_series), np.asarray(tip_z)
    period = 1.0 / sine_frequency
    cycles, crossings = [], []
    steady = t_arr >= 2 * period  # skip the first two (transient) cycles
    z_mean = float(z_arr[steady].mean())
    for c in range(2, int(round(sine_duration * sine_frequency))):
        window = (t_arr >= c * period) & (t_arr < (c + 1) * period)
        cycles.append(float(z_arr[window].max() - z_arr[window].min()))
        above = z_arr[window] > z_mean
        crossings.append(int(np.count_nonzero(above[1:] != above[:-1])))
    # Stable up-down oscillation: one rise and one fall per drive period (two mean crossings), the same swing every
    # cycle (within 10 %), and a visible swing (> 2 cm).
    sinusoid = {
        "mean_N": sine_mean,
        "amplitude_N": sine_amplitude,
        "frequency_Hz": sine_frequency,
        "tip_z_peak_to_peak_m_per_cycle": cycles,
        "mean_crossings_per_cycle": crossings,
        "stable": bool(
            len(cycles) >= 2
            and all(c == 2 for c in crossings)
            and np.ptp(cycles) < 0.1 * np.mean(cycles)
            and np.mean(cycles) > 0.02
        ),
    }
    return {
        "result": {
            "experiment": "tail-bend",
            "variant": variant,
            "constant": constant,
            "stiffness": stiffness,
            "sinusoid": sinusoid,
        },
        "series": {"t": t_arr, "tip_z": z_arr, "tension": np.asarray(commands)},
    }
