"""Disturbances ``D_r(t)`` (torques, N·m) and ``D_t(t)`` (forces, N) acting on the vehicle.

The paper's disturbance, eq. (80), is ``D_i = 10 sin(t)`` on every axis of both
loops. Per axis (roll, pitch, yaw, x, y, z) a disturbance here is the sum of

- a sinusoid with an offset, ``c + A sin(ωt + φ)``, packed like the references (see
  :mod:`fwmav.references`) as a ``(4, 6)`` table — a constant is ``A = 0``, ``c ≠ 0``;
- a step of size ``s`` at time ``t_s`` (``t_s = inf``: none);
- band-limited random gusts: a sum of ``G`` sinusoids with random frequencies in a band
  and random phases, drawn once from a seeded generator (:func:`gust_table`), so a gust
  is a smooth, reproducible function of time that any integrator can follow.
"""
import numpy as np
from numba import njit

# fdlibm's sine (e_rem_pio2.c, k_sin.c, k_cos.c), with the polynomial forms of musl:
#   Copyright (C) 1993 by Sun Microsystems, Inc. All rights reserved.
#   Developed at SunPro, a Sun Microsystems, Inc. business.
#   Permission to use, copy, modify, and distribute this software is
#   freely granted, provided that this notice is preserved.
_INV_PIO2 = 6.36619772367581382433e-01      # 2/π
_PIO2_1 = 1.57079632673412561417e+00        # π/2 in three 33-bit parts and their tails
_PIO2_1T = 6.07710050650619224932e-11
_PIO2_2 = 6.07710050630396597660e-11
_PIO2_2T = 2.02226624879595063154e-21
_PIO2_3 = 2.02226624871116645580e-21
_PIO2_3T = 8.47842766036889956997e-32
_S1, _S2, _S3 = -1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04
_S4, _S5, _S6 = 2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10
_C1, _C2, _C3 = 4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05
_C4, _C5, _C6 = -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11
_SIN_LIMIT = 823549.0                       # 2^19 π/2: the reduction below is exact up to here


@njit(cache=True, error_model="numpy")
def vector_sin_into(x, out):
    """``out = sin(x)`` elementwise, several elements per instruction; returns ``out``.

    A gust is a sum of many sines, and the C library's scalar ``sin`` (some 20 ns a
    call) made it the largest cost of a sampled-data run. This is fdlibm's algorithm
    (Cody–Waite reduction by π/2 in three parts, then its sine and cosine polynomials on
    ``[−π/4, π/4]``) written without branches, so that the compiler vectorises the loop
    (3–5× faster than ``np.sin`` here). It agrees with ``np.sin`` to within 2 ulp,
    1.2e-16 in absolute terms (the last bit differs for some 15 % of arguments).
    Arrays with a non-finite element or ``|x| ≥ 823549`` go through ``np.sin`` instead.
    ``out`` may be ``x``, but the loop is vectorised only if they do not overlap.
    """
    in_range = True
    for i in range(x.size):
        in_range &= abs(x[i]) < _SIN_LIMIT
    if not in_range:
        for i in range(x.size):
            out[i] = np.sin(x[i])
        return out
    for i in range(x.size):
        xi = x[i]
        n = np.rint(xi * _INV_PIO2)         # x = n π/2 + y, |y| <~ π/4, y = y0 + y1
        r = xi - n * _PIO2_1
        t, w = r, n * _PIO2_2
        r = t - w
        w = n * _PIO2_2T - ((t - r) - w)
        t, w = r, n * _PIO2_3
        r = t - w
        w = n * _PIO2_3T - ((t - r) - w)
        y0 = r - w
        y1 = (r - y0) - w
        z = y0 * y0
        zz = z * z
        v = z * y0
        rs = _S2 + z * (_S3 + z * _S4) + z * zz * (_S5 + z * _S6)
        sin_y = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * _S1)
        rc = z * (_C1 + z * (_C2 + z * _C3)) + zz * zz * (_C4 + z * (_C5 + z * _C6))
        hz = 0.5 * z
        wc = 1.0 - hz
        cos_y = wc + (((1.0 - wc) - hz) + (z * rc - y0 * y1))
        quadrant = np.int64(n) & 3
        s = cos_y if quadrant & 1 else sin_y
        out[i] = -s if quadrant & 2 else s
    return out


