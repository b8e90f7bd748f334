"""The whole analysis for one design, and a sweep over one design parameter ([P] §III-B; issue 5).

``DesignConfig`` holds every input: gait, posture, leg geometry and masses, moment-arm scale, tension cap and the
numerics. ``run_analysis`` runs the paper's three steps (trajectory -> IK and differentiation -> inverse dynamics
-> tensions and speeds) for both arrangements and checks the inverse dynamics by forward simulation.
``summarize`` turns the result into the JSON the command prints; ``sweep`` repeats it over the values of one
parameter.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields, replace

import mujoco
import numpy as np

from .. import robot, wire_module
from ..assets import model_path
from .arrangements import build_arrangements
from .dynamics import ForwardCheck, StanceDynamics, forward_check, inverse_dynamics
from .kinematics import (
    DEFAULT_DIVISIONS,
    DEFAULT_FOOT_ANGLE,
    DEFAULT_ORDER,
    DEFAULT_PITCH,
    REFERENCE_POSTURE,
    Convergence,
    StanceKinematics,
    differentiate_converged,
)
from .model import (
    PAPER_BODY_MASS,
    PAPER_FOOT_MASS,
    PAPER_SHANK_MASS,
    PAPER_THIGH_MASS,
    AnalysisModel,
    LegMasses,
    robot_leg_geometry,
)
from .muscles import MuscleTrajectories, muscle_trajectories
from .muscles import summarize as summarize_muscles
from .trajectory import DEFAULT_TOUCHDOWN_HEIGHT, PAPER_FLIGHT_SHIFT, PAPER_SPEED, PAPER_STANCE_SHIFT, Gait

#: The paper's finding for its simplified leg ([P] §III-B, last paragraph).
PAPER_FINDING = {
    "loaded_muscles": 3,
    "peak_tension_range_N": [600.0, 800.0],
    "peak_speed_m_s": 1.0,
    "text": "three of four muscles peak at about 600-800 N, sharing the load almost equally, all at about 1 m/s "
    "maximum speed; the fourth carries almost nothing",
}
#: A muscle "carries almost nothing" below this fraction of the largest peak tension (PROPOSED, for the comparison).
NEAR_ZERO_FRACTION = 0.1


@dataclass(frozen=True)
class DesignConfig:
    """Every input of the analysis (SI units; angles in degrees where the name says so)."""

    speed: float = PAPER_SPEED  # m/s, [P]
    stance_shift: float = PAPER_STANCE_SHIFT  # m, [P]
    flight_shift: float = PAPER_FLIGHT_SHIFT  # m, [P]
    touchdown_height: float = DEFAULT_TOUCHDOWN_HEIGHT  # m, PROPOSED (trajectory.py)
    pitch_deg: float = float(np.rad2deg(DEFAULT_PITCH))  # deg nose-up, PROPOSED (kinematics.py)
    thigh: float | None = None  # m; None = the robot model's (0.18)
    shank: float | None = None  # m; None = the robot model's (0.30)
    foot: float | None = None  # m ankle to toe; None = the robot model's (0.20)
    body_mass: float = PAPER_BODY_MASS  # kg, [P]
    thigh_mass: float = PAPER_THIGH_MASS  # kg, [P]
    shank_mass: float = PAPER_SHANK_MASS  # kg, [P]
    foot_mass: float = PAPER_FOOT_MASS  # kg, [P]
    arm_scale: float = 1.0  # every moment arm times this
    f_max: float = float(wire_module.MAX_TENSION)  # N, QP upper bound: the module's 500 N
    divisions: int = DEFAULT_DIVISIONS
    order: int = DEFAULT_ORDER
    foot_angle_deg: float | None = float(np.rad2deg(DEFAULT_FOOT_ANGLE))  # deg heel up at mid-stance, PROPOSED
    reference_posture: tuple[float, float, float] = REFERENCE_POSTURE  # rad (hip, knee, ankle): see kinematics.py

    def gait(self) -> Gait:
        return Gait(self.speed, self.stance_shift, self.flight_shift, self.touchdown_height)


#: Parameters a sweep may vary (all the scalar fields).
SWEEPABLE = tuple(f.name for f in fields(DesignConfig) if f.name not in ("reference_posture", "divisions", "order"))


@dataclass
class Analysis:
    config: DesignConfig
    gait: Gait
    model: AnalysisModel
    kinematics: StanceKinematics
    convergence: Convergence
    dynamics: StanceDynamics
    forward: ForwardCheck | None
    arrangements: list[MuscleTrajectories]
    joint_range_violations: dict = field(default_factory=dict)
    min_heel_clearance: float = float("nan")  #: m, lowest heel height above the toe over the stance


def run_analysis(config: DesignConfig = DesignConfig(), check_forward: bool = True) -> Analysis:
    """The paper's three steps for one design, both arrangements."""
    gait = config.gait()
    geometry = robot_leg_geometry().with_lengths(config.thigh, config.shank, config.foot)
    masses = LegMasses(config.body_mass, config.thigh_mass, config.shank_mass, config.foot_mass)
    if not (np.isfinite(config.f_max) and config.f_max > 0):
        raise ValueError(f"f_max must be a positive number of newtons, got {config.f_max}")
    model = AnalysisModel(geometry, masses)
    kin, conv = differentiate_converged(
        model,
        gait,
        config.divisions,
        np.deg2rad(config.pitch_deg),
        config.reference_posture,
        config.order,
        None if config.foot_angle_deg is None else np.deg2rad(config.foot_angle_deg),
    )
    dyn = inverse_dynamics(model, kin)
    fwd = forward_check(model, kin, dyn) if check_forward else None
    results = [
        muscle_trajectories(arr, kin, dyn, config.f_max, config.order)
        for arr in build_arrangements(geometry, config.arm_scale)
    ]
    return Analysis(
        config, gait, model, kin, conv, dyn, fwd, results, _joint_range_violations(kin), _min_heel_clearance(model, kin)
    )


