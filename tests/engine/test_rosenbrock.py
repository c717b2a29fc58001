"""Tests of the Rodas5P integrator (fwmav.engine.rosenbrock / .integrate)."""

import numpy as np
import pytest
from numba import cfunc, njit, types
from scipy.integrate import solve_ivp

from fwmav.engine.integrate import (
    GUARD_BASE, GUARD_SIGNATURE, NON_FINITE, RHS_SIGNATURE, STEP_TOO_SMALL,
    SUCCESS, TOO_MANY_STEPS, integrate, integrate_interval, status_message)
from fwmav.engine.rosenbrock import EMBEDDED_ORDER, ORDER, rosenbrock_step

VEC = types.float64[::1]


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_nonstiff(t, x, p):
    # exact solution x0 = sin t + 2, x1 = exp(t^2 / 2)
    out = np.empty(2)
    out[0] = -x[0] * x[0] + np.cos(t) + (np.sin(t) + 2.0) ** 2
    out[1] = t * x[1]
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_prothero_robinson(t, x, p):
    out = np.empty(1)
    out[0] = p[0] * (x[0] - np.sin(t)) + np.cos(t)
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_vdp(t, x, p):
    out = np.empty(2)
    out[0] = x[1]
    out[1] = ((1.0 - x[0] * x[0]) * x[1] - x[0]) / p[0]
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_robertson(t, y, p):
    out = np.empty(3)
    out[0] = -0.04 * y[0] + 1e4 * y[1] * y[2]
    out[1] = 0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] * y[1]
    out[2] = 3e7 * y[1] * y[1]
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_linear(t, x, p):
    # x' = A x + b1 sin(2 t) + b2 sin(t), p = [A.ravel(), b1, b2]
    n = x.size
    out = np.empty(n)
    s1 = np.sin(2.0 * t)
    s2 = np.sin(t)
    for i in range(n):
        acc = p[n * n + i] * s1 + p[n * n + n + i] * s2
        for j in range(n):
            acc += p[i * n + j] * x[j]
        out[i] = acc
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_square(t, x, p):
    out = np.empty(1)
    out[0] = x[0] * x[0]
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_growth(t, x, p):
    out = np.empty(1)
    out[0] = x[0]
    return out


@cfunc(GUARD_SIGNATURE, cache=True)
def guard_none(t, x, p):
    return 0


@cfunc(GUARD_SIGNATURE, cache=True)
def guard_above_two(t, x, p):
    if x[0] > 2.0:
        return 7
    return 0


@njit(types.Tuple((types.float64[:, ::1], types.int64, types.int64[::1]))(
    types.FunctionType(RHS_SIGNATURE), types.FunctionType(GUARD_SIGNATURE),
    VEC, VEC, VEC, types.float64, VEC), cache=True)
def run_sampled(rhs, guard, x0, t_grid, p, rtol, atol):
    """Call integrate_interval once per grid interval from compiled code."""
    x = x0.copy()
    X = np.empty((t_grid.size, x.size))
    X[0] = x
    stats = np.zeros(4, dtype=np.int64)
    h = 0.0
    for k in range(1, t_grid.size):
        status, t, h = integrate_interval(rhs, guard, x, t_grid[k - 1],
                                          t_grid[k], p, rtol, atol, h, 0.0,
                                          10000, stats)
        if status != SUCCESS:
            return X[:k], status, stats
        X[k] = x
    return X, SUCCESS, stats


def _fixed_step_errors(use_embedded):
    p = np.zeros(1)
    errors = []
    for n_steps in (5, 10, 20, 40, 80):
        h = 1.0 / n_steps
        x = np.array([2.0, 1.0])
        for k in range(n_steps):
            x_new, err = rosenbrock_step(rhs_nonstiff, k * h, x, h, p)
            x = x_new - err if use_embedded else x_new
        exact = np.array([np.sin(1.0) + 2.0, np.exp(0.5)])
        errors.append(np.abs(x - exact).max())
    return np.array(errors)


def test_main_solution_converges_with_order_5():
    errors = _fixed_step_errors(False)
    orders = np.log2(errors[:-1] / errors[1:])
    assert ORDER == 5
    assert np.all(np.abs(orders - ORDER) < 0.3), orders


def test_embedded_solution_converges_with_order_4():
    errors = _fixed_step_errors(True)
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(orders - EMBEDDED_ORDER) < 0.3), orders


