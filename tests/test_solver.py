"""The load-distribution QP: KKT conditions, torque balance, independent reference, warm start."""

import numpy as np
import pytest
from scipy.optimize import minimize

from hypoidlab.contact import solver
from hypoidlab.contact.solver import SolverError, solve_load_distribution


def random_problem(n, seed, s_scale=1.0):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    C = A @ A.T / n + 0.05 * np.eye(n)
    s = s_scale * np.abs(rng.normal(size=n))
    h = 0.3 + rng.random(n)
    T = 1.0 + 5.0 * rng.random()
    return C, s, h, T


def check_kkt(C, s, h, T, sol, tol=1e-9):
    p, th = sol.p, sol.theta
    g = C @ p + s - h * th
    scale = max(abs(th) * h.max(), np.abs(s).max(), np.abs(C @ p).max())
    assert abs(h @ p - T) <= 1e-9 * T  # torque balance
    assert p.min() >= 0.0
    assert g.min() >= -tol * scale  # no penetration
    assert np.abs(p * g).max() <= tol * scale * p.max()  # complementarity
    np.testing.assert_allclose(sol.gap, g, atol=1e-12 * scale)


@pytest.mark.parametrize("n,seed", [(1, 0), (3, 1), (10, 2), (40, 3), (150, 4)])
@pytest.mark.parametrize("add_many,pivoting", [(False, False), (True, False), (True, True)])
def test_kkt_and_torque_balance(n, seed, add_many, pivoting):
    C, s, h, T = random_problem(n, seed, s_scale=0.2)
    sol = solve_load_distribution(C, s, h, T, add_many=add_many, pivoting=pivoting)
    check_kkt(C, s, h, T, sol)
    assert sol.torque_residual <= 1e-9 and sol.kkt_residual <= 1e-9


@pytest.mark.parametrize("seed", range(6))
def test_against_slsqp(seed):
    """An independent solver (SciPy SLSQP on the same QP) finds the same forces and objective."""
    n = 8
    C, s, h, T = random_problem(n, 100 + seed, s_scale=0.3)
    sol = solve_load_distribution(C, s, h, T)

    def f(p):
        return 0.5 * p @ C @ p + s @ p

    ref = minimize(f, np.full(n, T / h.sum()), jac=lambda p: C @ p + s, method="SLSQP",
                   bounds=[(0, None)] * n, constraints=[{"type": "eq", "fun": lambda p: h @ p - T,
                                                          "jac": lambda p: h}],
                   options={"ftol": 1e-15, "maxiter": 1000})
    assert ref.success
    assert f(sol.p) <= f(ref.x) + 1e-10 * abs(f(ref.x))
    np.testing.assert_allclose(sol.p, ref.x, atol=1e-5 * sol.p.max())


def test_two_identical_springs_share_equally():
    """Two independent identical springs at equal arms: half the force each, dT/dθ = 2 h²/c."""
    c, h, T = 2e-9, 0.05, 100.0
    sol = solve_load_distribution(np.diag([c, c]), np.zeros(2), np.array([h, h]), T)
    np.testing.assert_allclose(sol.p, [T / (2 * h)] * 2, rtol=1e-14)
    np.testing.assert_allclose(sol.theta, c * T / (2 * h * h), rtol=1e-14)
    np.testing.assert_allclose(sol.angular_stiffness, 2 * h * h / c, rtol=1e-14)


def test_gap_keeps_second_spring_unloaded_until_closed():
    """Spring 2 has an initial gap δ: it takes load only when spring 1's deflection exceeds δ."""
    c, h, delta = 1e-9, 1.0, 1e-6
    C, s, hh = np.diag([c, c]), np.array([0.0, delta]), np.array([h, h])
    low = solve_load_distribution(C, s, hh, 0.5 * delta / c)  # deflection δ/2 < δ
    assert low.p[1] == 0.0 and low.p[0] == pytest.approx(0.5 * delta / c)
    high = solve_load_distribution(C, s, hh, 3 * delta / c)  # both: c p1 = c p2 + δ
    assert high.p[1] > 0
    np.testing.assert_allclose(c * high.p[0], c * high.p[1] + delta, rtol=1e-12)


