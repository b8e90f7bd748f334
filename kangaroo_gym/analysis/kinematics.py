"""Step 2: inverse kinematics of the leg along the stance phase, and the numerical differentiation ([P] §III-B).

In stance the toe is a fixed pin. The leg has three joints (hip, knee, ankle) and the toe angle follows from them
and the torso pitch, so the COG position (x, z) fixes two of the three joint angles: one degree of freedom is left
over. The paper does not say how it resolved it. We fix the posture at mid-stance, where the load peaks, by the
foot's inclination (heel up; the paper's point toe needs the heel off the ground), and take at every other instant
the posture closest to that one (Euclidean norm in joint angles) among those that put the COG on the planned point
with the planned pitch (PROPOSED: smooth in time, independent of the path history; the foot then rolls about the
toe, steep at touchdown and lift-off and flattest at mid-stance).

The joint trajectory is then sampled at N + 1 points over [0, T_s] (N divisions) and differentiated numerically:
central differences inside, one-sided differences of the same order at touchdown and lift-off (so that the stance
motion is never mixed with the flight phase, and the IK is never asked for a point outside the stance).
``differentiate_converged`` repeats it with 2N divisions and reports how far the derivatives moved: the paper warns
that too few divisions make the differentiation error large.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import robot
from .model import AnalysisModel
from .trajectory import Gait

#: Torso pitch during stance (rad, nose up). PROPOSED: constant, the robot's standing pitch (20 deg, [P] §VI: the
#: torso "about 20 deg from horizontal"); the paper says only that the pitch is given.
DEFAULT_PITCH = float(robot.STANDING_PITCH)
#: Foot inclination at mid-stance (rad, heel up). PROPOSED: 20 deg keeps the heel 6 cm or more off the ground over
#: the whole stance with the default gait, and the joints inside the robot's working range; a flat foot puts the
#: heel on the ground (the point-toe assumption fails), steeper ones bend the knee past its working range.
DEFAULT_FOOT_ANGLE = float(np.deg2rad(20.0))
#: Starting posture (hip, knee, ankle) rad of the mid-stance solve (and the reference when no foot angle is given):
#: the model's standing posture (robot.py).
REFERENCE_POSTURE = tuple(float(q) for q in robot.STANDING_POSTURE)
DEFAULT_DIVISIONS = 200  # N over the stance phase: 1 ms steps at T_s = 0.2 s (PROPOSED; converged, see tests)

# d(chain qpos)/d(hip, knee, ankle) at fixed pitch: toe = -pitch + ankle - knee + hip (AnalysisModel.toe_angle).
_CHAIN_FROM_LEG = np.array([[1.0, -1.0, 1.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


class UnreachableError(ValueError):
    """The planned COG point cannot be reached by the leg with the toe fixed."""


def _task(model: AnalysisModel, q: np.ndarray, pitch: float) -> tuple[np.ndarray, np.ndarray]:
    """COG (x, z) from the toe and its Jacobian (2, 3) in leg angles (hip, knee, ankle), at fixed pitch."""
    model.set_state(model.to_chain(model.toe_angle(pitch, q), q))
    return model.cog(), model.task_jacobian()[:2] @ _CHAIN_FROM_LEG


def solve_posture(
    model: AnalysisModel,
    cog: np.ndarray,
    pitch: float,
    guess: np.ndarray,
    reference: np.ndarray,
    foot_angle: float | None = None,
    tol: float = 1e-12,
    max_iter: int = 100,
) -> np.ndarray:
    """Leg angles (hip, knee, ankle) that put the COG at ``cog`` (x, z from the toe, m) with torso ``pitch``.

    With ``foot_angle`` None: among the one-parameter family of solutions, the one nearest ``reference``:
    ``min |q - reference|^2 s.t. cog(q) = cog``, by Newton's method on its optimality (KKT) conditions, the
    constraint curvature taken by central differences of the Jacobian (quadratic convergence). With
    ``foot_angle`` (rad, heel up positive: the foot's rotation about world +y) the foot inclination is a third
    constraint and the solution is the unique one near ``guess`` (Newton). Raises ``UnreachableError``.
    """
    q = np.array(guess, dtype=float)
    reference = np.asarray(reference, dtype=float)
    lam = None
    for _ in range(max_iter):
        c, jac = _task(model, q, pitch)
        err = c - cog
        if foot_angle is not None:
            err = np.append(err, model.toe_angle(pitch, q) - foot_angle)
            jac = np.vstack([jac, _CHAIN_FROM_LEG[0]])
        if np.linalg.svd(jac, compute_uv=False)[-1] < 1e-4:
            break  # singular: the leg is straight, the point is at or beyond its reach
        if foot_angle is not None:
            if np.linalg.norm(err) < tol:
                return q
            step = -np.linalg.solve(jac, err)
        else:
            grad = q - reference
            if lam is None:  # multipliers that best satisfy stationarity at the start
                lam = -np.linalg.lstsq(jac.T, grad, rcond=None)[0]
            stationarity = grad + jac.T @ lam
            if np.linalg.norm(err) < tol and np.linalg.norm(stationarity) < tol:
                return q
            eps = 1e-6
            curvature = np.zeros((3, 3))  # d(J^T lam)/dq
            for k in range(3):
                dq = np.zeros(3)
                dq[k] = eps
                jp = _task(model, q + dq, pitch)[1]
                jm = _task(model, q - dq, pitch)[1]
                curvature[:, k] = (jp - jm).T @ lam / (2.0 * eps)
            kkt = np.block([[np.eye(3) + curvature, jac.T], [jac, np.zeros((2, 2))]])
            delta = -np.linalg.solve(kkt, np.concatenate([stationarity, err]))
            step, lam = delta[:3], lam + delta[3:]
        scale = min(1.0, 0.3 / max(1e-12, float(np.abs(step).max())))  # at most 0.3 rad per step
        q = q + scale * step
    reach = model.geometry.reach
    raise UnreachableError(
        f"the leg cannot put the COG at x={cog[0]:+.3f} m, z={cog[1]:.3f} m from the toe with the torso pitched "
        f"{np.rad2deg(pitch):.1f} deg (leg reach {reach:.3f} m, hip-to-toe at the last try "
        f"{np.linalg.norm(model.points()['hip'] - model.points()['toe']):.3f} m): lower the touchdown height, "
        f"shorten the stance shift or lengthen the leg"
    )


@dataclass(frozen=True)
class StanceKinematics:
    """Joint trajectory of one stance phase, N + 1 samples over [0, T_s].

    ``leg`` (N+1, 3) hip, knee, ankle (rad, + = extension); ``chain`` (N+1, 4) the analysis model's qpos
    (toe, ankle, knee, hip); ``*_vel`` and ``*_acc`` their numerical first and second derivatives (rad/s,
    rad/s^2); ``time`` (N+1,) s from touchdown; ``cog_*`` the planned COG (x, z) from the toe.
    """

    time: np.ndarray
    step: float
    pitch: float
    leg: np.ndarray
    leg_vel: np.ndarray
    leg_acc: np.ndarray
    chain: np.ndarray
    chain_vel: np.ndarray
    chain_acc: np.ndarray
    cog_pos: np.ndarray
    cog_vel: np.ndarray
    cog_acc: np.ndarray

    @property
    def divisions(self) -> int:
        return len(self.time) - 1


# Finite-difference stencils (coefficients times samples, divided by step or step^2), second and fourth order.
_STENCILS = {
    2: {
        "v_mid": ([-0.5, 0.0, 0.5], 1),
        "a_mid": ([1.0, -2.0, 1.0], 1),
        "v_end": [([-1.5, 2.0, -0.5], 0)],
        "a_end": [([2.0, -5.0, 4.0, -1.0], 0)],
    },
    4: {
        "v_mid": (np.array([1.0, -8.0, 0.0, 8.0, -1.0]) / 12.0, 2),
        "a_mid": (np.array([-1.0, 16.0, -30.0, 16.0, -1.0]) / 12.0, 2),
        # one-sided at the first sample and shifted at the second (mirrored at the other end)
        "v_end": [
            (np.array([-25.0, 48.0, -36.0, 16.0, -3.0]) / 12.0, 0),
            (np.array([-3.0, -10.0, 18.0, -6.0, 1.0]) / 12.0, 1),
        ],
        "a_end": [
            (np.array([45.0, -154.0, 214.0, -156.0, 61.0, -10.0]) / 12.0, 0),
            (np.array([10.0, -15.0, -4.0, 14.0, -6.0, 1.0]) / 12.0, 1),
        ],
    },
}
DEFAULT_ORDER = 4  # PROPOSED: see ``differentiate``


def differentiate(samples: np.ndarray, step: float, order: int = DEFAULT_ORDER) -> tuple[np.ndarray, np.ndarray]:
    """First and second time derivative of (M, ...) samples spaced ``step`` s, to ``order`` 2 or 4.

    Central differences inside; one-sided (and, for order 4, shifted) stencils of the same order at the ends,
    so that no sample from outside the stance is needed. Fourth order is the default (PROPOSED): the open-loop
    forward check of the inverse dynamics amplifies torque errors (a compressed three-link leg driven by fixed
    torques is unstable), and fourth-order differences make those errors ~100x smaller at the same N. The paper
    does not say which differences it used.
    """
    if order not in _STENCILS:
        raise ValueError(f"differentiation order must be 2 or 4, got {order!r}")
    q = np.asarray(samples, dtype=float)
    st = _STENCILS[order]
    need = max(len(c) for c, _ in st["a_end"])
    if len(q) < need + 1:
        raise ValueError(f"need at least {need + 1} samples to differentiate to order {order}, got {len(q)}")
    vel = np.empty_like(q)
    acc = np.empty_like(q)
    for out, (coef, half), scale in ((vel, st["v_mid"], step), (acc, st["a_mid"], step**2)):
        n = len(q) - 2 * half
        out[half : len(q) - half] = sum(c * q[k : k + n] for k, c in enumerate(coef) if c != 0.0) / scale
    for out, key, scale, sign in ((vel, "v_end", step, -1.0), (acc, "a_end", step**2, 1.0)):
        for coef, at in st[key]:
            coef = np.asarray(coef)
            out[at] = np.tensordot(coef, q[: len(coef)], 1) / scale
            # mirrored end: reversed samples; a first derivative changes sign under time reversal
            out[len(q) - 1 - at] = sign * np.tensordot(coef, q[::-1][: len(coef)], 1) / scale
    return vel, acc


def stance_kinematics(
    model: AnalysisModel,
    gait: Gait,
    divisions: int = DEFAULT_DIVISIONS,
    pitch: float = DEFAULT_PITCH,
    reference=REFERENCE_POSTURE,
    order: int = DEFAULT_ORDER,
    foot_angle: float | None = DEFAULT_FOOT_ANGLE,
) -> StanceKinematics:
    """Solve the IK at the N + 1 instants of the stance phase and differentiate numerically.

    ``foot_angle`` (rad, heel up) fixes the mid-stance posture, which is then the reference of every other
    instant; None uses ``reference`` (hip, knee, ankle) as the reference directly.
    """
    if not (isinstance(divisions, (int, np.integer)) and divisions >= 4):
        raise ValueError(f"the number of divisions must be an integer >= 4, got {divisions!r}")
    if not np.isfinite(pitch) or abs(pitch) >= np.pi / 2:
        raise ValueError(f"torso pitch must be within (-90, 90) deg, got {np.rad2deg(pitch)} deg")
    h = gait.stance_time / divisions
    time = np.arange(divisions + 1) * h
    pos, vel, acc = gait.stance_cog(time)
    reference = np.asarray(reference, dtype=float)
    if foot_angle is not None:
        if not (np.isfinite(foot_angle) and abs(foot_angle) < np.pi / 2):
            raise ValueError(f"foot angle must be within (-90, 90) deg, got {np.rad2deg(foot_angle)} deg")
        mid_cog, _, _ = gait.stance_cog(gait.stance_time / 2.0)
        reference = solve_posture(model, mid_cog, pitch, reference, reference, foot_angle)
    # March from the middle outwards so that every solve starts next to its answer.
    leg = np.zeros((len(time), 3))
    mid = len(time) // 2
    leg[mid] = solve_posture(model, pos[mid], pitch, reference, reference)
    for sweep in (range(mid + 1, len(time)), range(mid - 1, -1, -1)):
        guess = leg[mid]
        for i in sweep:
            guess = leg[i] = solve_posture(model, pos[i], pitch, guess, reference)
    chain = np.array([model.to_chain(model.toe_angle(pitch, q), q) for q in leg])
    leg_vel, leg_acc = differentiate(leg, h, order)
    chain_vel, chain_acc = differentiate(chain, h, order)
    return StanceKinematics(
        time=time,
        step=h,
        pitch=float(pitch),
        leg=leg,
        leg_vel=leg_vel,
        leg_acc=leg_acc,
        chain=chain,
        chain_vel=chain_vel,
        chain_acc=chain_acc,
        cog_pos=pos,
        cog_vel=vel,
        cog_acc=acc,
    )


@dataclass(frozen=True)
class Convergence:
    """How much the derivatives moved when the number of divisions doubled (relative to their largest value)."""

    divisions: int
    velocity_change: float
    acceleration_change: float
    tolerance: float

    @property
    def converged(self) -> bool:
        return max(self.velocity_change, self.acceleration_change) <= self.tolerance


def differentiation_change(coarse: StanceKinematics, fine: StanceKinematics) -> tuple[float, float]:
    """Largest change of joint velocity and acceleration between N and 2N divisions, at the shared instants."""
    if fine.divisions != 2 * coarse.divisions:
        raise ValueError("the fine trajectory must have twice the divisions of the coarse one")
    dv = np.abs(fine.leg_vel[::2] - coarse.leg_vel).max() / max(1e-12, np.abs(fine.leg_vel).max())
    da = np.abs(fine.leg_acc[::2] - coarse.leg_acc).max() / max(1e-12, np.abs(fine.leg_acc).max())
    return float(dv), float(da)


def differentiate_converged(
    model: AnalysisModel,
    gait: Gait,
    divisions: int = DEFAULT_DIVISIONS,
    pitch: float = DEFAULT_PITCH,
    reference=REFERENCE_POSTURE,
    order: int = DEFAULT_ORDER,
    foot_angle: float | None = DEFAULT_FOOT_ANGLE,
    tolerance: float = 1e-3,
) -> tuple[StanceKinematics, Convergence]:
    """``stance_kinematics`` with N divisions, and its convergence check against 2N."""
    coarse = stance_kinematics(model, gait, divisions, pitch, reference, order, foot_angle)
    fine = stance_kinematics(model, gait, 2 * divisions, pitch, reference, order, foot_angle)
    dv, da = differentiation_change(coarse, fine)
    return coarse, Convergence(divisions, dv, da, tolerance)
