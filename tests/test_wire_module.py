"""The wire module (dcmotor on its drum) and its wire (a pull-only cable): stall force, back-EMF roll-off, a wire
that never pushes, measured vs delivered tension."""

import mujoco
import numpy as np
import pytest

from kangaroo_gym import wire_module as wm
from kangaroo_gym.model import build_model
from kangaroo_gym.physics import KangarooPhysics

# A test rig: one wire module of the robot's (a drum of the spool radius on a hinge, the module on the hinge) winding
# a cable of the robot's line up to a relay point and down to a free slider.
RIG = """
<mujoco>
  <option timestep="0.0005" integrator="discrete" gravity="0 0 0"/>
  <worldbody>
    <site name="relay" pos="0 0 2"/>
    <body name="drum" pos="0.3 0 2.0">
      <joint name="drum" type="hinge" axis="0 1 0" frictionloss="{friction}" actuatorfrcrange="0 4.021"/>
      <geom name="drum" type="cylinder" size="{radius} 0.006" zaxis="0 1 0" contype="0" conaffinity="0" mass="1e-4"/>
      <site name="anchor" pos="0 0 -{radius}"/>
    </body>
    <body name="load">
      <joint name="slide" type="slide" axis="0 0 1"/>
      <geom type="sphere" size="0.05" mass="{mass}"/>
      <site name="end"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="wire" springlength="0 {rest}" stiffness="{k}" damping="{c}">
      <site site="anchor"/><geom geom="drum" turns="20"/><site site="relay"/><site site="end"/>
    </spatial>
  </tendon>
  <actuator>
    <dcmotor name="module" joint="drum" input="ff" motorconst="0.1005 0.1005" resistance="0.15"
             saturation="0 40 0" controller="0 0 0 0 0 50" armature="{armature}" ctrlrange="0 4.02"/>
  </actuator>
</mujoco>
"""


def rig(mass=1.0, friction=0.0, armature=wm.ROTOR_INERTIA, k=1.5e5, c=100.0):
    text = RIG.format(mass=mass, friction=friction, armature=armature, radius=wm.SPOOL_RADIUS, rest=1.0, k=k, c=c)
    model = mujoco.MjModel.from_xml_string(text)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    # The cable just taut at the slider's start: its rest length is its length there.
    text = RIG.format(
        mass=mass,
        friction=friction,
        armature=armature,
        radius=wm.SPOOL_RADIUS,
        rest=float(data.ten_length[0]),
        k=k,
        c=c,
    )
    model = mujoco.MjModel.from_xml_string(text)
    model.actuator_forcerange[0, 0] = 0.0  # as kangaroo_gym.model.build_spec sets it: the current never reverses
    return model


def test_rig_module_is_the_robots_module():
    robot_model = build_model("planar")
    r = rig()
    for field in (
        "actuator_gainprm",
        "actuator_biasprm",
        "actuator_dynprm",
        "actuator_gear",
        "actuator_ctrlrange",
        "actuator_forcerange",
        "actuator_armature",
    ):
        np.testing.assert_array_equal(getattr(r, field)[0], getattr(robot_model, field)[0], err_msg=field)
    drum = robot_model.joint(robot_model.actuator_trnid[0, 0]).id
    assert robot_model.geom_size[robot_model.geom(robot_model.joint(drum).name).id][0] == pytest.approx(
        wm.SPOOL_RADIUS, rel=1e-6
    )
    # the motor pulls, never pushes (parts/defaults.xml, class wire_spool)
    np.testing.assert_array_equal(r.jnt_actfrcrange[0], robot_model.jnt_actfrcrange[drum])
    assert robot_model.jnt_actfrclimited[drum] and robot_model.jnt_actfrcrange[drum][0] == 0.0
    assert robot_model.jnt_actfrcrange[drum][1] >= wm.MAX_TENSION * wm.SPOOL_RADIUS


def _tension_at(model, speed, command=wm.MAX_TENSION):
    """Motor tension (N) with the wire shortening at ``speed`` m/s (the drum winding in at speed / r)."""
    data = mujoco.MjData(model)
    data.ctrl[0] = wm.tension_to_ctrl(command)
    data.qvel[0] = speed / wm.SPOOL_RADIUS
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
    assert data.qfrc_actuator[0] >= -1e-12  # the motor only winds in
    assert tension >= -1e-9


