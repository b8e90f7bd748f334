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
    prelanding_time: float | None = None  # [s] in flight, the cap from when a foot is this near the floor; None: off
    prelanding_max_tension: float | None = None  # [N] that cap; None: landing_max_tension
    overload_guard: float | None = None  # [N] each wire at most guard - impedance x reel-in speed; None: off
    guard_impedance: float = 600.0  # [N s/m]
    slack_reel_speed: float | None = None  # [m/s] a slack leg wire's drum reels in at most this fast; None: off
    slack_impedance: float = 250.0  # [N s/m] its cap, env min + impedance x (slack_reel_speed - reel-in speed)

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


#: Gain presets by env version (``env.unwrapped.version``). -v1: the final mean, unrounded, of the third of
#:     python -m evaluation.tune raibert --env kangaroo_gym/KangarooHop-v1 --target-speed 1.5 --seeds 100-105
#:         --seconds 10 --iterations 14 --population 10 --sigma 0.05 --rng 11 --out raibert_v1_15a.json
#:     python -m evaluation.tune raibert --env kangaroo_gym/KangarooHop-v1 --target-speed 1.5 --seeds 100-105
#:         --seconds 10 --iterations 12 --population 10 --sigma 0.03 --rng 12 --init raibert_v1_15a.json:best
#:         --out raibert_v1_15b.json
#:     python -m evaluation.tune raibert --env kangaroo_gym/KangarooHop-v1 --target-speed 1.0 1.5 --seeds 100-105
#:         --seconds 10 --iterations 10 --population 10 --sigma 0.02 --rng 13 --overload-weight 1.0
#:         --init raibert_v1_15b.json:best --out raibert_v1.json
#: the first started from the previous -v1 preset (8/10 at 1.0 m/s, 0/10 at 1.5 on held-out seeds; made by two
#: searches at 1.0 m/s on the home keyframe with the tail hanging at rest, docs/baseline.md). The speed the first two
#: searched alone, 1.5 m/s, is the harder one; the third holds both. The pre-landing cap (prelanding_time one control
#: step, prelanding_max_tension 300 N) was added by hand after the searches, then the slack limit (slack_reel_speed
#: 0.8 m/s, chosen at 1.5 m/s on seeds 0-39 and 100-139 among 0.3-1.0 m/s; slack_impedance 250 N s/m, the rotor's
#: 2.48 kg over the 10 ms control step) against the snaps of wires gone slack (docs/baseline.md).
PRESETS: dict[str, RaibertGains] = {
    "v0": RaibertGains(),
    "v1": RaibertGains(
        stance_time=0.11454272021598885,
        rest_length=0.5076050452550458,
        touchdown_length=0.4674801685254606,
        damping=94.9161800582906,
        apex_height=0.0901056007406553,
        apex_height_speed=0.003957869036755425,
        energy_gain=35.14834380174122,
        energy_force_max=339.93988092718286,
        axial_force_max=4.652419141606219,
        contact_along=0.0216268836588385,
        pitch_target=0.5497825255577558,
        pitch_kp=12.015001782527378,
        pitch_kd=9.653127292533771,
        liftoff_pitch_rate=2.0843760491607877,
        liftoff_pitch_rate_speed=1.5019756454289364,
        launch_force=2.4715266707499404,
        launch_time=0.14080356305094954,
        speed_gain=0.0644630966470659,
        speed_integral_gain=0.015152070112082004,
        speed_integral_limit=0.06587228640720327,
        placement_offset=-0.005754715459776023,
        touchdown_length_speed=-0.013454913039916083,
        touchdown_speed_matching=0.14160112463888544,
        touchdown_descent_matching=0.13084429989405028,
        matching_window=0.065278895422729,
        touchdown_foot_pitch=-0.0051845165769515145,
        swing_kp=(103.55211476936375, 69.03474317957583, 11.808574491243235),
        swing_kd=(5.4354403562324975, 3.6236269041549987, 0.6102950575418945),
        swing_torque_limit=(26.190053512573396, 26.190053512573396, 6.984014270019572),
        tail_kp=0.29941998955904336,
        tail_kd=0.32021349303384655,
        tail_cocontraction=109.9962300670519,
        max_tension=490.11187813841667,
        min_tension=57.66326004535033,
        flight_max_tension=469.91345049093263,
        landing_max_tension=397.12769155777016,
        landing_time=0.025878636533511093,
        prelanding_time=0.01,
        prelanding_max_tension=300.0,
        overload_guard=736.0458871385308,
        guard_impedance=377.035322672266,
        slack_reel_speed=0.8,
    ),
}
