"""The MJCF models: the paper's numbers, naming, stability, the wire Jacobian and positive spanning."""

import itertools
import re
from pathlib import Path

import mujoco
import numpy as np
import pytest

from kangaroo_gym import robot
from kangaroo_gym.assets import model_path
from kangaroo_gym.model import tighten_wires
from kangaroo_gym.physics import KangarooPhysics

VARIANTS = ("planar", "3d")


@pytest.fixture(scope="module", params=VARIANTS)
def phys(request):
    p = KangarooPhysics(variant=request.param)
    p.reset("home")
    return p


def _subtree_mass(model, body):
    return model.body_subtreemass[model.body(body).id]


def test_paper_masses_and_dimensions(phys):
    m = phys.model
    assert phys.mass() == pytest.approx(18.5, rel=0.01)  # [P] total mass
    for side in robot.SIDES:
        assert _subtree_mass(m, f"{side}_thigh") == pytest.approx(1.1, rel=0.01)  # [P] leg mass
        length = sum(abs(m.body_pos[m.body(f"{side}_{b}").id][2]) for b in ("shank", "foot"))
        toe = m.geom_pos[m.geom(f"{side}_toe").id][0]
        assert length + toe == pytest.approx(0.68, rel=0.01)  # [P] leg length: thigh + shank + foot
    torso = m.geom("torso")
    assert 2 * torso.size == pytest.approx([0.65, 0.39, 0.19], rel=0.01)  # [P] L x W x H
    assert _subtree_mass(m, "tail_link1") == pytest.approx(1.6, rel=0.01)  # [P] tail mass


def test_sole_line_constants_match_the_foot_geoms(phys):
    """robot.SOLE_DEPTH / SOLE_ENDS (the controllers' foot points and the Raibert hopper's touchdown prediction) are
    the bottom line of the sole capsule and toe sphere in the foot frame."""
    m = phys.model
    for side in robot.SIDES:
        sole, toe = m.geom(f"{side}_sole"), m.geom(f"{side}_toe")
        assert sole.type[0] == mujoco.mjtGeom.mjGEOM_CAPSULE and toe.type[0] == mujoco.mjtGeom.mjGEOM_SPHERE
        radius, half = sole.size[0], sole.size[1]
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, sole.quat)  # the capsule's frame: its z axis runs along the sole
        ends = sole.pos + np.outer((-half, half), mat.reshape(3, 3)[:, 2])
        assert ends[:, 2] - radius == pytest.approx([-robot.SOLE_DEPTH] * 2, abs=1e-6)
        assert toe.pos[2] - toe.size[0] == pytest.approx(-robot.SOLE_DEPTH, abs=1e-6)
        assert min(ends[:, 0]) == pytest.approx(robot.SOLE_ENDS[0], abs=1e-6)  # the heel end
        assert toe.pos[0] == pytest.approx(robot.SOLE_ENDS[1], abs=1e-6)


def test_tail_parameters(phys):
    m = phys.model
    ids = [m.joint(n).id for n in robot.TAIL_JOINTS]
    assert len(ids) == 8
    assert m.jnt_stiffness[ids] == pytest.approx(10.0)  # [P] 10 Nm/rad
    assert np.rad2deg(m.jnt_range[ids]) == pytest.approx(np.tile([-30.0, 30.0], (8, 1)))
    links = [m.body(f"tail_link{i}").id for i in range(2, 9)]
    assert np.linalg.norm(m.body_pos[links], axis=1) == pytest.approx(0.05)  # [P] 0.05 m links
    assert 7 * 0.05 + 2 * m.geom_size[m.geom("tail_link8").id][1] == pytest.approx(0.4, rel=0.01)  # [P] 0.4 m
    # Straight tail: the wires' arms are +-0.035 m (robot.TAIL_WIRE_ARM) at every joint ([P] tail table).
    phys.data.qpos[phys._tail_qpos] = 0.0
    mujoco.mj_forward(m, phys.data)
    G = phys.moment_arm_matrix()
    upper, lower = robot.WIRE_NAMES.index("tail_upper"), robot.WIRE_NAMES.index("tail_lower")
    assert robot.TAIL_WIRE_ARM == 0.035
    assert -G[upper, phys._tail_dof] == pytest.approx(robot.TAIL_WIRE_ARM, abs=1e-6)
    assert -G[lower, phys._tail_dof] == pytest.approx(-robot.TAIL_WIRE_ARM, abs=1e-6)
    phys.reset("home")


