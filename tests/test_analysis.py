"""Tests of the paper's design analysis (kangaroo_gym.analysis, issue 5): one or more per step."""

from __future__ import annotations

import io
import json
import subprocess
import sys
from contextlib import redirect_stderr, redirect_stdout

import mujoco
import numpy as np
import pytest

from kangaroo_gym import robot, wire_module
from kangaroo_gym.analysis import cli
from kangaroo_gym.analysis.arrangements import PAPER_SIMPLIFIED_ARMS, ConstantArmArrangement, TorsoRoutedArrangement
from kangaroo_gym.analysis.dynamics import StanceDynamics, forward_check
from kangaroo_gym.analysis.explore import DesignConfig, run_analysis, summarize, sweep
from kangaroo_gym.analysis.kinematics import differentiate, differentiation_change, stance_kinematics
from kangaroo_gym.analysis.model import AnalysisModel, LegMasses, robot_leg_geometry
from kangaroo_gym.analysis.muscles import muscle_trajectories
from kangaroo_gym.analysis.trajectory import Gait
from kangaroo_gym.assets import model_path


@pytest.fixture(scope="module")
def analysis():
    return run_analysis(DesignConfig())


@pytest.fixture(scope="module")
def summary(analysis):
    return summarize(analysis)


# -- step 1: trajectory ------------------------------------------------------------------------------------------


def test_gait_closed_form_matches_physics_reference():
    g = Gait()  # the paper's 2 m/s, 0.4 m, 0.6 m
    expected = {"stance_time": 0.2, "flight_time": 0.3, "liftoff_speed": 1.47, "stance_dip": 0.094, "apex_rise": 0.110}
    for name, value in expected.items():
        assert getattr(g, name) == pytest.approx(value, rel=0.01), name
    peak, mean = g.ground_force(15.2)
    assert peak == pytest.approx(500.0, rel=0.01)
    assert mean == pytest.approx(373.0, rel=0.01)


def test_gait_path_is_continuous_periodic_and_ballistic_in_flight():
    g = Gait()
    dt = 1e-5
    t = np.arange(0.0, 2 * g.period, dt)
    pos, vel, acc, stance = g.cog(t)
    # position and velocity continuous everywhere (the switches included): no jump bigger than one step's motion
    assert np.abs(np.diff(pos[:, 1])).max() < 2.0 * dt * np.abs(vel[:, 1]).max()
    assert np.abs(np.diff(vel[:, 1])).max() < 2.0 * dt * np.abs(acc[:, 1]).max()
    # velocity is the derivative of position, acceleration of velocity
    assert np.allclose(np.gradient(pos[:, 1], dt)[1:-1], vel[1:-1, 1], atol=1e-3)
    assert np.allclose(np.gradient(pos[:, 0], dt), g.speed)
    # flight is free fall; stance dip and apex rise measured from the path itself
    assert np.allclose(acc[~stance, 1], -g.gravity)
    assert g.touchdown_height - pos[:, 1].min() == pytest.approx(0.094, rel=0.01)
    assert pos[:, 1].max() - g.touchdown_height == pytest.approx(0.110, rel=0.01)
    liftoff = np.flatnonzero(np.diff(stance.astype(int)) == -1)[0]
    assert vel[liftoff, 1] == pytest.approx(1.47, rel=0.01)
    assert stance.mean() == pytest.approx(g.stance_time / g.period, abs=1e-3)


@pytest.mark.parametrize(
    "kwargs, word",
    [
        ({"speed": -2.0}, "speed"),
        ({"stance_shift": 0.0}, "stance_shift"),
        ({"touchdown_height": 0.05}, "cannot be realized"),
    ],
)
def test_gait_rejects_bad_input_by_name(kwargs, word):
    with pytest.raises(ValueError, match=word):
        Gait(**kwargs)


# -- analysis model ----------------------------------------------------------------------------------------------


