"""What the integrators share (compiled with numba).

The stiff engine, Radau IIA (:mod:`fwmav.engine.radau`), and the explicit
Dormand–Prince method (:mod:`fwmav.engine.explicit`) are built on the pieces
here:

* the numba types of vectors and matrices and the signatures of right-hand
  sides (``f(t, x, p) -> dx/dt``) and guards (``g(t, x, p) -> int``);
* the status codes and :func:`status_message`;
* the checks of the arguments and of the initial state
  (:func:`check_interval`, :func:`start_run`) and :func:`all_finite`;
* the finite-difference Jacobian (:func:`fd_jacobian`,
  :func:`jacobian_floor`) and a small dense LU, real or complex
  (:func:`lu_factor`, :func:`lu_solve`).

Step-size control (first step, error norm, landing on output times) is in
:mod:`fwmav.engine.steps`.

What is specific to a method lives beside it: :mod:`fwmav.engine.radau_core`
(Radau IIA coefficients, the Newton iteration), :mod:`fwmav.engine.radau_dense`
(error estimate, collocation polynomial) and :mod:`fwmav.engine.radau` (its
driver); :mod:`fwmav.engine.explicit` (Dormand–Prince coefficients and driver).
"""

import numpy as np
from numba import njit, types

from .. import status as _status
from ..status import Outcome, describe

VEC = types.float64[::1]
MAT = types.float64[:, ::1]
IVEC = types.int64[::1]
RHS_SIGNATURE = VEC(types.float64, VEC, VEC)
RHS_TYPE = types.FunctionType(RHS_SIGNATURE)
#: ``f(t, x, p, dx, scratch)``: a right-hand side that writes ``ẋ`` into ``dx`` and uses
#: ``scratch`` as its own, allocating nothing (the held plant of a sampled-data run, whose
#: evaluations are most of its cost: :func:`fwmav.engine.explicit.dopri5_interval_work`).
RHS_INTO_SIGNATURE = types.void(types.float64, VEC, VEC, VEC, VEC)
GUARD_SIGNATURE = types.int64(types.float64, VEC, VEC)
GUARD_TYPE = types.FunctionType(GUARD_SIGNATURE)

# The integrators' status codes, from the one vocabulary of outcomes (fwmav.status).
SUCCESS = int(Outcome.OK)
NON_FINITE = int(Outcome.NON_FINITE)
STEP_TOO_SMALL = int(Outcome.STEP_TOO_SMALL)
TOO_MANY_STEPS = int(Outcome.TOO_MANY_STEPS)
SINGULAR = int(Outcome.SINGULAR)
GUARD_BASE = _status.GUARD_BASE

__all__ = ["VEC", "MAT", "IVEC", "RHS_SIGNATURE", "RHS_TYPE", "RHS_INTO_SIGNATURE",
           "GUARD_SIGNATURE",
           "GUARD_TYPE", "SUCCESS", "NON_FINITE", "STEP_TOO_SMALL",
           "TOO_MANY_STEPS", "SINGULAR", "GUARD_BASE", "status_message",
           "all_finite", "check_interval", "start_run", "JAC_REL", "JAC_FLOOR",
           "jacobian_floor", "fd_jacobian", "lu_factor", "lu_solve"]

#: Relative increment of the forward-difference Jacobian, larger than
#: sqrt(eps) on purpose: with eigenvalues ~1e9 the rounding noise ~eps/JAC_REL
#: of sqrt(eps) alone exceeded rtol = 1e-8 on the stiff linear test problem;
#: 1e-6 cuts it ~70x and stays harmless on Van der Pol (eps = 1e-6).
JAC_REL = 1.0e-6
#: Default floor of the Jacobian increment, delta_j = JAC_REL * max(|x_j|,
#: floor_j), used by the fixed test step (`radau_step`);
#: the drivers use floor_j from the tolerances (`jacobian_floor`).
JAC_FLOOR = 1.0e-3


def status_message(code):
    """Human-readable description of a status code (:mod:`fwmav.status`).

    Parameters
    ----------
    code : int
        Status returned by an ``integrate`` or ``integrate_interval``.

    Returns
    -------
    str
    """
    return describe(code)


@njit(cache=True, inline="always")
def copy_into(dst, src):
    """``dst[:] = src`` for 1-D arrays of equal size, element by element: numba's slice
    assignment checks the shapes and formats its error message, which alone takes seconds
    to compile in every process that compiles a caller."""
    for i in range(src.size):
        dst[i] = src[i]


@njit(cache=True)
def all_finite(v):
    """True if every entry of the vector `v` is finite."""
    for i in range(v.size):
        if not np.isfinite(v[i]):
            return False
    return True


@njit(cache=True)
def check_interval(x, t0, t1, atol, stats):
    """Argument checks of ``integrate_interval``.

    Raises
    ------
    ValueError
        If ``t1 < t0``, `atol` does not match `x` or `stats` is too short.
    """
    if not t1 >= t0:
        raise ValueError("integrate_interval needs t1 >= t0")
    if atol.size != x.size or stats.size < 4:
        raise ValueError("atol must match x and stats have 4 entries")