def test_every_element_is_named(phys):
    m = phys.model
    for objtype, count in (
        (mujoco.mjtObj.mjOBJ_BODY, m.nbody),
        (mujoco.mjtObj.mjOBJ_JOINT, m.njnt),
        (mujoco.mjtObj.mjOBJ_TENDON, m.ntendon),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, m.nu),
        (mujoco.mjtObj.mjOBJ_SITE, m.nsite),
        (mujoco.mjtObj.mjOBJ_GEOM, m.ngeom),
    ):
        names = [
            mujoco.mj_id2name(m, objtype, i) for i in range(1 if objtype == mujoco.mjtObj.mjOBJ_BODY else 0, count)
        ]
        assert all(names), f"unnamed {objtype.name}"
        assert len(set(names)) == len(names)


def test_both_variants_share_the_wire_layout():
    models = [mujoco.MjModel.from_xml_path(model_path(v)) for v in VARIANTS]
    for m in models:
        assert m.nu == 10 and m.ntendon == 10
        assert [m.actuator(i).name for i in range(m.nu)] == [f"{w}_module" for w in robot.WIRE_NAMES]
        # Each module drives its wire's drum (a hinge), and that wire is the tendon of the same name.
        assert all(m.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_JOINT for i in range(m.nu))
        assert [m.joint(m.actuator_trnid[i, 0]).name for i in range(m.nu)] == [f"{w}_spool" for w in robot.WIRE_NAMES]
        assert [m.tendon(i).name for i in range(m.ntendon)] == list(robot.WIRE_NAMES)
    a, b = models
    np.testing.assert_array_equal(a.actuator_gainprm, b.actuator_gainprm)
    np.testing.assert_array_equal(a.tendon_stiffness, b.tendon_stiffness)
    np.testing.assert_array_equal(a.dof_frictionloss[-10:], b.dof_frictionloss[-10:])


def test_models_load_from_any_working_directory_with_a_relative_path(tmp_path, monkeypatch):
    """``python -m mujoco.viewer --mjcf envs_assets/kangaroo_planar.xml`` from the repository root, or the file's own
    folder, or elsewhere: the nested leg and tail models resolve against the top-level file."""
    import os

    folder = os.path.dirname(model_path("planar"))
    for cwd in (os.path.dirname(folder), folder, str(tmp_path)):
        monkeypatch.chdir(cwd)
        for variant in VARIANTS:
            path = os.path.relpath(model_path(variant), cwd)
            assert mujoco.MjModel.from_xml_path(path).nu == 10, (cwd, path)


@pytest.mark.parametrize("variant", VARIANTS)
def test_random_tensions_raise_no_warning(variant):
    p = KangarooPhysics(variant=variant)
    p.reset("home")
    rng = np.random.default_rng(0)
    for _ in range(200):  # 2 s at 100 Hz
        p.set_tension_command(rng.uniform(0.0, 500.0, 10))
        p.step(10)
    assert [w.number for w in p.data.warning] == [0] * len(p.data.warning)
    assert np.all(np.isfinite(p.data.qpos))


def test_home_keyframe_stands_on_the_floor(phys):
    phys.reset("home")
    soles = [phys.model.geom(f"{s}_sole").id for s in robot.SIDES]
    # Feet touch (within 1 mm), nothing else does.
    mujoco.mj_forward(phys.model, phys.data)
    for i in range(phys.data.ncon):
        c = phys.data.contact[i]
        assert {c.geom1, c.geom2} & set(soles + [phys.model.geom(f"{s}_toe").id for s in robot.SIDES])
    assert phys.torso_pitch() == pytest.approx(robot.STANDING_PITCH, abs=1e-6)
    assert phys.leg_joint_angles() == pytest.approx(np.tile(robot.STANDING_POSTURE, 2), abs=1e-6)