def test_prothero_robinson_stays_accurate_with_large_steps():
    p = np.array([-1e8])
    errors = []
    for n_steps in (5, 10, 20, 40):      # h * |lambda| from 2e7 to 2.5e6
        h = 1.0 / n_steps
        x = np.array([0.0])
        for k in range(n_steps):
            x, _ = rosenbrock_step(rhs_prothero_robinson, k * h, x, h, p)
        errors.append(abs(x[0] - np.sin(1.0)))
    errors = np.array(errors)
    assert np.all(errors < 1e-11), errors
    assert np.all(errors[1:] < errors[:-1]), errors


def test_error_on_stiff_van_der_pol_follows_rtol():
    eps = 1e-6
    x0 = np.array([2.0, 0.0])          # off the slow manifold
    t_out = np.linspace(0.0, 0.8, 9)   # ends just before the jump

    def f(t, x):
        return [x[1], ((1 - x[0] ** 2) * x[1] - x[0]) / eps]

    def jac(t, x):
        return [[0.0, 1.0],
                [(-2 * x[0] * x[1] - 1) / eps, (1 - x[0] ** 2) / eps]]

    ref = solve_ivp(f, (0.0, 0.8), x0, method="Radau", rtol=1e-12,
                    atol=1e-12, jac=jac, t_eval=t_out).y.T
    errors = []
    for rtol in (1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9):
        atol = np.full(2, rtol)
        X, status, t_stop, stats = integrate(
            rhs_vdp, guard_none, x0, t_out, np.array([eps]), rtol, atol,
            0.0, 0.0, 100000)
        assert status == SUCCESS and t_stop == 0.8
        scaled = np.abs(X - ref) / (atol + rtol * np.abs(ref))
        assert scaled.max() < 100.0, (rtol, scaled.max())
        errors.append(np.abs(X - ref).max())
    errors = np.array(errors)
    assert np.all(errors[1:] < errors[:-1]), errors
    assert errors[0] / errors[-1] > 1e4, errors


def test_robertson_tiny_component_follows_rtol_in_few_steps():
    def f(t, y):
        return [-0.04 * y[0] + 1e4 * y[1] * y[2],
                0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2,
                3e7 * y[1] ** 2]

    def jac(t, y):
        return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
                [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
                [0.0, 6e7 * y[1], 0.0]]

    y0 = np.array([1.0, 0.0, 0.0])
    t_out = np.array([0.0, 1e-3, 1.0, 1e3, 1e5])
    ref = solve_ivp(f, (0.0, 1e5), y0, method="Radau", rtol=1e-12,
                    atol=1e-20, jac=jac, t_eval=t_out).y.T
    for rtol in (1e-6, 1e-10):
        atol = np.array([1e-4, 1e-10, 1e-4]) * rtol   # y2 ~ 1e-5 ... 1e-8
        X, status, _, stats = integrate(rhs_robertson, guard_none, y0, t_out,
                                        np.zeros(1), rtol, atol, 0.0, 0.0,
                                        100000)
        assert status == SUCCESS
        rel_y2 = np.abs(X[1:, 1] - ref[1:, 1]) / ref[1:, 1]
        assert rel_y2.max() < 100 * rtol, (rtol, rel_y2)
        assert stats[0] + stats[1] < 5000, stats


def _linear_stiff_problem(n=20, seed=1):
    """x' = A x + forcing, eigenvalues -1 ... -1e9, exact solution."""
    rng = np.random.default_rng(seed)
    lam = -np.logspace(9.0, 0.0, n)
    S = np.eye(n) + np.triu(rng.uniform(-0.5, 0.5, (n, n)), 1)
    S_inv = np.linalg.inv(S)
    A = S @ np.diag(lam) @ S_inv
    b1, b2 = rng.uniform(-1.0, 1.0, n), rng.uniform(-1.0, 1.0, n)
    p = np.concatenate([A.ravel(), b1, b2])
    c1, c2 = S_inv @ b1, S_inv @ b2

    def z_forced(t, c, w):   # particular solution of z' = lam z + c sin(w t)
        return c * (-lam * np.sin(w * t) - w * np.cos(w * t)) / (lam ** 2
                                                                  + w ** 2)

    def exact(x0, t_out):
        zp0 = z_forced(0.0, c1, 2.0) + z_forced(0.0, c2, 1.0)
        z0 = S_inv @ x0
        return np.array([S @ ((z0 - zp0) * np.exp(lam * t)
                              + z_forced(t, c1, 2.0) + z_forced(t, c2, 1.0))
                         for t in t_out])

    return p, exact