def _min_heel_clearance(model: AnalysisModel, kin: StanceKinematics) -> float:
    """Lowest height (m) of the heel (rear end of the sole) above the toe over the stance: < 0 means the sole
    would be on the ground and the toe would not be the only contact."""
    lowest = np.inf
    for q in kin.chain:
        model.set_state(q)
        lowest = min(lowest, float(model.points()["heel"][1]))
    return lowest


def _joint_range_violations(kin: StanceKinematics) -> dict:
    """Joints whose stance angles leave the robot model's joint range: {joint: [min, max] reached} (rad)."""
    m = mujoco.MjModel.from_xml_path(model_path("planar"))
    index = robot.RobotIndex(m)
    ranges = m.jnt_range[index.leg_joint[index.side_columns("left")[0]]]  # the left leg's, robot.LEG_JOINTS order
    out = {}
    for j, name in enumerate(robot.LEG_JOINTS):
        lo, hi = ranges[j]
        q = kin.leg[:, j]
        if q.min() < lo or q.max() > hi:
            out[name] = {"reached_rad": [float(q.min()), float(q.max())], "range_rad": [float(lo), float(hi)]}
    return out


def compare_with_paper(arrangement: dict) -> dict:
    """How one arrangement's required tensions and speeds compare with the paper's finding (PAPER_FINDING).

    The paper's figures are the tensions its QP needed, so the comparison uses the uncapped (required) ones, over
    the instants where the torques can be produced by pulling at all.
    """
    muscles = arrangement["muscles"]
    peaks = np.array(
        [np.nan if mu["required_peak_tension_N"] is None else mu["required_peak_tension_N"] for mu in muscles]
    )
    speeds = np.array([mu["peak_speed_m_s"] for mu in muscles])
    names = [mu["name"] for mu in muscles]
    if not np.isfinite(peaks).any():
        return {"loaded_muscles": None, "near_zero_muscles": [], "note": "the torques are never reachable"}
    top = np.nanmax(peaks)
    loaded = np.isfinite(peaks) & (peaks >= NEAR_ZERO_FRACTION * top)
    lo, hi = PAPER_FINDING["peak_tension_range_N"]
    return {
        "loaded_muscles": int(loaded.sum()),
        "near_zero_muscles": [n for n, p in zip(names, peaks) if np.isfinite(p) and p < NEAR_ZERO_FRACTION * top],
        "loaded_peak_tension_range_N": [float(peaks[loaded].min()), float(peaks[loaded].max())],
        "loaded_peak_tensions_in_paper_range": bool(np.all((peaks[loaded] >= lo) & (peaks[loaded] <= hi))),
        "loaded_peak_speed_range_m_s": [float(speeds[loaded].min()), float(speeds[loaded].max())],
        "unreachable_instants": arrangement["unreachable_instants"],
    }


