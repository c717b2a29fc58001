"""The high-gain observer (42)–(43) estimates the rate of a measured signal."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from fwmav.observers.high_gain import high_gain_observer_rate


@pytest.mark.parametrize("epsilon", [1e-2, 1e-3])
def test_rate_estimate_converges_with_error_of_order_epsilon(epsilon):
    lam = 2.0
    x = lambda t: np.array([np.sin(t), 0.2 * np.sin(2 * t), np.cos(3 * t)])
    dx = lambda t: np.array([np.cos(t), 0.4 * np.cos(2 * t), -3 * np.sin(3 * t)])
    ddx_max = 9.0

    def f(t, y):
        a, b = high_gain_observer_rate(y[:3], y[3:], x(t), epsilon, lam)
        return np.concatenate([a, b])

    y0 = np.concatenate([x(0.0), np.zeros(3)])
    sol = solve_ivp(f, (0, 3), y0, method="Radau", rtol=1e-10, atol=1e-12, dense_output=True)
    t = np.linspace(1.0, 3.0, 40)
    err = np.array([sol.sol(ti)[3:] - dx(ti) for ti in t])
    # ξ2 = π2/ε − ẋ ≈ −ε λ ẍ (eq. 44), so ‖ξ2‖ ≤ ε h2 with h2 ≈ λ max|ẍ|.
    assert np.abs(err).max() < 1.5 * epsilon * lam * ddx_max
    assert np.abs(err).max() > 0.1 * epsilon * lam   # an observer, not the true rate


def test_observer_equals_paper_form_with_pi2_over_epsilon():
    """(π1, x̂2 = π2/ε) is the paper's (π1, π2) rescaled: same derivative of π2."""
    rng = np.random.default_rng(1)
    pi1, pi2, x1 = rng.normal(size=(3, 3))
    eps, lam = 1e-3, 1.7
    dpi1, dxhat2 = high_gain_observer_rate(pi1, pi2 / eps, x1, eps, lam)
    np.testing.assert_allclose(dpi1, pi2 / eps)                         # (42)
    np.testing.assert_allclose(eps * dxhat2 * eps, -lam * pi2 - pi1 + x1, rtol=1e-12)  # (43)
