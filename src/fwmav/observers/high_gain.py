"""High-gain observer of the Euler-angle rates, eqs. (42)–(45).

The paper's observer is

    ε π̇_1 = π_2                                              (42)
    ε π̇_2 = −λ̄_1 π_2 − π_1 + x_r1                            (43)

with the rate estimate ``x̂_r2 = π_2 / ε`` (44). Its state is kept here as
``(π_1, x̂_r2)`` instead of ``(π_1, π_2)``: the same system, but every component
is of the size of the signal it estimates, so the integrator's absolute
tolerance means the same for all of them (``π_2`` itself is ``ε`` times smaller,
about 1e-9 rad on the insect-scale vehicle). In these variables

    π̇_1 = x̂_r2,       dx̂_r2/dt = (x_r1 − π_1 − λ̄_1 ε x̂_r2) / ε².

Only the measured angles ``x_r1`` enter; the observer is a second-order filtered
differentiator with bandwidth ``1/ε`` and damping ratio ``λ̄_1/2``.
"""
import numpy as np
from numba import njit


@njit(cache=True, error_model="numpy")
def high_gain_observer_rate_t(pi1, xhat2, x1, epsilon, lam):
    """Derivatives of ``(π_1, x̂_r2)`` from eqs. (42)–(43) as two 3-tuples."""
    k, e2 = lam * epsilon, epsilon * epsilon
    return ((xhat2[0], xhat2[1], xhat2[2]),
            ((x1[0] - pi1[0] - k * xhat2[0]) / e2, (x1[1] - pi1[1] - k * xhat2[1]) / e2,
             (x1[2] - pi1[2] - k * xhat2[2]) / e2))


@njit(cache=True, error_model="numpy")
def high_gain_observer_rate(pi1, xhat2, x1, epsilon, lam):
    """Derivatives of ``(π_1, x̂_r2)`` from eqs. (42)–(43)."""
    dpi1, dxhat2 = high_gain_observer_rate_t(pi1, xhat2, x1, epsilon, lam)
    return np.array(dpi1), np.array(dxhat2)
