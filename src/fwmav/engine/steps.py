"""Step-size control of the drivers (compiled with numba).

What the Radau IIA driver (:mod:`fwmav.engine.radau`) and the Dormand–Prince
driver (:mod:`fwmav.engine.explicit`) share: Hairer's error norm
(:func:`error_norm`), the landing of a step on its target, an output time or
the end of an interval (:func:`step_towards`, `STRETCH`), and the limit of
consecutive failed trials (`MAX_RETRIES`).  Also Hairer's first step
(:func:`initial_step`; a Dormand–Prince interval starts from the step carried
over instead).  Each driver keeps its own controller (safety factor, bounds of
the step ratio, exponent).
"""

import numpy as np
from numba import njit

__all__ = ["EPS", "STRETCH", "MAX_RETRIES", "initial_step", "step_towards",
           "error_norm"]

#: Machine epsilon of float64.
EPS = 2.220446049250313e-16
#: A step is stretched by up to this factor to land on its target (an output
#: time, the end of an interval) rather than leave a sliver; see `step_towards`.
STRETCH = 1.05
#: Consecutive failed trials (singular matrix, non-finite values) allowed.
MAX_RETRIES = 10

#: Order ``p`` of the methods in Hairer's first-step formula
#: ``h1 = (0.01 / max(d1, d2))**(1 / (p + 1))`` (Radau IIA: 5).
_INITIAL_STEP_ORDER = 5


@njit(cache=True)
def initial_step(rhs, t0, x0, f0, p, rtol, atol, h_max, span):
    """Initial step by Hairer's heuristic (Solving ODEs I, Sec. II.4).

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        Right-hand side.
    t0, x0, f0, p : float, ndarray (n,), ndarray (n,), ndarray
        Initial time and state, ``f(t0, x0, p)``, parameters.
    rtol, atol : float, ndarray (n,)
        Tolerances.
    h_max, span : float
        Largest step allowed, length of the interval to integrate (> 0).

    Returns
    -------
    float
        Proposed first step (one extra evaluation of `rhs`).  Too large a
        proposal on a stiff problem is cut back by the first rejections.
    """
    n = x0.size
    d0 = 0.0
    d1 = 0.0
    for i in range(n):
        sc = atol[i] + rtol * abs(x0[i])
        d0 += (x0[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = np.sqrt(d0 / n)
    d1 = np.sqrt(d1 / n)
    if d0 < 1e-5 or d1 < 1e-5 or not d1 < np.inf:
        h0 = 1e-6
    else:
        h0 = 0.01 * d0 / d1
    h0 = min(h0, h_max, span)
    x1 = x0 + h0 * f0
    f1 = rhs(t0 + h0, x1, p)
    d2 = 0.0
    for i in range(n):
        sc = atol[i] + rtol * abs(x0[i])
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    d2 = np.sqrt(d2 / n) / h0
    dm = max(d1, d2)
    if not dm < np.inf:
        h1 = h0 * 1e-3
    elif dm <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / dm) ** (1.0 / (_INITIAL_STEP_ORDER + 1))
    return min(100.0 * h0, h1, h_max, span)


@njit(cache=True)
def step_towards(h, remaining, split):
    """The step to take, of proposed size `h`, towards a target `remaining` away.

    Parameters
    ----------
    h, remaining : float
        Step proposed by the error control, distance to the target (> 0).
    split : bool
        If the target is not reached: False takes `h`; True divides
        `remaining` into equal steps of at most ``STRETCH h`` and takes one,
        so that the same step (and an implicit method's LUs) serves the
        following output intervals too.

    Returns
    -------
    h_step : float
        `remaining` if ``STRETCH h`` reaches the target, else as `split` says.
    landing : bool
        True if the step ends on the target.
    """
    if STRETCH * h >= remaining:
        return remaining, True
    if split:
        return remaining / np.ceil(remaining / (STRETCH * h)), False
    return h, False


@njit(cache=True)
def error_norm(err, x, x_new, atol, rtol):
    """Weighted RMS norm of an error estimate (Hairer's norm).

    Parameters
    ----------
    err, x, x_new, atol : ndarray, shape (n,)
        Error estimate, states at the start and end of the step, absolute
        tolerances.
    rtol : float
        Relative tolerance.

    Returns
    -------
    float
        ``sqrt(mean((err_i / (atol_i + rtol max(|x_i|, |x_new_i|)))**2))``;
        ``inf`` if it is not finite.
    """
    n = err.size
    s = 0.0
    for i in range(n):
        sc = atol[i] + rtol * max(abs(x[i]), abs(x_new[i]))
        q = err[i] / sc
        s += q * q
    r = np.sqrt(s / n)
    if not r < np.inf:
        return np.inf
    return r
