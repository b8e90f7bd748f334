"""The direct-drive wire module of the kangaroo robot, in numbers ([P] §V-A; envs_assets/README.md, step 3).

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
#: Rotor inertia (kg m^2): CALIBRATED on the single-jump replica within the PROPOSED 1.6-2.6e-4 of an 87 mm outrunner
#: (envs_assets/README.md step 7): the light end on -v1 (the -v0 robot, rigidly coupled, took the heavy end, 2.6e-4).
ROTOR_INERTIA = 1.6e-4
ROTOR_INERTIA_V0 = 2.6e-4
REFLECTED_MASS = ROTOR_INERTIA * GEAR**2  # kg, rotor inertia felt along the wire (2.5 kg; -v0: 4.0 kg)
#: Relay-pulley friction along each wire (N): CALIBRATED with the rotor inertia within the PROPOSED 2-5 N
#: (needle-bearing pulleys, [P] §V-A): 2.0 N on -v1 (-v0: 3.5 N).
RELAY_FRICTION = 2.0
MAX_TENSION = TORQUE_CONSTANT * PEAK_CURRENT * GEAR  # N, 500.1
#: The module's maximum tension as the paper states it (N, [P] §V-A: 500 N): the envs' default ``max_tension`` and
#: the QP's upper bound (``MAX_TENSION`` is the model's exact 40 A x Kt x gear).
PAPER_MAX_TENSION = 500.0
#: The paper's pretension on every leg wire (N, [P] §VI-A): the envs' default ``min_tension`` and the QP's lower bound.
PRETENSION = 10.0
#: -v1: the least tension (N) of any wire at action 0 (the envs' standing tensions, ``neutral_tension="standing"``,
#: and the tail wires' tension there, which the home keyframe's tail rests under): a pretension above the paper's
#: 10 N ([P] §VI-A), so that actions below 0 still lower every wire. CHOSEN.
STANDING_PRETENSION = 30.0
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


# -- The wire: a braided line from the spool through the relay pulleys to its insertion (-v1 model) -----------------
# The paper names no line ([P] §V-A: the module winds the wire on a spool with a spring-loaded aligning roller). The
# choice and its numbers are derived in envs_assets/README.md ("The wire"); they are PROPOSED.
LINE = "12-strand braided UHMWPE (Dyneema SK78), 2 mm"
LINE_DIAMETER = 2.0e-3  # m
#: Axial stiffness EA (N): fibre modulus 109-132 GPa (DSM Dyneema fact sheet, SK75/SK78) x 1.57 mm^2 of fibre (half
#: the 2 mm section: a braid's fill) x 0.8 (the braid angle's loss of axial modulus), rounded.
LINE_EA = 1.5e5
#: Breaking load (N): 1.57 mm^2 x 3.3-3.9 GPa fibre strength (same sheet) x 0.7 (braid and spliced termination).
LINE_BREAKING_LOAD = 3900.0
#: Design factor of the rated load: 5, as for running rigging and wire ropes in lifting service (textile slings use 7).
LINE_SAFETY_FACTOR = 5.0
#: Rated (working) load of every wire (N): breaking load / safety factor. Above it a delivered tension is an overload.
WIRE_RATED_LOAD = LINE_BREAKING_LOAD / LINE_SAFETY_FACTOR  # 780 N
#: Damping ratio of each wire's axial mode against its rotor (the line's internal friction, strand on strand):
#: PROPOSED, c = 2 zeta sqrt(k m_rotor) per wire (parts/wires.xml).
LINE_DAMPING_RATIO = 0.1
#: The -v0 slack-wire option's spool store: its slide joint moves the wire's first point along the straight extension
#: of the wire's first segment, this far behind the exit pulley at s = 0 (m). (-v1 spools are drums: make_wires.py.)
SPOOL_STORE = 0.25
