"""The Raibert hopper's gains: one frozen ``RaibertGains`` per env version (``PRESETS``), the set that
``python -m evaluation.tune`` searches and writes (``RaibertGains.load`` reads its output). The law they
parameterize is in ``raibert.py``'s docstring."""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path
from typing import Any

from .base import PLANNING_MAX_TENSION, SWING_TORQUE_LIMIT


@dataclasses.dataclass(frozen=True)
class RaibertGains:
    """The Raibert hopper's gains and options (units in brackets; see the module docstring for the law).

    The defaults are the -v0 gains (cross-entropy searches at 1.0 and 1.5 m/s on KangarooHop-v0); ``PRESETS`` holds
    one set per env version. ``replace(**changes)`` gives a modified copy, ``load(path)`` the ``"params"`` of a
    ``python -m evaluation.tune`` output over a preset. Vectors (hip, knee, ankle) apply to both legs."""

    target_speed: float = 1.0  # [m/s] v* when the observation has no target_speed
    speed_command_limit: float | None = 1.5  # [m/s] fastest v* followed; None: no limit
    # stance: the virtual spring and energy shaping
    stance_time: float = 0.1089  # [s] T_s*, sets k = m (pi / T_s*)^2
    rest_length: float = 0.5037  # [m] l0
    touchdown_length: float = 0.4508  # [m] l_td
    damping: float = 143.5402  # [N s/m] b
    apex_height: float = 0.0632  # [m] h*
    apex_height_speed: float = 0.0077  # [m per m/s] h* growth above speed_reference
    energy_gain: float = 41.0211  # [N/J] K_E
    energy_force_max: float = 337.1852  # [N] saturation of u_E
    axial_force_max: float | None = 3.9003  # [body weights] cap of the force along the leg; None: none
    cone_weights: tuple = (3.0, 1.0, 10.0)  # [N, N, N m] the fallback's weights: along, across, contact moment
    contact_along: float = 0.0258  # [m] centre of pressure ahead of the ankle
    # stance: the pitch servo
    pitch_target: float | None = 0.5659  # [rad] phi*; None: the env's standing pitch
    pitch_kp: float = 9.9691  # [N m/rad]
    pitch_kd: float = 11.7667  # [N m s/rad]
    liftoff_pitch_rate: float = 0.98  # [rad/s] w* while the leg extends ...
    liftoff_pitch_rate_speed: float = 1.1401  # [rad/s per m/s] ... plus this times v_x
    roll_kp: float = 400.0  # [N m/rad] 3D roll servo in stance
    roll_kd: float = 40.0  # [N m s/rad]
    # phase changes
    touchdown_force: float = 20.0  # [N] summed foot touch force of touchdown / lift-off
    min_stance_time: float = 0.051  # [s]
    min_flight_time: float = 0.05  # [s]
    touchdown_descending: bool = True  # a touchdown only while the COM descends
    liftoff_extending: bool = True  # a lift-off only while the leg extends
    liftoff_at_rest_length: bool = True  # also lift off at l0 while extending
    # launch from standing
    launch_force: float = 2.393  # [body weights]
    launch_time: float = 0.1343  # [s]; 0: the episode starts in stance
    # flight: foot placement
    speed_gain: float = 0.051  # [s] k_v
    speed_integral_gain: float = 0.0166  # [m per m/s] per hop
    speed_integral_limit: float = 0.0563  # [m]
    speed_integral_hop_mean: bool = True  # the integral on the hop's mean speed (else the lift-off speed)
    placement_offset: float = -0.015  # [m] x_0
    touchdown_length_speed: float = -0.0229  # [m per m/s] l_td change above speed_reference
    speed_reference: float = 0.75  # [m/s]
    touchdown_speed_matching: float = 0.0317  # fraction of v_x the foot target moves back before touchdown
    touchdown_descent_matching: float = 0.0319  # fraction of the touchdown v_z it moves up
    matching_window: float = 0.0753  # [s]
    touchdown_pitch_prediction: float = 0.0541  # gain on dphi/dt x time left for the inverse kinematics' pitch
    touchdown_foot_pitch: float = 0.0582  # [rad] foot angle held in flight (+: toe up)
    # flight: the joint PD
    swing_kp: tuple = (104.8116, 69.8744, 11.9522)  # [N m/rad]
    swing_kd: tuple = (5.24058, 3.49372, 0.588416)  # [N m s/rad]
    swing_torque_limit: tuple = SWING_TORQUE_LIMIT  # [N m]
    swing_lead: float = 0.0017  # [s] the joint targets extrapolated this far ahead
    # tail
    tail_kp: float = 2.6993  # [N m/rad]
    tail_kd: float = 0.133  # [N m s/rad]
    tail_cocontraction: float = 106.1327  # [N]
    # tensions
    max_tension: float = PLANNING_MAX_TENSION  # [N] the QP's cap
    min_tension: float | None = None  # [N] the QP's floor; None: the env's pretension
    flight_max_tension: float | None = None  # [N] the cap in flight; None: max_tension
    landing_max_tension: float | None = None  # [N] the cap in the first landing_time of a stance; None: none
    landing_time: float = 0.03  # [s]
    overload_guard: float | None = None  # [N] each wire at most guard - impedance x reel-in speed; None: off
    guard_impedance: float = 600.0  # [N s/m]

    def replace(self, **changes) -> RaibertGains:
        unknown = sorted(set(changes) - set(self.as_dict()))
        if unknown:
            raise TypeError(f"unknown RaibertHopper arguments {unknown}; known: {sorted(self.as_dict())}")
        return dataclasses.replace(self, **changes)

    def as_dict(self) -> dict[str, Any]:
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    @classmethod
    def load(cls, path: str | Path, base: RaibertGains | None = None) -> RaibertGains:
        """A ``python -m evaluation.tune raibert ... --out PATH`` output's ``"gains"`` (the whole set), or with ``base``
        its ``"params"`` (the searched values) over ``base``; or a JSON object of arguments over ``base`` or -v0's."""
        data = json.loads(Path(path).read_text())
        if "config" in data:  # a tune output
            data = data["gains"] if base is None and "gains" in data else data["params"]
        return (base or cls()).replace(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})


