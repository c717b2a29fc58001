"""Operating points: where the loop's rates vanish, found by Newton's method.

Newton's method on ``ẋ(z) = 0`` over the free variables ``z`` (states, inputs), with the
Jacobian of :mod:`.differences`: the vehicle is affine in its commands and the paper's loops
are linear near hover, so it converges in one or two iterations. It is affine-invariant,
which matters here, where one row of ``ẋ`` is ``1/ε² ≈ 1e18`` times another;
``control.find_operating_point`` (``scipy.optimize.root``) differences with steps of
``1.5e-8`` absolute, which move the network input of (46) by far more than its width on
the hummingbird robot. Rows and columns are scaled (each row by the size of its terms,
each variable by its size) so that an over-determined trim (12 rates, 6 commands) is
solved in the least-squares sense of relative residuals.
"""
from dataclasses import dataclass

import numpy as np

from ..errors import ConfigError
from .differences import jacobian

#: A rate counts as zero below this fraction of the size of its terms, plus FLOOR (SI
#: units: rounding leaves about 1e-15 m/s² where a force holds the weight against g).
RTOL = 1e-12
FLOOR = 1e-12
MAX_ITERATIONS = 20
#: Times after the point's (s) at which its rates are checked to stay zero.
LATER = (0.0123, 0.377)


@dataclass(frozen=True)
class Solution:
    """An operating point: ``states``, ``inputs``, ``outputs`` at time ``t``, the rates
    ``residual`` that remain there and the Newton ``iterations`` it took."""
    t: float
    states: np.ndarray
    inputs: np.ndarray
    outputs: np.ndarray
    residual: np.ndarray
    iterations: int


def solve(fn, t, x0, u0, free_states, free_inputs, rtol=RTOL, max_iterations=MAX_ITERATIONS):
    """The operating point of the loop function ``fn`` (:class:`.points.LoopFunction`)
    near ``(x0, u0)``: ``ẋ = 0``, varying the states ``free_states`` and the inputs
    ``free_inputs`` (boolean masks), the others held.

    Converged when every rate is below ``rtol`` times the size of its terms
    (``Σ_j |∂ẋ_i/∂z_j| max(|z_j|, 1)``, SI units) plus :data:`FLOOR`.
    :class:`ConfigError` if that is not reached in ``max_iterations`` (no such point, or
    not near the start).
    """
    nx = fn.x0.size
    z = np.concatenate([np.asarray(x0, float), np.asarray(u0, float)])
    free = np.concatenate([np.asarray(free_states, bool), np.asarray(free_inputs, bool)])

    def rates(points):
        return fn.batch(t, points[:, :nx], points[:, nx:])[0]

    for iteration in range(max_iterations + 1):
        f = rates(z[None, :])[0]
        if not np.any(f):
            break
        J = jacobian(lambda zz: rates(_embed(z, free, zz)), z[free])[0]
        size = np.maximum(np.abs(z[free]), 1.0)
        terms = np.abs(J) @ size
        if np.all(np.abs(f) <= rtol * terms + FLOOR):
            break
        if iteration == max_iterations:
            worst = int(np.argmax(np.abs(f) / (rtol * terms + FLOOR)))
            raise ConfigError(f"no operating point found near the start: after "
                              f"{max_iterations} Newton iterations the rate of "
                              f"{fn.state_names[worst]!r} is {f[worst]:.3g}")
        rows = np.where(terms > 0, 1.0 / np.where(terms > 0, terms, 1.0), 1.0)
        step = np.linalg.lstsq(rows[:, None] * J * size[None, :], -rows * f, rcond=None)[0]
        z[free] += size * step
    dx, y = fn(t, z[:nx], z[nx:])
    tolerance = rtol * terms + FLOOR if np.any(f) else FLOOR
    for later in LATER:         # held, the loop must not depend on time any more
        moved = fn(t + later, z[:nx], z[nx:])[0]
        if np.any(np.abs(moved) > np.maximum(tolerance, np.abs(dx))):
            worst = int(np.argmax(np.abs(moved) - tolerance))
            raise ConfigError(f"the loop held at the point still depends on time (a plant of "
                              f"time, such as beating wings, has no equilibrium): the rate of "
                              f"{fn.state_names[worst]!r} is {moved[worst]:.3g} at "
                              f"t = {t + later:g} s")
    return Solution(float(t), z[:nx].copy(), z[nx:].copy(), y, dx, iteration)


def _embed(z, free, values):
    """Rows of ``z`` with the free entries replaced by each row of ``values``."""
    out = np.repeat(z[None, :], values.shape[0], axis=0)
    out[:, free] = values
    return out
