"""The torque-to-tension QP: optimality, bounds, infeasibility handling, bad input."""

import numpy as np
import pytest
from scipy.optimize import lsq_linear

from kangaroo_gym import robot
from kangaroo_gym.allocation import TensionAllocator
from kangaroo_gym.physics import KangarooPhysics

# A positively spanning leg G (wires x joints, m): the model's left leg at its home posture, rounded.
_G_SPANNING = -np.array([[0.077, 0.079, 0.0], [-0.020, 0.063, 0.0], [0.050, 0.024, 0.036], [-0.066, -0.066, -0.040]])


@pytest.fixture(scope="module")
def leg_G():
    p = KangarooPhysics(variant="planar")
    p.reset("home")
    return p.leg_moment_arm_matrix()[:4, :3]


def test_paper_jump_torques_are_feasible_under_the_145N_cap(leg_G):
    alloc = TensionAllocator(4, 0.0, 145.0).solve(leg_G, np.array([9.6, 19.2, 1.4]))  # [P] §VI-A
    assert alloc.feasible
    np.testing.assert_allclose(-leg_G.T @ alloc.tensions, [9.6, 19.2, 1.4], atol=1e-6)
    assert np.all(alloc.tensions <= 145.0) and np.all(alloc.tensions >= 0.0)


def _closed_form(G, tau, f_min, f_max, f_ref=0.0):
    """Independent reference: 3 equalities, 4 unknowns -> f = f_p + a n over the 1-D null space, a clamped
    (a minimizes ||f - f_ref||^2; f_ref = 0: the minimum-norm answer)."""
    A = -G.T
    f_p = np.linalg.pinv(A) @ tau
    n = np.linalg.svd(A)[2][-1]
    lo, hi = -np.inf, np.inf
    for fp_i, n_i in zip(f_p, n):
        if abs(n_i) < 1e-12:
            continue
        a, b = sorted(((f_min - fp_i) / n_i, (f_max - fp_i) / n_i))
        lo, hi = max(lo, a), min(hi, b)
    if lo > hi:
        return None
    return f_p + np.clip(-((f_p - f_ref) @ n) / (n @ n), lo, hi) * n


def test_solution_is_the_minimum_norm_one(leg_G):
    rng = np.random.default_rng(0)
    allocator = TensionAllocator(4, 0.0, 500.0)
    checked = 0
    for _ in range(80):
        tau = rng.uniform(-15.0, 15.0, 3)
        alloc = allocator.solve(leg_G, tau)
        ref = _closed_form(leg_G, tau, 0.0, 500.0)
        assert alloc.feasible == (ref is not None)
        if ref is not None:
            np.testing.assert_allclose(alloc.tensions, ref, atol=1e-5)
            checked += 1
    assert checked >= 20


def test_positive_spanning_leaves_one_wire_at_its_lower_bound(leg_G):
    """With a strictly positive null vector n, f* is orthogonal to n when unconstrained, so one f_i must be at 0."""
    alloc = TensionAllocator(4, 0.0, 500.0).solve(leg_G, np.array([5.0, 10.0, 1.0]))
    assert alloc.feasible and alloc.tensions.min() == pytest.approx(0.0, abs=1e-6)