#: Gain presets by env version (``env.unwrapped.version``). -v1: the final mean, unrounded, of
#:     python -m evaluation.tune raibert --env kangaroo_gym/KangarooHop-v1 --target-speed 1.0 1.5 --seeds 100-102
#:         --seconds 10 --iterations 27 --population 10 --sigma 0.08 --rng 5 --init '{"min_tension": 40,
#:         "overload_guard": 700, "guard_impedance": 400, "flight_max_tension": 450, "landing_max_tension": 450,
#:         "landing_time": 0.03}' --out raibert_v1.json
PRESETS: dict[str, RaibertGains] = {
    "v0": RaibertGains(),
    "v1": RaibertGains(
        min_tension=51.06021642775115,
        max_tension=462.93457405050276,
        flight_max_tension=459.3722968979496,
        swing_kp=(109.11049321058317, 72.74032880705543, 12.442424664364747),
        swing_kd=(4.613617754876388, 3.075745169917592, 0.5180202391440155),
        swing_torque_limit=(29.03274535181263, 29.03274535181263, 7.742065427150035),
        stance_time=0.11045770868907011,
        rest_length=0.4982177971362941,
        touchdown_length=0.46726519872572864,
        damping=141.46820197249122,
        apex_height=0.07236393357885858,
        energy_gain=40.6465172139245,
        energy_force_max=353.7204992726475,
        axial_force_max=4.04512470927861,
        pitch_target=0.5395795701762771,
        pitch_kp=1.7372683012271801,
        pitch_kd=8.050455619103378,
        speed_gain=0.056025043616509236,
        tail_kp=2.286986459862969,
        tail_kd=0.1683130150324608,
        tail_cocontraction=123.15136465663134,
        contact_along=0.01922852707656755,
        touchdown_foot_pitch=0.020504867262151547,
        launch_force=2.463770652769925,
        launch_time=0.1430552412355771,
        liftoff_pitch_rate=1.8136616298833075,
        liftoff_pitch_rate_speed=1.5090389260398789,
        speed_integral_gain=0.0170091059165826,
        speed_integral_limit=0.053232662353687094,
        placement_offset=-0.009166641976443332,
        touchdown_speed_matching=0.10759364562743018,
        touchdown_descent_matching=0.07135883229460745,
        matching_window=0.06849927894778103,
        touchdown_length_speed=-0.03499620177407097,
        apex_height_speed=0.001503058950491953,
        overload_guard=696.1280387259653,
        guard_impedance=379.24032181618657,
        landing_max_tension=450.0,
        landing_time=0.024858766741524672,
    ),
}
