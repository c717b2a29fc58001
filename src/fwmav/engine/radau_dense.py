"""Radau IIA of order 5: what is made of the converged stages of a step.

The coefficients and the Newton iteration on the stage equations are in
:mod:`fwmav.engine.radau_core`, the adaptive driver in
:mod:`fwmav.engine.radau`.  This module holds

* the filtered error estimate of the embedded order-3 method
  ``y0 + h (gamma0 f(t0, y0) + sum_i bhat_i f(Y_i))``, ``gamma0 = 1/gamma``
  (Hairer & Wanner II, eq. (8.19)-(8.20));
* the collocation polynomial of an accepted step, in Newton form, for dense
  output and for the starting values of the next step's Newton iteration;
* :func:`record_outputs`, the rows of the output times an accepted step
  reaches (landed on, or interpolated);
* :func:`radau_step`, one fixed step solved to round-off, for the tests of
  the order of accuracy.

References
----------
E. Hairer and G. Wanner, Solving Ordinary Differential Equations II, 2nd ed.,
Springer 1996, Sec. IV.8 (implementation).
"""

import numpy as np
from numba import njit

from fwmav.engine.common import JAC_FLOOR, copy_into, fd_jacobian, lu_solve
from fwmav.engine.radau_core import (
    _C, _C1, _C1M1, _C2, _C2M1, _E1, _E2, _E3, _TI11, _TI12, _TI13, _TI21,
    _TI22, _TI23, _TI31, _TI32, _TI33, factorise, newton_sweep)
from fwmav.engine.steps import error_norm


@njit(cache=True)
def error_estimate(rhs, t, x, h, p, f0, Z, E1, piv1, x_new, err, tmp, xs,
                   atol, rtol, refine, stats):
    """Filtered error estimate of the step (Hairer & Wanner II, (8.20)).

    ``err = (I - h gamma0 J)^-1 (h gamma0 f0 + sum_i e_i z_i)``, computed as
    ``E1^-1 (f0 + sum_i e_i z_i / (h gamma0))`` with the real factor ``E1``;
    if its norm is >= 1 and `refine` (first or rejected step) it is redone
    with ``f(t, x + err)`` in place of ``f0``, as RADAU5 does, which removes
    the spurious growth of the estimate for very stiff components.

    Parameters
    ----------
    rhs, t, x, h, p : as for :func:`~fwmav.engine.radau_core.newton_sweep`
    f0 : ndarray, shape (n,)
        ``f(t, x)``.
    Z, E1, piv1 : ndarray
        Converged stage increments; real factor of ``(gamma/h) I - J``.
    x_new : ndarray, shape (n,)
        Solution at ``t + h`` (for the error scale).
    err, tmp, xs : ndarray, shape (n,)
        Output estimate; work arrays.
    atol, rtol : ndarray (n,), float
        Tolerances (scale ``atol + rtol max(|x|, |x_new|)``).
    refine : bool
        Allow the second estimate.
    stats : ndarray of int64, shape (4,)
        ``stats[2]`` counts the extra `rhs` evaluation.

    Returns
    -------
    float
        Weighted RMS norm of ``err``, at least 1e-10 (``inf`` if not finite).
    """
    n = x.size
    inv_h = 1.0 / h
    for i in range(n):
        tmp[i] = (_E1 * Z[0, i] + _E2 * Z[1, i] + _E3 * Z[2, i]) * inv_h
        err[i] = f0[i] + tmp[i]
    lu_solve(E1, piv1, err)
    errn = error_norm(err, x, x_new, atol, rtol)
    if errn >= 1.0 and refine and errn < np.inf:
        for i in range(n):
            xs[i] = x[i] + err[i]
        f1 = rhs(t, xs, p)
        stats[2] += 1
        for i in range(n):
            err[i] = f1[i] + tmp[i]
        lu_solve(E1, piv1, err)
        errn = error_norm(err, x, x_new, atol, rtol)
    return max(errn, 1.0e-10)


@njit(cache=True)
def dense_coefficients(Z, x_new, cont):
    """Newton form of the collocation polynomial of an accepted step.

    Parameters
    ----------
    Z : ndarray, shape (3, n)
        Converged stage increments.
    x_new : ndarray, shape (n,)
        ``x + z_3``, the solution at the step end.
    cont : ndarray, shape (4, n)
        Output: with ``s = (t - t_new) / h`` in ``[-1, 0]`` the polynomial is
        ``cont[0] + s (cont[1] + (s - c2 + 1) (cont[2] + (s - c1 + 1)
        cont[3]))``, interpolating ``x`` at ``s = -1`` and the stages at
        ``s = c_i - 1`` (divided differences on the nodes 1, c2, c1, 0).
    """
    for i in range(x_new.size):
        z1, z2, z3 = Z[0, i], Z[1, i], Z[2, i]
        d1 = (z2 - z3) / _C2M1
        ak = (z1 - z2) / (_C1 - _C2)
        d2 = (ak - d1) / _C1M1
        acont3 = (ak - z1 / _C1) / _C2
        cont[0, i] = x_new[i]
        cont[1, i] = d1
        cont[2, i] = d2
        cont[3, i] = d2 - acont3


