"""The paper's planar one-leg analysis model ([P] §III-B), built as MJCF for MuJoCo's own dynamics.

The paper models one hind leg with three hinge joints, a point toe and the body on top; the toe torque is zero
and the tail supplies the body moment the leg cannot. We write that model as a serial chain rooted at the toe:

    world --toe hinge (passive)--> foot --ankle--> shank --knee--> thigh --hip--> torso (the body)

so that in stance (toe fixed) the toe is a pin and ``qpos = (toe, ankle, knee, hip)``, the paper's θ with the toe
first. The hip, knee and ankle axes are chosen so that their angles and torques are exactly those of the robot
model's leg joints (``envs_assets/parts/leg.xml``: + = extension), and the toe angle is the foot's rotation about
world +y. Every link frame coincides with the robot model's link frame at zero pose (leg straight down the torso's
-z axis, foot pointing +x), so the chain is the robot's left leg, only rooted at the other end.

Masses are the paper's ([P] table "Physical parameters used in analysis by motion trajectory"); the segment
geometry and the hip position on the body are read from the compiled robot model (the paper gives no lengths).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import lru_cache

import mujoco
import numpy as np

from ..assets import model_path
from ..robot import SIDES, RobotIndex

# [P] table "Physical parameters used in analysis by motion trajectory"
PAPER_BODY_MASS = 14.0  # kg
PAPER_THIGH_MASS = 0.3  # kg, leg link 1
PAPER_SHANK_MASS = 0.5  # kg, leg link 2
PAPER_FOOT_MASS = 0.4  # kg, leg link 3
# [P] table "Physical parameters of the kangaroo robot": torso 0.65 x 0.19 x 0.39 m (L x H x W). The body's inertia
# is that of a uniform box of these sides (PROPOSED: no mass distribution is given); its centre of mass is the
# torso centre (PROPOSED: the batteries and drivers fill the monocoque).
TORSO_SIZE = (0.65, 0.39, 0.19)  # m, x (length) y (width) z (height)

LEG_JOINTS_CHAIN = ("toe", "ankle", "knee", "hip")  #: qpos order of the analysis model (the paper's θ)


@dataclass(frozen=True)
class LegGeometry:
    """Planar geometry of the leg, each vector (x, z) in the frame of the link it belongs to, zero pose (m).

    ``hip``: hip joint from the torso centre (torso frame); ``thigh``: knee from hip; ``shank``: ankle from knee;
    ``foot``: toe from ankle (foot frame, +x forward along the sole); ``heel``: the rear end of the sole from the
    ankle (foot frame), the point that must stay off the ground for the toe to be the only contact.
    """

    hip: tuple[float, float]
    thigh: tuple[float, float]
    shank: tuple[float, float]
    foot: tuple[float, float]
    heel: tuple[float, float] = (-0.05, -0.02)

    @property
    def thigh_length(self) -> float:
        return float(np.hypot(*self.thigh))

    @property
    def shank_length(self) -> float:
        return float(np.hypot(*self.shank))

    @property
    def foot_length(self) -> float:
        """Ankle to toe along the sole (m): the x part of ``foot``; the sole's small drop below the ankle is kept."""
        return float(self.foot[0])

    @property
    def reach(self) -> float:
        """Largest hip-to-toe distance (m): the leg straight."""
        return self.thigh_length + self.shank_length + float(np.hypot(*self.foot))

    def with_lengths(
        self, thigh: float | None = None, shank: float | None = None, foot: float | None = None
    ) -> LegGeometry:
        """The same leg with some segments set to new lengths (m), each kept along its own direction."""
        out = self
        for name, value in (("thigh", thigh), ("shank", shank)):
            if value is None:
                continue
            _check_length(name, value)
            v = np.asarray(getattr(self, name), dtype=float)
            out = replace(out, **{name: tuple(float(c) for c in v / np.linalg.norm(v) * value)})
        if foot is not None:
            _check_length("foot", foot)
            out = replace(out, foot=(float(foot), self.foot[1]))
        return out


def _check_length(name: str, value: float) -> None:
    if not (np.isfinite(value) and 0.02 <= value <= 2.0):
        raise ValueError(f"{name} length must be between 0.02 and 2 m, got {value}")


