"""Muscle arrangements of the leg: wire lengths L(q) and their Jacobian G(q) = dL/dq ([P] §III-B, eq. 2).

Two arrangements are compared, both four wires named after their anatomical analogue (``robot.LEG_WIRES``):

``paper_simplified``
    The paper's "hypothetical" simplified four-muscle leg. The paper's figure of it is not available and its text
    gives no routing, so we choose (PROPOSED) constant moment arms: the PROPOSED arms of envs_assets/tools/route_wires.py, the project's
    proposal for this leg (W1 hip+knee extensor, W2 hip flexor + knee extensor, W3 three-joint extensor to the
    heel, W4 three-joint flexor). Why constant: a wire running over a pulley of fixed radius at every joint it
    crosses has exactly constant arms, the simplest routing a design study starts from; and these are the values
    the robot's real routing was tuned to at the standing posture (envs_assets/tools/route_wires.py), so the two
    arrangements differ by the posture dependence only.

``torso_routed``
    Our model's polyarticular wiring, all four wires starting at spools in the torso and running straight between
    relay sites (envs_assets/parts/leg.xml): G(q) of the left leg of the compiled planar model, posture dependent.
    The relay coordinates are read from the model at run time.

Design exploration scales the arms (``arm_scale``: every moment arm, i.e. every relay offset, times a factor) and
the segment lengths. For the torso-routed wiring a longer segment moves its child joint and the relay sites on it
proportionally along the link (PROPOSED: a stretched link keeps its relay points at the same fractions of its
length); the heel stays 0.05 m.
"""

from __future__ import annotations

import mujoco
import numpy as np

from .. import robot
from ..assets import model_path
from .model import LegGeometry, robot_leg_geometry

#: Moment arms a = -dL/dq (m, + = extension), rows robot.LEG_WIRES, columns hip, knee, ankle: PROPOSED, the
#: routing's targets at the standing posture (envs_assets/README.md, step 4; the paper gives no routing).
PAPER_SIMPLIFIED_ARMS = np.array(
    [
        [0.075, 0.075, 0.0],  # W1 gluteal_vastus: hip + knee extensor
        [-0.020, 0.060, 0.0],  # W2 rectus_femoris: hip flexor + knee extensor
        [0.050, 0.025, 0.035],  # W3 gastrocnemius: three-joint extensor over the knee to the heel
        [-0.065, -0.070, -0.040],  # W4 iliopsoas_tibialis: three-joint flexor
    ]
)


class ConstantArmArrangement:
    """Wires with constant moment arms: L(q) = L0 - arms @ q, G = -arms."""

    def __init__(
        self, name: str, arms: np.ndarray, wire_names=robot.LEG_WIRES, arm_scale: float = 1.0, description: str = ""
    ):
        arms = np.asarray(arms, dtype=float)
        if arms.shape != (len(wire_names), 3):
            raise ValueError(f"arms must be ({len(wire_names)}, 3), got {arms.shape}")
        _check_scale(arm_scale)
        self.name = name
        self.wire_names = tuple(wire_names)
        self.arms = arms * arm_scale
        self.description = description
        self._rest_length = 0.5  # m; only length changes matter

    def lengths(self, leg: np.ndarray) -> np.ndarray:
        """(M, n_wires) wire lengths (m) at (M, 3) leg angles (hip, knee, ankle)."""
        return self._rest_length - np.atleast_2d(leg) @ self.arms.T

    def jacobian(self, leg: np.ndarray) -> np.ndarray:
        """(n_wires, 3) G = dL/dq at leg angles (hip, knee, ankle)."""
        return -self.arms.copy()


class TorsoRoutedArrangement:
    """The compiled robot model's left-leg wiring (posture dependent), optionally with scaled segments and arms."""

    def __init__(self, geometry: LegGeometry | None = None, arm_scale: float = 1.0):
        _check_scale(arm_scale)
        self.name = "torso_routed"
        self.wire_names = tuple(robot.LEG_WIRES)
        self.description = (
            "our model's torso-routed polyarticular wiring (envs_assets/parts/leg.xml), "
            "G(q) from the compiled planar model"
        )
        self.arm_scale = float(arm_scale)
        self.model = mujoco.MjModel.from_xml_path(model_path("planar"))
        self.data = mujoco.MjData(self.model)
        m = self.model
        index = robot.RobotIndex(m)
        if geometry is not None:
            _stretch_leg(m, index, robot_leg_geometry(), geometry)
        joints, wires = index.side_columns("left")  # robot.LEG_JOINTS, robot.LEG_WIRES order
        self._tendons = index.tendon[wires]
        self._dofs = index.leg_dof[joints]
        self._qpos = index.leg_qpos[joints]
        self._dense = np.zeros((m.ntendon, m.nv))

    def _set(self, leg: np.ndarray) -> None:
        self.data.qpos[self._qpos] = leg
        mujoco.mj_kinematics(self.model, self.data)
        mujoco.mj_comPos(self.model, self.data)
        mujoco.mj_tendon(self.model, self.data)

    def lengths(self, leg: np.ndarray) -> np.ndarray:
        """(M, 4) wire lengths (m) at (M, 3) leg angles; scaled by ``arm_scale`` (only changes matter)."""
        out = []
        for q in np.atleast_2d(leg):
            self._set(q)
            out.append(self.data.ten_length[self._tendons] * self.arm_scale)
        return np.array(out)

    def jacobian(self, leg: np.ndarray) -> np.ndarray:
        """(4, 3) G = dL/dq at leg angles (hip, knee, ankle), from MuJoCo's sparse tendon Jacobian."""
        self._set(np.asarray(leg, dtype=float))
        m = self.model
        mujoco.mju_sparse2dense(self._dense, self.data.ten_J, m.ten_J_rownnz, m.ten_J_rowadr, m.ten_J_colind)
        return self._dense[np.ix_(self._tendons, self._dofs)] * self.arm_scale


def _check_scale(scale: float) -> None:
    if not (np.isfinite(scale) and scale > 0.0):
        raise ValueError(f"moment-arm scale must be a positive number, got {scale}")


def _stretch_leg(m: mujoco.MjModel, index: robot.RobotIndex, old: LegGeometry, new: LegGeometry) -> None:
    """Give the compiled model's left leg the segment lengths of ``new`` (in place)."""
    left = robot.SIDES.index("left")
    thigh, shank, foot = index.thigh_body[left], index.shank_body[left], index.foot_body[left]
    scale_thigh = new.thigh_length / old.thigh_length
    scale_shank = new.shank_length / old.shank_length
    scale_foot = new.foot_length / old.foot_length
    m.body_pos[shank, [0, 2]] = new.thigh
    m.body_pos[foot, [0, 2]] = new.shank
    for i in range(m.nsite):
        if m.site_bodyid[i] == thigh:
            m.site_pos[i, 2] *= scale_thigh
        elif m.site_bodyid[i] == shank:
            m.site_pos[i, 2] *= scale_shank
        elif m.site_bodyid[i] == foot and m.site_pos[i, 0] > 0.0:
            m.site_pos[i, 0] *= scale_foot


def build_arrangements(geometry: LegGeometry | None = None, arm_scale: float = 1.0) -> list:
    """The two arrangements of the analysis, paper's simplified one first."""
    paper = ConstantArmArrangement(
        "paper_simplified",
        PAPER_SIMPLIFIED_ARMS,
        arm_scale=arm_scale,
        description="the paper's simplified four-muscle leg, constant PROPOSED moment arms (PAPER_SIMPLIFIED_ARMS)",
    )
    return [paper, TorsoRoutedArrangement(geometry, arm_scale)]
