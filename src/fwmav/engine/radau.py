"""Adaptive driver for the Radau IIA method of order 5 (compiled with numba).

The engine of :func:`fwmav.simulate` for continuous-time runs (the stiff
closed loops); docs/paper-notes.md, "Engine", says why this method.  Method
and step control follow Hairer & Wanner (Solving ODEs II, Sec. IV.8, the code
RADAU5); the pieces of a step are in :mod:`fwmav.engine.radau_core`
(coefficients, LUs, Newton iteration) and :mod:`fwmav.engine.radau_dense`
(error estimate, collocation polynomial, output rows), the pieces shared with
the explicit driver in :mod:`fwmav.engine.common` and :mod:`fwmav.engine.steps`.
Radau IIA has stage order 3, so unlike a Rosenbrock method (stage order 1) it
keeps its order on the stiff loops.

* Simplified Newton iteration with RADAU5's stopping test
  (``fnewt = max(10 eps / rtol, min(0.03, sqrt(rtol)))``), contraction
  estimate and step reduction on (predicted) divergence; starting values
  from the last collocation polynomial.
* Forward-difference Jacobian (central ones gave the same steps at 1.5x the
  cost), recomputed only after a step that contracted slower than
  `THETA_JACOBIAN` or after a failure with an old Jacobian.  LUs are redone
  only when ``h`` changes by more than `LU_REUSE_TOL`; ``h`` is kept for a
  proposed ratio in ``[1, KEEP_STEP_RATIO]``.
* Filtered error estimate (extra evaluation on first and rejected steps),
  safety 0.9 reduced with the Newton iterations, ratio in [0.2, 8],
  Gustafsson's predictive controller.  ``rtol`` is used as given (as SciPy
  does; RADAU5 replaces it by ``0.1 rtol**(2/3)``).
* Two additions for the rounding noise of the closed loops (a 1-ulp change
  of the state moves some derivatives by up to 1e-3 relative, see
  :func:`~fwmav.engine.radau_core.rounding_level`): a Newton iteration that
  stagnates below `NEWTON_STAGNATION` times the expected noise is accepted,
  and the error test does not ask for less than `ERROR_NOISE_FLOOR` times
  the noise.  Without them RADAU5's rules collapse the step size at rtol
  1e-9 (paper-pd) and 1e-7 (paper-nn-output-feedback), where no step size
  can meet the tests.

Outputs: by default (`DENSE_DEFAULT` False) steps land on every output time,
each output interval being split into equal steps (so that ``h`` and the LUs
carry over); ``integrate_dense(..., dense=True)`` evaluates the collocation
polynomial instead.  On the four paper scenarios (6 s, 0.01 s outputs,
rtol 1e-5 ... 1e-9) the landing mode was 2-80x more accurate in the
attitude at equal rtol and about as fast (dense output up to 30 % faster on
the small loops, up to 50 % slower on the NN ones); docs/paper-notes.md,
"Engine" explains why outputs are not interpolated.
"""

import numpy as np
from numba import njit

from fwmav.engine.common import (
    GUARD_BASE, NON_FINITE, RHS_SIGNATURE, SINGULAR, STEP_TOO_SMALL, SUCCESS,
    TOO_MANY_STEPS, all_finite, check_interval, fd_jacobian, jacobian_floor,
    copy_into, start_run, status_message)
from fwmav.engine.radau_core import (
    CONVERGED, SLOW, STAGE_NON_FINITE, STAGNATED, factorise, newton,
    rounding_level)
from fwmav.engine.radau_dense import (
    dense_coefficients, error_estimate, radau_step, record_outputs,
    starting_values)
from fwmav.engine.steps import EPS, MAX_RETRIES, initial_step, step_towards

__all__ = ["RHS_SIGNATURE", "SUCCESS", "NON_FINITE", "STEP_TOO_SMALL",
           "TOO_MANY_STEPS", "SINGULAR", "GUARD_BASE", "status_message",
           "integrate", "integrate_dense", "integrate_interval", "radau_step",
           "THETA_JACOBIAN", "NIT", "DENSE_DEFAULT"]