def test_analysis_chain_is_the_robot_leg_with_the_paper_masses():
    am = AnalysisModel()
    assert am.total_mass == pytest.approx(14.0 + 0.3 + 0.5 + 0.4)
    m = mujoco.MjModel.from_xml_path(model_path("planar"))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(1)
    for _ in range(5):
        leg = rng.uniform(-1.2, 0.4, 3)
        pitch = rng.uniform(-0.4, 0.6)
        d.joint("root_pitch").qpos = pitch
        for name, q in zip(robot.LEG_JOINTS, leg):
            d.joint(f"left_{name}").qpos = q
        mujoco.mj_kinematics(m, d)
        toe = d.site("left_toe").xpos
        am.set_state(am.to_chain(am.toe_angle(pitch, leg), leg))
        p = am.points()
        for body, point in (
            ("torso", "torso_centre"),
            ("left_thigh", "hip"),
            ("left_shank", "knee"),
            ("left_foot", "ankle"),
        ):
            assert np.allclose(d.body(body).xpos[[0, 2]] - toe[[0, 2]], p[point], atol=1e-12), point
        assert am.torso_pitch() == pytest.approx(pitch, abs=1e-12)


# -- step 2: inverse kinematics and differentiation --------------------------------------------------------------


def test_ik_puts_the_cog_on_the_plan_with_the_given_pitch_and_foot(analysis):
    kin, am = analysis.kinematics, analysis.model
    for i in range(0, len(kin.time), 10):
        am.set_state(kin.chain[i])
        assert np.allclose(am.cog(), kin.cog_pos[i], atol=1e-10)
        assert am.torso_pitch() == pytest.approx(kin.pitch, abs=1e-10)
        assert np.allclose(am.points()["toe"], 0.0)  # the chain is closed at the fixed toe
    mid = len(kin.time) // 2
    assert kin.chain[mid, 0] == pytest.approx(np.deg2rad(analysis.config.foot_angle_deg), abs=1e-9)
    # the motion is smooth (no branch switch): joint steps stay small
    assert np.abs(np.diff(kin.leg, axis=0)).max() < 0.05


def test_ik_reports_an_unreachable_cog():
    with pytest.raises(ValueError, match="cannot put the COG"):
        stance_kinematics(AnalysisModel(), Gait(touchdown_height=0.75), divisions=20)


@pytest.mark.parametrize("order, ratio", [(2, 4.0), (4, 16.0)])
def test_finite_differences_have_their_order(order, ratio):
    errors = []
    for n in (40, 80):
        t = np.linspace(0.0, 1.0, n + 1)
        q = np.sin(3 * t) + t**3
        v, a = differentiate(q, t[1], order)
        errors.append(
            (np.abs(v - (3 * np.cos(3 * t) + 3 * t**2)).max(), np.abs(a - (-9 * np.sin(3 * t) + 6 * t)).max())
        )
    assert errors[0][0] / errors[1][0] == pytest.approx(ratio, rel=0.25)
    assert errors[0][1] / errors[1][1] > 0.75 * ratio


def test_stance_differentiation_converges_in_the_number_of_divisions(analysis):
    am, gait = AnalysisModel(), Gait()
    changes = [
        differentiation_change(stance_kinematics(am, gait, n, order=2), stance_kinematics(am, gait, 2 * n, order=2))[1]
        for n in (10, 40, 80, 160)
    ]
    assert changes[0] > 0.05  # the paper's warning: too few divisions, a large differentiation error
    # second order: the change shrinks by about 4 per doubling once N is large enough
    assert changes[1] / changes[2] > 2.8 and changes[2] / changes[3] > 2.8
    assert analysis.convergence.converged and analysis.convergence.acceleration_change < 1e-3


# -- step 3: inverse dynamics ------------------------------------------------------------------------------------


def test_inverse_dynamics_has_zero_toe_torque_and_the_planned_ground_force(analysis):
    dyn, kin = analysis.dynamics, analysis.kinematics
    assert np.abs(dyn.toe_residual).max() < 1e-9
    planned = analysis.model.total_mass * (kin.cog_acc + [0.0, 9.81])
    assert np.allclose(dyn.ground_force, planned, atol=0.05)  # N: MuJoCo's RNE vs the plan's COG acceleration
    assert dyn.ground_force[:, 1].max() == pytest.approx(500.0, rel=0.01)
    # the tail must act: with the toe 0.2 m ahead of the COG at touchdown the body needs a moment
    assert np.abs(dyn.tail_moment).max() > 10.0


