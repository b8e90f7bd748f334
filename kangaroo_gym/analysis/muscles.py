"""Step 4: muscle (wire) tensions by the QP at every instant, and muscle speeds ([P] §III-B, eq. 3-4).

    minimize ||f||^2   s.t.   tau = -G^T f,   0 <= f <= f_max

solved by the project's ``TensionAllocator`` (daqp, with a bounded least-squares fallback that is reported as an
infeasible instant). The muscle speeds are the numerical time derivative of the wire lengths L(q(t)), as in the
paper; G q̇ gives the same to the differentiation error (tested).

The QP is solved twice per instant: with the cap ``f_max`` (default the module's 500 N), as the robot would, and
with no practical cap (``UNCAPPED_N``), which gives the tensions the motion *requires*: the paper's design output
(the module is then chosen to deliver them). The capped tensions of an infeasible instant are the bounded
least-squares answer, i.e. pinned at the cap, which says only that the cap is too low.

Module limits (``wire_module``): a tension above ``f_max`` makes the capped QP infeasible;
the speed-dependent limit ``tension_limit(shortening speed)`` (500 N up to 3.5 m/s of shortening, 0 at the 4.0
m/s no-load speed) is checked on the QP's tensions afterwards. Mechanical power is tension times shortening speed:
positive when the module winds in under load (it works), negative when the wire is pulled out under tension (it
brakes).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import wire_module
from ..allocation import TensionAllocator
from .dynamics import StanceDynamics
from .kinematics import DEFAULT_ORDER, StanceKinematics, differentiate

SPEED_LIMIT_SLACK = 1e-6  # N: a tension this close to the speed limit still counts as within it
UNCAPPED_N = 1e6  # N: upper bound of the "required tension" QP, far above any wire's need


@dataclass(frozen=True)
class MuscleTrajectories:
    """Per-instant results of one arrangement over the stance samples; arrays (N+1, n_wires) unless noted."""

    arrangement: str
    description: str
    wire_names: tuple[str, ...]
    time: np.ndarray  #: (N+1,) s
    f_max: float  #: N, the QP's upper bound
    tension: np.ndarray  #: N
    qp_feasible: np.ndarray  #: (N+1,) bool: tau = -G^T f reached within 0 <= f <= f_max
    torque_residual: np.ndarray  #: (N+1,) N m, ||tau + G^T f||
    jacobian: np.ndarray  #: (N+1, n_wires, 3) G = dL/dq, columns hip, knee, ankle
    length: np.ndarray  #: m
    velocity: np.ndarray  #: m/s, + = the wire lengthens (numerical derivative of ``length``)
    speed_limit: np.ndarray  #: N, wire_module.tension_limit(shortening speed)
    required_tension: np.ndarray  #: N, the QP's answer without the cap
    reachable: np.ndarray  #: (N+1,) bool: the torques can be produced by pulling at all (uncapped QP feasible)

    @property
    def shortening_speed(self) -> np.ndarray:
        return -self.velocity

    @property
    def power(self) -> np.ndarray:
        """W, tension x shortening speed: + the module does work on the leg."""
        return self.tension * self.shortening_speed

    @property
    def required_power(self) -> np.ndarray:
        """W, required tension x shortening speed."""
        return self.required_tension * self.shortening_speed

    @property
    def within_speed_limit(self) -> np.ndarray:
        return self.tension <= self.speed_limit + SPEED_LIMIT_SLACK

    @property
    def feasible(self) -> bool:
        """Every instant: the QP reached the torques within [0, f_max] and every tension is within its speed limit."""
        return bool(self.qp_feasible.all() and self.within_speed_limit.all())


def muscle_trajectories(
    arrangement,
    kin: StanceKinematics,
    dyn: StanceDynamics,
    f_max: float = wire_module.MAX_TENSION,
    order: int = DEFAULT_ORDER,
) -> MuscleTrajectories:
    """Tensions, lengths and speeds of one arrangement along the stance."""
    if not (np.isfinite(f_max) and f_max > 0.0):
        raise ValueError(f"f_max must be a positive number of newtons, got {f_max}")
    n_wires = len(arrangement.wire_names)
    allocator = TensionAllocator(n_wires, 0.0, f_max)
    uncapped = TensionAllocator(n_wires, 0.0, max(UNCAPPED_N, f_max))
    n = len(kin.time)
    tension = np.zeros((n, n_wires))
    required = np.zeros((n, n_wires))
    feasible = np.zeros(n, dtype=bool)
    reachable = np.zeros(n, dtype=bool)
    residual = np.zeros(n)
    jac = np.zeros((n, n_wires, 3))
    for i in range(n):
        jac[i] = arrangement.jacobian(kin.leg[i])
        alloc = allocator.solve(jac[i], dyn.torque[i])
        tension[i], feasible[i], residual[i] = alloc.tensions, alloc.feasible, alloc.residual
        if alloc.feasible:
            required[i], reachable[i] = alloc.tensions, True
        else:
            need = uncapped.solve(jac[i], dyn.torque[i])
            required[i], reachable[i] = need.tensions, need.feasible
    length = arrangement.lengths(kin.leg)
    velocity, _ = differentiate(length, kin.step, order)
    limit = wire_module.tension_limit(-velocity)
    return MuscleTrajectories(
        arrangement.name,
        arrangement.description,
        tuple(arrangement.wire_names),
        kin.time,
        float(f_max),
        tension,
        feasible,
        residual,
        jac,
        length,
        velocity,
        limit,
        required,
        reachable,
    )


def spanning_margin(G: np.ndarray) -> float:
    """Smallest component of the unit null vector of G^T (4 wires, 3 joints), its sign chosen to sum positive.

    > 0: the wires positively span joint-torque space, every torque can be produced by pulling; the closer to 0,
    the larger the tensions some torque needs. The criterion of envs_assets/tools/route_wires.py.
    """
    null = np.linalg.svd(np.asarray(G).T)[2][-1]
    null = null * np.sign(null.sum())
    return float(null.min() / np.linalg.norm(null))


def _nanmax(x: np.ndarray) -> float | None:
    """Largest finite value, or None when there is none."""
    finite = x[np.isfinite(x)]
    return float(finite.max()) if finite.size else None


def _integral(y: np.ndarray, t: np.ndarray) -> float:
    """Trapezoidal integral (numpy 1.26 has no ``trapezoid``)."""
    return float(np.sum((y[1:] + y[:-1]) * np.diff(t)) / 2.0)


def _ranges(mask: np.ndarray, time: np.ndarray) -> list[list[float]]:
    """[[t_start, t_end], ...] (s) of the runs where ``mask`` is True."""
    out = []
    idx = np.flatnonzero(mask)
    if idx.size:
        breaks = np.flatnonzero(np.diff(idx) > 1)
        starts = np.concatenate([[idx[0]], idx[breaks + 1]])
        ends = np.concatenate([idx[breaks], [idx[-1]]])
        out = [[float(time[a]), float(time[b])] for a, b in zip(starts, ends)]
    return out


def summarize(result: MuscleTrajectories) -> dict:
    """Per-muscle peaks and the feasibility of one arrangement, JSON-ready (SI units in the key names)."""
    muscles = []
    power = result.power
    # Required tensions only where pulling can produce the torques at all (elsewhere no tension can).
    required = np.where(result.reachable[:, None], result.required_tension, np.nan)
    required_power = required * result.shortening_speed
    for j, name in enumerate(result.wire_names):
        f = result.tension[:, j]
        v = result.velocity[:, j]
        k = int(np.argmax(f))
        muscles.append(
            {
                "name": name,
                "peak_tension_N": float(f.max()),
                "peak_tension_time_s": float(result.time[k]),
                "required_peak_tension_N": _nanmax(required[:, j]),
                "peak_speed_m_s": float(np.abs(v).max()),
                "peak_shortening_speed_m_s": float(max(0.0, (-v).max())),
                "peak_power_W": float(max(0.0, power[:, j].max())),
                "peak_braking_power_W": float(max(0.0, (-power[:, j]).max())),
                "required_peak_power_W": _nanmax(np.clip(required_power[:, j], 0.0, None)),
                "positive_work_J": _integral(np.clip(power[:, j], 0.0, None), result.time),
                "min_speed_limit_margin_N": float((result.speed_limit[:, j] - f).min()),
                "within_speed_limit": bool(result.within_speed_limit[:, j].all()),
            }
        )
    infeasible = ~result.qp_feasible
    return {
        "description": result.description,
        "f_max_N": result.f_max,
        "feasible": result.feasible,
        "qp_infeasible_instants": int(infeasible.sum()),
        "qp_infeasible_time_ranges_s": _ranges(infeasible, result.time),
        "max_torque_residual_Nm": float(result.torque_residual.max()),
        "unreachable_instants": int((~result.reachable).sum()),
        "min_spanning_margin": min(spanning_margin(G) for G in result.jacobian)
        if len(result.wire_names) == 4
        else None,
        "speed_limited_instants": int((~result.within_speed_limit).any(axis=1).sum()),
        "muscles": muscles,
    }