#: Recompute the Jacobian after a step whose Newton contraction exceeded
#: this (RADAU5's ``THET``: 0.001, or 0.1 "when Jacobians are costly"; one
#: costs n = 15-72 evaluations here, and 0.1 halved the evaluations).
THETA_JACOBIAN = 0.1
#: Largest number of Newton iterations per step (RADAU5's ``NIT``).
NIT = 7
#: Accept a Newton iterate that stops contracting once its correction is
#: below this multiple of the expected rounding noise
#: (:func:`fwmav.engine.radau_core.rounding_level`); 0 restores RADAU5.
NEWTON_STAGNATION = 10.0
#: Floor of the absolute tolerance in the error test, as a multiple of the
#: rounding noise of the step (:func:`fwmav.engine.radau_core.rounding_level`
#: per component); 0 keeps the requested atol everywhere.
ERROR_NOISE_FLOOR = 10.0
#: Reuse the LUs of step ``h_lu`` for a step ``h`` within this relative
#: distance (the Newton matrix only needs to be approximate).
LU_REUSE_TOL = 1.0e-3
#: Keep ``h`` (and the LUs) if the proposed ratio is in [1, this].
KEEP_STEP_RATIO = 1.2
#: Output mode of :func:`integrate`: False lands on every output time.
DENSE_DEFAULT = False

_SAFETY = 0.9
_CFAC = _SAFETY * (1 + 2 * NIT)
_FAC_MIN = 0.2           # smallest step ratio h_new / h
_FAC_MAX = 8.0           # largest step ratio h_new / h
_FAC_FIRST_REJECT = 0.1
_HMIN_REL = 1.0e-14
_HMIN_ABS = 1.0e-18


@njit(cache=True)
def _solve(rhs, guard, x, t_out, p, rtol, atol, h, h_max, max_steps, dense,
           X, stats, f0, J, E1, piv1, E2, piv2, Z, W, F, cont, xs, x_new, err,
           tmp, scal, cw, floor, atol_eff):
    """Core loop: advance ``x`` over ``t_out``, writing ``X[k]`` as reached.

    Returns ``(status, t_reached, h_next)``; rows of `X` for times after
    ``t_reached`` are left untouched.
    """
    n = x.size
    m = t_out.size
    t = t_out[0]
    t_end = t_out[m - 1]
    k = record_outputs(X, t_out, 1, t, x, cont, 1.0, False)
    if k >= m:
        return SUCCESS, t, h
    hmax = h_max if h_max > 0.0 else np.inf
    fnewt = max(10.0 * EPS / rtol, min(0.03, np.sqrt(rtol)))
    copy_into(f0, rhs(t, x, p))
    stats[2] += 1
    if not (all_finite(x) and all_finite(f0)):
        return NON_FINITE, t, h
    if not h > 0.0:
        h = initial_step(rhs, t, x, f0, p, rtol, atol, hmax, t_end - t)
        stats[2] += 1
    h = min(h, hmax)
    need_jac, jac_current, h_lu = True, False, 0.0
    first, reject, have_cont, h_cont = True, False, False, 1.0
    faccon, theta = 1.0, THETA_JACOBIAN
    have_prev, h_prev, err_prev = False, 0.0, 0.0   # Gustafsson memory
    retries = steps = 0
    while True:
        target = t_end if dense else t_out[k]
        remaining = target - t
        if h < max(_HMIN_REL * abs(t), _HMIN_ABS):
            return STEP_TOO_SMALL, t, h
        if steps >= max_steps:
            return TOO_MANY_STEPS, t, h
        h_prop = h
        h, landing = step_towards(h, remaining, not dense)
        if need_jac:
            fd_jacobian(rhs, t, x, p, f0, J, xs, floor)
            stats[2] += n
            stats[3] += 1
            need_jac, jac_current, h_lu = False, True, 0.0
        steps += 1
        if not abs(h - h_lu) <= LU_REUSE_TOL * h:
            if not factorise(J, h, E1, piv1, E2, piv2):
                stats[1] += 1
                retries += 1
                if retries > MAX_RETRIES:
                    return SINGULAR, t, h
                h_lu = 0.0
                h *= 0.5
                reject = True
                continue
            h_lu = h
        for i in range(n):
            scal[i] = atol[i] + rtol * abs(x[i])
        if have_cont:
            starting_values(cont, h / h_cont, Z, W)
        else:
            Z[:] = 0.0
            W[:] = 0.0
        faccon = max(faccon, EPS) ** 0.8
        fstag = NEWTON_STAGNATION * rounding_level(J, x, E1, piv1, scal, tmp)
        for i in range(n):
            atol_eff[i] = max(atol[i], ERROR_NOISE_FLOOR * abs(tmp[i]))
        code, newt, faccon, theta, hfac = newton(
            rhs, t, x, h, p, Z, W, F, xs, scal, E1, piv1, E2, piv2, cw, fnewt,
            faccon, THETA_JACOBIAN, NIT, fstag)
        stats[2] += 3 * newt
        if code == STAGNATED:
            theta = THETA_JACOBIAN      # a new Jacobian would not help
        if code != CONVERGED and code != STAGNATED:
            stats[1] += 1
            if code == STAGE_NON_FINITE:
                retries += 1
                if retries > MAX_RETRIES:
                    return NON_FINITE, t, h
            h *= hfac if code == SLOW else 0.5
            reject = True
            if not jac_current:
                need_jac = True
            continue
        for i in range(n):
            x_new[i] = x[i] + Z[2, i]
        errn = error_estimate(rhs, t, x, h, p, f0, Z, E1, piv1, x_new, err,
                              tmp, xs, atol_eff, rtol, first or reject, stats)
        if not (errn < np.inf and all_finite(x_new)):
            stats[1] += 1
            retries += 1
            if retries > MAX_RETRIES:
                return NON_FINITE, t, h
            h *= _FAC_MIN
            reject = True
            if not jac_current:
                need_jac = True
            continue
        retries = 0
        fac = min(_SAFETY, _CFAC / (newt + 2 * NIT))
        q = max(1.0 / _FAC_MAX, min(1.0 / _FAC_MIN, errn ** 0.25 / fac))
        if errn < 1.0:
            if have_prev:
                qg = (h_prev / h) * (errn * errn / err_prev) ** 0.25 / _SAFETY
                q = max(q, max(1.0 / _FAC_MAX, min(1.0 / _FAC_MIN, qg)))
            have_prev, h_prev, err_prev = True, h, max(1.0e-2, errn)
            h_new = h / q
            t_new = target if landing else t + h
            dense_coefficients(Z, x_new, cont)
            have_cont, h_cont = True, h
            if dense or landing:
                k = record_outputs(X, t_out, k, t_new, x_new, cont, h, dense)
            t = t_new
            copy_into(x, x_new)
            stats[0] += 1
            first = False
            if reject:
                h_new = min(h_new, h)
            elif h < h_prop:
                h_new = max(h_new, h_prop)   # undo the shortening to land
            h_new = min(h_new, hmax)
            reject = False
            g = guard(t, x, p)
            if g != 0:
                return GUARD_BASE + g, t, h_new
            if k >= m:
                return SUCCESS, t, h_new
            copy_into(f0, rhs(t, x, p))
            stats[2] += 1
            if not all_finite(f0):
                return NON_FINITE, t, h_new
            jac_current = False
            if theta > THETA_JACOBIAN:
                need_jac = True
            elif 1.0 <= h_new / h <= KEEP_STEP_RATIO:
                h_new = h
            h = h_new
        else:
            stats[1] += 1
            h = h * _FAC_FIRST_REJECT if first else h / q
            reject = True
            if not jac_current:
                need_jac = True