def test_home_tail_hangs_at_rest_under_the_standing_pretension(phys):
    """The keyframe's tail is where gravity, its springs and 30 N on both tail wires balance (-v0: straight), so
    that under action 0 it stays put: within 0.01 rad over 0.2 s, where the straight tail swung 0.29 rad (its first joint)."""
    import gymnasium as gym

    from kangaroo_gym.model import tail_rest_angles
    from kangaroo_gym.wire_module import STANDING_PRETENSION

    m = phys.model
    key = m.key_qpos[m.key("home").id]
    tail = key[phys.index.tail_qpos]
    np.testing.assert_allclose(tail, tail_rest_angles(m, key, STANDING_PRETENSION), atol=1e-5)
    assert -0.3 < tail[0] < -0.2 and np.all(np.diff(tail) > 0)  # bent most at the base, least at the tip
    variant = "planar" if phys.index.is_planar else "3d"
    v0 = mujoco.MjModel.from_xml_path(model_path(variant, "v0"))
    assert np.all(v0.key_qpos[v0.key("home").id][phys.index.tail_qpos] == 0.0)

    env_id = "kangaroo_gym/KangarooHop-v1" if variant == "planar" else "kangaroo_gym/KangarooHop3D-v1"
    env = gym.make(env_id, reset_noise_scale=0.0)
    base = env.unwrapped
    env.reset(seed=0)
    start = base.data.qpos[base.robot_index.tail_qpos].copy()
    for _ in range(20):
        env.step(np.zeros(10, np.float32))
    assert np.abs(base.data.qpos[base.robot_index.tail_qpos] - start).max() < 0.01


def test_action_zero_stands_until_the_open_loop_stance_tips():
    """Action 0 (the standing tensions) holds the robot up for 0.8 s or more on every seed (0.86-1.88 s measured;
    0.41-0.51 s when the tail started straight): what a fresh policy's mean action gets before it must balance."""
    import gymnasium as gym

    env = gym.make("kangaroo_gym/KangarooJump-v1")
    for seed in range(5):
        env.reset(seed=seed)
        for k in range(300):
            _, _, terminated, truncated, _ = env.step(np.zeros(10, np.float32))
            if terminated or truncated:
                break
        assert (k + 1) * env.unwrapped.dt >= 0.8, seed


def test_moment_arm_matrix_equals_finite_differences(phys):
    m, d = phys.model, phys.data
    rng = np.random.default_rng(1)
    hinge_dofs = np.concatenate([phys._leg_dof, phys._tail_dof])
    for _ in range(5):
        phys.reset("home")
        d.qpos[phys._leg_qpos] += rng.uniform(-0.3, 0.3, 6)
        d.qpos[phys._tail_qpos] = rng.uniform(-0.4, 0.4, 8)
        mujoco.mj_forward(m, d)
        G = phys.moment_arm_matrix()
        q0 = d.qpos.copy()
        h = 1e-6
        for dof in hinge_dofs:
            qadr = m.jnt_qposadr[m.dof_jntid[dof]]
            lengths = []
            for s in (+1, -1):
                d.qpos[:] = q0
                d.qpos[qadr] += s * h
                mujoco.mj_kinematics(m, d)
                mujoco.mj_comPos(m, d)
                mujoco.mj_tendon(m, d)
                lengths.append(phys.wire_lengths())
            np.testing.assert_allclose(G[:, dof], (lengths[0] - lengths[1]) / (2 * h), atol=1e-7)
        d.qpos[:] = q0
    phys.reset("home")


def test_tension_shortens_its_wire_and_acts_as_minus_G_transpose_f(phys):
    m, d = phys.model, phys.data
    rng = np.random.default_rng(2)
    for _ in range(3):
        phys.reset("home")
        d.qpos[phys._leg_qpos] += rng.uniform(-0.2, 0.2, 6)
        f = rng.uniform(0.0, 400.0, 10)
        phys.set_tension_command(f)
        mujoco.mj_forward(m, d)
        G = phys.moment_arm_matrix()
        np.testing.assert_allclose(phys.measured_tension(), f, rtol=1e-9)  # at rest: no back-EMF limit
        # The wires, wound in to hold f (at rest), act on the robot's joints as -G^T f (the tail's joint springs
        # aside); the modules' torques act on their drums only.
        tighten_wires(m, d, f)
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        np.testing.assert_allclose(phys.actual_tension(), f, rtol=1e-6)  # d length / d drum angle = radius, to 1e-8
        springs = np.zeros(m.nv)
        springs[phys._tail_dof] = -m.jnt_stiffness[m.dof_jntid[phys._tail_dof]] * d.qpos[phys._tail_qpos]
        robot_dofs = np.concatenate([phys._leg_dof, phys._tail_dof])
        np.testing.assert_allclose((d.qfrc_spring - springs)[robot_dofs], (-G.T @ f)[robot_dofs], atol=1e-7 * 500)
        np.testing.assert_allclose(d.qfrc_actuator[robot_dofs], 0.0, atol=1e-12)
    # Each wire, pulled alone on the robot floating without gravity, gets shorter.
    for i in range(10):
        phys.reset("home")
        m.opt.gravity[:] = 0.0
        try:
            f = np.zeros(10)
            f[i] = 200.0
            phys.set_tension_command(f)
            before = phys.wire_lengths()[i]
            phys.step(round(0.02 / phys.timestep))  # 20 ms
            assert phys.wire_lengths()[i] < before - 1e-4, robot.WIRE_NAMES[i]
        finally:
            m.opt.gravity[:] = [0.0, 0.0, -9.81]
    phys.reset("home")