@lru_cache(maxsize=1)
def robot_leg_geometry() -> LegGeometry:
    """The left leg's geometry as compiled from ``envs_assets/`` (planar model)."""
    m = mujoco.MjModel.from_xml_path(model_path("planar"))
    idx, left = RobotIndex(m), SIDES.index("left")
    hip = m.body_pos[idx.hip_mount_body[left]] + m.body_pos[idx.thigh_body[left]]
    thigh = m.body_pos[idx.shank_body[left]]
    shank = m.body_pos[idx.foot_body[left]]
    foot = m.site_pos[idx.toe_site[left]]
    sole = idx.sole_geom[left]  # capsule along its local z: the two ends are pos -/+ half-length * axis
    axis = np.zeros(9)
    mujoco.mju_quat2Mat(axis, m.geom_quat[sole])
    ends = [m.geom_pos[sole] + sign * m.geom_size[sole][1] * axis.reshape(3, 3)[:, 2] for sign in (-1.0, 1.0)]
    heel = min(ends, key=lambda p: p[0])
    return LegGeometry(*(tuple(float(c) for c in v[[0, 2]]) for v in (hip, thigh, shank, foot, heel)))


@dataclass(frozen=True)
class LegMasses:
    """Masses (kg) of the analysis model, [P] table "Physical parameters used in analysis by motion trajectory"."""

    body: float = PAPER_BODY_MASS
    thigh: float = PAPER_THIGH_MASS
    shank: float = PAPER_SHANK_MASS
    foot: float = PAPER_FOOT_MASS

    def __post_init__(self):
        for name in ("body", "thigh", "shank", "foot"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0.0):
                raise ValueError(f"{name} mass must be a positive number of kg, got {value}")

    @property
    def total(self) -> float:
        return self.body + self.thigh + self.shank + self.foot


def _rod(mass: float, a: np.ndarray, b: np.ndarray) -> str:
    """<inertial> of a uniform thin rod from a to b (x, z): PROPOSED link model (the paper gives masses only)."""
    com = (a + b) / 2.0
    length = float(np.linalg.norm(b - a))
    i_perp = mass * length**2 / 12.0
    i_axial = max(1e-6, 1e-3 * i_perp)
    # Rod axis in the x-z plane: the inertia about y is always i_perp; full tensor in the link frame.
    u = (b - a) / length
    ux, uz = u
    ixx = i_perp * (1 - ux**2) + i_axial * ux**2
    izz = i_perp * (1 - uz**2) + i_axial * uz**2
    ixz = (i_axial - i_perp) * ux * uz
    return (
        f'<inertial pos="{com[0]:.9g} 0 {com[1]:.9g}" mass="{mass:.9g}" '
        f'fullinertia="{ixx:.9g} {i_perp:.9g} {izz:.9g} 0 {ixz:.9g} 0"/>'
    )


