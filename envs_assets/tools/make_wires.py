"""Write envs_assets/parts/modules.xml and parts/wires.xml: the ten wire modules' spools and the ten wires.

Run: PYTHONPATH=. python envs_assets/tools/make_wires.py          (derivation step 3 of envs_assets/README.md)

A wire runs from its spool through the relay pulleys to its insertion (the site lists below); the relay and exit
sites live in parts/leg.xml and parts/tail.xml. Each module's spool is a drum of the spool radius (8.04 mm) on a
hinge in the torso, ``SPOOL_OFFSET`` behind the module's exit pulley along the wire's first segment, with
``SPOOL_TURNS`` turns of the wire on it at home (MuJoCo >= 4.1 spools: the wire's length grows by radius x angle as
the drum winds it in, and it can pay out, slack, far beyond what the legs pull). The wire is a MuJoCo cable
(``springlength="0 L"``): pull-only, with the line's axial stiffness EA over its free length (exit pulley to
insertion in the home posture, the tail hanging at rest as in the keyframe) and a damping of ``LINE_DAMPING_RATIO`` against the rotor (2.5 kg along the wire on -v1: ``wire_module.REFLECTED_MASS``).
L is its length at home with the drum at 0, so the home keyframe has every wire just taut; the envs' reset winds
each in to its pretension (``kangaroo_gym.model.tighten_wires``). The module (``dcmotor``, class ``wire_module``)
drives the drum's hinge; its armature is the rotor inertia.
"""

from __future__ import annotations

import math
import re
import sys
from pathlib import Path

import mujoco
import numpy as np

from kangaroo_gym import robot, wire_module
from kangaroo_gym.model import standing_qpos

ASSETS = Path(__file__).resolve().parents[1]

#: Each leg wire's path, site names in the leg (parts/leg.xml), from the module's exit pulley to the insertion.
LEG_WIRE_PATHS = {
    "gluteal_vastus": ("exit", "hip_relay", "thigh_proximal", "thigh_distal", "shank_insertion"),
    "rectus_femoris": ("exit", "hip_relay", "thigh_proximal", "thigh_distal", "shank_insertion"),
    "gastrocnemius": (
        "exit",
        "hip_relay",
        "thigh_proximal",
        "thigh_distal",
        "shank_proximal",
        "shank_distal",
        "heel_insertion",
    ),
    "iliopsoas_tibialis": (
        "exit",
        "hip_relay",
        "thigh_proximal",
        "thigh_distal",
        "shank_proximal",
        "shank_distal",
        "foot_insertion",
    ),
}


def wire_paths() -> dict[str, list[str]]:
    """Wire name (robot.WIRE_NAMES order) -> its site names in the compiled model, exit pulley first."""
    paths = {}
    for side in robot.SIDES:
        for wire in robot.LEG_WIRES:
            paths[f"{side}_{wire}"] = [f"{side}_{wire}_{site}" for site in LEG_WIRE_PATHS[wire]]
    for wire in robot.TAIL_WIRES:  # tail_upper, tail_lower: exit, then the relay on every link
        half = wire.split("_")[1]
        paths[wire] = [f"tail_{half}_exit"] + [f"tail_link{i}_{half}" for i in range(1, robot.N_TAIL_JOINTS + 1)]
    return paths


def _bare_model() -> mujoco.MjModel:
    """The planar model without its modules and wires (the sites only), posed nowhere yet."""
    top = (ASSETS / "kangaroo_planar.xml").read_text()
    top = top.replace('      <include file="parts/modules.xml"/>\n', "").replace(
        '  <include file="parts/wires.xml"/>\n', ""
    )
    top = re.sub(r"\s*<keyframe>.*?</keyframe>", "", top, flags=re.S)
    tmp = ASSETS / "_make_wires_bare.xml"
    tmp.write_text(top)
    try:
        return mujoco.MjModel.from_xml_path(str(tmp))
    finally:
        tmp.unlink()


def home_qpos(model: mujoco.MjModel) -> np.ndarray:
    """The home posture (``standing_qpos``) with the tail where the planar model file's keyframe has it: hanging at
    rest (``tools/make_keyframes.py``, which needs the wires' pull, so it runs first; the wires' lengths do not
    change their moment arms, so a second pass changes nothing)."""
    qpos = standing_qpos(model)
    full = mujoco.MjModel.from_xml_path(str(ASSETS / "kangaroo_planar.xml"))
    home = full.key_qpos[full.key("home").id]
    for joint in robot.TAIL_JOINTS:
        qpos[model.jnt_qposadr[model.joint(joint).id]] = home[full.jnt_qposadr[full.joint(joint).id]]
    return qpos


#: Distance (m) from a module's exit pulley back to where the wire leaves its drum, and the turns on the drum at home
#: (CHOSEN: the drum inside the module, behind its pulley; 60 turns = 3.0 m of wire, more than a slack rotor pays out
#: from 4 m/s against its 10 N pretension: 2.4 m).
SPOOL_OFFSET = 0.03
SPOOL_TURNS = 60


