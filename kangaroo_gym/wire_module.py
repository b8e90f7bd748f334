"""The direct-drive wire module of the kangaroo robot, in numbers ([P] §V-A; physics.md §3).

The module itself runs inside ``mj_step``: every wire is a MuJoCo ``dcmotor`` actuator on its tendon
(``envs_assets/parts/defaults.xml``, class ``wire_module``), which implements the current-controlled driver, the
40 A limit, the 50 V back-EMF limit and the rotor inertia in C. This file holds the same constants for Python (to
convert a tension command into the actuator's control, and to read current, measured tension and power back) and
the closed-form torque-speed curve the tests compare the simulation against.
"""

from __future__ import annotations

import numpy as np

KV = 95.0  # rpm/V, [P] §V-A: T-Motor U8Lite L KV95
TORQUE_CONSTANT = 0.1005  # N m/A, Kt = Ke = 60 / (2 pi KV) = 0.10051, rounded as in the MJCF
RESISTANCE = 0.15  # ohm, PROPOSED (KV95 not published; siblings 0.13-0.23 ohm)
SUPPLY_VOLTAGE = 50.0  # V, [P] §V-A
PEAK_CURRENT = 40.0  # A, [P] §V-A driver peak
GEAR = 124.4  # 1/m, = 1 / spool radius; |gear| of the dcmotor actuators
SPOOL_RADIUS = 1.0 / GEAR  # m, 8.04 mm: 40 A x Kt / r = 500 N ([P] §V-A: maximum tension 500 N)
ROTOR_INERTIA = 2.6e-4  # kg m^2, calibrated within the PROPOSED 1.6-2.6e-4 (envs_assets/README.md step 7)
REFLECTED_MASS = ROTOR_INERTIA * GEAR**2  # kg, rotor inertia felt along the wire (4.0 kg)
MAX_TENSION = TORQUE_CONSTANT * PEAK_CURRENT * GEAR  # N, 500.1
NO_LOAD_SPEED = SUPPLY_VOLTAGE / TORQUE_CONSTANT * SPOOL_RADIUS  # m/s of wire shortening, 4.0


def tension_limit(shortening_speed: np.ndarray | float) -> np.ndarray:
    """Largest tension (N) the module can hold while its wire shortens at ``shortening_speed`` (m/s).

    The driver needs ``V = R I + Ke w`` volts for current ``I`` at motor speed ``w = v / r``; with ``V <= 50 V`` and
    ``I <= 40 A`` the tension ``Kt I / r`` is 500 N up to (V - I_pk R) / Ke * r = 3.52 m/s, then falls linearly to 0
    at the no-load speed of 4.0 m/s. A wire pulled out (negative speed) is limited by the current alone.
    """
    omega = np.asarray(shortening_speed, dtype=float) * GEAR
    current = np.clip((SUPPLY_VOLTAGE - TORQUE_CONSTANT * omega) / RESISTANCE, 0.0, PEAK_CURRENT)
    return TORQUE_CONSTANT * current * GEAR


def tension_to_ctrl(tension: np.ndarray) -> np.ndarray:
    """Commanded tension (N) -> the dcmotor's control, the commanded motor torque (N m) = tension x spool radius."""
    return np.asarray(tension) / GEAR