def test_forward_simulation_reproduces_the_planned_stance(analysis):
    fwd = analysis.forward
    assert fwd.max_joint_error < 2e-3  # rad, open loop over the whole 0.2 s stance
    assert fwd.max_cog_error < 1e-5  # m
    assert fwd.max_pitch_error < 1e-4  # rad


def test_forward_check_detects_a_missing_tail_moment(analysis):
    dyn = analysis.dynamics
    no_tail = StanceDynamics(
        dyn.torque, np.zeros_like(dyn.tail_moment), dyn.toe_residual, dyn.ground_force, dyn.generalized_force
    )
    fwd = forward_check(analysis.model, analysis.kinematics, no_tail, substeps=5)
    assert fwd.max_cog_error > 0.01


# -- step 4: muscles ---------------------------------------------------------------------------------------------


def test_qp_tensions_reproduce_the_torques_within_bounds(analysis):
    kin, dyn = analysis.kinematics, analysis.dynamics
    light = StanceDynamics(
        dyn.torque * 0.02, dyn.tail_moment, dyn.toe_residual, dyn.ground_force, dyn.generalized_force
    )
    for arr in (ConstantArmArrangement("paper", PAPER_SIMPLIFIED_ARMS), TorsoRoutedArrangement()):
        res = muscle_trajectories(arr, kin, light, f_max=500.0)
        ok = res.qp_feasible
        assert ok.sum() > len(ok) // 2, arr.name
        produced = -np.einsum("nwj,nw->nj", res.jacobian, res.tension)
        assert np.allclose(produced[ok], light.torque[ok], atol=1e-5), arr.name
        assert res.tension.min() >= 0.0 and res.tension.max() <= 500.0
    # the real torques exceed 500 N on the paper arrangement: reported, and the tensions still respect the cap
    res = analysis.arrangements[0]
    assert not res.feasible and (~res.qp_feasible).sum() > 0
    assert res.tension.max() <= wire_module.MAX_TENSION + 1e-9
    ok = res.reachable
    produced = -np.einsum("nwj,nw->nj", res.jacobian, res.required_tension)
    assert np.allclose(produced[ok], dyn.torque[ok], atol=1e-4)


def test_muscle_speed_from_lengths_matches_jacobian_times_joint_speed(analysis):
    kin = analysis.kinematics
    for res in analysis.arrangements:
        via_jacobian = np.einsum("nwj,nj->nw", res.jacobian, kin.leg_vel)
        assert np.abs(res.velocity - via_jacobian).max() < 1e-3 * max(1.0, np.abs(via_jacobian).max()), res.arrangement


def test_torso_routed_jacobian_is_the_derivative_of_the_model_wire_lengths():
    arr = TorsoRoutedArrangement()
    q = np.array(robot.STANDING_POSTURE)
    eps = 1e-6
    fd = np.array([(arr.lengths(q + eps * e) - arr.lengths(q - eps * e))[0] / (2 * eps) for e in np.eye(3)]).T
    assert np.allclose(arr.jacobian(q), fd, atol=1e-8)


def test_speed_dependent_limit_is_applied():
    # three times the arms: the flexor shortens faster than the module's 3.5 m/s knee of the torque-speed curve
    res = run_analysis(DesignConfig(arm_scale=3.0, divisions=50, f_max=1e5), check_forward=False).arrangements[0]
    limit = wire_module.tension_limit(res.shortening_speed)
    assert np.array_equal(res.within_speed_limit, res.tension <= limit + 1e-6)
    assert res.shortening_speed.max() > 3.6 and not res.within_speed_limit.all()
    assert not res.feasible


# -- step 5/6: arrangements, exploration -------------------------------------------------------------------------


def test_summary_has_both_arrangements_and_the_paper_comparison(summary):
    assert set(summary["arrangements"]) == {"paper_simplified", "torso_routed"}
    paper = summary["arrangements"]["paper_simplified"]
    assert [mu["name"] for mu in paper["muscles"]] == list(robot.LEG_WIRES)
    assert paper["min_spanning_margin"] == pytest.approx(0.136, abs=0.002)  # the PROPOSED arms' null vector
    cmp_ = paper["comparison_with_paper"]
    assert cmp_["loaded_muscles"] + len(cmp_["near_zero_muscles"]) == 4