def test_warm_start_same_answer_fewer_iterations():
    C, s, h, T = random_problem(120, 7, s_scale=0.05)
    cold = solve_load_distribution(C, s, h, T, add_many=False)
    warm = solve_load_distribution(C, s * 1.01, h, T, active=cold.active, add_many=False)
    ref = solve_load_distribution(C, s * 1.01, h, T, add_many=False)
    np.testing.assert_allclose(warm.p, ref.p, atol=1e-12 * ref.p.max())
    assert warm.iterations < ref.iterations


def test_bad_input_named():
    C, s, h, T = random_problem(4, 9)
    with pytest.raises(SolverError, match="moment arms h must be > 0"):
        solve_load_distribution(C, s, -h, T)
    with pytest.raises(SolverError, match="torque must be > 0"):
        solve_load_distribution(C, s, h, 0.0)
    with pytest.raises(SolverError, match="shapes"):
        solve_load_distribution(C[:3], s, h, T)
    with pytest.raises(SolverError, match="not positive definite"):
        solve_load_distribution(-np.eye(4), np.zeros(4), h, T, label="position 7")
    with pytest.raises(SolverError, match="did not converge"):
        solve_load_distribution(C, s * 0, h, T, max_iter=0, label="position 3")


@pytest.mark.parametrize("add_many", [False, True])
def test_cell_touching_with_zero_force(add_many):
    """A face minimiser with a force exactly 0 (cell 2 touches at θ = s_2 and carries nothing):
    the exact solution, no failed step ratio."""
    sol = solve_load_distribution(np.eye(5), np.array([0.0, 1.0, 2.0, 2.5, 2.5]), np.ones(5), 3.0,
                                  add_many=add_many)
    np.testing.assert_allclose(sol.p, [2.0, 1.0, 0.0, 0.0, 0.0], atol=1e-15)
    assert sol.theta == pytest.approx(2.0) and sol.kkt_residual <= 1e-15


def test_coincident_cells_freed_in_one_batch():
    """Two coincident cells (identical compliance rows): a batch freeing both makes the face
    block singular; the solver retries with one and solves the problem."""
    rng = np.random.default_rng(11)
    C, s, h, T = random_problem(12, 11, s_scale=0.05)
    C = np.insert(np.insert(C, 12, C[5], axis=0), 12, np.append(C[5], C[5, 5]), axis=1)
    s, h = np.append(s, s[5]), np.append(h, h[5])
    assert np.linalg.matrix_rank(C) == 12
    T2 = T + rng.random()
    sol = solve_load_distribution(C, s, h, T2, add_many=True)
    check_kkt(C, s, h, T2, sol)


def test_near_degenerate_gaps_are_resolved():
    """At the exact solution of a problem, cell k barely open (gap +1e-8 of the scale) stays
    unloaded and cell j barely closed (gap −1e-8) takes load: the stopping tolerance 1e-11 is
    what decides, not a coarse one."""
    C, s, h, T = random_problem(30, 21, s_scale=0.2)
    ref = solve_load_distribution(C, s, h, T)
    g = ref.gap
    scale = max(abs(ref.theta) * h.max(), np.abs(s).max(), np.abs(C @ ref.p).max())
    j, k = np.flatnonzero(~ref.active)[:2]
    s2 = s.copy()
    s2[j] -= g[j] + 1e-8 * scale  # closes by 1e-8 of the scale at the old solution
    s2[k] -= g[k] - 1e-8 * scale  # stays open by 1e-8
    sol = solve_load_distribution(C, s2, h, T, active=ref.active)
    check_kkt(C, s2, h, T, sol, tol=1e-11)
    assert sol.p[j] > 0 and sol.p[k] == 0.0
    assert sol.gap[k] > 0