def test_a_reference_tension_keeps_every_wire_off_its_bound_and_the_torque_exact(leg_G):
    """The option for "every wire contributing": min ||f - f_ref||^2 gives the closest answer to f_ref (checked in
    closed form), the same torque, and no wire on the lower bound where the min-norm QP leaves one there."""
    tau = np.array([9.6, 19.2, 1.4])  # [P] §VI-A
    plain = TensionAllocator(4, 10.0, 145.0).solve(leg_G, tau)
    assert plain.tensions.min() == pytest.approx(10.0, abs=1e-6)  # the theorem: one wire on its bound
    ref = TensionAllocator(4, 10.0, 145.0, reference=80.0).solve(leg_G, tau)
    assert ref.feasible
    np.testing.assert_allclose(-leg_G.T @ ref.tensions, tau, atol=1e-6)
    np.testing.assert_allclose(ref.tensions, _closed_form(leg_G, tau, 10.0, 145.0, 80.0), atol=1e-5)
    assert ref.tensions.min() > 10.0 + 1.0
    assert np.all(ref.tensions <= 145.0)
    # reference=0 with f_min=0 is the paper's QP
    rng = np.random.default_rng(3)
    for tau in rng.uniform(-10.0, 10.0, (10, 3)):
        a, b = TensionAllocator(4).solve(leg_G, tau), TensionAllocator(4, reference=0.0).solve(leg_G, tau)
        np.testing.assert_allclose(a.tensions, b.tensions, atol=1e-6)
    # the fallback keeps the bounds with a reference too
    far = TensionAllocator(4, 10.0, 145.0, reference=40.0).solve(leg_G, np.array([60.0, 80.0, 30.0]))
    assert not far.feasible and np.all(far.tensions >= 10.0) and np.all(far.tensions <= 145.0)


def test_unreachable_torque_returns_bounded_least_squares_and_says_so(leg_G):
    allocator = TensionAllocator(4, 10.0, 145.0)
    tau = np.array([60.0, 80.0, 30.0])  # far beyond what 145 N can give
    alloc = allocator.solve(leg_G, tau)
    assert not alloc.feasible
    assert np.all(alloc.tensions >= 10.0 - 1e-12) and np.all(alloc.tensions <= 145.0 + 1e-12)
    ref = lsq_linear(-leg_G.T, tau, bounds=(10.0, 145.0))
    assert alloc.residual == pytest.approx(np.linalg.norm(-leg_G.T @ ref.x - tau), rel=1e-4)
    assert alloc.residual > 1.0


def test_a_metric_weighs_the_least_squares_fallback_and_leaves_exact_answers_alone(leg_G):
    """``metric`` M: the fallback minimises ||M (-G^T f - tau)|| (lsq_linear on M A, M tau as the reference); a
    heavy weight on the first torque makes its error smaller than the unweighted answer's; an exact answer is the
    QP's whatever the metric."""
    allocator = TensionAllocator(4, 10.0, 145.0)
    tau = np.array([60.0, 80.0, 30.0])
    M = np.diag([20.0, 1.0, 1.0])
    plain, weighted = allocator.solve(leg_G, tau), allocator.solve(leg_G, tau, metric=M)
    assert not weighted.feasible
    assert np.all(weighted.tensions >= 10.0 - 1e-12) and np.all(weighted.tensions <= 145.0 + 1e-12)
    ref = lsq_linear(M @ -leg_G.T, M @ tau, bounds=(10.0, 145.0))
    np.testing.assert_allclose(-leg_G.T @ weighted.tensions, -leg_G.T @ ref.x, atol=1e-3)
    assert weighted.residual == pytest.approx(np.linalg.norm(-leg_G.T @ weighted.tensions - tau))
    error = lambda a: abs(float(-leg_G.T[0] @ a.tensions) - tau[0])  # noqa: E731
    assert error(weighted) < error(plain) - 1.0  # the heavily weighted torque is nearer its target...
    assert weighted.residual > plain.residual + 1.0  # ...at the cost of the others (plain minimises the sum)
    easy = np.array([9.6, 19.2, 1.4])
    np.testing.assert_array_equal(
        allocator.solve(leg_G, easy, metric=M).tensions, allocator.solve(leg_G, easy).tensions
    )
    with pytest.raises(ValueError, match="metric must have shape"):
        allocator.solve(leg_G, tau, metric=np.eye(2))
    with pytest.raises(ValueError, match="metric must be finite"):
        allocator.solve(leg_G, tau, metric=np.full((3, 3), np.nan))