def analysis_xml(geometry: LegGeometry, masses: LegMasses = LegMasses(), timestep: float = 1e-4) -> str:
    """MJCF of the toe-rooted analysis chain. Contacts are disabled: the toe pin is the only ground contact."""
    g = {k: np.asarray(getattr(geometry, k), dtype=float) for k in ("hip", "thigh", "shank", "foot")}
    zero = np.zeros(2)
    lx, ly, lz = TORSO_SIZE
    m = masses.body
    torso_inertia = (m * (ly**2 + lz**2) / 12.0, m * (lx**2 + lz**2) / 12.0, m * (lx**2 + ly**2) / 12.0)
    # Each body's frame origin is its proximal joint in this chain, i.e. the distal end of the robot's link.
    ankle_in_foot = -g["foot"]  # the foot body's origin is the toe
    knee_in_shank = -g["shank"]  # the shank body's origin is the ankle
    hip_in_thigh = -g["thigh"]  # the thigh body's origin is the knee
    centre_in_torso = -g["hip"]  # the torso body's origin is the hip

    def v(p):
        return f"{p[0]:.9g} 0 {p[1]:.9g}"

    inertia = " ".join(f"{i:.9g}" for i in torso_inertia)

    return f"""<mujoco model="kangaroo_leg_analysis">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{timestep:.9g}" integrator="RK4" gravity="0 0 -9.81">
    <flag contact="disable"/>
  </option>
  <worldbody>
    <body name="foot">
      <joint name="toe" type="hinge" axis="0 1 0"/>
      {_rod(masses.foot, ankle_in_foot, zero)}
      <site name="toe" pos="0 0 0" size="0.005"/>
      <site name="heel" pos="{v(ankle_in_foot + np.asarray(geometry.heel))}" size="0.005"/>
      <body name="shank" pos="{v(ankle_in_foot)}">
        <joint name="ankle" type="hinge" axis="0 -1 0"/>
        {_rod(masses.shank, knee_in_shank, zero)}
        <site name="ankle" pos="0 0 0" size="0.005"/>
        <body name="thigh" pos="{v(knee_in_shank)}">
          <joint name="knee" type="hinge" axis="0 1 0"/>
          {_rod(masses.thigh, hip_in_thigh, zero)}
          <site name="knee" pos="0 0 0" size="0.005"/>
          <body name="torso" pos="{v(hip_in_thigh)}">
            <joint name="hip" type="hinge" axis="0 -1 0"/>
            <inertial pos="{v(centre_in_torso)}" mass="{m:.9g}" diaginertia="{inertia}"/>
            <site name="hip" pos="0 0 0" size="0.005"/>
            <site name="torso_centre" pos="{v(centre_in_torso)}" size="0.005"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


class AnalysisModel:
    """The compiled analysis chain with the few kinematic quantities the analysis needs.

    Args:
        geometry: leg geometry; the robot model's by default.
        masses: link masses; the paper's by default.
    """

    def __init__(self, geometry: LegGeometry | None = None, masses: LegMasses = LegMasses(), timestep: float = 1e-4):
        self.geometry = geometry if geometry is not None else robot_leg_geometry()
        self.masses = masses
        self.model = mujoco.MjModel.from_xml_string(analysis_xml(self.geometry, masses, timestep))
        self.data = mujoco.MjData(self.model)
        self.torso = self.model.body("torso").id
        self.total_mass = float(self.model.body_subtreemass[1])
        self._jacp = np.zeros((3, self.model.nv))
        self._jacr = np.zeros((3, self.model.nv))

    # leg (hip, knee, ankle) <-> chain qpos (toe, ankle, knee, hip)
    @staticmethod
    def to_chain(toe: float, leg: np.ndarray) -> np.ndarray:
        hip, knee, ankle = leg
        return np.array([toe, ankle, knee, hip], dtype=float)

    @staticmethod
    def to_leg(chain: np.ndarray) -> np.ndarray:
        """(..., 4) chain coordinates -> (..., 3) leg joint coordinates (hip, knee, ankle)."""
        chain = np.asarray(chain)
        return chain[..., [3, 2, 1]]

    @staticmethod
    def toe_angle(pitch: float, leg: np.ndarray) -> float:
        """Toe (foot) angle about world +y that gives the torso a nose-up ``pitch`` (rad) with leg angles ``leg``.

        The torso's rotation about +y is toe - ankle + knee - hip (the chain's axes), and nose-up pitch is its
        negative.
        """
        hip, knee, ankle = leg
        return float(-pitch + ankle - knee + hip)

    def set_state(self, qpos: np.ndarray, qvel: np.ndarray | None = None) -> None:
        d = self.data
        d.qpos[:] = qpos
        d.qvel[:] = 0.0 if qvel is None else qvel
        mujoco.mj_kinematics(self.model, d)
        mujoco.mj_comPos(self.model, d)

    def cog(self) -> np.ndarray:
        """(x, z) of the whole model's centre of mass relative to the toe (m), after ``set_state``."""
        return self.data.subtree_com[1][[0, 2]].copy()

    def torso_pitch(self) -> float:
        """Nose-up pitch of the torso (rad), after ``set_state``."""
        x_axis = self.data.xmat[self.torso].reshape(3, 3)[:, 0]
        return float(np.arctan2(x_axis[2], x_axis[0]))

    def task_jacobian(self) -> np.ndarray:
        """(3, 4) d(cog x, cog z, pitch)/d qpos, after ``set_state``."""
        mujoco.mj_jacSubtreeCom(self.model, self.data, self._jacp, 1)
        jac = np.zeros((3, self.model.nv))
        jac[0] = self._jacp[0]
        jac[1] = self._jacp[2]
        jac[2] = -self.tail_jacobian()
        return jac

    def tail_jacobian(self) -> np.ndarray:
        """(4,) J_tail: the torso's angular velocity about world +y per qvel (the paper's J_tail for a moment)."""
        mujoco.mj_jacBody(self.model, self.data, None, self._jacr, self.torso)
        return self._jacr[1].copy()

    def points(self) -> dict[str, np.ndarray]:
        """World (x, z) of toe, heel, ankle, knee, hip and torso centre (m), after ``set_state``: the stick figure."""
        d = self.data
        return {
            name: d.site(name).xpos[[0, 2]].copy() for name in ("toe", "heel", "ankle", "knee", "hip", "torso_centre")
        }
