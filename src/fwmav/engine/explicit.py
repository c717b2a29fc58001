"""Dormand–Prince 5(4): an explicit adaptive Runge–Kutta method for non-stiff intervals.

In a sampled-data run the controller, with all its high gains, acts only at the
sample instants; between two samples the plant is driven by a held command and is
not stiff (its own time scales are the rigid-body ones, far slower than a 1 ms
sample). There an explicit method costs six evaluations per step and no Jacobian,
against a Jacobian (``n`` evaluations) and LU factorisations for the implicit
engine (:mod:`.radau`).

Coefficients: J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta
formulae", J. Comput. Appl. Math. 6, 19 (1980); order 5 with an embedded order-4
solution, first same as last. Step control as in Hairer, Nørsett & Wanner, Solving
ODEs I, Sec. II.4 (Hairer's RMS norm, safety 0.9, ratio in [0.2, 10]).

**The ends of an interval are evaluated from inside it.** A right-hand side may jump at an
interval's end (a sampled command changes there, a flapping wing reverses there): the first
stage is taken at ``t0 + δ`` and a stage at the landing ``t1`` at ``t1 − δ``, with δ sixteen
units in the last place of the larger end (4e-15 s at t = 1 s). Both one-sided values are the
limits the interval's solution sees; taken exactly at ``t1``, a right-hand side that switches
at ``t ≥ t1`` (and a wingbeat's floor(t f) that rounds up) would hand the step the value
after the jump. For a smooth right-hand side the shift changes a stage by δ |ḟ|.
"""
import numpy as np
from numba import njit, types

from .common import NON_FINITE, STEP_TOO_SMALL, SUCCESS, TOO_MANY_STEPS, copy_into
from .steps import EPS, MAX_RETRIES, error_norm, step_towards

ORDER = 5
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
_A = np.zeros((7, 7))
_A[1, 0] = 1 / 5
_A[2, :2] = [3 / 40, 9 / 40]
_A[3, :3] = [44 / 45, -56 / 15, 32 / 9]
_A[4, :4] = [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729]
_A[5, :5] = [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]
_A[6, :6] = [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84]   # = b (FSAL)
#: b − b̂, the difference of the order-5 and order-4 weights.
_E = np.array([71 / 57600, 0.0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])
_SAFETY = 0.9
_FAC_MIN = 0.2
_FAC_MAX = 10.0


_RESULT = types.Tuple((types.int64, types.float64, types.float64))
#: Rows of the work array of :func:`dopri5_interval_work`: 7 stages, the trial state, the error.
WORK_ROWS = 9


@njit(cache=True)
def dopri5_interval_work(rhs, x, t0, t1, p, rtol, atol, h, max_steps, stats, work, scratch):
    """Advance ``x`` in place from `t0` to exactly `t1` with adaptive Dormand–Prince steps.

    Parameters
    ----------
    rhs : FunctionType(RHS_INTO_SIGNATURE)
        Right-hand side ``f(t, x, p, dx, scratch)``, writing ``ẋ`` into ``dx`` (a stage of
        ``work``): nothing is allocated per evaluation.
    x : ndarray (n,)
        State at `t0`, overwritten by the state at the returned time.
    t0, t1 : float
        Interval (``t1 >= t0``).
    p : ndarray
        Parameters passed to `rhs`.
    rtol, atol : float, ndarray (n,)
        Tolerances (Hairer's RMS norm, as in :func:`fwmav.engine.steps.error_norm`).
    h : float
        Trial step; ``h <= 0`` starts from the whole interval.
    max_steps : int
        Largest number of accepted + rejected steps in this call.
    stats : ndarray of int64 (4,)
        Incremented: accepted steps, rejected steps, evaluations of `rhs`, 0 (no Jacobian).
    work : ndarray (WORK_ROWS, n)
        Scratch (the stages, the trial state and the error estimate), so that a caller
        that advances many intervals allocates it once.
    scratch : ndarray
        The right-hand side's own scratch, handed to it.

    Returns
    -------
    status, t_reached, h_next : int, float, float
        ``SUCCESS``, ``NON_FINITE``, ``STEP_TOO_SMALL`` or ``TOO_MANY_STEPS``; the time
        of `x`; the step proposed for what follows (the landing does not shorten it).
    """
    n = x.size
    span = t1 - t0
    if not span > 0.0:
        return SUCCESS, t0, h
    if not h > 0.0:
        h = span
    k = work[:7]
    xs = work[7]
    err = work[8]
    t = t0
    delta = min(16.0 * EPS * max(abs(t0), abs(t1)), 0.25 * span)   # see the module's docstring
    rhs(t0 + delta, x, p, k[0], scratch)
    stats[2] += 1
    steps = retries = 0
    reject = False
    while True:
        remaining = t1 - t
        if remaining <= 4.0 * EPS * max(abs(t), abs(t1)):
            return SUCCESS, t1, h
        if steps >= max_steps:
            return TOO_MANY_STEPS, t, h
        if h < 1e-14 * max(abs(t), 1.0):
            return STEP_TOO_SMALL, t, h
        h_prop = h
        h, landing = step_towards(h, remaining, False)
        for s in range(1, 7):
            for i in range(n):
                acc = x[i]
                for j in range(s):
                    acc += h * _A[s, j] * k[j, i]
                xs[i] = acc
            ts = t + _C[s] * h
            rhs(min(ts, t1 - delta) if landing else ts, xs, p, k[s], scratch)
        stats[2] += 6
        steps += 1
        for i in range(n):
            acc = 0.0
            for j in range(7):
                acc += _E[j] * k[j, i]
            err[i] = h * acc
        errn = error_norm(err, x, xs, atol, rtol)   # xs is the order-5 solution (FSAL row)
        if not errn < np.inf:
            stats[1] += 1
            retries += 1
            if retries > MAX_RETRIES:
                return NON_FINITE, t, h
            h *= _FAC_MIN
            reject = True
            continue
        retries = 0
        fac = _SAFETY * errn ** (-1.0 / ORDER) if errn > 0.0 else _FAC_MAX
        fac = min(_FAC_MAX, max(_FAC_MIN, fac))
        if errn <= 1.0:
            stats[0] += 1
            t = t1 if landing else t + h
            copy_into(x, xs)
            copy_into(k[0], k[6])
            h_new = h * (min(fac, 1.0) if reject else fac)
            reject = False
            h = max(h_new, h_prop) if landing else h_new
            if landing:
                return SUCCESS, t, h
        else:
            stats[1] += 1
            h *= fac
            reject = True


@njit(cache=True)
def dopri5_interval(rhs, x, t0, t1, p, rtol, atol, h, max_steps, stats, scratch_size=0):
    """:func:`dopri5_interval_work` with a work array and a scratch of ``scratch_size``
    of its own (same arguments, less ``work`` and ``scratch``)."""
    return dopri5_interval_work(rhs, x, t0, t1, p, rtol, atol, h, max_steps, stats,
                                np.empty((WORK_ROWS, x.size)), np.empty(scratch_size))
