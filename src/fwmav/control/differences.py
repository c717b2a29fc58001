"""Jacobians of a compiled loop by central differences, each entry at its own step.

The loop is compiled code (numba cfuncs): it takes real floats only, so neither the
complex step nor automatic differentiation reaches through it. Finite differences it
is, with two difficulties particular to these loops:

- **Scales.** One column may need very different steps for different rows. On the
  hummingbird robot the network input ``Z`` of (24)/(46) moves by ``K_2 K_1 / I ≈ 1e11``
  per radian of attitude, so the weights' rows of an angle column are linear only for
  steps below about 1e-15 rad, while the velocity rows of the same column, which
  difference ``R u ≈ m g`` against gravity, lose every digit to rounding there.
- **Stiffness.** Entries span 1e-3 to 1e18 (the high-gain observer's ``1/ε²``).

So each column is differenced at a sweep of steps ``h_k = s_j · 10^-k``, ``k = 2 … 15``
(``s_j = max(|z_j|, scale_j)``), each step rounded so that ``z_j ± h_k`` are exact, and
each *entry* takes the estimate of the step where it agrees best with its neighbours'
(the smallest of ``max(|D_k − D_{k−1}|, |D_k − D_{k+1}|)``): the truncation error of a
central difference falls as ``h²`` and its rounding error grows as ``1/h``, and between
the two the estimates agree. Of several runs of agreeing steps, the one that reaches the
smallest steps is used: at steps beyond where a nonlinearity saturates (a Gaussian of the
network far from its centre) both sides of the difference give the same value and the
estimates agree on a wrong one. Within that run the step is chosen by the disagreement plus
the rounding error, measured at the smallest steps and scaled as ``1/h``: estimates that
round alike agree by chance. That sum is returned as the entry's error estimate.

The cost is ``2 · 14`` evaluations per column, a few milliseconds for the
largest paper loop (75 states): every evaluation is the compiled loop.
"""
import numpy as np

#: The relative steps of the sweep: 1e-2 … 1e-15 times the scale of the variable.
STEPS = 10.0 ** -np.arange(2, 16)


def jacobian(function, z0, scale=1.0, steps=STEPS):
    """``∂F/∂z`` at ``z0`` of a function evaluated at many points at once.

    Parameters
    ----------
    function : callable
        ``function(Z) -> F``: ``Z`` (k, n) points, one a row; ``F`` (k, m).
    z0 : ndarray (n,)
        Where the Jacobian is taken.
    scale : float or ndarray (n,)
        Typical size of each variable (its unit): steps are ``max(|z0_j|, scale_j) · steps``.
    steps : ndarray
        Decreasing relative steps (at least three).

    Returns
    -------
    J : ndarray (m, n)
        The Jacobian; entry ``(i, j)`` from the step chosen for it (module docstring).
    error : ndarray (m, n)
        That disagreement plus the rounding error at that step: an estimate of the error
        of each entry.
    """
    z0 = np.asarray(z0, dtype=float)
    n = z0.size
    size = np.maximum(np.abs(z0), np.broadcast_to(np.asarray(scale, float), (n,)))
    h = ((z0[None, :] + size[None, :] * np.asarray(steps)[:, None]) - z0[None, :])  # exact
    n_steps = h.shape[0]
    points = np.repeat(z0[None, None, :], 2 * n_steps * n, axis=0).reshape(2, n_steps, n, n)
    columns = np.arange(n)
    points[0, :, columns, columns] = (z0[None, :] + h).T
    points[1, :, columns, columns] = (z0[None, :] - h).T
    values = np.asarray(function(points.reshape(-1, n)), dtype=float)
    values = values.reshape(2, n_steps, n, -1)
    with np.errstate(invalid="ignore", over="ignore"):
        d = (values[0] - values[1]) / (2.0 * h[:, :, None])      # (steps, n, m)
        gaps = np.abs(np.diff(d, axis=0))                         # (steps - 1, n, m)
    gaps[~np.isfinite(gaps)] = np.inf                             # a step that overflowed
    disagreement = np.maximum(gaps[:-1], gaps[1:])                # steps 1 … steps - 2
    # Rounding error grows as 1/h: its size at the smallest steps, scaled to each step,
    # is added to the disagreement (estimates that agree because they round alike, at
    # steps far below the best, do not win).
    inner = h[1:-1, :, None]
    with np.errstate(invalid="ignore"):
        rounding = np.min((disagreement * inner)[-3:], axis=0) / inner
    score = disagreement + np.where(np.isfinite(rounding), rounding, 0.0)
    best = _choose(d[1:-1], disagreement, score)                  # (n, m)
    pick = lambda a: np.take_along_axis(a, best[None], axis=0)[0]  # noqa: E731
    return pick(d[1:-1]).T, pick(score).T


def _choose(d, disagreement, score, cluster=1e-3):
    """Per entry, the index of the step to use: the step of least ``score`` in the run of
    agreeing steps (disagreement below ``cluster`` times the largest estimate) that reaches
    the smallest steps. A run at large steps can be spurious: where a nonlinearity
    saturates (a Gaussian of the network far from its centre), both sides give the same
    value and the estimates agree on a wrong one, zero; the estimates of the small steps,
    below where the function bends, then agree on another. Steps whose two sides are
    exactly equal (saturated, or a step lost in rounding against a large term) belong to
    no run."""
    k = np.arange(d.shape[0])[:, None, None]
    with np.errstate(invalid="ignore", divide="ignore"):
        relative = disagreement / np.max(np.abs(np.where(np.isfinite(d), d, 0.0)), axis=0)
    # a step whose two sides are equal tells nothing, unless no step tells anything
    informative = (d != 0.0) | np.all(d == 0.0, axis=0)
    agree = ((relative <= cluster) | (disagreement == 0.0)) & informative
    last = np.where(agree, k, -1).max(axis=0)                     # smallest agreeing step
    start = np.where(~agree & (k < last), k, -1).max(axis=0) + 1  # where its run begins
    window = np.where((k >= start) & (k <= last), score, np.inf)
    chosen = np.argmin(window, axis=0)
    return np.where(last >= 0, chosen, np.argmin(score, axis=0))
