"""Radau IIA of order 5 (three stages): coefficients and the stage equations.

The adaptive driver is :mod:`fwmav.engine.radau`; the method (Hairer &
Wanner, Solving ODEs II, Sec. IV.8, the code RADAU5) is split in two
modules.  This one holds

* the collocation coefficients, with nodes ``c = ((4 - √6)/10, (4 + √6)/10,
  1)`` and ``A`` from the collocation conditions ``sum_j a_ij c_j**(k-1) =
  c_i**k / k`` (k = 1, 2, 3); the real eigenvalue ``gamma`` and the complex
  pair ``alpha ± i beta`` of ``A^-1`` in closed form and a real ``T`` with
  ``T^-1 A^-1 T = [[gamma, 0, 0], [0, alpha, -beta], [0, beta, alpha]]``,
  built from null vectors of ``A^-1 - lambda I`` (all derived here and
  checked at import);
* the simplified Newton iteration on the transformed stage system, which
  needs one real LU of ``(gamma/h) I - J`` and one complex LU of
  ``((alpha + i beta)/h) I - J`` (both by the small dense LU of
  :mod:`fwmav.engine.common`; numba's ``np.linalg`` costs too much per call
  for n = 15-80), and the estimate of its rounding noise
  (:func:`rounding_level`).

What is made of the converged stages (the filtered error estimate, the
collocation polynomial for dense output and starting values, the fixed test
step ``radau_step``) is in :mod:`fwmav.engine.radau_dense`.

With ``z_i = Y_i - y0`` the stage system is ``Z = h (A x I) F(Z)``; the
Newton iteration works on ``W = (T^-1 x I) Z``, and ``y1 = y0 + z_3``
(stiffly accurate).

References
----------
E. Hairer and G. Wanner, Solving Ordinary Differential Equations II, 2nd ed.,
Springer 1996, Sec. IV.5 (collocation, Radau IIA) and IV.8 (implementation).
"""

import numpy as np
from numba import njit, types

from fwmav.engine.common import lu_factor, lu_solve

CMAT = types.complex128[:, ::1]
CVEC = types.complex128[::1]

#: Classical order of the method.
ORDER = 5
#: Order of the embedded solution behind the error estimate.
EMBEDDED_ORDER = 3


