"""Test problems shared by the integrator tests of ``tests/engine``.

Right-hand sides and guards as ``numba.cfunc`` objects of the engine's
signatures, exact solutions and SciPy references.  Not a test module: the
tests import it as ``from problems import ...``, which works because pytest
(default ``prepend`` import mode, no ``__init__.py`` here) puts this
directory on ``sys.path`` before importing a test file from it.
"""

import numpy as np
from numba import cfunc, njit
from scipy.integrate import solve_ivp

from fwmav.engine.common import GUARD_SIGNATURE, RHS_INTO_SIGNATURE, RHS_SIGNATURE, SUCCESS


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_nonstiff(t, x, p):
    # exact solution x0 = sin t + 2, x1 = exp(t^2 / 2)
    out = np.empty(2)
    out[0] = -x[0] * x[0] + np.cos(t) + (np.sin(t) + 2.0) ** 2
    out[1] = t * x[1]
    return out


@cfunc(RHS_INTO_SIGNATURE, cache=True)
def rhs_nonstiff_into(t, x, p, dx, scratch):
    """:func:`rhs_nonstiff` writing into ``dx`` (the held plant's form, Dormand–Prince's)."""
    dx[0] = -x[0] * x[0] + np.cos(t) + (np.sin(t) + 2.0) ** 2
    dx[1] = t * x[1]


def exact_nonstiff(t):
    """Exact solution of :func:`rhs_nonstiff` from ``x(0) = (2, 1)``."""
    t = np.asarray(t)
    return np.stack([np.sin(t) + 2.0, np.exp(t ** 2 / 2.0)], axis=-1)


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_prothero_robinson(t, x, p):
    # x' = lambda (x - sin t) + cos t, lambda = p[0]; solution sin t
    out = np.empty(1)
    out[0] = p[0] * (x[0] - np.sin(t)) + np.cos(t)
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_vdp(t, x, p):
    # Van der Pol, eps x'' = (1 - x**2) x' - x with eps = p[0]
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
    out[0] = x[0] * x[0]          # x = 1 / (1 - t) from x(0) = 1: infinite at t = 1
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_edge(t, x, p):
    """sqrt(1 - x): finite (0) at x = 1, not a number just beyond, where a forward
    difference of the Jacobian looks."""
    out = np.empty(1)
    out[0] = np.sqrt(1.0 - x[0])
    return out


@cfunc(RHS_INTO_SIGNATURE, cache=True)
def rhs_square_into(t, x, p, dx, scratch):
    dx[0] = x[0] * x[0]


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_growth(t, x, p):
    out = np.empty(1)
    out[0] = x[0]
    return out


@cfunc(RHS_SIGNATURE, cache=True)
def rhs_nan_after_half(t, x, p):
    out = np.empty(1)
    out[0] = np.nan if t > 0.5 else 1.0
    return out


@cfunc(GUARD_SIGNATURE, cache=True)
def guard_none(t, x, p):
    return 0


@cfunc(GUARD_SIGNATURE, cache=True)
def guard_above_two(t, x, p):
    if x[0] > 2.0:
        return 7
    return 0


def vdp_reference(eps, x0, t_out):
    """SciPy Radau solution of :func:`rhs_vdp` (rtol = atol = 1e-12) at `t_out`."""
    def f(t, x):
        return [x[1], ((1 - x[0] ** 2) * x[1] - x[0]) / eps]

    def jac(t, x):
        return [[0.0, 1.0],
                [(-2 * x[0] * x[1] - 1) / eps, (1 - x[0] ** 2) / eps]]

    return solve_ivp(f, (t_out[0], t_out[-1]), x0, method="Radau", rtol=1e-12,
                     atol=1e-12, jac=jac, t_eval=t_out).y.T


def robertson_reference(y0, t_out):
    """SciPy Radau solution of :func:`rhs_robertson` (rtol 1e-12, atol 1e-20)."""
    def f(t, y):
        return [-0.04 * y[0] + 1e4 * y[1] * y[2],
                0.04 * y[0] - 1e4 * y[1] * y[2] - 3e7 * y[1] ** 2,
                3e7 * y[1] ** 2]

    def jac(t, y):
        return [[-0.04, 1e4 * y[2], 1e4 * y[1]],
                [0.04, -1e4 * y[2] - 6e7 * y[1], -1e4 * y[1]],
                [0.0, 6e7 * y[1], 0.0]]

    return solve_ivp(f, (t_out[0], t_out[-1]), y0, method="Radau", rtol=1e-12,
                     atol=1e-20, jac=jac, t_eval=t_out).y.T


def linear_stiff_problem(n=20, seed=1):
    """x' = A x + forcing, eigenvalues -1 ... -1e9, exact solution.

    Returns
    -------
    p : ndarray
        Parameters of :func:`rhs_linear`.
    exact : callable
        ``exact(x0, t_out)``, the solution from ``x(0) = x0`` at `t_out`.
    """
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


def interval_runner(integrate_interval):
    """A compiled loop that calls an engine's ``integrate_interval`` once per grid interval,
    carrying the proposed step over, as the sampled-data runner does.

    Returns ``run(rhs, guard, x0, t_grid, p, rtol, atol) -> (X, status, stats)``.
    """
    @njit
    def run(rhs, guard, x0, t_grid, p, rtol, atol):
        x = x0.copy()
        X = np.empty((t_grid.size, x.size))
        X[0] = x
        stats = np.zeros(4, dtype=np.int64)
        h = 0.0
        for k in range(1, t_grid.size):
            status, t, h = integrate_interval(rhs, guard, x, t_grid[k - 1], t_grid[k], p,
                                              rtol, atol, h, 0.0, 10000, stats)
            if status != SUCCESS:
                return X[:k], status, stats
            X[k] = x
        return X, SUCCESS, stats
    return run