@njit(cache=True)
def dense_value(cont, s, out):
    """Evaluate the collocation polynomial of :func:`dense_coefficients`.

    Parameters
    ----------
    cont : ndarray, shape (4, n)
        Coefficients.
    s : float
        ``(t - t_new) / h``; ``[-1, 0]`` inside the step.
    out : ndarray, shape (n,)
        Output: the interpolated state (error O(h**4): stage order 3).
    """
    a = s - _C2M1
    b = s - _C1M1
    for i in range(out.size):
        out[i] = cont[0, i] + s * (cont[1, i] + a * (cont[2, i]
                                                     + b * cont[3, i]))


@njit(cache=True)
def record_outputs(X, t_out, k, t, x, cont, h, interpolate):
    """Write the rows ``X[k:]`` of the output times up to `t`, reached by a step
    of size `h` ending at ``(t, x)``; return the index of the next output time.

    Rows of times before `t` get ``x`` or, if `interpolate`, the value of the
    step's collocation polynomial `cont` (:func:`dense_value`).
    """
    while k < t_out.size and t_out[k] <= t:
        if t_out[k] == t or not interpolate:
            copy_into(X[k], x)
        else:
            dense_value(cont, (t_out[k] - t) / h, X[k])
        k += 1
    return k


@njit(cache=True)
def starting_values(cont, ratio, Z, W):
    """Stage increments of the next step extrapolated from the last polynomial.

    Parameters
    ----------
    cont : ndarray, shape (4, n)
        Coefficients of the last accepted step.
    ratio : float
        New step over the step of `cont`.
    Z, W : ndarray, shape (3, n)
        Outputs: ``z_i = u(t_new + c_i h) - x_new`` and ``(T^-1 x I) Z``.
    """
    n = cont.shape[1]
    for s in range(3):
        q = _C[s] * ratio
        a = q - _C2M1
        b = q - _C1M1
        for i in range(n):
            Z[s, i] = q * (cont[1, i] + a * (cont[2, i] + b * cont[3, i]))
    for i in range(n):
        z1, z2, z3 = Z[0, i], Z[1, i], Z[2, i]
        W[0, i] = _TI11 * z1 + _TI12 * z2 + _TI13 * z3
        W[1, i] = _TI21 * z1 + _TI22 * z2 + _TI23 * z3
        W[2, i] = _TI31 * z1 + _TI32 * z2 + _TI33 * z3


@njit(cache=True)
def radau_step(rhs, t, x, h, p):
    """One fixed Radau IIA step with the stage equations solved to round-off.

    For tests of the order of accuracy: forward-difference Jacobian (floor
    `JAC_FLOOR`), zero starting values, up to 60 simplified Newton
    iterations until the correction stops decreasing below ``1e-14``.

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        Right-hand side ``f(t, x, p)``.
    t, x, h, p : float, ndarray (n,), float, ndarray
        Time, state at `t`, step (> 0), parameters.

    Returns
    -------
    x_new : ndarray, shape (n,)
        Order-5 solution at ``t + h`` (NaN if the iteration failed).
    err : ndarray, shape (n,)
        Filtered error estimate (a vector, not a norm).
    """
    n = x.size
    f0 = rhs(t, x, p)
    J = np.empty((n, n))
    xs = np.empty(n)
    fd_jacobian(rhs, t, x, p, f0, J, xs, np.full(n, JAC_FLOOR))
    E1 = np.empty((n, n))
    E2 = np.empty((n, n), dtype=np.complex128)
    piv1 = np.empty(n, dtype=np.int64)
    piv2 = np.empty(n, dtype=np.int64)
    Z = np.zeros((3, n))
    W = np.zeros((3, n))
    F = np.empty((3, n))
    cw = np.empty(n, dtype=np.complex128)
    x_new = np.full(n, np.nan)
    err = np.full(n, np.nan)
    if not factorise(J, h, E1, piv1, E2, piv2):
        return x_new, err
    scal = 1.0 + np.abs(x)
    last = np.inf
    for _ in range(60):
        d = newton_sweep(rhs, t, x, h, p, Z, W, F, xs, scal, E1, piv1, E2,
                         piv2, cw)
        if not d < np.inf:
            return x_new, err
        if d == 0.0 or (d < 1e-14 and d >= 0.5 * last):
            break
        last = d
    for i in range(n):
        x_new[i] = x[i] + Z[2, i]
    stats = np.zeros(4, dtype=np.int64)
    error_estimate(rhs, t, x, h, p, f0, Z, E1, piv1, x_new, err,
                   np.empty(n), xs, np.ones(n), 1.0, False, stats)
    return x_new, err