def test_never_out_of_bounds_on_random_problems(leg_G):
    rng = np.random.default_rng(3)
    allocator = TensionAllocator(4, 5.0, 145.0)
    for _ in range(200):
        alloc = allocator.solve(leg_G * rng.uniform(0.5, 1.5, leg_G.shape), rng.normal(0.0, 20.0, 3))
        assert np.all(alloc.tensions >= 5.0) and np.all(alloc.tensions <= 145.0)
        assert alloc.feasible == (alloc.residual < 1e-5)


def test_both_legs_and_the_tail_at_once():
    """10 wires, 7 coordinates: the six leg joints and the tail's base joint."""
    p = KangarooPhysics(variant="planar")
    p.reset("home")
    cols = np.concatenate([p._leg_dof, p._tail_dof[:1]])
    G = p.moment_arm_matrix()[:, cols]
    tau = np.array([9.6, 19.2, 1.4, 9.6, 19.2, 1.4, 2.0])
    alloc = TensionAllocator(10, 0.0, 450.0).solve(G, tau)
    assert alloc.feasible
    np.testing.assert_allclose(-G.T @ alloc.tensions, tau, atol=1e-6)
    tail = [robot.WIRE_NAMES.index("tail_upper"), robot.WIRE_NAMES.index("tail_lower")]
    assert alloc.tensions[tail[0]] > alloc.tensions[tail[1]]  # tail up: the upper wire pulls


@pytest.mark.parametrize(
    "G, tau, match",
    [
        (np.zeros((3, 3)), np.zeros(3), "n_wires"),
        (np.zeros((4, 3)), np.zeros(2), "tau must have shape"),
        (np.zeros((4, 3)), np.array([np.nan, 0, 0]), "finite"),
        (np.full((4, 3), np.inf), np.zeros(3), "finite"),
        # One bad entry of a usable G, with a torque that is otherwise easy (the fast path checks G only through
        # the answer's residual: this pins that a NaN or inf still reaches the error, not a NaN tension).
        (np.where(np.eye(4, 3, dtype=bool), np.nan, _G_SPANNING), np.array([1.0, 0.5, 0.2]), "G must be finite"),
        (np.where(np.eye(4, 3, dtype=bool), np.inf, _G_SPANNING), np.array([1.0, 0.5, 0.2]), "G must be finite"),
        (np.where(np.eye(4, 3, dtype=bool), -np.inf, _G_SPANNING), np.array([0.0, 0.0, 0.0]), "G must be finite"),
    ],
)
def test_bad_input_raises(G, tau, match):
    with pytest.raises(ValueError, match=match):
        TensionAllocator(4).solve(G, tau)


def test_bad_configuration_raises():
    with pytest.raises(ValueError, match="f_min"):
        TensionAllocator(4, 200.0, 100.0)
    with pytest.raises(ValueError, match="QP solver"):
        TensionAllocator(4, solver="no-such-solver")
    with pytest.raises(ValueError, match="reference tension .* within"):
        TensionAllocator(4, 10.0, 145.0, reference=5.0)
    with pytest.raises(ValueError, match="reference must be a scalar or have shape"):
        TensionAllocator(4, reference=[1.0, 2.0])
    with pytest.raises(ValueError, match="reference tension must be finite"):
        TensionAllocator(4, reference=float("nan"))


def test_answers_do_not_share_memory_with_the_reused_problem():
    # The allocator reuses one qpsolvers Problem per joint count and clips the solver's answer in place: each
    # answer must still be its own array, unchanged by the next solve.
    allocator = TensionAllocator(4, 0.0, 450.0)
    first = allocator.solve(_G_SPANNING, np.array([1.0, 2.0, 0.3]))
    kept = first.tensions.copy()
    second = allocator.solve(_G_SPANNING, np.array([3.0, 1.0, 0.1]))
    third = allocator.solve(_G_SPANNING, np.array([300.0, 100.0, 100.0]))  # infeasible: the fallback path
    assert not third.feasible and second.feasible
    np.testing.assert_array_equal(first.tensions, kept)
    assert not np.shares_memory(first.tensions, second.tensions)
    np.testing.assert_allclose(-_G_SPANNING.T @ second.tensions, [3.0, 1.0, 0.1], atol=1e-6)