def test_leg_wires_start_in_the_torso_and_two_are_polyarticular(phys):
    m = phys.model
    torso = m.body("torso").id
    torso_weld = m.body_weldid[torso]
    phys.reset("home")
    G = phys.leg_moment_arm_matrix()
    for side_index, side in enumerate(robot.SIDES):
        poly = 0
        for w in robot.LEG_WIRES:
            t = m.tendon(f"{side}_{w}").id
            adr = m.tendon_adr[t]
            # Anchored on its module's drum (a body on the torso), wound around it, then out through the module's
            # exit pulley, a fixed point of the torso ([P] §III-C: "all four muscles extend from the torso").
            assert [m.wrap_type[adr + k] for k in range(3)] == [
                mujoco.mjtWrap.mjWRAP_SITE,
                mujoco.mjtWrap.mjWRAP_SPOOL,
                mujoco.mjtWrap.mjWRAP_SITE,
            ], f"{side}_{w}"
            drum = m.geom_bodyid[m.wrap_objid[adr + 1]]
            assert m.body_parentid[drum] == torso and m.site_bodyid[m.wrap_objid[adr]] == drum
            assert m.body_weldid[m.site_bodyid[m.wrap_objid[adr + 2]]] == torso_weld, f"{side}_{w}"
            arms = -G[robot.WIRE_NAMES.index(f"{side}_{w}"), 3 * side_index : 3 * side_index + 3]
            poly += np.sum(np.abs(arms) > 0.01) >= 2
        assert poly >= 2


def _spanning(arms):
    _, s, vt = np.linalg.svd(arms.T)
    null = vt[-1] * np.sign(vt[-1].sum())
    return s[-1], null.min() / np.linalg.norm(null)


@pytest.mark.parametrize("side", robot.SIDES)
def test_leg_moment_arms_positively_span_over_the_working_range(phys, side):
    """Rank 3 and a strictly positive null vector on a 7^3 grid: every joint torque is reachable by pulling."""
    m, d = phys.model, phys.data
    k = robot.SIDES.index(side)
    rows = [robot.WIRE_NAMES.index(f"{side}_{w}") for w in robot.LEG_WIRES]
    worst_margin, worst_sigma = 1.0, 1.0
    for q in itertools.product(*(np.linspace(lo, hi, 7) for lo, hi in robot.WORKING_RANGE.values())):
        phys.reset("home")
        d.qpos[phys._leg_qpos[3 * k : 3 * k + 3]] = q
        mujoco.mj_kinematics(m, d)
        mujoco.mj_comPos(m, d)
        mujoco.mj_tendon(m, d)
        arms = -phys.leg_moment_arm_matrix()[rows][:, 3 * k : 3 * k + 3]
        sigma, margin = _spanning(arms)
        worst_margin, worst_sigma = min(worst_margin, margin), min(worst_sigma, sigma)
    assert worst_sigma > 0.01  # rank 3, well conditioned (m)
    assert worst_margin > 0.05  # strictly positive null vector
    phys.reset("home")


def test_standing_moment_arms_are_the_proposed_design(phys):
    """The PROPOSED arms (route_wires.TARGET_ARMS) at the standing posture (the routing tool's target), within 3 mm."""
    phys.reset("home")
    target = np.array([[0.075, 0.075, 0.0], [-0.020, 0.060, 0.0], [0.050, 0.025, 0.035], [-0.065, -0.070, -0.040]])
    arms = -phys.leg_moment_arm_matrix()[:4, :3]
    np.testing.assert_allclose(arms, target, atol=0.003)