@njit(cache=True, error_model="numpy", inline="always")
def disturbance_into(t, v, table, step_time, step_size, gusts, n_gusts, out, work):
    """The disturbance vector at time ``t`` into ``out`` (6,); see :func:`disturbance`.

    The parameters are read from the flat array ``v`` (the parameter vector of a run), so
    that no views of it are made on the hot path: the (4, 6) sinusoid table row-major at
    ``v[table:]``, the step times and sizes at ``v[step_time:]`` and ``v[step_size:]``,
    and ``n_gusts`` gust components (``n_gusts``, 3, 6) row-major at ``v[gusts:]``.
    ``work`` is scratch of at least ``12 n_gusts`` floats. The sines of the gusts are
    taken all at once by :func:`vector_sin_into`; a sinusoid of zero amplitude is skipped
    (a constant axis costs no ``sin``).
    """
    n = 6 * n_gusts
    for k in range(n_gusts):                # phases ω_k t + φ_k of axis j at work[6 k + j]
        row = gusts + 18 * k
        for j in range(6):
            work[6 * k + j] = v[row + 6 + j] * t + v[row + 12 + j]
    gust_sin = vector_sin_into(work[:n], work[n:2 * n])     # not in place: that is not vectorised
    for j in range(6):
        amplitude, d = v[table + j], v[table + 18 + j]      # rows A, ω, φ, c
        if amplitude != 0.0:
            d += amplitude * np.sin(v[table + 6 + j] * t + v[table + 12 + j])
        if t >= v[step_time + j]:
            d += v[step_size + j]
        out[j] = d
    for k in range(n_gusts):                # k outer: the six sums advance side by side
        row = gusts + 18 * k
        for j in range(6):
            out[j] += v[row + j] * gust_sin[6 * k + j]
    return out


@njit(cache=True, error_model="numpy")
def disturbance(t, table, step_time, step_size, gusts):
    """The disturbance vector at time ``t`` (eq. 80 plus steps and gusts).

    Parameters
    ----------
    t : float
        Time, s.
    table : ndarray (4, 6)
        Sinusoid table: amplitude, angular frequency, phase, offset per axis.
    step_time, step_size : ndarray (6,)
        Step times (s; ``inf`` = no step) and sizes.
    gusts : ndarray (G, 3, 6)
        Gust components: amplitude, angular frequency (rad/s), phase per axis.

    Returns
    -------
    ndarray (6,)
    """
    n_gusts = gusts.shape[0]
    v = np.concatenate((table.ravel(), step_time, step_size, gusts.ravel()))
    return disturbance_into(t, v, 0, 24, 30, 36, n_gusts, np.empty(6), np.empty(12 * n_gusts))


# In a sampled-data run the smooth part of the disturbance (sinusoid and gusts) is
# evaluated from its Taylor polynomial about a sample instant, exact to rounding over the
# span of samples it serves (taylor_span): a gust of G components costs 6 G sines per evaluation, the polynomial N
# multiply-adds per axis (docs/paper-notes.md, "Realism options").

def taylor_order(omega_max, interval, max_order):
    """Smallest order ``N <= max_order`` at which the Taylor polynomial of a sum of sinusoids
    with angular frequencies up to ``omega_max`` is exact to rounding over ``interval``.

    The remainder of a sinusoid of amplitude ``a`` after the term of order ``N`` is at most
    ``a (ω h)^(N+1) / (N+1)!``; ``N`` is the first order at which this is below ``2⁻⁵³ a``
    for ``h = interval``. Returns -1 (evaluate exactly) if no order up to ``max_order`` is.
    """
    x = omega_max * interval
    bound = x
    for order in range(max_order + 1):
        if bound <= 2.0 ** -53:
            return order
        bound *= x / (order + 2)
    return -1


def taylor_span(omega_max, period, max_order, max_samples=64):
    """How many sample periods one Taylor polynomial covers, and its order.

    The largest ``M <= max_samples`` for which :func:`taylor_order` over ``M·period`` is an
    order (the polynomial is then re-expanded every ``M`` samples, which costs 6 G sines
    and cosines, while evaluating it costs ``N`` multiply-adds per axis), and that order:
    ``(M, N)``. ``(1, -1)`` if even one period needs exact evaluation.
    """
    for samples in range(max_samples, 0, -1):
        order = taylor_order(omega_max, samples * period, max_order)
        if order >= 0:
            return samples, order
    return 1, -1


def smooth_omega_max(table, gusts):
    """Largest angular frequency (rad/s) of the sinusoid table (4, 6) and the gusts (G, 3, 6)
    among the terms of non-zero amplitude; 0 if there are none."""
    table, gusts = np.asarray(table).reshape(4, 6), np.asarray(gusts).reshape(-1, 3, 6)
    omegas = np.concatenate([np.abs(table[1][table[0] != 0]),
                             np.abs(gusts[:, 1][gusts[:, 0] != 0])])
    return float(omegas.max()) if omegas.size else 0.0


