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

from .references import sinusoid


@njit(cache=True)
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
    d = sinusoid(t, table)[0]
    for j in range(6):
        if t >= step_time[j]:
            d[j] += step_size[j]
        for k in range(gusts.shape[0]):
            d[j] += gusts[k, 0, j] * np.sin(gusts[k, 1, j] * t + gusts[k, 2, j])
    return d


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
