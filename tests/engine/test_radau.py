"""Tests of the Radau IIA integrator (fwmav.engine.radau / .radau_core / .radau_dense)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fwmav.engine.common import GUARD_BASE, SUCCESS
from fwmav.engine.radau import (
    DENSE_DEFAULT, integrate, integrate_dense, integrate_interval,
    status_message)
from fwmav.engine.radau_core import ORDER
from fwmav.engine.radau_dense import radau_step
from problems import (
    exact_nonstiff, guard_above_two, guard_none, interval_runner, linear_stiff_problem,
    rhs_edge, rhs_growth, rhs_linear, rhs_nonstiff,
    rhs_prothero_robinson, rhs_robertson, rhs_vdp,
    robertson_reference, vdp_reference)


run_sampled = interval_runner(integrate_interval)


def test_fixed_steps_converge_with_order_5():
    p = np.zeros(1)
    errors = []
    for n_steps in (2, 4, 8, 16):
        h = 1.0 / n_steps
        x = np.array([2.0, 1.0])
        for k in range(n_steps):
            x, _ = radau_step(rhs_nonstiff, k * h, x, h, p)
        errors.append(np.abs(x - exact_nonstiff(1.0)).max())
    errors = np.array(errors)
    slope = -np.polyfit(np.log([2, 4, 8, 16]), np.log(errors), 1)[0]
    assert ORDER == 5
    assert abs(slope - ORDER) < 0.2, (slope, errors)
    orders = np.log2(errors[:-1] / errors[1:])
    assert np.all(np.abs(orders - ORDER) < 0.3), orders


def test_local_error_estimate_is_of_order_4():
    # the embedded method has order 3, so its local error is O(h**4)
    p = np.zeros(1)
    est = [np.abs(radau_step(rhs_nonstiff, 0.3, exact_nonstiff(0.3), h, p)[1])
           .max() for h in (0.2, 0.1, 0.05)]
    orders = np.log2(np.array(est[:-1]) / np.array(est[1:]))
    assert np.all(np.abs(orders - 4.0) < 0.5), orders


def test_prothero_robinson_fixed_large_steps_stay_accurate():
    p = np.array([-1e8])
    errors = []
    for n_steps in (5, 10, 20, 40):      # h * |lambda| from 2e7 to 2.5e6
        h = 1.0 / n_steps
        x = np.array([0.0])
        for k in range(n_steps):
            x, _ = radau_step(rhs_prothero_robinson, k * h, x, h, p)
        errors.append(abs(x[0] - np.sin(1.0)))
    errors = np.array(errors)
    assert np.all(errors < 1e-11), errors


def test_prothero_robinson_adaptive_takes_few_steps_and_follows_rtol():
    p = np.array([-1e8])
    t_out = np.linspace(0.0, 10.0, 11)
    for rtol in (1e-6, 1e-10):
        X, status, _, stats = integrate(
            rhs_prothero_robinson, guard_none, np.array([0.5]), t_out, p,
            rtol, np.array([rtol]), 0.0, 0.0, 100000)
        assert status == SUCCESS
        err = np.abs(X[1:, 0] - np.sin(t_out[1:]))
        assert err.max() < 10 * rtol, (rtol, err.max())
        assert stats[0] + stats[1] < 2000, stats


def test_error_on_stiff_van_der_pol_follows_rtol():
    eps = 1e-6
    x0 = np.array([2.0, 0.0])          # off the slow manifold
    t_out = np.linspace(0.0, 0.8, 9)   # ends just before the jump
    ref = vdp_reference(eps, x0, t_out)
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
        assert stats[3] < stats[0], stats        # Jacobians are reused
    errors = np.array(errors)
    assert np.all(errors[2:] < errors[:-2]), errors   # per two decades
    assert errors[0] / errors[-1] > 1e4, errors


def test_robertson_tiny_component_follows_rtol_in_few_steps():
    y0 = np.array([1.0, 0.0, 0.0])
    t_out = np.array([0.0, 1e-3, 1.0, 1e3, 1e5])
    ref = robertson_reference(y0, t_out)
    for rtol in (1e-6, 1e-10):
        atol = np.array([1e-4, 1e-10, 1e-4]) * rtol   # y2 ~ 1e-5 ... 1e-8
        X, status, _, stats = integrate(rhs_robertson, guard_none, y0, t_out,
                                        np.zeros(1), rtol, atol, 0.0, 0.0,
                                        100000)
        assert status == SUCCESS
        rel_y2 = np.abs(X[1:, 1] - ref[1:, 1]) / ref[1:, 1]
        assert rel_y2.max() < 100 * rtol, (rtol, rel_y2)
        assert np.abs(X.sum(axis=1) - 1.0).max() < 1e-12   # mass conserved
        assert stats[0] + stats[1] < 5000, stats


@pytest.mark.parametrize("dense", [False, True])
def test_stiff_linear_system_matches_analytic_solution_reusing_jacobians(
        dense):
    n = 20
    p, exact = linear_stiff_problem(n)
    x0 = np.ones(n)                    # far from the slow manifold
    t_out = np.linspace(0.0, 20.0, 201)
    ref = exact(x0, t_out)
    for rtol in (1e-6, 1e-8, 1e-10):
        atol = np.full(n, 1e-3 * rtol)
        X, status, t_stop, stats = integrate_dense(
            rhs_linear, guard_none, x0, t_out, p, rtol, atol, 0.0, 0.0,
            100000, dense)
        assert status == SUCCESS and t_stop == 20.0
        scaled = np.abs(X - ref) / (atol + rtol * np.abs(ref))
        assert scaled.max() < 10.0, (rtol, scaled.max())
        # explicit methods: ~1e10 steps; the order-3 error estimate makes
        # rtol = 1e-10 cost ~8000 steps
        assert stats[0] + stats[1] < 10000, stats
        assert stats[3] < 0.2 * stats[0], stats    # linear: J rarely redone


def test_adaptive_error_decreases_with_rtol_against_scipy_radau():
    t_out = np.linspace(0.0, 2.0, 21)
    x0 = exact_nonstiff(0.0)

    def f(t, x):
        return [-x[0] ** 2 + np.cos(t) + (np.sin(t) + 2) ** 2, t * x[1]]

    ref = solve_ivp(f, (0.0, 2.0), x0, method="Radau", rtol=1e-12,
                    atol=1e-14, t_eval=t_out).y.T
    assert np.abs(ref - exact_nonstiff(t_out)).max() < 1e-9
    errors = []
    for rtol in (1e-4, 1e-6, 1e-8, 1e-10):
        X, status, _, _ = integrate(rhs_nonstiff, guard_none, x0, t_out,
                                    np.zeros(1), rtol, np.full(2, rtol), 0.0,
                                    0.0, 100000)
        assert status == SUCCESS
        errors.append(np.abs(X - ref).max())
        assert errors[-1] < 100 * rtol, (rtol, errors[-1])
    errors = np.array(errors)
    assert np.all(errors[1:] < errors[:-1]), errors


def test_dense_output_is_accurate_between_steps():
    t_out = np.linspace(0.0, 2.0, 2001)
    x0 = exact_nonstiff(0.0)
    exact = exact_nonstiff(t_out)
    for rtol in (1e-6, 1e-9):
        atol = np.full(2, rtol)
        X, status, t_stop, stats = integrate_dense(
            rhs_nonstiff, guard_none, x0, t_out, np.zeros(1), rtol, atol,
            0.0, 0.0, 100000, True)
        assert status == SUCCESS and t_stop == 2.0
        assert stats[0] < 0.2 * t_out.size, stats   # outputs are interpolated
        scaled = np.abs(X - exact) / (atol + rtol * np.abs(exact))
        assert scaled.max() < 20.0, (rtol, scaled.max())
        Xl, status, _, stats_l = integrate_dense(
            rhs_nonstiff, guard_none, x0, t_out, np.zeros(1), rtol, atol,
            0.0, 0.0, 100000, False)
        assert status == SUCCESS and stats_l[0] >= t_out.size - 1
        assert np.abs(X[-1] - Xl[-1]).max() < 100 * rtol * np.abs(Xl[-1]).max()


def test_default_output_mode_is_what_integrate_uses():
    t_out = np.linspace(0.0, 1.0, 11)
    args = (rhs_nonstiff, guard_none, exact_nonstiff(0.0), t_out,
            np.zeros(1), 1e-8, np.full(2, 1e-8), 0.0, 0.0, 100000)
    X, _, _, stats = integrate(*args)
    Xd, _, _, stats_d = integrate_dense(*args, DENSE_DEFAULT)
    assert np.array_equal(X, Xd) and np.array_equal(stats, stats_d)


def test_guard_stops_dense_output_run_at_crossing_time():
    """integrate() is in test_integrator_contract.py; here the dense-output mode."""
    dense = True
    t_out = np.linspace(0.0, 2.0, 5)
    h_max = 1e-3
    X, status, t_stop, stats = integrate_dense(
        rhs_growth, guard_above_two, np.array([1.0]), t_out, np.zeros(1),
        1e-8, np.array([1e-10]), 0.0, h_max, 100000, dense)
    assert status == GUARD_BASE + 7
    assert "7" in status_message(status)
    assert np.log(2.0) < t_stop <= np.log(2.0) + h_max * (1 + 1e-9)
    assert np.allclose(X[:2, 0], np.exp(t_out[:2]), rtol=1e-7)
    assert np.all(np.isnan(X[t_out > t_stop]))


def test_repeated_short_intervals_match_one_integrate_call():
    n = 20
    p, _ = linear_stiff_problem(n, seed=2)
    x0 = np.ones(n)
    t_grid = np.linspace(0.0, 1.0, 101)          # 10 ms intervals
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
    # h_next carries the step over: no restart of the step size per interval
    assert stats_loop[0] <= 1.2 * stats_one[0], (stats_loop, stats_one)


def test_a_jacobian_that_is_not_a_number_ends_the_run_as_singular():
    # sqrt(1 - x) from x = 1: the right-hand side is 0 there, but the forward difference of
    # the Jacobian steps past 1, so no step's Newton matrix can be factorised
    from fwmav.engine.common import SINGULAR
    X, status, t_stop, stats = integrate(rhs_edge, guard_none, np.array([1.0]),
                                         np.linspace(0.0, 1.0, 3), np.zeros(1), 1e-6,
                                         np.full(1, 1e-6), 0.0, 0.0, 1000)
    assert status == SINGULAR and t_stop == 0.0
    assert stats[0] == 0 and stats[1] > 0          # no step accepted, the retries rejected
    assert "singular" in status_message(status)
