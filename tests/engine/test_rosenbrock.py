"""Tests of the Rodas5P integrator (fwmav.engine.rosenbrock / .integrate)."""

import numpy as np

from fwmav.engine.common import SUCCESS
from fwmav.engine.integrate import integrate, integrate_interval
from fwmav.engine.rosenbrock import EMBEDDED_ORDER, ORDER, rosenbrock_step
from problems import (
    exact_nonstiff, guard_none, interval_runner, linear_stiff_problem, rhs_linear,
    rhs_nonstiff, rhs_prothero_robinson, rhs_robertson, rhs_vdp,
    robertson_reference, vdp_reference)


run_sampled = interval_runner(integrate_interval)


def _fixed_step_errors(use_embedded):
    p = np.zeros(1)
    errors = []
    for n_steps in (5, 10, 20, 40, 80):
        h = 1.0 / n_steps
        x = np.array([2.0, 1.0])
        for k in range(n_steps):
            x_new, err = rosenbrock_step(rhs_nonstiff, k * h, x, h, p)
            x = x_new - err if use_embedded else x_new
        errors.append(np.abs(x - exact_nonstiff(1.0)).max())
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
    errors = np.array(errors)
    assert np.all(errors[1:] < errors[:-1]), errors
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
        assert stats[0] + stats[1] < 5000, stats


def test_stiff_linear_system_matches_analytic_solution_in_few_steps():
    n = 20
    p, exact = linear_stiff_problem(n)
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


def test_repeated_short_intervals_match_one_integrate_call():
    n = 20
    p, _ = linear_stiff_problem(n, seed=2)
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


