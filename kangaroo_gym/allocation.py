"""Joint torques to wire tensions: the paper's QP ([P] §III-B, eq. 3-4).

    minimize ||f||^2   subject to   tau = -G^T f,   f_min <= f <= f_max

with ``G = dL/dq`` the wire-length Jacobian (wires x joints). Solved by daqp (a dense dual active-set solver,
called directly: about 7 us for one leg's 4 wires) or by any other qpsolvers backend (``solver``). daqp goes
through qpsolvers too when asked for by another name; directly it gets the very arrays qpsolvers would build for
it (the same answers, bit for bit, tests/test_allocation.py) without qpsolvers' ~25 us of Python per call
(qpsolvers 4.13; it was ~9 us with the package versions of 2026-12-13, the baseline controller's hot path).

When ``tau`` cannot be produced within the bounds, no backend returns a usable answer (qpsolvers gives None, some
backends leave a meaningless x behind), so the allocator checks every answer itself and falls back to the bounded
least-squares problem ``min ||G^T f + tau||^2 + eps ||f||^2, f_min <= f <= f_max``, which always has one, and says
so in ``Allocation.feasible``. It never returns a tension outside the bounds. ``solve(..., metric=M)`` measures that
fallback's torque error through ``M`` instead, ``min ||M (G^T f + tau)||^2 + eps ||f||^2``: which torque errors
matter more (e.g. the joint torques written as the forces they put on the ground, RaibertHopper's "cone" priority).

Optionally (``reference``, off by default) the objective becomes ``||f - f_ref||^2``: the tensions closest to a
reference tension that produce ``tau``. Why it exists: for wires that positively span joint space (a strictly
positive null vector n of G^T) the paper's min-norm QP leaves at least one wire on its lower bound at every instant
(KKT: with no bound active, f = G lambda, so n.f = 0, impossible for f > 0), so "every wire contributing" is out of
its reach whatever the routing; with a reference above the lower bound, f - f_ref = G lambda gives n.f = n.f_ref > 0
and every wire can stay clear of its bound. The reference shifts the co-contraction, not the torque: tau is met
exactly in both cases.

One leg (4 wires, 3 joints) also has a closed form (``solver="closed-form"``, what the baseline controllers use:
their hot path calls it twice per control step, and daqp's ~7 us plus its Python are a good part of a step): when
G has full rank 3 the tensions that give tau form a line ``f = f_p + t n`` (n spanning the null space of G^T),
the bounds cut an interval of t out of it, and the optimum is the unconstrained minimiser
``t* = n.(f_ref - f_p) / n.n`` clipped to that interval; an empty interval means tau is out of reach (the same
least-squares fallback follows). It is the QP's answer to ~1e-12 N (tests/test_allocation.py compares it with daqp
on random problems); for a (nearly) rank-deficient G, whose null space is larger, and for any other shape, daqp
answers instead.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from ctypes import c_int
from typing import NamedTuple

import daqp
import numpy as np
import qpsolvers

from .wire_module import PAPER_MAX_TENSION


class Allocation(NamedTuple):
    """Result of one torque-to-tension allocation."""

    tensions: np.ndarray  #: (n_wires,) N, within [f_min, f_max]
    feasible: bool  #: True when tau = -G^T f holds (within ``tolerance``); False: bounded least squares
    residual: float  #: ||tau + G^T f|| (N m): the torque that could not be produced


class TensionAllocator:
    """The torque-to-tension QP for a fixed number of wires.

    Args:
        n_wires: number of wires (columns of ``-G.T``).
        f_min, f_max: tension bounds (N), scalars or (n_wires,) arrays. The paper uses 0 and the experiment's cap
            (145 N, 190 N, 450 N or the module's 500 N).
        solver: qpsolvers backend name (``qpsolvers.available_solvers``); daqp by default, which is called
            directly (``"qpsolvers:daqp"``: through qpsolvers, the same answers, for comparison).
            ``"closed-form"``: the closed form for 4 wires and 3 joints (module docstring), daqp (direct) for
            any other shape and for a rank-deficient G; the same answers as daqp to ~1e-12 N, not bit for bit.
        tolerance: largest torque residual (N m) for an answer to count as exact.
        regularization: the eps of the least-squares fallback, which makes its answer unique.
        reference: None (the paper's ``min ||f||^2``) or a reference tension f_ref (N, scalar or (n_wires,), within
            the bounds): minimize ``||f - f_ref||^2`` instead (see the module docstring).
    """

    def __init__(
        self,
        n_wires: int,
        f_min: float | np.ndarray = 0.0,
        f_max: float | np.ndarray = PAPER_MAX_TENSION,
        solver: str = "daqp",
        tolerance: float = 1e-6,
        regularization: float = 1e-8,
        reference: float | np.ndarray | None = None,
    ):
        self._closed_form = solver == "closed-form"
        backend = "daqp" if self._closed_form else solver.removeprefix("qpsolvers:")
        if backend not in qpsolvers.available_solvers:
            raise ValueError(
                f"unknown or uninstalled QP solver {solver!r}; available: {qpsolvers.available_solvers} "
                f"or 'closed-form'"
            )
        # daqp's own entry point, without qpsolvers' per-call Python (also the closed form's backup)
        self._direct = solver in ("daqp", "closed-form")
        self.n_wires = int(n_wires)
        self._closed_form &= self.n_wires == 4  # one leg's wires (and, per call, 3 joints)
        self.f_min = np.broadcast_to(np.asarray(f_min, dtype=float), (self.n_wires,)).copy()
        self.f_max = np.broadcast_to(np.asarray(f_max, dtype=float), (self.n_wires,)).copy()
        if not (np.all(np.isfinite(self.f_min)) and np.all(np.isfinite(self.f_max))):
            raise ValueError("tension bounds must be finite")
        if np.any(self.f_min < 0.0) or np.any(self.f_min > self.f_max):
            raise ValueError(f"need 0 <= f_min <= f_max, got f_min={self.f_min}, f_max={self.f_max}")
        self.solver = solver
        self._backend = backend
        self.tolerance = float(tolerance)
        self.regularization = float(regularization)
        if reference is None:
            self.reference = None
        else:
            ref = np.asarray(reference, dtype=float)
            if ref.ndim > 1 or (ref.ndim == 1 and ref.shape != (self.n_wires,)):
                raise ValueError(f"reference must be a scalar or have shape ({self.n_wires},), got {ref.shape}")
            self.reference = np.broadcast_to(ref, (self.n_wires,)).copy()
            if not np.all(np.isfinite(self.reference)):
                raise ValueError("reference tension must be finite (got NaN or inf)")
            if np.any(self.reference < self.f_min) or np.any(self.reference > self.f_max):
                raise ValueError(f"reference tension {self.reference} must lie within [f_min, f_max]")
        self._eye = np.eye(self.n_wires)
        # q of qpsolvers' 1/2 x'Px + q'x: 0 for min ||f||^2, -f_ref for min ||f - f_ref||^2
        self._q = np.zeros(self.n_wires) if self.reference is None else -self.reference
        self._eps_eye, self._eps_q = self.regularization * self._eye, self.regularization * self._q
        self._problems: dict[int, qpsolvers.Problem] = {}
        # daqp's arrays per joint count (daqp_arrays)
        self._daqp: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}
        n = self.n_wires
        self._box = (np.zeros((0, n)), self.f_max.copy(), self.f_min.copy(), np.zeros(n, dtype=c_int))
        # the closed form's data as Python floats (it works on scalars: numpy's per-call cost on 4-vectors is larger
        # than the arithmetic)
        self._bounds = list(zip(self.f_min.tolist(), self.f_max.tolist()))
        self._reference = [0.0] * n if self.reference is None else self.reference.tolist()

    def solve(
        self, G: np.ndarray, tau: np.ndarray, metric: np.ndarray | Callable[[], np.ndarray] | None = None
    ) -> Allocation:
        """Tensions for joint torques ``tau`` (n_joints,) given ``G = dL/dq`` (n_wires x n_joints); ``metric``
        (m x n_joints), if given, weighs the least-squares fallback's torque error (module docstring); it may be a
        function returning that matrix, then called only when the fallback runs (when building it costs)."""
        G = np.asarray(G, dtype=float)
        tau = np.asarray(tau, dtype=float)
        if G.ndim != 2 or G.shape[0] != self.n_wires:
            raise ValueError(f"G must be (n_wires={self.n_wires}, n_joints), got shape {G.shape}")
        if tau.shape != (G.shape[1],):
            raise ValueError(f"tau must have shape ({G.shape[1]},) to match G, got {tau.shape}")
        f, feasible, residual = self._solve(G.tolist(), G, tau.tolist(), tau, metric, True)
        return Allocation(np.array(f) if isinstance(f, list) else f, feasible, residual)

    def solve_lists(
        self, rows: list, tau: list, metric: np.ndarray | Callable[[], np.ndarray] | None = None
    ) -> tuple[list[float], bool]:
        """``solve`` for G given as rows of floats (n_wires lists of n_joints) and tau as floats: (tensions as
        floats, feasible), the same tensions without the arrays, their checks and the residual (the controllers'
        hot path: one leg's G is read from the sparse tendon Jacobian as floats, and most answers are the closed
        form's floats)."""
        f, feasible, _ = self._solve(rows, None, tau, None, metric, False)
        return (f if isinstance(f, list) else f.tolist()), feasible

    def _solve(
        self, rows: list, G: np.ndarray | None, t: list, tau: np.ndarray | None, metric, want_residual: bool
    ) -> tuple[list[float] | np.ndarray, bool, float]:
        """``solve``'s answer (tensions, feasible, residual; the residual only with ``want_residual``) from G and tau
        as floats (``rows``, ``t``) and, when at hand, as arrays (else built when needed)."""
        tau_norm = math.hypot(*t)  # also the scale of the tolerance below (hypot: 1 us less than tau @ tau)
        if not math.isfinite(tau_norm * tau_norm):  # any NaN or inf (or |tau| > 1e154) in tau
            raise ValueError("tau must be finite (got NaN or inf)")
        # A NaN or inf in G makes the answer's residual NaN or inf, never within the tolerance, so G is checked on
        # the fallback path only (2 us saved per call on the fast path).
        tolerance = self.tolerance * (tau_norm if tau_norm > 1.0 else 1.0)
        closed = self._solve_closed_form(rows, t) if self._closed_form and len(t) == 3 else None
        if closed is not None and closed[1] <= tolerance:
            return closed[0], True, closed[1]
        if closed is not None:
            # Out of reach (the closed form is exact). G is finite: it passed the closed form's rank test, which NaN
            # and inf fail. The fallback gets -G^T as the daqp path below leaves it (np.negative's floats).
            (x0, y0, z0), (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = rows
            A = np.array([[-x0, -x1, -x2, -x3], [-y0, -y1, -y2, -y3], [-z0, -z1, -z2, -z3]], dtype=float)
            tau = np.array(t, dtype=float) if tau is None else tau
        else:
            if G is None:
                G, tau = np.array(rows, dtype=float), np.array(t, dtype=float)
            f, A = self._solve_qp(G, tau)
            if f is not None:
                # a fresh array per solve: clipped in place
                np.minimum(np.maximum(f, self.f_min, out=f), self.f_max, out=f)
                r = A @ f
                r -= tau
                residual = math.sqrt(r @ r)
                if residual <= tolerance:
                    return f, True, residual
            g = G.ravel()
            if not math.isfinite(float(g @ g)):
                raise ValueError("G must be finite (got NaN or inf)")
        # The fallback (A and tau are not kept: no copies needed)
        if metric is None:
            f = self._box_least_squares(A, tau)
        else:
            if callable(metric):
                metric = metric()
            M = np.asarray(metric, dtype=float)
            if M.ndim != 2 or M.shape[1] != tau.shape[0]:
                raise ValueError(f"metric must have shape (m, {tau.shape[0]}) to match tau, got {M.shape}")
            if not np.isfinite(M).all():
                raise ValueError("metric must be finite (got NaN or inf)")
            f = self._box_least_squares(M @ A, M @ tau)
        return f, False, (_distance(A @ np.array(f), tau) if want_residual else math.nan)

    def _solve_qp(self, G: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray | None, np.ndarray]:
        """The backend's answer to the QP (None when it finds none) and the -G^T it was given (A)."""
        if self._direct:
            A, upper, lower, sense = self.daqp_arrays(tau.shape[0])
            np.negative(G.T, out=A)
            upper[self.n_wires :] = tau
            f, _, exitflag, _ = daqp.solve(self._eye, self._q, A, upper, lower, sense)
            return (f if exitflag > 0 else None), A
        # One qpsolvers Problem per joint count, reused: its equality rows are overwritten in place, which saves
        # building and checking a new Problem per call.
        problem = self._problems.get(tau.shape[0])
        if problem is None:
            problem = self._problems[tau.shape[0]] = qpsolvers.Problem(
                self._eye,
                self._q,
                A=np.zeros((tau.shape[0], self.n_wires)),
                b=np.zeros(tau.shape[0]),
                lb=self.f_min,
                ub=self.f_max,
            )
        np.negative(G.T, out=problem.A)
        problem.b[:] = tau
        solution = qpsolvers.solve_problem(problem, solver=self._backend)
        return (solution.x if solution.found else None), problem.A

    def _solve_closed_form(self, rows: list, tau: list) -> tuple[list[float], float] | None:
        """The one-leg QP (4 wires, 3 joints) in closed form: (tensions, residual), the tensions within the bounds;
        None when G is (nearly) rank-deficient or not finite (then daqp answers). When tau is out of reach the
        tensions are those of the line's point in the middle of the bounds' gap, clipped: their residual fails the
        caller's tolerance unless the gap is a rounding error wide (where daqp, too, answers within it).

        Written out in plain floats: on 4-vectors each numpy operation, and even each Python function call or
        builtin min / max, costs more than its arithmetic (this is ~2 us where numpy takes ~25 us)."""
        (x0, y0, z0), (x1, y1, z1), (x2, y2, z2), (x3, y3, z3) = rows
        t0, t1, t2 = tau
        b0, b1, b2 = -t0, -t1, -t2  # sum_i f_i g_i = b (g_i: the rows of G): tau = -G^T f
        # n_i = (-1)^i det(G without row i), from g0 x g1 and g2 x g3: sum_i n_i g_i = 0, so n spans the null space
        # of G^T when G has rank 3
        u, v, w = y2 * z3 - z2 * y3, z2 * x3 - x2 * z3, x2 * y3 - y2 * x3
        n = [x1 * u + y1 * v + z1 * w, -(x0 * u + y0 * v + z0 * w)]
        u, v, w = y0 * z1 - z0 * y1, z0 * x1 - x0 * z1, x0 * y1 - y0 * x1
        n += [x3 * u + y3 * v + z3 * w, -(x2 * u + y2 * v + z2 * w)]
        size = [abs(n[0]), abs(n[1]), abs(n[2]), abs(n[3])]
        k = size.index(max(size))
        # A particular solution with f_k = 0, k the largest |n_k| (the best-conditioned 3 x 3 system): Cramer's
        # rule on the other wires p < q < r, whose determinant is (-1)^k n_k.
        p, q, r = _OTHER_WIRES[k]
        (xp, yp, zp), (xq, yq, zq), (xr, yr, zr) = rows[p], rows[q], rows[r]
        # Hadamard: |det(g_p, g_q, g_r)| <= |g_p| |g_q| |g_r|; far below it G is rank-deficient (its null space
        # 2-D or more) or nearly so. A NaN or inf in G fails the test too.
        if not size[k] * size[k] > 1e-18 * (
            (xp * xp + yp * yp + zp * zp) * (xq * xq + yq * yq + zq * zq) * (xr * xr + yr * yr + zr * zr)
        ):
            return None
        det = n[k] if k % 2 == 0 else -n[k]
        f = [0.0, 0.0, 0.0, 0.0]
        f[p] = (b0 * (yq * zr - zq * yr) + b1 * (zq * xr - xq * zr) + b2 * (xq * yr - yq * xr)) / det
        f[q] = (b0 * (yr * zp - zr * yp) + b1 * (zr * xp - xr * zp) + b2 * (xr * yp - yr * xp)) / det
        f[r] = (b0 * (yp * zq - zp * yq) + b1 * (zp * xq - xp * zq) + b2 * (xp * yq - yp * xq)) / det
        # Every answer is f + t n: the bounds give an interval [lo, hi] of t, the objective ||f - f_ref||^2 its
        # minimiser t* = n.(f_ref - f) / n.n.
        lo, hi = -math.inf, math.inf
        for fi, ni, (f_min, f_max) in zip(f, n, self._bounds):
            if ni > 0.0:
                a, c = (f_min - fi) / ni, (f_max - fi) / ni
            elif ni < 0.0:
                a, c = (f_max - fi) / ni, (f_min - fi) / ni
            elif f_min <= fi <= f_max:
                continue
            else:  # this wire's tension is fixed by tau alone, and out of its bounds
                a, c = math.inf, -math.inf
            if a > lo:
                lo = a
            if c < hi:
                hi = c
        r0, r1, r2, r3 = self._reference
        n0, n1, n2, n3 = n
        t = ((r0 - f[0]) * n0 + (r1 - f[1]) * n1 + (r2 - f[2]) * n2 + (r3 - f[3]) * n3) / (
            n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3
        )
        if lo <= hi:
            t = lo if t < lo else hi if t > hi else t
        elif lo < math.inf and hi > -math.inf:
            t = 0.5 * (lo + hi)  # out of reach (or only just: see the docstring)
        (l0, h0), (l1, h1), (l2, h2), (l3, h3) = self._bounds
        f0, f1, f2, f3 = f[0] + t * n0, f[1] + t * n1, f[2] + t * n2, f[3] + t * n3
        f0 = l0 if f0 < l0 else h0 if f0 > h0 else f0  # rounding: never out of bounds
        f1 = l1 if f1 < l1 else h1 if f1 > h1 else f1
        f2 = l2 if f2 < l2 else h2 if f2 > h2 else f2
        f3 = l3 if f3 < l3 else h3 if f3 > h3 else f3
        e0 = f0 * x0 + f1 * x1 + f2 * x2 + f3 * x3 - b0  # G^T f + tau
        e1 = f0 * y0 + f1 * y1 + f2 * y2 + f3 * y3 - b1
        e2 = f0 * z0 + f1 * z1 + f2 * z2 + f3 * z3 - b2
        return [f0, f1, f2, f3], math.sqrt(e0 * e0 + e1 * e1 + e2 * e2)

    def daqp_arrays(self, n_joints: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """daqp's (A, upper, lower, sense) for ``n_joints`` equality rows, built once per joint count and reused:
        the box's rows, then the equality rows (sense 5, lower bound -1e30, their upper bound = tau), as qpsolvers'
        daqp interface builds them. ``solve`` overwrites A with -G^T and the equality bounds with tau."""
        arrays = self._daqp.get(n_joints)
        if arrays is None:
            n = self.n_wires
            sense = np.zeros(n + n_joints, dtype=c_int)
            sense[n:] = 5  # equality rows
            arrays = self._daqp[n_joints] = (
                np.zeros((n_joints, n)),
                np.concatenate([self.f_max, np.zeros(n_joints)]),
                np.concatenate([self.f_min, np.full(n_joints, -1e30)]),
                sense,
            )
        return arrays

    def _box_least_squares(self, A: np.ndarray, tau: np.ndarray) -> list[float]:
        """The fallback's tensions (floats): ``min ||A f - tau||^2 + eps ||f - f_ref||^2`` within the bounds."""
        # eps ||f||^2 or eps ||f - f_ref||^2; eps I and eps q built once (the same floats, fewer numpy calls)
        P = A.T @ A + self._eps_eye
        q = self._eps_q - A.T @ tau
        if self._direct:  # a box-constrained QP: daqp's arrays as qpsolvers builds them
            f, _, exitflag, _ = daqp.solve(P, q, *self._box)
            f = f if exitflag > 0 else None
        else:
            f = qpsolvers.solve_qp(P, q, lb=self.f_min, ub=self.f_max, solver=self._backend)
        if f is None:  # cannot happen for a strictly convex box QP; never return out-of-bounds values anyway
            f = np.linalg.lstsq(A, tau, rcond=None)[0]
        # np.minimum(np.maximum(f, f_min), f_max), on floats
        return [lo if x < lo else hi if x > hi else x for x, (lo, hi) in zip(f.tolist(), self._bounds)]


#: The other three wires of each wire k (in order): the rows of the 3 x 3 system with f_k = 0 (``_solve_closed_form``).
_OTHER_WIRES = ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2))


def _distance(x: np.ndarray, y: np.ndarray) -> float:
    """||x - y||, as np.linalg.norm computes it (the square root of the dot product), without its Python."""
    r = x - y
    return math.sqrt(r @ r)
