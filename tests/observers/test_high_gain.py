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


def _euler_steps(x, period, epsilon, lam=2.0, pi1=None, xhat2=None):
    """The observer advanced by forward Euler, as a sampled-data loop does: the estimate
    read at each sample (before its step), for the measurements ``x`` (n, 3)."""
    pi1 = np.array(x[0] if pi1 is None else pi1, float)
    xhat2 = np.zeros(3) if xhat2 is None else np.array(xhat2, float)
    read = []
    for xk in x:
        read.append(xhat2.copy())
        dpi1, dxhat2 = high_gain_observer_rate(pi1, xhat2, xk, epsilon, lam)
        pi1, xhat2 = pi1 + period * dpi1, xhat2 + period * dxhat2
    return np.array(read)


def test_the_euler_step_of_the_observer_is_stable_only_for_epsilon_above_half_the_period():
    period, x = 1 / 34, np.zeros((60, 3))      # a constant signal, the observer started off
    for ratio, grows in ((0.45, True), (0.55, False), (1.0, False), (3.0, False)):
        read = _euler_steps(x, period, ratio * period, pi1=[1e-3, 0, 0], xhat2=[0.1, 0, 0])
        assert (np.abs(read[-1]).max() > np.abs(read[1]).max()) == grows, ratio


def test_at_epsilon_equal_to_the_period_the_rate_is_the_backward_difference_of_two_samples():
    period = 1 / 34
    rng = np.random.default_rng(3)
    x = np.cumsum(rng.normal(0, 0.01, (12, 3)), axis=0)
    read = _euler_steps(x, period, period)
    # deadbeat: from the third sample on, the rate read at t_k is (x_{k-1} - x_{k-2}) / T
    np.testing.assert_allclose(read[3:], (x[2:-1] - x[1:-2]) / period, rtol=1e-9, atol=1e-12)


def test_a_sampled_scenario_with_epsilon_below_half_the_period_is_refused():
    from fwmav.errors import ConfigError
    from fwmav.simulation import simulate
    from fwmav.scenarios.model import load_scenario
    sc = load_scenario("flapping-nn-output-feedback",
                       {"attitude.high_gain_observer.epsilon": 0.014})   # T/2 = 14.7 ms
    with pytest.raises(ConfigError, match="at most half the sample period"):
        simulate(sc, duration=sc.output_step)
