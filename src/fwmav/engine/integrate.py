"""Adaptive driver for the Rodas5P Rosenbrock method (compiled with numba).

The second engine, kept as an independent cross-check of the default Radau IIA
(:mod:`fwmav.engine.radau`): on the stiff loops this stage-order-1 method loses
order at tight tolerances (docs/paper-notes.md, "Engine").

Right-hand sides and guards are numba first-class functions (e.g.
``@numba.cfunc(RHS_SIGNATURE, cache=True)`` and
``@numba.cfunc(GUARD_SIGNATURE, cache=True)`` objects), so that everything
here is compiled once and cached on disk, and callable from other njit code::

    X, status, t_stop, stats = integrate(rhs, guard, x0, t_out, p, 1e-8,
                                         atol, 0.0, 0.0, 100_000)

Step-size control follows Hairer & Wanner (Solving ODEs II, Sec. IV.7 and
the code RODAS): Hairer's RMS error norm, safety factor 0.9, step ratio in
[0.2, 6], Gustafsson's predictive controller, no growth right after a
rejection.  The Jacobian is recomputed at every accepted state (kept after
a rejection, when only the factorisation of ``I/(gamma h) - J`` is redone),
by central differences for ``rtol < CENTRAL_JACOBIAN_RTOL`` (always, by
default) and forward ones otherwise, with increments
``c max(|x_j|, atol_j / rtol)`` (see :func:`fwmav.engine.common.fd_jacobian`).
The error estimate is filtered through ``(I - gamma h J)^-1`` as in Radau5.
Both choices and their measurements: docs/paper-notes.md, "Engine".

The method is in :mod:`fwmav.engine.rosenbrock`; the types, signatures,
status codes, first step and the other pieces shared with Radau IIA are in
:mod:`fwmav.engine.common` and re-exported here under their old names.
"""

import numpy as np
from numba import njit

from fwmav.engine.common import (
    GUARD_BASE, GUARD_SIGNATURE, NON_FINITE, RHS_SIGNATURE, SINGULAR, STEP_TOO_SMALL,
    SUCCESS, TOO_MANY_STEPS, all_finite, check_interval, error_norm, fd_jacobian,
    initial_step, jacobian_floor, lu_solve, start_run, status_message)
from fwmav.engine.rosenbrock import (
    EMBEDDED_ORDER, GAMMA, NSTAGES, fd_time_derivative, rodas5p_stages)

__all__ = ["RHS_SIGNATURE", "GUARD_SIGNATURE", "SUCCESS", "NON_FINITE",
           "STEP_TOO_SMALL", "TOO_MANY_STEPS", "SINGULAR", "GUARD_BASE",
           "CENTRAL_JACOBIAN_RTOL", "status_message", "initial_step", "integrate_interval",
           "integrate"]

_SAFETY = 0.9
_FAC_MIN = 0.2          # smallest step ratio h_new / h
_FAC_MAX = 6.0          # largest step ratio h_new / h
_FAC_FIRST_REJECT = 0.1  # ratio after a rejected very first step
_EXPO = 1.0 / (EMBEDDED_ORDER + 1)
_HMIN_REL = 1.0e-14
_HMIN_ABS = 1.0e-18
_STRETCH = 1.05         # stretch a step by up to 5 % to land on t1
_MAX_RETRIES = 10       # consecutive singular / non-finite trials allowed
_EPS = 2.220446049250313e-16
#: Below this rtol the Jacobian is taken by central differences (see
#: :func:`fwmav.engine.common.fd_jacobian`), above by forward ones; 1.0
#: means always central (see the module docstring for the measurements).
CENTRAL_JACOBIAN_RTOL = 1.0


