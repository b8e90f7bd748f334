"""Joint-space and support-force building blocks shared by the controllers (all on the controller's own model)."""

from __future__ import annotations

import numpy as np

from .. import robot
from .kinematics import Kinematics

#: Sole extent (m from the ankle along the foot, envs_assets/parts/leg.xml: heel -0.05, toe 0.20), kept a little
#: inside the edges so a centre of pressure placed there does not tip the foot.
SOLE_RANGE = (-0.035, 0.17)


def support_torques(kin: Kinematics, force: np.ndarray, along: float | np.ndarray) -> np.ndarray:
    """Joint torques (6,) N m that make each foot push the ground reaction ``force`` (3,) or (2, 3) N (world frame,
    force ON the robot) with its centre of pressure ``along`` m from the ankle: ``tau = -J_c^T F``."""
    force = np.broadcast_to(np.asarray(force, float), (2, 3))
    along = np.broadcast_to(np.asarray(along, float), (2,))
    tau = np.zeros(6)
    for side in range(2):
        point = kin.foot_point(side, float(along[side]))
        J = kin.point_jacobian(side, point)
        tau[3 * side:3 * side + 3] = -J.T @ force[side]
    return tau


def cop_under_com(kin: Kinematics, side: int, offset: float = 0.0) -> float:
    """Position along the foot (m from the ankle) of the point below the centre of mass (+ ``offset``), clipped to
    the sole; assumes a flat foot."""
    ankle = kin.foot_point(side, 0.0)
    toe = kin.foot_point(side, 1.0)
    axis = toe - ankle
    along = (kin.com()[0] + offset - ankle[0]) / max(axis[0], 1e-6)
    return float(np.clip(along, *SOLE_RANGE))


def joint_pd(kin: Kinematics, target: np.ndarray, kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """PD torques (6,) N m towards ``target`` (3,) or (6,) rad with gains per joint (3,) or (6,)."""
    target = np.resize(np.asarray(target, float), 6)
    kp = np.resize(np.asarray(kp, float), 6)
    kd = np.resize(np.asarray(kd, float), 6)
    return kp * (target - kin.leg_angles()) - kd * kin.leg_velocities()


STANDING_POSTURE = robot.STANDING_POSTURE