def test_a_cable_pulls_when_stretched_and_goes_slack_instead_of_pushing():
    """The wire is a MuJoCo cable: tension k x stretch (+ damping) when taut, exactly 0 when slack, never negative,
    whatever the slider's speed toward the relay."""
    model = rig(k=1.5e5, c=100.0)
    data = mujoco.MjData(model)
    for stretch, speed in ((1e-3, 0.0), (2e-3, 1.0), (-1e-3, 0.0), (1e-4, -30.0), (-1e-3, 5.0)):
        data.qpos[:] = 0.0
        data.qpos[1] = -stretch  # the slider down: the wire stretched
        data.qvel[:] = 0.0
        data.qvel[1] = speed  # + = toward the relay: the wire shortens
        mujoco.mj_forward(model, data)
        tension = -(data.qfrc_spring[0] + data.qfrc_damper[0]) / wm.SPOOL_RADIUS
        assert tension >= 0.0
        if stretch < 0.0:
            assert tension == 0.0  # slack
        elif speed == 0.0:
            assert tension == pytest.approx(1.5e5 * stretch, rel=1e-6)
        # the slider feels the same pull toward the relay
        assert data.qfrc_spring[1] + data.qfrc_damper[1] == pytest.approx(tension, rel=1e-6, abs=1e-9)


def test_delivered_tension_is_what_the_load_feels():
    """The module winds its rotor (4.0 kg along the wire) against the cable; the cable's tension, not the measured
    (current) tension, accelerates the load: M a = T_delivered. Once moving steadily, T = M (T_motor - f) / (M + m_r)."""
    mass, friction = 5.0, 4.0
    model = rig(mass=mass, friction=friction * wm.SPOOL_RADIUS, c=500.0)
    data = mujoco.MjData(model)
    data.ctrl[0] = wm.tension_to_ctrl(300.0)
    for step in range(120):  # 0.06 s: the wire's ringing against the rotor (25 ms period) has died out
        mujoco.mj_step(model, data)
        delivered = -(data.qfrc_spring[0] + data.qfrc_damper[0]) / wm.SPOOL_RADIUS
        # the slider's equation of motion over the step just taken (discrete: qacc is the step's velocity change / h)
        assert delivered >= 0.0
    measured = data.actuator_force[0] * wm.GEAR
    assert measured == pytest.approx(300.0)
    # the wire's oscillation against the rotor has died out: the load accelerates as one with the rotor
    expected = (300.0 - friction) / (mass + wm.REFLECTED_MASS)
    assert data.qacc[1] == pytest.approx(expected, rel=0.03)
    assert delivered == pytest.approx(mass * expected, rel=0.03)
    assert wm.REFLECTED_MASS == pytest.approx(wm.ROTOR_INERTIA * 124.4**2)


def test_physics_reports_module_quantities_consistently():
    p = KangarooPhysics(variant="planar")
    p.reset("home")
    tighten = __import__("kangaroo_gym.model", fromlist=["tighten_wires"]).tighten_wires
    tighten(p.model, p.data, 10.0)
    mujoco.mj_forward(p.model, p.data)
    command = np.linspace(20.0, 480.0, 10)
    p.set_tension_command(command)
    p.step(5)
    np.testing.assert_allclose(p.commanded_tension(), command)
    current = p.motor_current()
    np.testing.assert_allclose(p.measured_tension(), wm.TORQUE_CONSTANT * current * wm.GEAR, rtol=1e-7)
    power = current**2 * wm.RESISTANCE + wm.TORQUE_CONSTANT * current * p.motor_speed()
    np.testing.assert_allclose(p.electrical_power(), power, rtol=1e-9)
    assert np.all(current <= wm.PEAK_CURRENT + 1e-9) and np.all(current >= 0.0)
    # The rotors are accelerating: the delivered (cable) tension differs from the measured one by inertia + friction.
    assert np.max(np.abs(p.actual_tension() - p.measured_tension())) > 1.0
    assert np.all(p.actual_tension() >= 0.0)


def test_command_delay_postpones_the_tension():
    """The optional transport delay (MuJoCo's native actuator delay): a step in the command reaches the wire later."""
    from kangaroo_gym.model import build_model

    delay = 0.005
    for d_s, expect_zero_until in ((0.0, 0), (delay, 9)):
        p = KangarooPhysics(build_model("planar", command_delay=d_s))
        p.reset("home")
        command = np.zeros(10)
        command[0] = 300.0
        p.set_tension_command(command)
        seen = []
        for _ in range(20):
            p.step()
            seen.append(p.measured_tension()[0])
        seen = np.asarray(seen)
        # No delay: the first step already pulls. With 5 ms at 0.5 ms steps: nothing for the first steps, then 300 N.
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