def summarize(analysis: Analysis) -> dict:
    """One JSON-ready dict: ``config``, ``gait``, ``checks``, ``arrangements`` (name -> summary with ``muscles``)."""
    a = analysis
    gait = a.gait.summary(a.model.total_mass)
    dyn = a.dynamics
    gait.update(
        torso_pitch_deg=a.config.pitch_deg,
        peak_ground_force_ID_N=float(dyn.ground_force[:, 1].max()),
        peak_tail_pitch_moment_Nm=float(np.abs(dyn.tail_pitch_moment).max()),
        peak_joint_torque_Nm={n: float(np.abs(dyn.torque[:, j]).max()) for j, n in enumerate(robot.LEG_JOINTS)},
        joint_angle_range_rad={
            n: [float(a.kinematics.leg[:, j].min()), float(a.kinematics.leg[:, j].max())]
            for j, n in enumerate(robot.LEG_JOINTS)
        },
        peak_joint_speed_rad_s={
            n: float(np.abs(a.kinematics.leg_vel[:, j]).max()) for j, n in enumerate(robot.LEG_JOINTS)
        },
    )
    checks = {
        "divisions": a.convergence.divisions,
        "differentiation_order": a.config.order,
        "velocity_change_at_2N": a.convergence.velocity_change,
        "acceleration_change_at_2N": a.convergence.acceleration_change,
        "differentiation_converged": a.convergence.converged,
        "max_toe_torque_Nm": float(np.abs(dyn.toe_residual).max()),
        "joint_range_violations": a.joint_range_violations,
        "min_heel_clearance_m": a.min_heel_clearance,
    }
    if a.forward is not None:
        checks.update(
            forward_max_joint_error_rad=a.forward.max_joint_error,
            forward_max_cog_error_m=a.forward.max_cog_error,
            forward_max_pitch_error_rad=a.forward.max_pitch_error,
        )
    arrangements = {}
    for res in a.arrangements:
        s = summarize_muscles(res)
        s["comparison_with_paper"] = compare_with_paper(s)
        arrangements[res.arrangement] = s
    config = asdict(a.config)
    config["reference_posture"] = list(config["reference_posture"])
    geometry = a.model.geometry
    config.update(thigh=geometry.thigh_length, shank=geometry.shank_length, foot=geometry.foot_length)
    return {"config": config, "gait": gait, "checks": checks, "arrangements": arrangements, "paper": PAPER_FINDING}


def sweep(base: DesignConfig, parameter: str, values) -> list[dict]:
    """``summarize(run_analysis(...))`` for each value of one parameter (no forward check: it is per design).

    A value for which the gait cannot be realized gives a row with ``error`` instead of results.
    """
    if parameter not in SWEEPABLE:
        raise ValueError(f"cannot sweep {parameter!r}; choose one of {', '.join(SWEEPABLE)}")
    rows = []
    for value in values:
        try:
            cfg = replace(base, **{parameter: float(value)})
            rows.append({"value": float(value), **summarize(run_analysis(cfg, check_forward=False))})
        except ValueError as err:
            rows.append({"value": float(value), "error": str(err)})
    return rows