def test_every_designed_arm_keeps_its_sign_over_the_working_range(phys):
    """route_wires.py's design rule: each (wire, joint) crossing keeps the sign of its PROPOSED arm, by at least
    1 cm, over that joint's working range (each joint swept alone, the others standing: a crossing's arm depends on
    its own joint only). Beyond the working range the arms may change sign (envs_assets/tools/sweep_arms.py)."""
    m, d = phys.model, phys.data
    target = np.array([[0.075, 0.075, 0.0], [-0.020, 0.060, 0.0], [0.050, 0.025, 0.035], [-0.065, -0.070, -0.040]])
    for j, joint in enumerate(robot.LEG_JOINTS):
        for q in np.linspace(*robot.WORKING_RANGE[joint], 15):
            phys.reset("home")
            posture = robot.STANDING_POSTURE.copy()
            posture[j] = q
            d.qpos[phys._leg_qpos[:3]] = posture
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            mujoco.mj_tendon(m, d)
            arms = -phys.leg_moment_arm_matrix()[:4, j]
            designed = target[:, j] != 0.0
            assert np.all(np.sign(target[designed, j]) * arms[designed] > 0.01), (joint, q, arms)
            assert np.all(np.abs(arms[~designed]) < 1e-9), (joint, q, arms)  # wires that do not cross the joint
    phys.reset("home")


def test_home_posture_can_be_held_by_pulling(phys):
    """Static balance at home: the COM is over the feet, and the joint torques that hold the pose (gravity, with each
    foot carrying half the weight under the COM) are reachable within 10..200 N per wire."""
    from kangaroo_gym.allocation import TensionAllocator

    m, d = phys.model, phys.data
    phys.reset("home")
    com, weight = phys.com(), phys.mass() * 9.81
    support = []
    ground = np.zeros(m.nv)
    for side in robot.SIDES:
        foot = m.body(f"{side}_foot").id
        heel = d.geom_xpos[m.geom(f"{side}_sole").id][0] - m.geom_size[m.geom(f"{side}_sole").id][1]
        support.append((heel, d.site_xpos[m.site(f"{side}_toe").id][0]))
        jac = np.zeros((3, m.nv))
        mujoco.mj_jac(m, d, jac, None, np.array([com[0], d.xpos[foot][1], 0.0]), foot)
        ground += jac.T @ np.array([0.0, 0.0, weight / 2])
    for heel, toe in support:
        assert heel + 0.03 < com[0] < toe - 0.03  # the COM is over the feet with 3 cm to spare
    needed = (d.qfrc_bias - ground)[phys._leg_dof]
    G = phys.leg_moment_arm_matrix()
    allocator = TensionAllocator(4, 10.0, 200.0)
    for k in range(2):
        alloc = allocator.solve(G[4 * k : 4 * k + 4, 3 * k : 3 * k + 3], needed[3 * k : 3 * k + 3])
        assert alloc.feasible, (needed, alloc)