def test_sweep_of_the_moment_arms_trades_tension_for_speed():
    rows = sweep(DesignConfig(divisions=50), "arm_scale", [1.0, 2.0])
    a, b = (r["arrangements"]["paper_simplified"]["muscles"] for r in rows)
    for m1, m2 in zip(a, b):
        assert m2["required_peak_tension_N"] == pytest.approx(m1["required_peak_tension_N"] / 2, rel=1e-3)
        assert m2["peak_speed_m_s"] == pytest.approx(2 * m1["peak_speed_m_s"], rel=1e-6)
    with pytest.raises(ValueError, match="cannot sweep"):
        sweep(DesignConfig(), "colour", [1.0])


def test_stretched_leg_is_the_same_in_the_analysis_and_the_robot_model():
    geometry = robot_leg_geometry().with_lengths(thigh=0.22, shank=0.26, foot=0.15)
    am = AnalysisModel(geometry, LegMasses())
    arr = TorsoRoutedArrangement(geometry)
    leg = np.array([-0.6, -1.5, -0.2])
    am.set_state(am.to_chain(am.toe_angle(0.0, leg), leg))
    m, d = arr.model, arr.data
    d.qpos[:] = 0.0
    for name, q in zip(robot.LEG_JOINTS, leg):
        d.joint(f"left_{name}").qpos = q
    mujoco.mj_kinematics(m, d)
    hip_from_toe = d.body("left_thigh").xpos - d.site("left_toe").xpos
    assert np.allclose(hip_from_toe[[0, 2]], am.points()["hip"] - am.points()["toe"], atol=1e-12)
    with pytest.raises(ValueError, match="thigh length"):
        robot_leg_geometry().with_lengths(thigh=-0.1)


# -- command line ------------------------------------------------------------------------------------------------


def _run_cli(argv):
    out, err = io.StringIO(), io.StringIO()
    with redirect_stdout(out), redirect_stderr(err):
        rc = cli.main(argv)
    return rc, out.getvalue(), err.getvalue()


def test_cli_json_is_one_object_with_the_required_keys():
    proc = subprocess.run(
        [sys.executable, "-m", "kangaroo_gym.analysis", "--json", "--divisions", "60"],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    data = json.loads(proc.stdout)  # exactly one JSON document, nothing else on stdout
    assert data["gait"]["stance_time_s"] == pytest.approx(0.2)
    assert data["gait"]["liftoff_vertical_speed_m_s"] == pytest.approx(1.47, rel=0.01)
    for name in ("paper_simplified", "torso_routed"):
        muscles = data["arrangements"][name]["muscles"]
        assert len(muscles) == 4
        for mu in muscles:
            assert isinstance(mu["name"], str)
            assert mu["peak_tension_N"] >= 0.0 and mu["peak_speed_m_s"] >= 0.0


def test_cli_table_and_plots(tmp_path):
    rc, out, _ = _run_cli(["--divisions", "60", "--out", str(tmp_path)])
    assert rc == 0
    assert "paper_simplified" in out and "torso_routed" in out and "stance 0.200 s" in out
    for name in ("stance_stick_figure.png", "muscle_tension_speed.png", "joints.png"):
        assert (tmp_path / name).stat().st_size > 10_000
    assert json.loads((tmp_path / "analysis.json").read_text())["arrangements"]


@pytest.mark.parametrize(
    "argv, word",
    [
        (["--speed", "-1"], "speed"),
        (["--f-max", "0"], "f_max"),
        (["--touchdown-height", "0.9"], "cannot put the COG"),
        (["--sweep", "colour", "1", "2", "3"], "cannot sweep"),
    ],
)
def test_cli_rejects_bad_input_with_a_clear_message(argv, word):
    rc, out, err = _run_cli(argv + ["--no-plots", "--divisions", "20"])
    assert rc == 2 and word in err and out == ""
