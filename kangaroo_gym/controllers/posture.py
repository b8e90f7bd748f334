"""Joint-space and support-force building blocks shared by the controllers (all on the controller's own model)."""

from __future__ import annotations

import math

import numpy as np

from .. import robot
from .kinematics import Kinematics

#: Sole extent (m from the ankle along the foot, ``robot.SOLE_ENDS``: heel -0.05, toe 0.20), kept a little
#: inside the edges so a centre of pressure placed there does not tip the foot.
SOLE_RANGE = (-0.035, 0.17)
STANDING_POSTURE = robot.STANDING_POSTURE  # rad, hip, knee, ankle (robot.py)


def support_torques(kin: Kinematics, force: np.ndarray, along: float | np.ndarray) -> np.ndarray:
    """Joint torques (6,) N m that make each foot push the ground reaction ``force`` (3,) or (2, 3) N (world frame,
    force ON the robot) with its centre of pressure ``along`` m from the ankle: ``tau = -J_c^T F``."""
    force = np.asarray(force, float)
    forces = (force, force) if force.ndim == 1 else force  # (np.broadcast_to costs more than the rest of a step)
    per_foot = isinstance(along, (list, tuple)) or (isinstance(along, np.ndarray) and along.ndim > 0)
    alongs = along if per_foot else (along, along)
    tau = np.zeros(6)
    for side in range(2):
        point = kin.foot_point(side, float(alongs[side]))
        J = kin.point_jacobian(side, point)
        tau[3 * side : 3 * side + 3] = -J.T @ forces[side]
    return tau


def cop_under_com(kin: Kinematics, side: int, offset: float = 0.0) -> float:
    """Position along the foot (m from the ankle) of the point below the centre of mass (+ ``offset``), clipped to
    the sole; assumes a flat foot."""
    ankle, toe = kin.foot_point_x(side, 0.0), kin.foot_point_x(side, 1.0)
    along = (kin.com()[0] + offset - ankle) / max(toe - ankle, 1e-6)
    return float(min(max(along, SOLE_RANGE[0]), SOLE_RANGE[1]))  # np.clip's answer, on floats


def push_through_com_torques(kin: Kinematics, weight_force: float, lean: float = 0.0) -> np.ndarray:
    """(6,) leg joint torques (N m) for a ground push of ``weight_force`` (N, both feet together) from each foot's
    centre of pressure (under the COM) toward the COM, tilted forward by ``lean`` (added to the unit direction's x)."""
    com = kin.com()
    tau = np.zeros(6)
    for side in range(2):
        point = kin.foot_point(side, cop_under_com(kin, side))
        e = com - point
        e[1] = 0.0
        e /= math.sqrt(e @ e)  # np.linalg.norm's answer
        if lean:
            e[0] += lean
            e /= math.sqrt(e @ e)
        tau[3 * side : 3 * side + 3] = -kin.point_jacobian(side, point).T @ (0.5 * weight_force * e)
    return tau


def joint_pd(kin: Kinematics, target: np.ndarray, kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """PD torques (6,) N m towards ``target`` (3,) or (6,) rad with gains per joint (3,) or (6,)."""
    return _per_joint(kp) * (_per_joint(target) - kin.leg_angles()) - _per_joint(kd) * kin.leg_velocities()


def _per_joint(x) -> np.ndarray:
    """(6,) values for both legs' hip, knee, ankle from (6,) or one leg's (3,): np.resize's answer, without its
    ~3 us per call (joint_pd takes three of them every control step)."""
    x = np.asarray(x, float)
    if x.shape == (6,):
        return x
    return np.concatenate((x, x)) if x.shape == (3,) else np.resize(x, 6)


def balance_torques(
    kin: Kinematics,
    pitch: float,
    pitch_rate: float,
    posture=STANDING_POSTURE,
    kp=(60.0, 60.0, 10.0),
    kd=(3.0, 3.0, 0.5),
    pitch_target: float = float(robot.STANDING_PITCH),
    pitch_kp: float = 100.0,
    pitch_kd: float = 10.0,
    support: float = 1.0,
) -> np.ndarray:
    """Joint torques (6,) N m that hold the robot standing: each foot carries ``support`` x half the weight with its
    centre of pressure under the COM (clipped to the sole), joint PD towards ``posture``, and a hip servo on the
    torso pitch (hip extension pitches the torso nose-up while the feet are planted)."""
    along = [cop_under_com(kin, side) for side in range(2)]
    tau = support_torques(kin, [0.0, 0.0, 0.5 * support * kin.mass * kin.gravity], along)
    tau += joint_pd(kin, posture, kp, kd)
    tau[[0, 3]] += pitch_kp * (pitch_target - pitch) - pitch_kd * pitch_rate
    return tau