@njit(cache=True)
def _advance(rhs, guard, x, t0, t1, p, rtol, atol, h, h_max, max_steps,
             stats, f0, J, ft, W, piv, K, xs, x_new, err, floor):
    """Core loop of :func:`integrate_interval` on preallocated work arrays."""
    n = x.size
    if not t1 > t0:
        return SUCCESS, t0, h
    hmax = h_max if h_max > 0.0 else np.inf
    central = rtol < CENTRAL_JACOBIAN_RTOL
    t = t0
    f0[:] = rhs(t, x, p)
    stats[2] += 1
    if not (all_finite(x) and all_finite(f0)):
        return NON_FINITE, t, h
    if not h > 0.0:
        h = initial_step(rhs, t, x, f0, p, rtol, atol, hmax, t1 - t0)
        stats[2] += 1
    h = min(h, hmax)
    need_f0, need_jac, reject = False, True, False
    have_prev, h_prev, err_prev = False, 0.0, 0.0   # Gustafsson memory
    retries = steps = 0
    while True:
        remaining = t1 - t
        if remaining <= max(4.0 * _EPS * max(abs(t), abs(t1)), _HMIN_ABS):
            return SUCCESS, t1, h
        if need_f0:
            f0[:] = rhs(t, x, p)
            stats[2] += 1
            if not all_finite(f0):
                return NON_FINITE, t, h
            need_f0 = False
        if h < max(_HMIN_REL * abs(t), _HMIN_ABS):
            return STEP_TOO_SMALL, t, h
        if steps >= max_steps:
            return TOO_MANY_STEPS, t, h
        h_prop = h
        landing = _STRETCH * h >= remaining
        if landing:
            h = remaining
        if need_jac:
            fd_jacobian(rhs, t, x, p, f0, J, xs, floor, central)
            fd_time_derivative(rhs, t, x, p, ft)
            stats[2] += (2 * n if central else n) + 2
            stats[3] += 1
            need_jac = False
        steps += 1
        factorised = rodas5p_stages(rhs, t, x, h, p, f0, J, ft, W, piv, K,
                                    xs, x_new, err)
        errn = np.inf
        if factorised:
            stats[2] += NSTAGES - 1
            # Filter the estimate through (I - gamma h J)^-1 = (gamma h W)^-1, as
            # Radau5 does (Hairer & Wanner II, Sec. IV.8): stiff components of the
            # raw estimate u_8 are damped by 1/|gamma h lambda|, so oscillatory
            # modes with |h lambda| >> 1, which the L-stable step damps anyway, no
            # longer force tiny steps; smooth components are unchanged to O(h).
            lu_solve(W, piv, err)
            scale = 1.0 / (GAMMA * h)
            for i in range(n):
                err[i] *= scale
            errn = error_norm(err, x, x_new, atol, rtol)
        if not (errn < np.inf and all_finite(x_new)):
            # singular stage matrix or overflow: retry with a smaller step
            stats[1] += 1
            retries += 1
            if retries > _MAX_RETRIES:
                return (NON_FINITE if factorised else SINGULAR), t, h
            h *= _FAC_MIN
            reject = True
            continue
        retries = 0
        # step ratio h_new / h from the error (Hairer's RODAS controller)
        q = max(1.0 / _FAC_MAX,
                min(1.0 / _FAC_MIN, errn ** _EXPO / _SAFETY))
        if errn <= 1.0:
            if have_prev:
                qg = (h_prev / h) * (errn * errn / err_prev) ** _EXPO / _SAFETY
                qg = max(1.0 / _FAC_MAX, min(1.0 / _FAC_MIN, qg))
                q = max(q, qg)
            have_prev, h_prev, err_prev = True, h, max(1.0e-2, errn)
            h_new = min(h / q, h) if reject else h / q
            if landing:
                h_new = max(h_new, h_prop)
            h_new = min(h_new, hmax)
            reject = False
            t = t1 if landing else t + h
            x[:] = x_new
            stats[0] += 1
            need_f0 = need_jac = True
            g = guard(t, x, p)
            if g != 0:
                return GUARD_BASE + g, t, h_new
            if landing:
                return SUCCESS, t, h_new
            h = h_new
        else:
            stats[1] += 1
            h = h * _FAC_FIRST_REJECT if stats[0] == 0 else h / q
            reject = True


@njit(cache=True)
def _work(atol, rtol):
    n = atol.size
    floor = np.empty(n)
    jacobian_floor(atol, rtol, floor)
    return (np.empty(n), np.empty((n, n)), np.empty(n), np.empty((n, n)),
            np.empty(n, dtype=np.int64), np.empty((NSTAGES, n)),
            np.empty(n), np.empty(n), np.empty(n), floor)