def test_stiff_linear_system_matches_analytic_solution_in_few_steps():
    n = 20
    p, exact = _linear_stiff_problem(n)
    x0 = np.ones(n)                    # far from the slow manifold
    t_out = np.linspace(0.0, 20.0, 201)
    ref = exact(x0, t_out)
    for rtol in (1e-8, 1e-10):         # forward / central-difference Jacobian
        atol = np.full(n, 1e-3 * rtol)
        X, status, t_stop, stats = integrate(rhs_linear, guard_none, x0,
                                             t_out, p, rtol, atol, 0.0, 0.0,
                                             100000)
        assert status == SUCCESS and t_stop == 20.0
        scaled = np.abs(X - ref) / (atol + rtol * np.abs(ref))
        assert scaled.max() < 10.0, (rtol, scaled.max())
        assert stats[0] + stats[1] < 5000, stats   # explicit: ~1e10 steps
        assert stats[3] == stats[0]    # one Jacobian per accepted state


def test_guard_stops_run_with_guard_code_at_crossing_time():
    t_out = np.linspace(0.0, 2.0, 5)
    h_max = 1e-3
    X, status, t_stop, stats = integrate(
        rhs_growth, guard_above_two, np.array([1.0]), t_out, np.zeros(1),
        1e-8, np.array([1e-10]), 0.0, h_max, 100000)
    assert status == GUARD_BASE + 7
    assert "7" in status_message(status)
    assert np.log(2.0) < t_stop <= np.log(2.0) + h_max * (1 + 1e-9)
    assert np.allclose(X[:2, 0], np.exp(t_out[:2]), rtol=1e-7)
    assert np.all(np.isnan(X[t_out > t_stop]))


def test_blow_up_fails_near_singularity_with_nan_rows_after_it():
    t_out = np.array([0.0, 0.5, 0.9, 1.5, 2.0])
    X, status, t_stop, stats = integrate(
        rhs_square, guard_none, np.array([1.0]), t_out, np.zeros(1), 1e-8,
        np.array([1e-10]), 0.0, 0.0, 100000)
    assert status in (STEP_TOO_SMALL, NON_FINITE)
    assert abs(t_stop - 1.0) < 1e-6
    assert np.allclose(X[:3, 0], 1.0 / (1.0 - t_out[:3]), rtol=1e-6)
    assert np.all(np.isnan(X[3:]))
    assert stats[0] + stats[1] < 5000


def test_max_steps_is_honoured():
    max_steps = 50
    t_out = np.linspace(0.0, 0.8, 3)
    X, status, t_stop, stats = integrate(
        rhs_vdp, guard_none, np.array([2.0, 0.0]), t_out, np.array([1e-6]),
        1e-10, np.full(2, 1e-10), 0.0, 0.0, max_steps)
    assert status == TOO_MANY_STEPS
    assert stats[0] + stats[1] == max_steps
    assert t_stop < 0.8 and np.all(np.isnan(X[t_out > t_stop]))


def test_non_finite_initial_state_is_reported():
    X, status, t_stop, _ = integrate(
        rhs_growth, guard_none, np.array([np.nan]), np.array([0.0, 1.0]),
        np.zeros(1), 1e-6, np.array([1e-8]), 0.0, 0.0, 100)
    assert status == NON_FINITE and t_stop == 0.0
    assert status_message(SUCCESS) == "success"


def test_repeated_short_intervals_match_one_integrate_call():
    n = 20
    p, _ = _linear_stiff_problem(n, seed=2)
    x0 = np.ones(n)
    t_grid = np.linspace(0.0, 1.0, 1001)          # 1 ms intervals
    rtol, atol = 1e-8, np.full(n, 1e-11)
    X_loop, status, stats_loop = run_sampled(rhs_linear, guard_none, x0,
                                             t_grid, p, rtol, atol)
    assert status == SUCCESS
    X_one, status, _, stats_one = integrate(rhs_linear, guard_none, x0,
                                            t_grid, p, rtol, atol, 0.0, 0.0,
                                            100000)
    assert status == SUCCESS
    scale = atol + rtol * np.abs(X_one)
    assert (np.abs(X_loop - X_one) / scale).max() < 10.0
    # h_next carries the step over: no restart cost per interval (the first
    # ms holds ~200 steps of the initial transient, then one step each)
    assert stats_loop[0] <= 1.05 * stats_one[0], (stats_loop, stats_one)
    assert stats_loop[0] < 1.5 * (t_grid.size - 1), stats_loop


@pytest.mark.parametrize("code", [1, 2, 3, 4, 105, 42])
def test_status_message_is_a_nonempty_string(code):
    assert isinstance(status_message(code), str) and status_message(code)
