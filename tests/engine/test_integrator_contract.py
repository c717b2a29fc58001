"""The contract of the stiff integrator (fwmav.engine.radau): guards, failures, step budgets
and bad input."""

import numpy as np
import pytest

from fwmav.engine import radau as engine
from fwmav.engine.common import GUARD_BASE, NON_FINITE, STEP_TOO_SMALL, SUCCESS, TOO_MANY_STEPS
from problems import (guard_above_two, guard_none, rhs_growth, rhs_nan_after_half, rhs_square,
                      rhs_vdp)


def test_guard_stops_run_with_guard_code_at_crossing_time():
    t_out = np.linspace(0.0, 2.0, 5)
    h_max = 1e-3
    X, status, t_stop, stats = engine.integrate(
        rhs_growth, guard_above_two, np.array([1.0]), t_out, np.zeros(1),
        1e-8, np.array([1e-10]), 0.0, h_max, 100000)
    assert status == GUARD_BASE + 7
    assert "7" in engine.status_message(status)
    assert np.log(2.0) < t_stop <= np.log(2.0) + h_max * (1 + 1e-9)
    assert np.allclose(X[:2, 0], np.exp(t_out[:2]), rtol=1e-7)
    assert np.all(np.isnan(X[t_out > t_stop]))


def test_blow_up_fails_near_singularity_with_nan_rows_after_it():
    t_out = np.array([0.0, 0.5, 0.9, 1.5, 2.0])
    X, status, t_stop, stats = engine.integrate(
        rhs_square, guard_none, np.array([1.0]), t_out, np.zeros(1), 1e-8,
        np.array([1e-10]), 0.0, 0.0, 100000)
    assert status in (STEP_TOO_SMALL, NON_FINITE)
    assert abs(t_stop - 1.0) < 1e-6
    assert np.allclose(X[:3, 0], 1.0 / (1.0 - t_out[:3]), rtol=1e-6)
    assert np.all(np.isnan(X[3:]))
    assert stats[0] + stats[1] < 5000


def test_non_finite_right_hand_side_stops_run_with_nan_rows_after_it():
    t_out = np.array([0.0, 0.25, 0.75, 1.0])
    X, status, t_stop, stats = engine.integrate(
        rhs_nan_after_half, guard_none, np.array([0.0]), t_out, np.zeros(1),
        1e-6, np.array([1e-8]), 0.0, 0.0, 100000)
    # f is finite up to t = 0.5: the steps approach it until too small
    assert status in (NON_FINITE, STEP_TOO_SMALL)
    assert abs(t_stop - 0.5) < 1e-6
    assert abs(X[1, 0] - 0.25) < 1e-12 and np.all(np.isnan(X[2:, 0]))
    assert stats[0] + stats[1] < 5000
    X, status, t_stop, _ = engine.integrate(
        rhs_nan_after_half, guard_none, np.array([0.0]),
        np.array([0.6, 1.0]), np.zeros(1), 1e-6, np.array([1e-8]), 0.0, 0.0,
        100)
    assert status == NON_FINITE and t_stop == 0.6 and np.isnan(X[1, 0])


def test_max_steps_is_honoured():
    max_steps = 50
    t_out = np.linspace(0.0, 0.8, 3)
    X, status, t_stop, stats = engine.integrate(
        rhs_vdp, guard_none, np.array([2.0, 0.0]), t_out, np.array([1e-6]),
        1e-10, np.full(2, 1e-10), 0.0, 0.0, max_steps)
    assert status == TOO_MANY_STEPS
    assert stats[0] + stats[1] == max_steps
    assert t_stop < 0.8 and np.all(np.isnan(X[t_out > t_stop]))


def test_non_finite_initial_state_is_reported():
    X, status, t_stop, _ = engine.integrate(
        rhs_growth, guard_none, np.array([np.nan]), np.array([0.0, 1.0]),
        np.zeros(1), 1e-6, np.array([1e-8]), 0.0, 0.0, 100)
    assert status == NON_FINITE and t_stop == 0.0
    assert engine.status_message(SUCCESS) == "ok"


def test_bad_arguments_raise_value_error():
    with pytest.raises(ValueError):
        engine.integrate(rhs_growth, guard_none, np.array([1.0]),
                         np.array([0.0, 1.0, 0.5]), np.zeros(1), 1e-6,
                         np.array([1e-8]), 0.0, 0.0, 100)
    with pytest.raises(ValueError):
        engine.integrate_interval(rhs_growth, guard_none, np.array([1.0]), 1.0, 0.0,
                                  np.zeros(1), 1e-6, np.array([1e-8]), 0.0, 0.0,
                                  100, np.zeros(4, dtype=np.int64))


@pytest.mark.parametrize("code", [1, 2, 3, 4, 105, 42])
def test_status_message_is_a_nonempty_string(code):
    assert isinstance(engine.status_message(code), str) and engine.status_message(code)
