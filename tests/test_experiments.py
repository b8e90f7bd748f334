"""The paper's experiments replayed on the model (issue 2: "What must be shown")."""

import json
import subprocess
import sys

import numpy as np
import pytest

from kangaroo_gym.experiments import SingleJumpConfig, run_single_jump, run_tail_bend
from kangaroo_gym.robot import LEG_WIRES, SIDES


@pytest.fixture(scope="module")
def single_jump():
    return run_single_jump(SingleJumpConfig())


def test_single_jump_lands_near_the_paper(single_jump):
    res = single_jump["result"]
    assert 0.07 <= res["hip_rise_m"] <= 0.13  # [P] §VI-A: about 10 cm (-v1: 9.5 cm)
    # [P] §VI-A: about 3 cm. -v1: 0.9 cm; the -v0 robot's 1.3 cm came partly from the flexor's rigidly coupled rotor
    # catching the leg as it stopped paying out (envs_assets/README.md step 7).
    assert 0.003 <= res["sole_lift_m"] <= 0.05
    peaks = np.array(list(res["peak_tension_N"].values()))
    assert peaks.shape == (8,)
    assert np.all(peaks <= 145.0 + 1e-6)  # within the cap
    s = single_jump["series"]
    t0, t1 = single_jump["t_push"]
    push = (s["t"] > t0) & (s["t"] < t1)
    # Three extensor wires carry the push; the flexor holds the pretension (the QP's lower bound, see
    # test_allocation.test_positive_spanning_leaves_one_wire_at_its_lower_bound).
    for k, side in enumerate(SIDES):
        cmd = s["commanded"][push][:, 4 * k : 4 * k + 4]
        assert np.all(cmd.max(axis=0)[:3] > 40.0), side
        assert np.all(cmd >= 10.0 - 1e-6)
    # ... and the summary says so (it once called the flexor's 1e-8 N of solver round-off a contribution).
    assert res["all_leg_wires_contribute"] is False
    assert not any(w.endswith("iliopsoas_tibialis") for w in res["wires_above_pretension"])
    assert len(res["wires_above_pretension"]) == 6


def test_single_jump_with_a_reference_tension_has_all_four_leg_wires_contributing(single_jump):
    """The owner's option for issue 2 (not the paper's QP): min ||f - f_ref||^2 lifts the flexor off its bound
    while the jump stays the paper's (same joint torques: hip rise within 5 mm of the min-norm replica)."""
    res = run_single_jump(SingleJumpConfig(qp_reference=60.0))["result"]
    assert res["all_leg_wires_contribute"] is True
    assert len(res["wires_above_pretension"]) == 8
    assert max(res["peak_tension_N"].values()) <= 145.0 + 1e-6
    assert abs(res["hip_rise_m"] - single_jump["result"]["hip_rise_m"]) < 0.005
    assert 0.003 <= res["sole_lift_m"] <= 0.05


def test_single_jump_is_symmetric_and_returns_to_pretension(single_jump):
    s = single_jump["series"]
    np.testing.assert_allclose(s["commanded"][:, :4], s["commanded"][:, 4:8], atol=1e-6)
    assert s["commanded"][-1, :8] == pytest.approx(10.0)


def test_higher_cap_does_not_lower_the_jump(single_jump):
    high = run_single_jump(SingleJumpConfig(max_tension=190.0))["result"]
    assert high["hip_rise_m"] >= single_jump["result"]["hip_rise_m"] - 0.005
    assert max(high["peak_tension_N"].values()) <= 190.0 + 1e-6


def test_single_jump_cli_json_has_the_required_keys():
    out = subprocess.run(
        [sys.executable, "-m", "kangaroo_gym.experiments", "single-jump", "--json"],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    res = json.loads(out.stdout)
    for key in ("hip_rise_m", "sole_lift_m", "peak_tension_N"):
        assert key in res
    assert sorted(res["peak_tension_N"]) == sorted(f"{s}_{w}" for s in SIDES for w in LEG_WIRES)


def test_cli_rejects_bad_arguments():
    out = subprocess.run(
        [sys.executable, "-m", "kangaroo_gym.experiments", "single-jump", "--max-tension", "-5", "--json"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert out.returncode == 2 and "max-tension" in out.stderr


@pytest.fixture(scope="module")
def tail():
    return run_tail_bend()["result"]


def test_tail_relaxed_is_a_gentle_curve(tail):
    relaxed = tail["constant"]["relaxed"]
    angles = np.asarray(relaxed["joint_angles_deg"])
    assert relaxed["joints_at_limit"] == 0
    assert np.all(angles < 0.0) and np.all(angles > -15.0)  # droops a little at every joint
    assert relaxed["tip_dz_m"] < 0.0


def test_tail_bends_toward_the_stronger_wire(tail):
    up = np.asarray(tail["constant"]["upper_stronger"]["joint_angles_deg"])
    down = np.asarray(tail["constant"]["lower_stronger"]["joint_angles_deg"])
    relaxed = np.asarray(tail["constant"]["relaxed"]["joint_angles_deg"])
    assert np.all(up > relaxed + 5.0)
    assert np.all(down < relaxed - 5.0)


def test_equal_tensions_keep_the_shape_and_stiffen(tail):
    relaxed = np.asarray(tail["constant"]["relaxed"]["joint_angles_deg"])
    co = np.asarray(tail["constant"]["co_contraction_100"]["joint_angles_deg"])
    assert np.mean(np.abs(co - relaxed)) < 5.0  # degrees: nearly unchanged
    s = tail["stiffness"]
    assert s["co_contraction_100"]["tip_drop_under_load_m"] < 0.9 * s["relaxed"]["tip_drop_under_load_m"]


def test_large_difference_drives_the_joints_to_their_limits(tail):
    assert tail["constant"]["upper_450"]["joints_at_limit"] == 8
    assert tail["constant"]["lower_450"]["joints_at_limit"] == 8


def test_anti_phase_sinusoid_oscillates_stably(tail):
    assert tail["sinusoid"]["stable"]
