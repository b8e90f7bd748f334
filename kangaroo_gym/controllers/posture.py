"""Joint-space and support-force building blocks shared by the controllers (all on the controller's own model)."""

from __future__ import annotations

import numpy as np

from .. import robot
from .kinematics import Kinematics

#: Sole extent (m from the ankle along the foot, envs_assets/parts/leg.xml: heel -0.05, toe 0.20), kept a little
#: inside the edges so a centre of pressure placed there does not tip the foot.
SOLE_RANGE = (-0.035, 0.17)
STANDING_POSTURE = robot.STANDING_POSTURE  # rad, hip, knee, ankle (robot.py)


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


def push_through_com_torques(kin: Kinematics, weight_force: float, lean: float = 0.0) -> np.ndarray:
    """(6,) leg joint torques (N m) for a ground push of ``weight_force`` (N, both feet together) from each foot's
    centre of pressure (under the COM) toward the COM, tilted forward by ``lean`` (added to the unit direction's x)."""
    com = kin.com()
    tau = np.zeros(6)
    for side in range(2):
        point = kin.foot_point(side, cop_under_com(kin, side))
        e = com - point
        e[1] = 0.0
        e /= np.linalg.norm(e)
        if lean:
            e[0] += lean
            e /= np.linalg.norm(e)
        tau[3 * side:3 * side + 3] = -kin.point_jacobian(side, point).T @ (0.5 * weight_force * e)
    return tau


def joint_pd(kin: Kinematics, target: np.ndarray, kp: np.ndarray, kd: np.ndarray) -> np.ndarray:
    """PD torques (6,) N m towards ``target`` (3,) or (6,) rad with gains per joint (3,) or (6,)."""
    target = np.resize(np.asarray(target, float), 6)
    kp = np.resize(np.asarray(kp, float), 6)
    kd = np.resize(np.asarray(kd, float), 6)
    return kp * (target - kin.leg_angles()) - kd * kin.leg_velocities()



def balance_torques(kin: Kinematics, pitch: float, pitch_rate: float, posture=STANDING_POSTURE,
                    kp=(60.0, 60.0, 10.0), kd=(3.0, 3.0, 0.5), pitch_target: float = float(robot.STANDING_PITCH),
                    pitch_kp: float = 100.0, pitch_kd: float = 10.0, support: float = 1.0) -> np.ndarray:
    """Joint torques (6,) N m that hold the robot standing: each foot carries ``support`` x half the weight with its
    centre of pressure under the COM (clipped to the sole), joint PD towards ``posture``, and a hip servo on the
    torso pitch (hip extension pitches the torso nose-up while the feet are planted)."""
    along = [cop_under_com(kin, side) for side in range(2)]
    tau = support_torques(kin, [0.0, 0.0, 0.5 * support * kin.mass * kin.gravity], along)
    tau += joint_pd(kin, posture, kp, kd)
    tau[[0, 3]] += pitch_kp * (pitch_target - pitch) - pitch_kd * pitch_rate
    return tau