@njit(cache=True)
def _run(rhs, guard, x, t_out, p, rtol, atol, h, h_max, max_steps, dense, X,
         stats):
    """Allocate the work arrays once and run :func:`_solve`."""
    n = x.size
    floor = np.empty(n)
    jacobian_floor(atol, rtol, floor)
    return _solve(rhs, guard, x, t_out, p, rtol, atol, h, h_max, max_steps,
                  dense, X, stats, np.empty(n), np.empty((n, n)),
                  np.empty((n, n)), np.empty(n, dtype=np.int64),
                  np.empty((n, n), dtype=np.complex128),
                  np.empty(n, dtype=np.int64), np.empty((3, n)),
                  np.empty((3, n)), np.empty((3, n)), np.empty((4, n)),
                  np.empty(n), np.empty(n), np.empty(n), np.empty(n),
                  np.empty(n), np.empty(n, dtype=np.complex128), floor,
                  np.empty(n))


@njit(cache=True)
def integrate_interval(rhs, guard, x, t0, t1, p, rtol, atol, h, h_max,
                       max_steps, stats):
    """Advance ``x`` in place from `t0` to exactly `t1` with Radau IIA.

    Parameters
    ----------
    rhs, guard, p, rtol, atol, h_max
        As for :func:`integrate`.
    x : ndarray, shape (n,)
        State at `t0`; overwritten by the state at the returned time.
    t0, t1 : float
        Start and end times (``t1 >= t0``).
    h : float
        Trial first step (``<= 0``: automatic).
    max_steps : int
        Largest number of accepted + rejected steps in this call.
    stats : ndarray of int64, shape (4,)
        Incremented: accepted, rejected, `rhs` evaluations, Jacobians.

    Returns
    -------
    status : int
        ``SUCCESS`` or a failure code of :mod:`fwmav.engine.common`.
    t_reached : float
        Time of `x` on return.
    h_next : float
        Proposed next step (not reduced by the landing on `t1`).

    Raises
    ------
    ValueError
        If ``t1 < t0``, `atol` does not match `x` or `stats` is too short.

    Notes
    -----
    Jacobian, LUs and collocation polynomial are not carried from one call
    to the next (each call starts with a new Jacobian); :func:`integrate`
    keeps them over all its output times.
    """
    check_interval(x, t0, t1, atol, stats)
    t_out = np.array([t0, t1])
    X = np.empty((2, x.size))
    return _run(rhs, guard, x, t_out, p, rtol, atol, h, h_max, max_steps,
                False, X, stats)