@pytest.mark.parametrize("reference", [None, 60.0])
def test_daqp_called_directly_gives_the_answers_of_qpsolvers_bit_for_bit(leg_G, reference):
    # The default backend skips qpsolvers' per-call Python by handing daqp the arrays qpsolvers would build: the
    # answers (exact, least-squares fallback, weighted fallback) must be the same floats, or every published
    # baseline episode would drift.
    direct = TensionAllocator(4, 10.0, 450.0, reference=reference)
    through = TensionAllocator(4, 10.0, 450.0, solver="qpsolvers:daqp", reference=reference)
    rng = np.random.default_rng(7)
    kinds = set()
    for i in range(600):
        G = leg_G * (1.0 + 0.3 * rng.normal(size=leg_G.shape))
        tau = rng.normal(0.0, 12.0, 3)
        metric = rng.normal(size=(3, 3)) if i % 3 == 0 else None
        a, b = direct.solve(G, tau, metric=metric), through.solve(G, tau, metric=metric)
        np.testing.assert_array_equal(a.tensions, b.tensions)
        assert a.feasible == b.feasible and a.residual == b.residual
        kinds.add((a.feasible, metric is None))
    assert kinds == {(True, True), (True, False), (False, True), (False, False)}  # every path was compared


# -- the closed form (solver="closed-form", what the controllers use) -------------------------------------------------


def _random_problems(leg_G, rng, n):
    """G around the real leg's (each entry scaled by 1 + 0.3 N(0, 1)) and fully random, torques from easy to far
    out of reach, a weighted fallback for every third."""
    for i in range(n):
        G = leg_G * (1.0 + 0.3 * rng.normal(size=leg_G.shape)) if i % 2 else rng.normal(0.0, 0.05, (4, 3))
        yield G, rng.normal(0.0, (1.0, 3.0, 8.0, 15.0, 30.0)[i % 5], 3), rng.normal(size=(3, 3)) if i % 3 == 0 else None


@pytest.mark.parametrize(
    "f_min, f_max, reference",
    [(0.0, 450.0, None), (10.0, 145.0, None), (51.0, 463.0, None), (10.0, 450.0, 60.0), (51.0, 463.0, 200.0)],
)
def test_closed_form_matches_daqp_on_random_problems(leg_G, f_min, f_max, reference):
    """The closed form gives daqp's answer (to 1e-9 N; daqp's own rounding is ~1e-10 N, the closed form's ~1e-12 N
    against a 50-digit solve) and daqp's feasibility verdict; out of reach both take the same fallback, bit for
    bit, with and without a metric (given as a function too: it is called then only)."""
    closed = TensionAllocator(4, f_min, f_max, solver="closed-form", reference=reference)
    direct = TensionAllocator(4, f_min, f_max, solver="daqp", reference=reference)
    rng = np.random.default_rng(11)
    counts = {True: 0, False: 0}
    for G, tau, metric in _random_problems(leg_G, rng, 1500):
        lazy = None if metric is None else (lambda metric=metric: metric)
        a, b = closed.solve(G, tau, metric=lazy), direct.solve(G, tau, metric=metric)
        assert a.feasible == b.feasible
        counts[a.feasible] += 1
        assert np.all(a.tensions >= f_min) and np.all(a.tensions <= f_max)
        if a.feasible:
            np.testing.assert_allclose(a.tensions, b.tensions, rtol=0.0, atol=1e-9)
            np.testing.assert_allclose(-G.T @ a.tensions, tau, atol=1e-9)
        else:
            np.testing.assert_array_equal(a.tensions, b.tensions)
            assert a.residual == b.residual
    assert min(counts.values()) >= 150  # both kinds, many times


