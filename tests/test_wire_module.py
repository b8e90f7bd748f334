"""The wire module (dcmotor on a tendon): stall force, back-EMF roll-off, unilateral wire, measured vs actual."""

import mujoco
import numpy as np
import pytest

from kangaroo_gym import wire_module as wm
from kangaroo_gym.assets import model_path
from kangaroo_gym.physics import KangarooPhysics

# A test rig: one wire module of the robot's class pulling a free slider through a fixed relay point.
RIG = """
<mujoco>
  <option timestep="0.001" integrator="implicitfast" gravity="0 0 0"/>
  <worldbody>
    <site name="relay" pos="0 0 2"/>
    <body name="load">
      <joint name="slide" type="slide" axis="0 0 1"/>
      <geom type="sphere" size="0.05" mass="{mass}"/>
      <site name="end"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="wire" actuatorfrcrange="0 500" frictionloss="{friction}">
      <site site="relay"/><site site="end"/>
    </spatial>
  </tendon>
  <actuator>
    <dcmotor name="module" tendon="wire" gear="-124.4" input="ff" motorconst="0.1005 0.1005" resistance="0.15"
             saturation="0 40 0" controller="0 0 0 0 0 50" armature="{armature}" ctrlrange="0 4.02"/>
  </actuator>
</mujoco>
"""


def rig(mass=1.0, friction=0.0, armature=wm.ROTOR_INERTIA):
    return mujoco.MjModel.from_xml_string(RIG.format(mass=mass, friction=friction, armature=armature))


def test_rig_module_is_the_robots_module():
    robot_model = mujoco.MjModel.from_xml_path(model_path("planar"))
    r = rig()
    for field in ("actuator_gainprm", "actuator_biasprm", "actuator_dynprm", "actuator_gear", "actuator_ctrlrange",
                  "actuator_forcerange", "actuator_armature"):
        np.testing.assert_array_equal(getattr(r, field)[0], getattr(robot_model, field)[0], err_msg=field)
    np.testing.assert_array_equal(r.tendon_actfrcrange[0], robot_model.tendon_actfrcrange[0])


def _tension_at(model, speed, command=wm.MAX_TENSION):
    """Motor tension (N) with the wire shortening at ``speed`` m/s (the load moves up toward the relay)."""
    data = mujoco.MjData(model)
    data.ctrl[0] = wm.tension_to_ctrl(command)
    data.qvel[0] = speed
    mujoco.mj_forward(model, data)
    return data.actuator_force[0] * wm.GEAR, data


def test_stall_is_500_newtons_at_40_amps():
    tension, data = _tension_at(rig(), 0.0)
    assert tension == pytest.approx(500.0, rel=0.001)
    assert data.actuator_force[0] / wm.TORQUE_CONSTANT == pytest.approx(40.0, rel=0.001)
    assert wm.MAX_TENSION == pytest.approx(500.0, rel=0.001)


def test_tension_follows_the_back_emf_limit():
    model = rig()
    for speed in np.linspace(0.0, 4.1, 42):
        tension, _ = _tension_at(model, speed)
        expected = float(wm.tension_limit(speed))
        assert tension == pytest.approx(expected, rel=0.01, abs=0.5), speed
    assert float(wm.tension_limit(3.3)) == pytest.approx(500.0, rel=0.001)  # full force to ~3.5 m/s
    assert 0.0 < float(wm.tension_limit(3.8)) < 250.0
    assert _tension_at(model, 0.999 * wm.NO_LOAD_SPEED)[0] < 5.0
    assert _tension_at(model, wm.NO_LOAD_SPEED)[0] == pytest.approx(0.0, abs=0.5)
    assert wm.NO_LOAD_SPEED == pytest.approx(4.0, rel=0.01)


@pytest.mark.parametrize("speed", [4.5, 6.0, -3.0, -8.0])
@pytest.mark.parametrize("command", [0.0, 250.0, 500.0])
def test_wire_never_pushes(speed, command):
    """Above the no-load speed the back-EMF would push; pulled out fast the driver brakes: never a negative pull."""
    tension, data = _tension_at(rig(), speed, command)
    # The force on the load is along +z (toward the relay) or zero, never away from it.
    assert data.qfrc_actuator[0] >= -1e-9
    assert tension >= -1e-9