@njit(cache=True)
def integrate_dense(rhs, guard, x0, t_out, p, rtol, atol, h0, h_max,
                    max_steps, dense):
    """:func:`integrate` with a choice of output mode.

    Parameters
    ----------
    rhs, guard, x0, t_out, p, rtol, atol, h0, h_max, max_steps
        As for :func:`integrate`.
    dense : bool
        True: steps are chosen by the error control alone and the states at
        interior output times are values of the collocation polynomial of
        the step containing them (only ``t_out[-1]`` is landed on); on a
        guard stop the rows up to the stop time are filled.  False: every
        output time is a step end, as in :func:`integrate`.

    Returns
    -------
    X, status, t_stop, stats
        As for :func:`integrate`.
    """
    X, x, stats, status = start_run(guard, x0, t_out, p, atol)
    if status != SUCCESS:
        return X, status, t_out[0], stats
    status, t, _ = _run(rhs, guard, x, t_out, p, rtol, atol, h0, h_max,
                        max_steps, dense, X, stats)
    return X, status, t, stats


@njit(cache=True)
def integrate(rhs, guard, x0, t_out, p, rtol, atol, h0, h_max, max_steps):
    """Integrate ``x' = f(t, x, p)`` with Radau IIA and return the states at `t_out`.

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        ``f(t, x, p) -> dx/dt`` (a new array), e.g. a ``numba.cfunc``.
    guard : FunctionType(GUARD_SIGNATURE)
        ``g(t, x, p) -> 0`` if the state is acceptable, ``k > 0`` otherwise;
        checked at ``t_out[0]`` and after every accepted step.
    x0 : ndarray, shape (n,)
        State at ``t_out[0]`` (not modified).
    t_out : ndarray, shape (m,)
        Non-decreasing output times; ``t_out[0]`` is the initial time.
    p : ndarray
        Flat parameter vector.
    rtol, atol : float, ndarray (n,)
        Relative tolerance, absolute tolerance per component.
    h0 : float
        First trial step; ``h0 <= 0`` chooses it automatically.
    h_max : float
        Largest step; ``h_max <= 0`` means no limit.
    max_steps : int
        Largest number of accepted + rejected steps over the whole call.

    Returns
    -------
    X : ndarray, shape (m, n)
        ``X[k]`` is the state at ``t_out[k]``; rows of times after `t_stop`
        are NaN.
    status : int
        ``SUCCESS``, ``NON_FINITE``, ``STEP_TOO_SMALL``, ``TOO_MANY_STEPS``,
        ``SINGULAR`` or ``GUARD_BASE + k``.
    t_stop : float
        Time reached (``t_out[-1]`` on success).
    stats : ndarray of int64, shape (4,)
        Accepted steps, rejected steps (including failed Newton iterations),
        `rhs` evaluations, Jacobian evaluations.

    Raises
    ------
    ValueError
        If `t_out` is empty or decreasing, or `atol` does not match `x0`.

    Notes
    -----
    Output mode `DENSE_DEFAULT` (see :func:`integrate_dense`).

    References
    ----------
    E. Hairer and G. Wanner, Solving Ordinary Differential Equations II,
    2nd ed., Springer 1996, Sec. IV.8.
    """
    return integrate_dense(rhs, guard, x0, t_out, p, rtol, atol, h0, h_max,
                           max_steps, DENSE_DEFAULT)