def _coefficients():
    s6 = np.sqrt(6.0)
    c = np.array([(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0])
    # A from the collocation conditions: V a_i = c_i**k / k
    V = np.array([c ** 0, c, c ** 2])
    A = np.array([np.linalg.solve(V, [ci, ci ** 2 / 2.0, ci ** 3 / 3.0])
                  for ci in c])
    Ai = np.linalg.inv(A)
    cr3 = 3.0 ** (1.0 / 3.0)
    gamma = 3.0 + cr3 * cr3 - cr3                   # real eigenvalue of A^-1
    alpha = 3.0 - 0.5 * (cr3 * cr3 - cr3)           # complex pair alpha
    beta = 0.5 * (3.0 ** (5.0 / 6.0) + 3.0 ** (7.0 / 6.0))  # +- i beta

    def null_vector(lam):
        M = Ai - lam * np.eye(3)
        v = np.cross(M[0], M[1])
        return v / v[2]
    v1 = null_vector(gamma)
    v2 = null_vector(alpha + 1j * beta)
    T = np.column_stack([v1, v2.real, -v2.imag])
    TI = np.linalg.inv(T)
    lam = np.array([[gamma, 0, 0], [0, alpha, -beta], [0, beta, alpha]])
    # embedded order-3 quadrature with weight gamma0 = 1/gamma at t0
    gamma0 = 1.0 / gamma
    bhat = np.linalg.solve(V, [1.0 - gamma0, 0.5, 1.0 / 3.0])
    e = (bhat - A[2]) @ Ai / gamma0      # estimate: E1^-1 (f0 + e.z / h)
    checks = (np.abs(A @ c ** 2 - c ** 3 / 3.0).max(),
              np.abs(TI @ Ai @ T - lam).max(),
              abs(A[2] @ c ** 4 - 0.2),                       # order 5
              abs(e[0] + (13.0 + 7.0 * s6) / 3.0) / 10.0,     # RADAU5's values
              abs(e[1] - (7.0 * s6 - 13.0) / 3.0), abs(e[2] + 1.0 / 3.0))
    if max(checks) > 1e-12:
        raise AssertionError(f"Radau IIA coefficients inconsistent: {checks}")
    return c, A, T, TI, gamma, alpha, beta, e


_C, _A, _T, _TI, GAMMA, ALPHA, BETA, _E = _coefficients()
_C1, _C2 = _C[0], _C[1]
_C1M1, _C2M1 = _C[0] - 1.0, _C[1] - 1.0
_T11, _T12, _T13 = _T[0]
_T21, _T22, _T23 = _T[1]
_T31, _T32, _T33 = _T[2]
_TI11, _TI12, _TI13 = _TI[0]
_TI21, _TI22, _TI23 = _TI[1]
_TI31, _TI32, _TI33 = _TI[2]
_E1, _E2, _E3 = _E

#: Newton outcomes of :func:`newton`.
CONVERGED = 0
SLOW = 1          # predicted not to converge in time: retry with h * hfac
DIVERGED = 2      # contraction >= 0.99 or iteration limit: retry with h / 2
STAGE_NON_FINITE = 3
STAGNATED = 4     # stopped decreasing at a level <= fstag: accepted as is


@njit(cache=True)
def factorise(J, h, E1, piv1, E2, piv2):
    """LU factors of ``(gamma/h) I - J`` and ``((alpha + i beta)/h) I - J``.

    Parameters
    ----------
    J, h : ndarray (n, n), float
        Jacobian approximation, step.
    E1, piv1, E2, piv2 : ndarray
        Outputs: real and complex factors with their pivots.

    Returns
    -------
    bool
        False if either matrix is singular.
    """
    n = J.shape[0]
    fac1 = GAMMA / h
    ca = complex(ALPHA / h, BETA / h)
    for i in range(n):
        for j in range(n):
            E1[i, j] = -J[i, j]
            E2[i, j] = -J[i, j]
        E1[i, i] += fac1
        E2[i, i] += ca
    if not lu_factor(E1, piv1):
        return False
    return lu_factor(E2, piv2)


@njit(cache=True)
def newton_sweep(rhs, t, x, h, p, Z, W, F, xs, scal, E1, piv1, E2, piv2, cw):
    """One simplified Newton iteration on the transformed stage system.

    Parameters
    ----------
    rhs, t, x, h, p : FunctionType(RHS_SIGNATURE), float, ndarray, float, ndarray
        Right-hand side, step start, state there, step, parameters.
    Z, W : ndarray, shape (3, n)
        Stage increments ``z_i = Y_i - x`` and ``W = (T^-1 x I) Z``; both
        updated in place.
    F : ndarray, shape (3, n)
        Work: stage derivatives, then the Newton correction ``dW``.
    xs, scal : ndarray, shape (n,)
        Work array, error scale ``atol + rtol |x|``.
    E1, piv1, E2, piv2, cw : ndarray
        Factors from :func:`factorise`; complex work vector.

    Returns
    -------
    float
        RMS norm of ``dW / scal`` (RADAU5's ``DYNO``); ``inf`` if a stage
        derivative is not finite (``Z``, ``W`` then undefined).  Three
        evaluations of `rhs`.
    """
    n = x.size
    for s in range(3):
        for i in range(n):
            xs[i] = x[i] + Z[s, i]
        fs = rhs(t + _C[s] * h, xs, p)
        for i in range(n):
            F[s, i] = fs[i]
    fac1 = GAMMA / h
    alphn = ALPHA / h
    betan = BETA / h
    for i in range(n):
        a1, a2, a3 = F[0, i], F[1, i], F[2, i]
        g1 = _TI11 * a1 + _TI12 * a2 + _TI13 * a3
        g2 = _TI21 * a1 + _TI22 * a2 + _TI23 * a3
        g3 = _TI31 * a1 + _TI32 * a2 + _TI33 * a3
        F[0, i] = g1 - fac1 * W[0, i]
        cw[i] = complex(g2 - alphn * W[1, i] + betan * W[2, i],
                        g3 - betan * W[1, i] - alphn * W[2, i])
    lu_solve(E1, piv1, F[0])
    lu_solve(E2, piv2, cw)
    s2 = 0.0
    for i in range(n):
        d1, d2, d3 = F[0, i], cw[i].real, cw[i].imag
        si = 1.0 / scal[i]
        s2 += (d1 * si) ** 2 + (d2 * si) ** 2 + (d3 * si) ** 2
        w1 = W[0, i] + d1
        w2 = W[1, i] + d2
        w3 = W[2, i] + d3
        W[0, i], W[1, i], W[2, i] = w1, w2, w3
        Z[0, i] = _T11 * w1 + _T12 * w2 + _T13 * w3
        Z[1, i] = _T21 * w1 + _T22 * w2 + _T23 * w3
        Z[2, i] = _T31 * w1 + _T32 * w2 + _T33 * w3
    r = np.sqrt(s2 / (3 * n))
    if not r < np.inf:
        return np.inf
    return r


@njit(cache=True)
def newton(rhs, t, x, h, p, Z, W, F, xs, scal, E1, piv1, E2, piv2, cw, fnewt,
           faccon, theta_min, nit, fstag):
    """Simplified Newton iteration with RADAU5's stopping and divergence tests.

    Parameters
    ----------
    rhs, t, x, h, p, Z, W, F, xs, scal, E1, piv1, E2, piv2, cw
        As for :func:`newton_sweep`; ``Z`` and ``W`` hold the starting values.
    fnewt : float
        Tolerance of the iteration (in units of `scal`).
    faccon : float
        ``theta / (1 - theta)`` carried over from the previous step (RADAU5
        raises it to the power 0.8 before the call).
    theta_min : float
        Initial contraction estimate (RADAU5's ``THET``).
    nit : int
        Largest number of iterations.
    fstag : float
        Accept the iterate (``STAGNATED``) instead of failing when the
        iteration stops contracting, is predicted not to reach `fnewt` or
        reaches `nit` while ``|dW| <= fstag`` (0: never); a multiple of
        :func:`rounding_level`.  The corrections then are rounding noise of
        the stage derivatives, which no reduction of ``h`` removes.

    Returns
    -------
    code : int
        ``CONVERGED``, ``STAGNATED`` (use the iterate), ``SLOW`` (retry
        with ``h * hfac``), ``DIVERGED`` (retry with ``h / 2``) or
        ``STAGE_NON_FINITE``.
    newt : int
        Iterations done (3 `rhs` evaluations each).
    faccon, theta : float
        Updated ``theta / (1 - theta)`` and contraction estimate (stays
        `theta_min` after a one-iteration convergence).
    hfac : float
        Step factor for ``SLOW`` (Hairer & Wanner II, Sec. IV.8).
    """
    theta = theta_min
    dynold = 1.0
    thqold = 1.0
    newt = 0
    dyno = np.inf
    while True:
        if newt >= nit:
            if dyno <= fstag:
                return STAGNATED, newt, faccon, theta, 1.0
            return DIVERGED, newt, faccon, theta, 0.5
        dyno = newton_sweep(rhs, t, x, h, p, Z, W, F, xs, scal, E1, piv1, E2,
                            piv2, cw)
        newt += 1
        if not dyno < np.inf:
            return STAGE_NON_FINITE, newt, faccon, theta, 0.5
        if newt > 1 and newt < nit:
            thq = dyno / dynold
            theta = thq if newt == 2 else np.sqrt(thq * thqold)
            thqold = thq
            if theta < 0.99:
                faccon = theta / (1.0 - theta)
                dyth = faccon * dyno * theta ** (nit - 1 - newt) / fnewt
                if dyth >= 1.0:
                    if dyno <= fstag:
                        return STAGNATED, newt, faccon, theta, 1.0
                    qnewt = max(1.0e-4, min(20.0, dyth))
                    hfac = 0.8 * qnewt ** (-1.0 / (4.0 + nit - 1 - newt))
                    return SLOW, newt, faccon, theta, hfac
            elif dyno <= fstag:
                return STAGNATED, newt, faccon, theta, 1.0
            else:
                return DIVERGED, newt, faccon, theta, 0.5
        dynold = max(dyno, 2.220446049250313e-16)
        if faccon * dyno <= fnewt:
            return CONVERGED, newt, faccon, theta, 1.0


_TI_ROW = float(np.abs(_TI).sum(axis=1).max())


@njit(cache=True)
def rounding_level(J, x, E1, piv1, scal, tmp):
    """Expected size of the rounding noise in a Newton correction.

    A relative rounding ``eps`` of the state changes ``f`` by about
    ``eps sum_j |J_ij x_j|``; through the transformation and the linear
    solves this becomes noise in ``dW`` that no iteration and no smaller
    step removes.  On the closed loops (gains of 1e9-1e10 1/s**2 acting on
    angles of 0.2 rad) it reaches the Newton tolerance of paper-pd at rtol
    ~ 1e-9 and the error tolerance of the attitude observer of
    paper-nn-output-feedback at rtol ~ 1e-8.

    Parameters
    ----------
    J, x : ndarray, shapes (n, n), (n,)
        Jacobian approximation and state.
    E1, piv1 : ndarray
        Real factor of ``(gamma/h) I - J``.
    scal : ndarray, shape (n,)
        Error scale of the Newton norm.
    tmp : ndarray, shape (n,)
        Work array.

    Returns
    -------
    float
        RMS over the components of ``max|T^-1| |E1^-1 eps |J| |x|| / scal``,
        comparable with the norm returned by :func:`newton_sweep`.
    """
    n = x.size
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += abs(J[i, j] * x[j])
        tmp[i] = 2.220446049250313e-16 * acc
    lu_solve(E1, piv1, tmp)
    s2 = 0.0
    for i in range(n):
        s2 += (tmp[i] / scal[i]) ** 2
    return _TI_ROW * np.sqrt(s2 / n)