@njit(cache=True, error_model="numpy")
def taylor_coefficients_into(t0, v, table, gusts, n_gusts, order, out, work):
    """Taylor coefficients about ``t0`` of the smooth disturbance, sinusoid plus gusts.

    ``out[6 m + j] = D_j^(m)(t0) / m!`` for ``m = 0 … order`` (the step is not smooth and
    is left to :func:`taylor_disturbance_into`). Parameters are read from ``v`` as in
    :func:`disturbance_into`; ``work`` has at least ``30 n_gusts`` floats. The derivatives
    of ``a sin(ωt + φ)`` are ``a ω^m sin(ωt + φ + mπ/2)``: the terms cycle through
    ``sin, cos, −sin, −cos``. ``out`` must not overlap the tables in ``v``.
    """
    n = 6 * n_gusts
    phase, sines, cosines = work[:n], work[n:2 * n], work[2 * n:3 * n]
    factor, omega = work[3 * n:4 * n], work[4 * n:5 * n]
    for k in range(n_gusts):
        row = gusts + 18 * k
        for j in range(6):
            factor[6 * k + j] = v[row + j]
            omega[6 * k + j] = v[row + 6 + j]
            phase[6 * k + j] = v[row + 6 + j] * t0 + v[row + 12 + j]
    vector_sin_into(phase, sines)
    for i in range(n):
        phase[i] += 0.5 * np.pi
    vector_sin_into(phase, cosines)
    s0, c0, f0, w0 = np.empty(6), np.empty(6), np.empty(6), np.empty(6)
    for j in range(6):                      # the sinusoid of each axis, with libm
        w0[j] = v[table + 6 + j]
        x = w0[j] * t0 + v[table + 12 + j]
        s0[j], c0[j], f0[j] = np.sin(x), np.cos(x), v[table + j]
    acc = np.empty(6)
    for m in range(order + 1):
        q = m & 3
        trig = sines if q % 2 == 0 else cosines
        direct = s0 if q % 2 == 0 else c0
        sign = 1.0 if q < 2 else -1.0
        for j in range(6):
            acc[j] = f0[j] * direct[j]
            f0[j] *= w0[j] / (m + 1)
        for k in range(n_gusts):            # the six sums side by side
            for j in range(6):
                acc[j] += factor[6 * k + j] * trig[6 * k + j]
        for j in range(6):
            out[6 * m + j] = sign * acc[j]
        scale = 1.0 / (m + 1)
        for i in range(n):
            factor[i] *= omega[i] * scale
    for j in range(6):
        out[j] += v[table + 18 + j]          # the offset
    return out


@njit(cache=True, error_model="numpy", inline="always")
def taylor_disturbance_into(t, v, coefficients, t0, order, step_time, step_size, out):
    """The disturbance at ``t`` from the Taylor polynomial at ``v[coefficients:]`` about
    ``t0`` (:func:`taylor_coefficients_into`), plus the steps at ``v[step_time:]``."""
    tau = t - t0
    for j in range(6):
        d = v[coefficients + 6 * order + j]
        for m in range(order - 1, -1, -1):
            d = d * tau + v[coefficients + 6 * m + j]
        if t >= v[step_time + j]:
            d += v[step_size + j]
        out[j] = d
    return out


def gust_table(std, band_hz, components, seed):
    """Random gust components whose sum has standard deviation ``std`` per axis.

    Parameters
    ----------
    std : array_like (6,)
        Standard deviation of the gust on each axis (N·m or N); 0 = no gust there.
    band_hz : (float, float)
        Frequency band (Hz), ``0 <= low < high``.
    components : int
        Number of sinusoids per axis.
    seed : int
        Seed of :func:`numpy.random.default_rng`.

    Returns
    -------
    ndarray (components, 3, 6)
        Amplitude ``std sqrt(2 / components)`` (so the variance is ``std²``), angular
        frequency uniform in the band, phase uniform in ``[0, 2π)``.
    """
    rng = np.random.default_rng(seed)
    std = np.broadcast_to(np.asarray(std, dtype=float), (6,))
    lo, hi = band_hz
    table = np.empty((components, 3, 6))
    table[:, 0, :] = std * np.sqrt(2.0 / components)
    table[:, 1, :] = 2.0 * np.pi * rng.uniform(lo, hi, size=(components, 6))
    table[:, 2, :] = rng.uniform(0.0, 2.0 * np.pi, size=(components, 6))
    return table


# ---- the default disturbance model: none beyond (80) ------------------------------------

from .components import Disturbance, compiled  # noqa: E402
from .schema.scenario import NoDisturbanceModel  # noqa: E402


@compiled
def no_disturbance(t, x, trig):
    """Nothing added to the scenario's disturbance (80)."""
    return (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)


class NoDisturbance(Disturbance):
    """No disturbance beyond the scenario's sinusoids, steps and gusts (80)."""
    name = "none"
    Table = NoDisturbanceModel
    update = no_disturbance