def test_kkt_residual_reports_a_violation_a_loose_tolerance_accepts():
    """With rtol = 1e-2 a cell penetrating by 1e-4 of the scale is left unloaded; kkt_residual
    says so (≈ 1e-4), and the default tolerance loads it (residual at round-off)."""
    C, s, h, T = random_problem(30, 22, s_scale=0.2)
    ref = solve_load_distribution(C, s, h, T)
    scale = max(abs(ref.theta) * h.max(), np.abs(s).max(), np.abs(C @ ref.p).max())
    j = np.flatnonzero(~ref.active)[0]
    s2 = s.copy()
    s2[j] -= ref.gap[j] + 1e-4 * scale
    loose = solve_load_distribution(C, s2, h, T, active=ref.active, rtol=1e-2)
    assert loose.p[j] == 0.0
    assert loose.kkt_residual == pytest.approx(1e-4, rel=1e-6)
    tight = solve_load_distribution(C, s2, h, T, active=ref.active)
    assert tight.p[j] > 0 and tight.kkt_residual <= 1e-12


def test_dp_dtheta_against_a_torque_difference():
    """dp/dθ on the loaded set equals the difference quotient of two solves with the same
    loaded cells (T and T(1 + 1e-6))."""
    C, s, h, T = random_problem(40, 23, s_scale=0.2)
    a = solve_load_distribution(C, s, h, T)
    b = solve_load_distribution(C, s, h, T * (1 + 1e-6), active=a.active)
    assert np.array_equal(a.active, b.active)
    fd = (b.p - a.p) / (b.theta - a.theta)
    np.testing.assert_allclose(a.dp_dtheta, fd, rtol=0, atol=1e-6 * np.abs(fd).max())
    assert a.angular_stiffness == pytest.approx((b.theta - a.theta) ** -1 * (T * 1e-6), rel=1e-6)


def contact_band(x0, n_u=40, n_v=20):
    """A contact-like problem: cells on a grid, an exponential-kernel compliance and a parabolic
    separation whose valley (the contact line, inclined) lies at x = x0 + 0.3 y."""
    x, y = np.meshgrid(np.linspace(-1, 1, n_u), np.linspace(-1, 1, n_v), indexing="ij")
    P = np.column_stack([x.ravel(), y.ravel()])
    C = np.exp(-np.linalg.norm(P[:, None] - P[None], axis=-1) / 0.3) + 0.5 * np.eye(P.shape[0])
    s = 4.0 * (P[:, 0] - x0 - 0.3 * P[:, 1]) ** 2 + 0.2 * P[:, 1] ** 2
    return C, s, 1.0 + 0.1 * P[:, 1]


@pytest.mark.parametrize("T", [5.0, 50.0])
def test_pivoting_start_same_solution_fewer_faces(T):
    """The contact line moves between two roll positions; warm-started from the first position's
    loaded cells, block principal pivoting reaches the active-set method's solution (to
    rounding) with far fewer face solves."""
    C, s, h = contact_band(0.0)
    prev = solve_load_distribution(C, s, h, T, pivoting=False)
    C, s2, h = contact_band(0.2)
    ref = solve_load_distribution(C, s2, h, T, active=prev.active, pivoting=False)
    piv = solve_load_distribution(C, s2, h, T, active=prev.active, pivoting=True)
    check_kkt(C, s2, h, T, piv)
    np.testing.assert_allclose(piv.p, ref.p, rtol=0, atol=1e-12 * ref.p.max())
    assert piv.theta == pytest.approx(ref.theta, rel=1e-12)
    assert np.array_equal(piv.active, ref.active)
    assert ref.iterations > 40 and piv.iterations <= 10


def test_pivoting_that_stops_early_is_finished_by_the_active_set_method(monkeypatch):
    """Pivoting cut short after one face (as after a stall): the active-set method completes it
    from that start to the same solution."""
    C, s, h = contact_band(0.1)
    T = 20.0
    ref = solve_load_distribution(C, s, h, T, pivoting=False)
    full = solver._principal_pivoting
    calls = []

    def one_round(*args, **kw):
        out = full(*args, **dict(kw, max_rounds=1))
        calls.append(out)
        return out

    monkeypatch.setattr(solver, "_principal_pivoting", one_round)
    sol = solve_load_distribution(C, s, h, T)
    assert len(calls) == 1 and calls[0][1] == 1
    assert calls[0][0].size != int(ref.active.sum())  # one face is not yet the solution
    check_kkt(C, s, h, T, sol)
    np.testing.assert_allclose(sol.p, ref.p, rtol=0, atol=1e-12 * ref.p.max())