def design() -> list[dict]:
    """Per wire: the drum's centre in the torso frame, its anchor, path, free length, rest length, k and c."""
    model = _bare_model()
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos(model)
    mujoco.mj_kinematics(model, data)
    torso = model.body("torso").id
    R, p = data.xmat[torso].reshape(3, 3), data.xpos[torso]
    rotor_mass = wire_module.REFLECTED_MASS
    radius = wire_module.SPOOL_RADIUS
    y_axis = np.array([0.0, 1.0, 0.0])  # drum axes along the torso's lateral axis: the wires run in sagittal planes
    out = []
    for name, sites in wire_paths().items():
        points = np.array([data.site(s).xpos for s in sites])
        free_length = float(np.sum(np.linalg.norm(np.diff(points, axis=0), axis=1)))
        exit_local = R.T @ (points[0] - p)
        u = R.T @ (points[0] - points[1])
        u -= y_axis * (u @ y_axis)
        u /= np.linalg.norm(u)  # from the first relay back through the exit pulley, into the torso (sagittal)
        n = np.cross(y_axis, u)  # in the sagittal plane, across the wire
        leave = exit_local + SPOOL_OFFSET * u  # where the wire leaves the drum, tangentially
        centre = leave + radius * n
        anchor = -radius * n  # on the drum (its own frame = the torso's, turned with the hinge)
        k = wire_module.LINE_EA / free_length
        out.append(
            {
                "name": name,
                "sites": sites,
                "centre": centre,
                "anchor": anchor,
                "free_length": free_length,
                "stiffness": k,
                "damping": 2.0 * wire_module.LINE_DAMPING_RATIO * math.sqrt(k * rotor_mass),
            }
        )
    return out


def _f(values) -> str:
    return " ".join(f"{v:.6g}" for v in np.atleast_1d(values))


def modules_xml(wires: list[dict]) -> str:
    bodies = []
    r = wire_module.SPOOL_RADIUS
    for w in wires:
        n = w["name"]
        bodies.append(f"""  <body name="{n}_spool" pos="{_f(w["centre"])}">
    <joint name="{n}_spool" class="wire_spool"/>
    <geom name="{n}_spool" class="wire_spool" size="{r:.15g} 0.006"/>
    <site name="{n}_anchor" class="wire_spool" pos="{_f(w["anchor"])}"/>
  </body>""")
    body_text = "\n".join(bodies)
    return f"""<!--
  The spools of the ten wire modules in the torso ([P] §V: the modules sit in the torso; [P] §V-A: a cylindrical
  spool on the motor's rotor winds the wire), included in the torso body. Each is a drum of the spool radius on a
  hinge (class wire_spool) {SPOOL_OFFSET} m behind its module's exit pulley, with {SPOOL_TURNS} turns of wire at home; its angle is
  the rotor's (+ = winding in), its inertia the rotor's (the module's dcmotor armature, parts/wires.xml).
  Generated by envs_assets/tools/make_wires.py: edit that script, not this file.
-->
<mujoco>
{body_text}
</mujoco>
"""


def wires_xml(wires: list[dict]) -> str:
    tendons, actuators = [], []
    for w in wires:
        n = w["name"]
        path = [f'      <site site="{n}_anchor"/>', f'      <geom geom="{n}_spool" turns="{SPOOL_TURNS}"/>']
        sites = "\n".join(path + [f'      <site site="{s}"/>' for s in w["sites"]])
        tendons.append(f"""    <!-- free length {w["free_length"]:.4f} m at home: k = EA / length, c = 2 zeta sqrt(k m_rotor) -->
    <spatial name="{n}" class="wire" springlength="0 {w["rest_length"]:.7f}" stiffness="{w["stiffness"]:.6g}"
             damping="{w["damping"]:.6g}">
{sites}
    </spatial>""")
        actuators.append(f'    <dcmotor name="{n}_module" class="wire_module" joint="{n}_spool"/>')
    return f"""<!--
  The ten wires and their modules (robot.WIRE_NAMES order: the action layout of every environment).
  A wire is a cable (springlength "0 L", MuJoCo >= 4.1): it pulls with EA / length x stretch (plus damping) and
  goes slack, never pushing. Line: {wire_module.LINE}, EA {wire_module.LINE_EA:.3g} N, breaking load
  {wire_module.LINE_BREAKING_LOAD:.0f} N, rated load {wire_module.WIRE_RATED_LOAD:.0f} N (kangaroo_gym/wire_module.py,
  envs_assets/README.md "The wire"); damping ratio {wire_module.LINE_DAMPING_RATIO:g} against the rotor.
  L is the wire's length at home with the drum at 0 (the turns on the drum included), so the home keyframe has every
  wire just taut.
  Generated by envs_assets/tools/make_wires.py: edit that script, not this file.
-->
<mujoco>
  <tendon>
{chr(10).join(tendons)}
  </tendon>

  <actuator>
{chr(10).join(actuators)}
  </actuator>
</mujoco>
"""


def rest_lengths(wires: list[dict]) -> None:
    """Each wire's length at home with its drum at 0, measured by MuJoCo on the model with the new drums (the turns
    on the drum included), as its cable rest length L."""
    for w in wires:
        w["rest_length"] = 1.0  # placeholder, replaced below
    (ASSETS / "parts" / "modules.xml").write_text(modules_xml(wires))
    (ASSETS / "parts" / "wires.xml").write_text(wires_xml(wires))
    model = mujoco.MjModel.from_xml_path(str(ASSETS / "kangaroo_planar.xml"))
    data = mujoco.MjData(model)
    data.qpos[:] = home_qpos(model)
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    mujoco.mj_tendon(model, data)
    for w in wires:
        w["rest_length"] = float(data.ten_length[model.tendon(w["name"]).id])


if __name__ == "__main__":
    wires = design()
    rest_lengths(wires)
    (ASSETS / "parts" / "modules.xml").write_text(modules_xml(wires))
    (ASSETS / "parts" / "wires.xml").write_text(wires_xml(wires))
    for w in wires:
        print(
            f"{w['name']:28s} free length {w['free_length']:.3f} m  k {w['stiffness']:9.0f} N/m  "
            f"c {w['damping']:6.1f} N s/m"
        )
    print(f"wrote {ASSETS / 'parts' / 'modules.xml'} and {ASSETS / 'parts' / 'wires.xml'}")
    sys.exit(0)
