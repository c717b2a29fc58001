"""The explicit Dormand–Prince 5(4) integrator used between controller samples."""
import numpy as np

from fwmav.engine.common import NON_FINITE, STEP_TOO_SMALL, SUCCESS, TOO_MANY_STEPS
from fwmav.engine.explicit import ORDER, dopri5_interval
from problems import exact_nonstiff
from problems import rhs_nonstiff_into as rhs_nonstiff
from problems import rhs_square_into as rhs_square


def fixed_step_error(n_steps, t1=1.5):
    x = exact_nonstiff(0.0)
    stats = np.zeros(4, dtype=np.int64)
    grid = np.linspace(0.0, t1, n_steps + 1)
    for a, b in zip(grid[:-1], grid[1:]):
        # a huge tolerance accepts the first trial step, which is the whole interval
        dopri5_interval(rhs_nonstiff, x, a, b, np.zeros(1), 1e30, np.full(2, 1e30), 0.0, 10, stats)
    assert stats[0] == n_steps and stats[1] == 0
    return np.abs(x - exact_nonstiff(t1)).max()


def test_fixed_steps_converge_with_order_five():
    assert ORDER == 5                   # the step control's exponent is Dormand-Prince's order
    errors = np.array([fixed_step_error(n) for n in (20, 40, 80, 160)])
    slopes = np.log2(errors[:-1] / errors[1:])
    np.testing.assert_allclose(slopes, 5.0, atol=0.3)       # 5.27, 5.14, 5.07 measured


def test_adaptive_error_shrinks_with_the_tolerance_and_meets_it():
    previous = np.inf
    for rtol in (1e-4, 1e-7, 1e-10):
        x = exact_nonstiff(0.0)
        stats = np.zeros(4, dtype=np.int64)
        status, t, _ = dopri5_interval(rhs_nonstiff, x, 0.0, 2.0, np.zeros(1), rtol,
                                       np.full(2, rtol), 0.0, 100_000, stats)
        assert status == SUCCESS and t == 2.0
        err = np.abs(x - exact_nonstiff(2.0)).max()
        assert err < previous and err < 100 * rtol * np.abs(exact_nonstiff(2.0)).max()
        previous = err


def test_step_budget_exhaustion_is_reported():
    x = exact_nonstiff(0.0)
    status, t, _ = dopri5_interval(rhs_nonstiff, x, 0.0, 2.0, np.zeros(1), 1e-12,
                                   np.full(2, 1e-12), 0.0, 5, np.zeros(4, dtype=np.int64))
    assert status == TOO_MANY_STEPS and 0.0 < t < 2.0


def test_solution_that_becomes_infinite_is_reported_not_returned():
    x = np.ones(1)
    status, t, _ = dopri5_interval(rhs_square, x, 0.0, 2.0, np.zeros(1), 1e-6,
                                   np.full(1, 1e-6), 0.0, 100_000,
                                   np.zeros(4, dtype=np.int64))
    assert status in (NON_FINITE, STEP_TOO_SMALL, TOO_MANY_STEPS)
    assert abs(t - 1.0) < 1e-3 and np.all(np.isfinite(x))


def test_work_array_variant_is_the_same_integration():
    from fwmav.engine.explicit import WORK_ROWS, dopri5_interval_work
    runs = []
    for with_work in (False, True):
        x = exact_nonstiff(0.0)
        stats = np.zeros(4, dtype=np.int64)
        args = (rhs_nonstiff, x, 0.0, 2.0, np.zeros(1), 1e-8, np.full(2, 1e-8), 0.0, 100_000, stats)
        if with_work:
            out = dopri5_interval_work(*args, np.full((WORK_ROWS, 2), np.nan), np.empty(0))
        else:
            out = dopri5_interval(*args)
        runs.append((out, x, stats))
    (out_a, x_a, s_a), (out_b, x_b, s_b) = runs
    assert out_a == out_b
    np.testing.assert_array_equal(x_a, x_b)
    np.testing.assert_array_equal(s_a, s_b)
