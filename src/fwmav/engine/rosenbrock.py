"""Rodas5P: an L-stable, stiffly accurate Rosenbrock method of order 5(4).

The method itself (coefficients, one step, the finite-difference ``df/dt``);
the adaptive driver is :mod:`fwmav.engine.integrate`.  The finite-difference
Jacobian, the dense LU of the stage systems and the error norm are shared
with Radau IIA and live in :mod:`fwmav.engine.common`.

Rodas5P (Steinebach 2023) has 8 stages, order 5 with an embedded order-4
solution, is L-stable (``R(z) ~ 12.5/z`` for ``z -> -inf``) and stiffly
accurate.  With ``W = I/(gamma h) - J``, ``J = df/dx(t, x)``,
``f_t = df/dt(t, x)``, a step solves for ``i = 1..8``

    W u_i = f(t + c_i h, x + sum_{j<i} a_ij u_j) + sum_{j<i} (C_ij / h) u_j
            + h d_i f_t

(Hairer & Wanner, Solving ODEs II, Sec. IV.7, eq. (7.4')).  The last rows of
``a`` equal the solution weights, so the embedded solution is the argument of
stage 8, the main solution is that plus ``u_8``, and ``u_8`` is the error
estimate.

References
----------
G. Steinebach, "Construction of Rosenbrock-Wanner method Rodas5P and numerical
benchmarks within the Julia Differential Equations package", BIT Numer. Math.
63, 27 (2023).  Coefficients: the double-precision values of that paper in
the (a, C, c, d) form, as tabulated in SciML OrdinaryDiffEq.jl
(``Rodas5PTableau``).  Checked here: the diagonal of ``Gamma`` is ``gamma``,
``sum(b) = 1``, ``c`` and ``d`` are the row sums of ``alpha`` and ``Gamma``,
several order conditions of orders 2-5 hold to 1e-14, and the tests measure
orders 5 and 4.

E. Hairer and G. Wanner, Solving Ordinary Differential Equations II, 2nd ed.,
Springer 1996, Sec. IV.7.
"""

import numpy as np
from numba import njit

from fwmav.engine.common import JAC_FLOOR, fd_jacobian, lu_factor, lu_solve

#: Classical order of the main solution.
ORDER = 5
#: Order of the embedded solution (the error estimate is O(h**(ORDER))).
EMBEDDED_ORDER = 4
#: Number of stages.
NSTAGES = 8
#: Diagonal coefficient gamma.
GAMMA = 0.21193756319429014

_A = np.zeros((8, 8))
_A[1, 0] = 3.0
_A[2, :2] = [2.849394379747939, 0.45842242204463923]
_A[3, :3] = [-6.954028509809101, 2.489845061869568, -10.358996098473584]
_A[4, :4] = [2.8029986275628964, 0.5072464736228206, -0.3988312541770524,
             -0.04721187230404641]
_A[5, :5] = [-7.502846399306121, 2.561846144803919, -11.627539656261098,
             -0.18268767659942256, 0.030198172008377946]
_A[6, :6] = _A[5, :6] + np.eye(8)[5, :6]     # stiffly accurate: rows 6-8
_A[7, :7] = _A[6, :7] + np.eye(8)[6, :7]     # are the solution weights

_C = np.zeros((8, 8))
_C[1, 0] = -14.155112264123755
_C[2, :2] = [-17.97296035885952, -2.859693295451294]
_C[3, :3] = [147.12150275711716, -1.41221402718213, 71.68940251302358]
_C[4, :4] = [165.43517024871676, -0.4592823456491126, 42.90938336958603,
             -5.961986721573306]
_C[5, :5] = [24.854864614690072, -3.0009227002832186, 47.4931110020768,
             5.5814197821558125, -0.6610691825249471]
_C[6, :6] = [30.91273214028599, -3.1208243349937974, 77.79954646070892,
             34.28646028294783, -19.097331116725623, -28.087943162872662]
_C[7, :7] = [37.80277123390563, -3.2571969029072276, 112.26918849496327,
             66.9347231244047, -40.06618937091002, -54.66780262877968,
             -9.48861652309627]

_CT = np.array([0.0, 0.6358126895828704, 0.4095798393397535,
                0.9769306725060716, 0.4288403609558664, 1.0, 1.0, 1.0])
_D = np.array([0.21193756319429014, -0.42387512638858027, -0.3384627126235924,
               1.8046452872882734, 2.325825639765069, 0.0, 0.0, 0.0])

#: Smallest half-width of the central difference in t.
DT_FLOOR = 1.0e-7