def test_closed_form_degenerate_legs(leg_G):
    """A wire whose null-space component is 0 (the other three rows coplanar: its tension is fixed by tau alone),
    within and out of its bounds; a rank-deficient G (a joint no wire acts on, two proportional columns: a 2-D null
    space, daqp answers); a zero torque; every answer daqp's."""
    closed = TensionAllocator(4, 10.0, 450.0, solver="closed-form")
    direct = TensionAllocator(4, 10.0, 450.0, solver="daqp")
    coplanar = leg_G.copy()
    coplanar[3] = 0.7 * coplanar[1] - 0.4 * coplanar[2]  # rows 1-3 coplanar: n_0 = det(rows 1-3) ~ 0
    exact = np.array([[0.03, -0.02, -0.04], [-0.05, 0.0, 0.0], [0.0, -0.04, 0.0], [0.03, 0.06, 0.0]])  # n_0 == 0.0
    no_joint = leg_G.copy()
    no_joint[:, 2] = 0.0
    parallel = leg_G.copy()
    parallel[:, 1] = 2.0 * parallel[:, 0]
    # torques in the range of a rank-deficient G^T half of the time (the others are out of reach)
    in_range = {
        "coplanar": lambda t: t,
        "exact": lambda t: t,
        "no_joint": lambda t: np.array([t[0], t[1], 0.0]),
        "parallel": lambda t: np.array([t[0], 2.0 * t[0], t[2]]),
    }
    rng = np.random.default_rng(5)
    kinds = set()
    for name, G in (("coplanar", coplanar), ("exact", exact), ("no_joint", no_joint), ("parallel", parallel)):
        for i, tau in enumerate([np.zeros(3), *rng.normal(0.0, 6.0, (200, 3))]):
            tau = in_range[name](tau) if i % 2 == 0 else tau
            a, b = closed.solve(G, tau), direct.solve(G, tau)
            assert a.feasible == b.feasible, (name, tau)
            np.testing.assert_allclose(a.tensions, b.tensions, rtol=0.0, atol=1e-9)
            kinds.add((name, a.feasible))
    assert kinds == {(name, verdict) for name in in_range for verdict in (True, False)}


def test_closed_form_bad_input_and_shapes(leg_G):
    closed = TensionAllocator(4, solver="closed-form")
    for bad in (np.where(np.eye(4, 3, dtype=bool), np.nan, _G_SPANNING), np.full((4, 3), np.inf)):
        with pytest.raises(ValueError, match="G must be finite"):
            closed.solve(bad, np.array([1.0, 0.5, 0.2]))
    with pytest.raises(ValueError, match="tau must be finite"):
        closed.solve(leg_G, np.array([np.nan, 0.0, 0.0]))
    # another joint count or wire count: daqp, the same answers as solver="daqp"
    G2 = leg_G[:, :2]
    np.testing.assert_array_equal(
        closed.solve(G2, np.array([3.0, 5.0])).tensions, TensionAllocator(4).solve(G2, np.array([3.0, 5.0])).tensions
    )
    p = KangarooPhysics(variant="planar")
    p.reset("home")
    cols = np.concatenate([p._leg_dof, p._tail_dof[:1]])
    G10 = p.moment_arm_matrix()[:, cols]
    tau = np.array([9.6, 19.2, 1.4, 9.6, 19.2, 1.4, 2.0])
    np.testing.assert_array_equal(
        TensionAllocator(10, 0.0, 450.0, solver="closed-form").solve(G10, tau).tensions,
        TensionAllocator(10, 0.0, 450.0).solve(G10, tau).tensions,
    )


def test_a_metric_function_is_called_only_for_the_fallback(leg_G):
    calls = []

    def metric():
        calls.append(1)
        return np.diag([20.0, 1.0, 1.0])

    allocator = TensionAllocator(4, 10.0, 145.0, solver="closed-form")
    assert allocator.solve(leg_G, np.array([9.6, 19.2, 1.4]), metric=metric).feasible and not calls
    far = np.array([60.0, 80.0, 30.0])
    np.testing.assert_array_equal(
        allocator.solve(leg_G, far, metric=metric).tensions,
        allocator.solve(leg_G, far, metric=np.diag([20.0, 1.0, 1.0])).tensions,
    )
    assert len(calls) == 1