def test_actual_tension_is_what_the_load_feels():
    """Measured (current) tension minus rotor inertia and relay friction accelerates the load: M a = T_actual."""
    mass, friction = 5.0, 4.0
    model = rig(mass=mass, friction=friction)
    data = mujoco.MjData(model)
    # KangarooPhysics needs the robot model; reproduce its actual-tension formula on the rig.
    data.ctrl[0] = wm.tension_to_ctrl(300.0)
    velocities = []
    for _ in range(50):
        mujoco.mj_step(model, data)
        wire_acc = data.ten_J[0] * data.qacc[0]  # one dof: the sparse Jacobian has one entry
        rows = np.flatnonzero(data.efc_type[: data.nefc] == mujoco.mjtConstraint.mjCNSTR_FRICTION_TENDON)
        fric = data.efc_force[rows].sum()
        measured = data.actuator_force[0] * wm.GEAR
        actual = measured + wm.REFLECTED_MASS * wire_acc - fric
        load_acc = data.qacc[0]
        assert mass * load_acc == pytest.approx(actual, rel=1e-6, abs=1e-6)
        velocities.append(data.qvel[0])
    assert measured == pytest.approx(300.0)
    # The reflected rotor mass slows the load as the paper's hardware (physics.md §6): a = (T - f) / (M + m_r).
    assert load_acc == pytest.approx((300.0 - friction) / (mass + wm.REFLECTED_MASS), rel=1e-3)
    assert wm.REFLECTED_MASS == pytest.approx(wm.ROTOR_INERTIA * 124.4**2)


def test_physics_reports_module_quantities_consistently():
    p = KangarooPhysics(variant="planar")
    p.reset("home")
    command = np.linspace(20.0, 480.0, 10)
    p.set_tension_command(command)
    p.step(5)
    np.testing.assert_allclose(p.commanded_tension(), command)
    current = p.motor_current()
    np.testing.assert_allclose(p.measured_tension(), wm.TORQUE_CONSTANT * current * wm.GEAR, rtol=1e-9)
    power = current**2 * wm.RESISTANCE + wm.TORQUE_CONSTANT * current * p.motor_speed()
    np.testing.assert_allclose(p.electrical_power(), power, rtol=1e-9)
    assert np.all(current <= wm.PEAK_CURRENT + 1e-9) and np.all(current >= 0.0)
    # The robot is accelerating its legs: the actual tension differs from the measured one by inertia + friction.
    assert np.max(np.abs(p.actual_tension() - p.measured_tension())) > 1.0


def test_command_delay_postpones_the_tension():
    """The optional transport delay (MuJoCo's native actuator delay): a step in the command reaches the wire later."""
    from kangaroo_gym.model import build_model

    delay = 0.005
    for d_s, expect_zero_until in ((0.0, 0), (delay, 4)):
        p = KangarooPhysics(build_model("planar", command_delay=d_s))
        p.reset("home")
        command = np.zeros(10)
        command[0] = 300.0
        p.set_tension_command(command)
        seen = []
        for _ in range(10):
            p.step()
            seen.append(p.measured_tension()[0])
        seen = np.asarray(seen)
        # No delay: the first step already pulls. With 5 ms at 1 ms steps: nothing for the first steps, then 300 N.
        assert np.all(seen[:expect_zero_until] < 1.0)
        assert seen[-1] == pytest.approx(300.0, rel=1e-6)
        if d_s == 0.0:
            assert seen[0] == pytest.approx(300.0, rel=1e-6)


def test_bad_model_options_raise():
    from kangaroo_gym.model import build_model

    with pytest.raises(ValueError, match="command_delay"):
        build_model("planar", command_delay=-0.001)
    with pytest.raises(ValueError, match="unknown model variant"):
        build_model("quadruped")
    with pytest.raises(ValueError, match="timestep"):
        build_model("planar", timestep=0.01)