@njit(cache=True)
def fd_time_derivative(rhs, t, x, p, ft):
    """Central-difference partial derivative ``df/dt`` at ``(t, x)``.

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        Right-hand side.
    t, x, p : float, ndarray (n,), ndarray
        Time, state, parameters.
    ft : ndarray, shape (n,)
        Output, overwritten.

    Notes
    -----
    Two evaluations of `rhs`, at ``t -+ delta`` with
    ``delta = max(DT_FLOOR, 64 eps |t|)``; the divisor is the exact distance
    of the two sample times.
    """
    delta = max(DT_FLOOR, 64.0 * 2.220446049250313e-16 * abs(t))
    tp = t + delta
    tm = t - delta
    fp = rhs(tp, x, p)
    fm = rhs(tm, x, p)
    inv = 1.0 / (tp - tm)
    for i in range(x.size):
        ft[i] = (fp[i] - fm[i]) * inv


@njit(cache=True)
def rodas5p_stages(rhs, t, x, h, p, f0, J, ft, W, piv, K, xs, x_new, err):
    """One Rodas5P step from ``(t, x)`` with given ``f``, Jacobian and ``f_t``.

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        Right-hand side.
    t, x, h, p : float, ndarray (n,), float, ndarray
        Time, state at `t` (not modified), step, parameters.
    f0, J, ft : ndarray, shapes (n,), (n, n), (n,)
        ``f``, ``df/dx`` and ``df/dt`` at ``(t, x)``.
    W, piv, K : ndarray, shapes (n, n), (n,) int64, (8, n)
        Work: LU factors of ``I/(gamma h) - J``, pivots, stages ``u_i``.
    xs : ndarray, shape (n,)
        Work: stage arguments; on return the embedded (order 4) solution.
    x_new : ndarray, shape (n,)
        Output: order-5 solution at ``t + h``.
    err : ndarray, shape (n,)
        Output: error estimate ``x_new - xs`` (= ``u_8``).

    Returns
    -------
    bool
        False if ``I/(gamma h) - J`` could not be factorised (outputs
        undefined).  Costs 7 evaluations of `rhs`.
    """
    n = x.size
    fac = 1.0 / (GAMMA * h)
    for i in range(n):
        for j in range(n):
            W[i, j] = -J[i, j]
        W[i, i] += fac
    if not lu_factor(W, piv):
        return False
    inv_h = 1.0 / h
    for s in range(NSTAGES):
        if s == 0:
            fs = f0
        else:
            for i in range(n):
                acc = x[i]
                for j in range(s):
                    acc += _A[s, j] * K[j, i]
                xs[i] = acc
            fs = rhs(t + _CT[s] * h, xs, p)
        hd = h * _D[s]
        for i in range(n):
            acc = fs[i] + hd * ft[i]
            for j in range(s):
                acc += (_C[s, j] * inv_h) * K[j, i]
            K[s, i] = acc
        lu_solve(W, piv, K[s])
    for i in range(n):
        err[i] = K[NSTAGES - 1, i]
        x_new[i] = xs[i] + err[i]
    return True


@njit(cache=True)
def rosenbrock_step(rhs, t, x, h, p):
    """One fixed Rodas5P step, Jacobian and ``df/dt`` by finite differences.

    The Jacobian is by forward differences with the floor `JAC_FLOOR`.

    Parameters
    ----------
    rhs : FunctionType(RHS_SIGNATURE)
        Right-hand side ``f(t, x, p)``, e.g. a ``numba.cfunc``.
    t, x, h, p : float, ndarray (n,), float, ndarray
        Time, state at `t`, step (> 0), parameters.

    Returns
    -------
    x_new : ndarray, shape (n,)
        Order-5 solution at ``t + h`` (all NaN if the stage matrix is
        singular).
    err : ndarray, shape (n,)
        Error estimate; ``x_new - err`` is the embedded order-4 solution.
    """
    n = x.size
    f0 = rhs(t, x, p)
    J = np.empty((n, n))
    ft = np.empty(n)
    xw = np.empty(n)
    fd_jacobian(rhs, t, x, p, f0, J, xw, np.full(n, JAC_FLOOR), False)
    fd_time_derivative(rhs, t, x, p, ft)
    W = np.empty((n, n))
    piv = np.empty(n, dtype=np.int64)
    K = np.empty((NSTAGES, n))
    x_new = np.empty(n)
    err = np.empty(n)
    if not rodas5p_stages(rhs, t, x, h, p, f0, J, ft, W, piv, K, xw, x_new,
                          err):
        x_new[:] = np.nan
        err[:] = np.nan
    return x_new, err
