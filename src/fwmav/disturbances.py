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