@pytest.mark.parametrize("version, slack", [("v1", False), ("v0", False), ("v0", True)])
@pytest.mark.parametrize("variant", VARIANTS)
def test_robot_index_names_every_part_once(variant, version, slack):
    """robot.RobotIndex: each index is the one its name gives, and the spool knowledge matches the model."""
    from kangaroo_gym import model as model_module
    from kangaroo_gym import wire_module

    m = model_module.build_model(variant, version=version, slack_wires=slack)
    idx = robot.RobotIndex(m)
    assert idx.is_planar == (variant == "planar")
    for names, qpos, dof in (
        (robot.LEG_JOINT_NAMES, idx.leg_qpos, idx.leg_dof),
        (robot.TAIL_JOINTS, idx.tail_qpos, idx.tail_dof),
    ):
        assert qpos.tolist() == [m.jnt_qposadr[m.joint(n).id] for n in names]
        assert dof.tolist() == [m.jnt_dofadr[m.joint(n).id] for n in names]
    assert [m.tendon(int(t)).name for t in idx.tendon] == list(robot.WIRE_NAMES)
    assert idx.actuator.tolist() == list(range(m.nu))
    assert [m.sensor(int(np.flatnonzero(m.sensor_adr == a)[0])).name for a in idx.foot_touch] == [
        f"{s}_foot_touch" for s in robot.SIDES
    ]
    assert [m.body(b).name for b in idx.foot_body] == [f"{s}_foot" for s in robot.SIDES]
    assert [m.body(b).name for b in idx.thigh_body] == [f"{s}_thigh" for s in robot.SIDES]
    assert [m.body(b).name for b in idx.shank_body] == [f"{s}_shank" for s in robot.SIDES]
    assert [m.body(b).name for b in idx.hip_mount_body] == [f"{s}_hip_mount" for s in robot.SIDES]
    assert [m.body(int(b)).name for b in idx.tail_body] == [f"tail_link{i}" for i in range(1, 9)]
    assert m.body(idx.tail_mount).name == "tail_mount"
    for side in robot.SIDES:  # where a side's joints and wires sit in the LEG_JOINT_NAMES and WIRE_NAMES arrays
        joints, wires = idx.side_columns(side)
        assert [m.joint(int(j)).name for j in idx.leg_joint[joints]] == [f"{side}_{j}" for j in robot.LEG_JOINTS]
        assert [m.tendon(int(t)).name for t in idx.tendon[wires]] == [f"{side}_{w}" for w in robot.LEG_WIRES]
    assert m.key(idx.home_key).name == robot.HOME_KEY
    assert "torso" in [m.body(int(b)).name for b in idx.link_bodies]
    # The spools: drums (-v1) or slides (-v0 slack wires), none on the -v0 default; the module gear is 1 / radius.
    assert idx.spools == (version == "v1" or slack)
    assert idx.cables == (version == "v1")
    assert idx.gear == pytest.approx(wire_module.GEAR, rel=1e-3)
    if idx.spools:
        assert idx.spool_qpos_slice == slice(int(idx.spool_qpos[0]), int(idx.spool_qpos[-1]) + 1)
        assert [m.joint(int(j)).name for j in m.dof_jntid[idx.spool_dof]] == [f"{n}_spool" for n in robot.WIRE_NAMES]
        expected_arm = wire_module.SPOOL_RADIUS if idx.cables else 1.0
        assert idx.spool_arm == pytest.approx(expected_arm, rel=1e-3)
    else:
        assert idx.spool_qpos is None and idx.encoder_zero(m, wire_module.SPOOL_STORE) is None
    if idx.cables:  # the encoder at drum angle 0 reads the free path at home (KangarooPhysics.wire_paid_out)
        phys = KangarooPhysics(m)
        mujoco.mj_resetDataKeyframe(m, phys.data, idx.home_key)
        mujoco.mj_kinematics(m, phys.data)
        zero = idx.encoder_zero(m, wire_module.SPOOL_STORE)
        assert zero == pytest.approx(phys.wire_lengths(), abs=1e-12)
        assert np.all((zero > 0.1) & (zero < 1.5))  # m: 0.43 (tail) to 1.15 (iliopsoas_tibialis)


#: A lookup of a model part by name: mj_name2id, or model.joint("...") / data.body(name) / ... with a name (an
#: id -> name lookup such as ``m.joint(int(j)).name`` or ``m.body(b)`` is not one).
NAME_LOOKUP = re.compile(
    r"mj_name2id|(?<![\w])(m|model|data|d|spec|self\.model|self\.data|phys\.model|phys\.data)"
    r"\.(joint|body|site|geom|sensor|tendon|actuator|key|camera)\((?!int\()(?![a-z]\))"
)
#: The files that may look parts up by name, and why.
NAME_LOOKUPS_ALLOWED = {
    "kangaroo_gym/robot.py": "the robot layer's index (RobotIndex)",
    "kangaroo_gym/model.py": "builds and edits the model (MjSpec) by name",
    "kangaroo_gym/controllers/leg_chain.py": "builds the legs' chain model (MjSpec) and maps its joints by name",
    "kangaroo_gym/physics.py": "named accessors: joint_angle(name), reset(keyframe)",
    "kangaroo_gym/envs/base.py": "checks a render camera name, not a robot part",
    "kangaroo_gym/analysis/model.py": "the analysis model's own MJCF (a toe-ankle-knee-hip chain), not the robot",
    "kangaroo_gym/analysis/dynamics.py": "the analysis model's own MJCF",
}


def test_robot_parts_are_looked_up_by_name_only_in_the_robot_layer():
    """Issue 20: one robot layer owns every name -> index lookup; the rest of the code reads robot.RobotIndex."""
    repo = Path(__file__).resolve().parents[1]
    found = {}
    for folder in ("kangaroo_gym", "evaluation", "training"):
        for path in sorted((repo / folder).rglob("*.py")):
            rel = path.relative_to(repo).as_posix()
            lines = [n for n, line in enumerate(path.read_text().splitlines(), 1) if NAME_LOOKUP.search(line)]
            if lines and rel not in NAME_LOOKUPS_ALLOWED:
                found[rel] = lines
    assert not found, f"name lookups outside the robot layer (file: lines); use robot.RobotIndex: {found}"