@njit(cache=True)
def start_run(guard, x0, t_out, p, atol):
    """Argument checks and outputs of ``integrate`` before the first step.

    Parameters
    ----------
    guard, x0, t_out, p, atol
        As for ``integrate``.

    Returns
    -------
    X : ndarray, shape (m, n)
        NaN but for ``X[0] = x0``.
    x : ndarray, shape (n,)
        A copy of `x0`.
    stats : ndarray of int64, shape (4,)
        Zeros.
    status : int
        ``SUCCESS`` to go on, else ``NON_FINITE`` (`x0` not finite) or
        ``GUARD_BASE + k`` (the guard refuses `x0` at ``t_out[0]``).

    Raises
    ------
    ValueError
        If `t_out` is empty or decreasing, or `atol` does not match `x0`.
    """
    n = x0.size
    m = t_out.size
    if m < 1:
        raise ValueError("t_out must not be empty")
    if atol.size != n:
        raise ValueError("atol must have the size of x0")
    for k in range(1, m):
        if not t_out[k] >= t_out[k - 1]:
            raise ValueError("t_out must be non-decreasing")
    stats = np.zeros(4, dtype=np.int64)
    X = np.full((m, n), np.nan)
    x = x0.copy()
    t = t_out[0]
    copy_into(X[0], x)
    if not all_finite(x):
        return X, x, stats, NON_FINITE
    g = guard(t, x, p)
    if g != 0:
        return X, x, stats, GUARD_BASE + g
    return X, x, stats, SUCCESS


@njit(cache=True)
def jacobian_floor(atol, rtol, floor):
    """Increment floors for :func:`fd_jacobian` from the tolerances.

    Parameters
    ----------
    atol, rtol : ndarray (n,), float
        Tolerances.
    floor : ndarray, shape (n,)
        Output: ``max(atol_j / max(rtol, 1e-10), 1e-30)``, the magnitude
        below which the error control of component ``j`` is absolute, taken
        as its scale (tolerance-based floors as in CVODE and MATLAB numjac).
        A fixed floor (1e-3) made Robertson at rtol = 1e-10 take 9x more
        steps (truncation error in the tiny, quadratic ``y2``).
    """
    r = max(rtol, 1e-10)
    for j in range(floor.size):
        floor[j] = max(atol[j] / r, 1e-30)


@njit(cache=True)
def fd_jacobian(rhs, t, x, p, f0, J, xwork, floor):
    """Forward-difference Jacobian ``J[i, j] = d f_i / d x_j`` at ``(t, x)`` (``n`` evaluations).

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        Right-hand side ``f(t, x, p)``.
    t, x, p : float, ndarray (n,), ndarray
        Time, state (not modified), parameters.
    f0 : ndarray, shape (n,)
        ``f(t, x, p)``, already evaluated.
    J : ndarray, shape (n, n)
        Output, overwritten.
    xwork : ndarray, shape (n,)
        Work array.
    floor : ndarray, shape (n,)
        Increment floors, e.g. from :func:`jacobian_floor`.

    Notes
    -----
    Increments ``JAC_REL max(|x_j|, floor_j)`` are signed like ``x_j`` and
    rounded so that ``x_j + delta`` is exact.
    """
    n = x.size
    for j in range(n):
        xwork[j] = x[j]
    for j in range(n):
        xj = x[j]
        delta = JAC_REL * max(abs(xj), floor[j])
        if xj < 0.0:
            delta = -delta
        xwork[j] = xj + delta
        delta = xwork[j] - xj
        fj = rhs(t, xwork, p)
        inv = 1.0 / delta
        for i in range(n):
            J[i, j] = (fj[i] - f0[i]) * inv
        xwork[j] = xj


@njit(cache=True)
def lu_factor(W, piv):
    """In-place LU factorisation with partial pivoting (``P W = L U``), real or complex.

    Parameters
    ----------
    W : ndarray of float64 or complex128, shape (n, n)
        Overwritten by ``L`` (unit lower, below the diagonal) and ``U``.
    piv : ndarray of int64, shape (n,)
        Output: at step ``k`` rows ``k`` and ``piv[k]`` were swapped.

    Returns
    -------
    bool
        False if a pivot is zero or not finite (singular matrix). Pivots are chosen
        by ``|Re| + |Im|`` (for a real matrix ``|w|``), as RADAU5 does for its
        complex system.
    """
    n = W.shape[0]
    for k in range(n):
        pk = k
        amax = abs(W[k, k].real) + abs(W[k, k].imag)
        for i in range(k + 1, n):
            a = abs(W[i, k].real) + abs(W[i, k].imag)
            if a > amax:
                amax = a
                pk = i
        if not (amax > 0.0 and amax < np.inf):
            return False
        piv[k] = pk
        if pk != k:
            for j in range(n):
                tmp = W[k, j]
                W[k, j] = W[pk, j]
                W[pk, j] = tmp
        inv = 1.0 / W[k, k]
        for i in range(k + 1, n):
            lik = W[i, k] * inv
            W[i, k] = lik
            if lik != 0.0:
                for j in range(k + 1, n):
                    W[i, j] -= lik * W[k, j]
    return True


@njit(cache=True)
def lu_solve(LU, piv, b):
    """Solve ``W y = b`` in place from the output of :func:`lu_factor` (real or complex).

    Parameters
    ----------
    LU, piv : ndarray, shapes (n, n) and (n,) int64
        Factors and pivots from :func:`lu_factor`.
    b : ndarray, shape (n,), of the dtype of ``LU``
        Right-hand side, overwritten by the solution.
    """
    n = b.size
    for k in range(n):
        pk = piv[k]
        if pk != k:
            tmp = b[k]
            b[k] = b[pk]
            b[pk] = tmp
    for i in range(1, n):
        s = b[i]
        for j in range(i):
            s -= LU[i, j] * b[j]
        b[i] = s
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= LU[i, j] * b[j]
        b[i] = s / LU[i, i]