@njit(cache=True)
def integrate_interval(rhs, guard, x, t0, t1, p, rtol, atol, h, h_max,
                       max_steps, stats):
    """Advance ``x`` in place from `t0` to exactly `t1`.

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        ``f(t, x, p) -> dx/dt`` (a new array), e.g. a ``numba.cfunc``.
    guard : FunctionType(GUARD_SIGNATURE)
        ``g(t, x, p) -> 0`` if the state is acceptable, ``k > 0`` otherwise;
        checked after every accepted step.
    x : ndarray, shape (n,)
        State at `t0`; overwritten by the state at the returned time.
    t0, t1 : float
        Start and end times (``t1 >= t0``; nothing is done if equal).
    p : ndarray
        Flat parameter vector passed to `rhs` and `guard`.
    rtol, atol : float, ndarray (n,)
        Relative tolerance, absolute tolerance per component.
    h : float
        Trial first step; ``h <= 0`` chooses it with :func:`initial_step`.
    h_max : float
        Largest step; ``h_max <= 0`` means no limit.
    max_steps : int
        Largest number of (accepted + rejected) steps in this call.
    stats : ndarray of int64, shape (4,)
        Incremented in place: accepted steps, rejected steps, `rhs`
        evaluations, Jacobian evaluations.

    Returns
    -------
    status : int
        ``SUCCESS``, ``NON_FINITE``, ``STEP_TOO_SMALL``, ``TOO_MANY_STEPS``,
        ``SINGULAR`` or ``GUARD_BASE + k``.
    t_reached : float
        Time of `x` on return (`t1` on success; on a guard stop, the time of
        the accepted step whose state the guard refused).
    h_next : float
        Step the controller proposes for continuing from `t_reached` (pass it
        as `h` to the next call).  The shortening of the last step to land on
        `t1` does not reduce it.

    Raises
    ------
    ValueError
        If ``t1 < t0``, `atol` does not match `x` or `stats` is too short.

    Notes
    -----
    Work arrays (``2 n**2 + 15 n`` numbers) are allocated per call;
    :func:`integrate` allocates them once for all its output intervals.
    """
    check_interval(x, t0, t1, atol, stats)
    w = _work(atol, rtol)
    return _advance(rhs, guard, x, t0, t1, p, rtol, atol, h, h_max,
                    max_steps, stats, w[0], w[1], w[2], w[3], w[4], w[5],
                    w[6], w[7], w[8], w[9])


@njit(cache=True)
def integrate(rhs, guard, x0, t_out, p, rtol, atol, h0, h_max, max_steps):
    """Integrate ``x' = f(t, x, p)`` and return the states at `t_out`.

    Parameters
    ----------
    rhs, guard, p, rtol, atol, h_max
        As for :func:`integrate_interval`; the guard is also checked at
        ``t_out[0]``.
    x0 : ndarray, shape (n,)
        State at ``t_out[0]`` (not modified).
    t_out : ndarray, shape (m,)
        Non-decreasing output times; ``t_out[0]`` is the initial time.  Steps
        land exactly on every output time (no interpolation).
    h0 : float
        First trial step; ``h0 <= 0`` chooses it automatically.
    max_steps : int
        Largest number of accepted + rejected steps over the whole call.

    Returns
    -------
    X : ndarray, shape (m, n)
        ``X[k]`` is the state at ``t_out[k]``; rows of times after `t_stop`
        are NaN.
    status : int
        ``SUCCESS`` or the failure code (see :func:`integrate_interval`).
    t_stop : float
        Time reached (``t_out[-1]`` on success).
    stats : ndarray of int64, shape (4,)
        Accepted steps, rejected steps, `rhs` evaluations, Jacobian
        evaluations.

    Raises
    ------
    ValueError
        If `t_out` is empty or decreasing, or `atol` does not match `x0`.
    """
    X, x, stats, status = start_run(guard, x0, t_out, p, atol)
    t = t_out[0]
    if status != SUCCESS:
        return X, status, t, stats
    f0, J, ft, W, piv, K, xs, x_new, err, floor = _work(atol, rtol)
    h = h0
    for k in range(1, t_out.size):
        used = stats[0] + stats[1]
        status, t, h = _advance(rhs, guard, x, t, t_out[k], p, rtol, atol, h,
                                h_max, max_steps - used, stats, f0, J, ft, W,
                                piv, K, xs, x_new, err, floor)
        if status != SUCCESS:
            if status > GUARD_BASE and t == t_out[k]:
                X[k] = x
            return X, status, t, stats
        X[k] = x
    return X, SUCCESS, t, stats
